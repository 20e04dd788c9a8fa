"""Brush mounts: plates holding a brush set in holes drilled at the design inclination.

The layout rule (rods or tufts of at most ``TUFT_DIAMETER``, hole = bundle +
clearance, walls of ``WALL_FACTOR * min_wall``, pitch ``D + w`` across and
``(D + w) / sin a`` along the tilt, plate thickness, the exact number of holes
a footprint holds) lives in :mod:`brushdesign.optimize.buildability`, which the
optimizer's margins use too, so a design it calls buildable builds here.  The
plate lies flat on the bed, ``x`` is the tilt direction, ``y`` across it:

* **Hole axis** makes the design inclination ``a`` with the bed plane:
  direction ``(cos a, 0, sin a)`` going up.  Holes go through the plate.
* **Spacing.**  Neighbours across the tilt plane sit ``D + w`` apart, along it
  ``(D + w) / sin a`` apart, so the wall between parallel hole axes, measured
  perpendicular to them, is ``w``; the outer walls keep ``w`` too.
* **Depth.**  The plate is ``max(MIN_PLATE_FACTOR * min_wall,
  ENGAGEMENT * D * sin a)`` thick, so each hole grips ``3 D`` of its bundle.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

from brushdesign.cad.solids import Hole, Part, box, cylinder, on_bed, union
from brushdesign.errors import GeometryError
from brushdesign.optimize.buildability import (
    ENGAGEMENT,
    MIN_PLATE_FACTOR,
    PACKING,
    ROD_DIAMETER,
    TUFT_DIAMETER,
    WALL_FACTOR,
    Bundle,
    bristle_outer_diameter,
    bundle,
    hole_grid,
)
from brushdesign.spec import Design

__all__ = [
    "ENGAGEMENT", "MIN_PLATE_FACTOR", "PACKING", "ROD_DIAMETER", "TUFT_DIAMETER", "WALL_FACTOR",
    "MountLayout", "brush_mount", "hole_centres", "mount_layout",
]


@dataclass(frozen=True)
class MountLayout:
    """Where the holes of a brush mount go (SI).

    Attributes
    ----------
    kind : {"rods", "tufts"}
    holes : int                    number of holes (tufts or rods)
    bristles_per_hole : int        at most; the last holes may hold one fewer
    bundle_diameter : float [m]    bristle or bundle diameter
    hole_diameter : float [m]      bundle + clearance
    rows, columns : int            along / across the tilt direction
    pitch_along, pitch_across : float [m]
    wall : float [m]               designed wall (perpendicular to the axes, and to the edges)
    thickness : float [m]          plate thickness
    length, width : float [m]      plate size along / across the tilt direction
    inclination : float [rad]      hole axis against the bed plane
    """

    kind: str
    holes: int
    bristles_per_hole: int
    bundle_diameter: float
    hole_diameter: float
    rows: int
    columns: int
    pitch_along: float
    pitch_across: float
    wall: float
    thickness: float
    length: float
    width: float
    inclination: float

    def to_json(self) -> dict[str, object]:
        """The layout with unit-suffixed names for parts.json."""
        data = asdict(self)
        out: dict[str, object] = {"kind": data.pop("kind")}
        for key in ("holes", "bristles_per_hole", "rows", "columns"):
            out[key] = data.pop(key)
        out["inclination_rad"] = data.pop("inclination")
        out.update({f"{key}_m": value for key, value in data.items()})
        return out


def _bundle(design: Design, part: str) -> Bundle:
    """The rods or tufts of the design's brush set (``buildability.bundle``)."""
    section = design.spec.brush.section
    if design.bristle_diameter is not None:
        diameter = design.bristle_diameter
    else:
        diameter = bristle_outer_diameter("rectangle", width=float(section.width),  # type: ignore[arg-type]
                                          thickness=float(section.thickness))  # type: ignore[arg-type]
    if design.bristle_count < 1:
        raise GeometryError(part, "brush.bristles", "a brush set needs at least one bristle")
    return bundle(diameter, design.bristle_count)


def mount_layout(design: Design, max_length: float, max_width: float,
                 part: str = "brush-mount", min_width: float = 0.0) -> MountLayout:
    """The hole layout of a brush mount inside a footprint.

    Parameters
    ----------
    design : Design
    max_length, max_width : float  [m]
        Largest plate size along / across the tilt direction.
    part : str
        Part name for errors.
    min_width : float  [m]
        Make the plate at least this wide (at most ``max_width``); otherwise it
        is as wide as its holes need.

    Raises
    ------
    GeometryError
        When the holes do not fit, or a hole is too small to print.
    """
    cad = design.spec.cad
    brush = _bundle(design, part)
    kind, per_hole, holes = brush.kind, brush.bristles_per_hole, brush.holes
    count = design.bristle_count
    hole = brush.diameter + cad.clearance
    parameter = "brush.section.diameter" if design.bristle_diameter is not None else "brush.section"
    if hole < 2.0 * cad.nozzle:
        raise GeometryError(part, parameter, f"hole of {hole:.3g} m is below the printable "
                            f"minimum of two nozzle widths ({2 * cad.nozzle:.3g} m)")
    a = design.inclination
    if not 0.0 < a < 0.5 * math.pi:
        raise GeometryError(part, "brush.inclination", "must lie strictly between 0 and 90 deg")
    grid = hole_grid(hole, a, cad.min_wall, max_length, max_width)
    columns_max, rows_max = grid.columns_max, grid.rows_max
    if columns_max < 1 or rows_max < 1 or grid.capacity < holes:
        raise GeometryError(
            part, "brush.bristles",
            f"{count} bristles need {holes} {kind[:-1]} holes of {hole:.3g} m at "
            f"{math.degrees(a):.1f} deg; a {max_length:.3g} x {max_width:.3g} m footprint "
            f"holds {grid.capacity} at printable spacing")
    columns = min(columns_max, holes)
    rows = math.ceil(holes / columns)
    columns = math.ceil(holes / rows)
    width = max((columns - 1) * grid.pitch_across + hole + 2 * grid.wall,
                min(min_width, max_width))
    return MountLayout(kind=kind, holes=holes, bristles_per_hole=per_hole,
                       bundle_diameter=brush.diameter, hole_diameter=hole, rows=rows,
                       columns=columns, pitch_along=grid.pitch_along,
                       pitch_across=grid.pitch_across, wall=grid.wall,
                       thickness=grid.thickness, length=max_length, width=width, inclination=a)


def hole_centres(layout: MountLayout) -> list[tuple[float, float]]:
    """``(x, y)`` of each hole axis at the plate's mid-thickness [m], row by row.

    The last row holds the remainder, centred across.
    """
    centres = []
    remaining = layout.holes
    for row in range(layout.rows):
        in_row = min(layout.columns, remaining)
        remaining -= in_row
        x = (row - 0.5 * (layout.rows - 1)) * layout.pitch_along
        for column in range(in_row):
            centres.append((x, (column - 0.5 * (in_row - 1)) * layout.pitch_across))
    return centres


def brush_mount(design: Design, max_length: float, max_width: float, name: str = "brush-mount",
                quantity: int = 1, min_width: float = 0.0) -> Part:
    """The plate holding one brush set, flat on the bed.

    Parameters
    ----------
    design : Design
    max_length, max_width : float  [m]   footprint the plate may use
    name : str
    quantity : int                       identical mounts to print
    min_width : float  [m]               see :func:`mount_layout`

    Returns
    -------
    Part
    """
    layout = mount_layout(design, max_length, max_width, name, min_width)
    a, t = layout.inclination, layout.thickness
    axis = (math.cos(a), 0.0, math.sin(a))
    radius = 0.5 * layout.hole_diameter
    # long enough to leave both faces: half-length * sin a > t/2 + r cos a
    cutter_length = (t + 2.0 * radius * math.cos(a)) / math.sin(a) + 2.0 * layout.wall
    cutters = [cylinder((x, y, 0.5 * t), axis, cutter_length, radius)
               for x, y in hole_centres(layout)]
    plate = box((layout.length, layout.width, t), (0.0, 0.0, 0.5 * t))
    solid = on_bed(plate - union(cutters))
    holes = tuple(Hole(f"{layout.kind[:-1]} {i}", c.original_id(), layout.hole_diameter, a)
                  for i, c in enumerate(cutters))
    return Part(
        name=name, solid=solid, quantity=quantity,
        description=f"brush mount: {layout.holes} {layout.kind[:-1]} "
                    f"hole{'s' if layout.holes != 1 else ''} at {math.degrees(a):.1f} deg "
                    f"for {design.bristle_count} bristle{'s' if design.bristle_count != 1 else ''}",
        holes=holes, layout=layout.to_json())
