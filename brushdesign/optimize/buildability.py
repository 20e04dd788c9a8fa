"""Buildability limits of the brush mounts (formulas of the optimizer's own).

The physics margins come from :func:`brushdesign.physics.evaluate.design_terms`;
this module adds the geometry the printed parts need: the bristles of one brush
set must fit the mount that holds them.

Mount packing
    Each bristle takes a square cell of its section's outer size (``d^2`` for a
    circle, ``width * thickness`` for a rectangle); the cells may cover at most
    :data:`MOUNT_FILL` of the mount's face (a tufted head is about half holes,
    half plastic between them).  The face is ``body.length`` long and

    * ``single`` / ``holonomic``: ``body.width / brush_sets`` wide;
    * ``differential``: at most the track width ``W`` (the two mounts must not
      overlap) and at most ``body.width - W`` (both mounts inside the body), so
      two margins, ``mount_packing_inner`` and ``mount_packing_outer``.

Each margin is "allowed over actual" like the physics margins: >= 1 when met.
It works on floats and CasADi symbols.
"""

from __future__ import annotations

#: Largest fraction of a mount's face the bristle cells may cover [-].
MOUNT_FILL = 0.5

#: Names of the buildability margins, by layout.
BUILDABILITY_NAMES = {
    "single": ("mount_packing",),
    "holonomic": ("mount_packing",),
    "differential": ("mount_packing_inner", "mount_packing_outer"),
}


def bristle_cell_area(shape: str, diameter=None, width=None, thickness=None):
    """Square cell one bristle takes in the mount [m^2].

    Examples
    --------
    >>> round(bristle_cell_area("circle", diameter=0.0002), 12)
    4e-08
    """
    if shape == "circle":
        return diameter**2
    return width * thickness


def buildability_margins(layout: str, bristles, cell_area, body_length, body_width,
                         track_width=None, brush_sets: int = 1) -> dict:
    """Mount-packing margins of one brush set (see the module docstring).

    Parameters
    ----------
    layout : {"single", "differential", "holonomic"}
    bristles : float  [-]           bristles per set (relaxed or whole)
    cell_area : float  [m^2]        :func:`bristle_cell_area`
    body_length, body_width : float  [m]
    track_width : float or None  [m]  ``W`` (differential only)
    brush_sets : int

    Returns
    -------
    dict
        Margin name -> ``MOUNT_FILL * face / (bristles * cell_area)``.

    Examples
    --------
    >>> m = buildability_margins("differential", 40, 4e-8, 0.045, 0.05, 0.04, 2)
    >>> round(m["mount_packing_outer"], 3)
    140.625
    """
    needed = bristles * cell_area
    if layout == "differential":
        return {
            "mount_packing_inner": MOUNT_FILL * body_length * track_width / needed,
            "mount_packing_outer": MOUNT_FILL * body_length * (body_width - track_width) / needed,
        }
    return {"mount_packing": MOUNT_FILL * body_length * body_width / brush_sets / needed}
