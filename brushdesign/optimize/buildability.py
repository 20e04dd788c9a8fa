"""Buildability of the brush mounts: the mount rule as margins, exact and relaxed.

The rule itself (rods or tufts, holes, spacing, footprint, exact capacity)
lives in :mod:`brushdesign.mechanism.mounts`, which the printed brush mount
(:mod:`brushdesign.cad.mounts`) reads too, so a design the optimizer calls
buildable builds; its names are importable from here as well.  All SI.

The relaxation (:func:`buildability_margins`, floats, numpy or CasADi)
    Smooth, and *conservative*: every design whose relaxed margins are all
    >= 1 passes the exact rule (for whole bristle counts).  Each exact
    quantity is replaced by a bound on the safe side:

    * ``floor(x + 1e-9) + 1 > x``: the rows and columns that fit are at least
      ``x_r`` and ``x_c``; the packing margin is ``x_c x_r / holes`` when both
      are >= 0, else ``min(x_c, x_r) / holes < 0`` (never >= 1 with a hole that
      does not fit at all);
    * tufts: ``n_max >= n_low = max(PACKING (TUFT_DIAMETER / d)^2 - 1, 1)``, so
      ``holes <= ceil(N / n_max) <= 1 + (N - 1) / n_low``; the bundle is at most
      ``TUFT_DIAMETER`` (``n <= n_max``) and at least ``d sqrt(n_tuft /
      PACKING)`` with ``n_tuft = N n_low / (N + n_low) <= n`` (without the
      ``1 / PACKING`` when the count may be 1, a rod of ``d``);
    * rods: ``holes = N`` and ``D = d + clearance`` exactly;
    * ``max(p, q) <= (p^16 + q^16)^(1/16)`` for the plate thickness; ``x_c`` and
      ``x_r`` fall as ``D`` and ``t`` grow, so the larger ``D`` and ``t`` are
      safe.

    Rods or tufts is chosen from the diameter's range: rods when the range
    lies at or above ``ROD_DIAMETER``, tufts when it lies below (a single
    bristle is then covered by the tuft bounds), and per design point when the
    range straddles it (there the margin jumps at ``ROD_DIAMETER``, as the rule
    does).  The ranges are NLP parameters, so the choice costs no rebuild.

After a solve the optimizer checks the chosen design with :func:`exact_margins`
(the integer rule); a violation counts as an unmet margin.
Each margin is "allowed over actual" like the physics margins: >= 1 when met.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import casadi
import numpy as np

from brushdesign.mechanism.mounts import (
    ENGAGEMENT,
    FLOOR_SLACK,
    MIN_PLATE_FACTOR,
    PACKING,
    ROD_DIAMETER,
    TUFT_DIAMETER,
    WALL_FACTOR,
    Bundle,
    HoleGrid,
    bristle_outer_diameter,
    bundle,
    columns_argument,
    footprint_widths,
    hole_grid,
    mount_footprint,
    mount_wall,
    plate_thickness,
    rows_argument,
)
from brushdesign.physics import sections
from brushdesign.physics.mathns import is_casadi, namespace_for
from brushdesign.physics.sections import shape_class

__all__ = [
    "BUILDABILITY_NAMES",
    "ENGAGEMENT",
    "FLOOR_SLACK",
    "MIN_PLATE_FACTOR",
    "PACKING",
    "PRINTABILITY_NAMES",
    "ROD_DIAMETER",
    "SAFETY",
    "SMOOTH_MAX_POWER",
    "TUFT_DIAMETER",
    "WALL_FACTOR",
    "Bundle",
    "HoleGrid",
    "MountInputs",
    "bristle_outer_diameter",
    "buildability_margins",
    "bundle",
    "columns_argument",
    "exact_margins",
    "footprint_widths",
    "hole_grid",
    "mount_footprint",
    "mount_margins",
    "mount_wall",
    "plate_thickness",
    "rows_argument",
]

#: Exponent of the smooth upper bound of ``max`` in the relaxation.
SMOOTH_MAX_POWER = 16
#: Every mount margin is divided by ``1 + SAFETY`` (room for the NLP's tolerances).
SAFETY = 1e-6

#: Names of the buildability margins, by layout (the NLP's, after the physics ones).
BUILDABILITY_NAMES = {
    "single": ("mount_packing",),
    "holonomic": (),
    "differential": ("mount_packing_inner", "mount_packing_outer"),
}
#: Names of the printability constraints, by layout: hard constraints (>= 1) of the NLP,
#: not margins to maximize (a fixed bristle would otherwise cap every robust design).
PRINTABILITY_NAMES = {"single": ("mount_hole",), "holonomic": (), "differential": ("mount_hole",)}


def _where(condition, if_true, if_false):
    """``if_true`` where ``condition`` holds, else ``if_false`` (bool, numpy or CasADi)."""
    if isinstance(condition, (bool, np.bool_)):
        return if_true if condition else if_false
    if is_casadi(condition):
        return casadi.if_else(condition, if_true, if_false)
    return np.where(condition, if_true, if_false)


# -- the exact rule --------------------------------------------------------------------------
def exact_margins(spec) -> dict[str, float]:
    """The integer rule on a fixed spec: holes that fit over holes needed, per footprint.

    Returns
    -------
    dict
        ``mount_packing*``: capacity / holes; ``mount_hole``: hole / two nozzle widths;
        holonomic: ``mount_packing`` = 1 / bristles for one round rod per set (0 for a
        section that is not round).  Each >= 1 when the parts can be built.
    """
    robot, brush, cad = spec.robot, spec.brush, spec.cad
    count = int(brush.bristles)
    section = brush.section
    if robot.layout == "holonomic":
        return {"mount_packing": 1.0 / count if shape_class(section.shape).round else 0.0}
    diameter = bristle_outer_diameter(
        section.shape, section.diameter, section.width, section.thickness
    )
    brush_bundle = bundle(float(diameter), count)
    hole = brush_bundle.diameter + cad.clearance
    inclination = float(brush.inclination)
    track = None if robot.track_width is None else float(robot.track_width)
    out: dict[str, float] = {}
    for name, width in footprint_widths(robot.layout, robot.body.width, track).items():
        grid = hole_grid(hole, inclination, cad.min_wall, robot.body.length, width)
        out[name] = grid.capacity / brush_bundle.holes
    out["mount_hole"] = hole / (2.0 * cad.nozzle)
    return out


# -- the relaxation --------------------------------------------------------------------------
def _smooth_max(first, second):
    """A smooth upper bound of ``max(first, second)`` for ``first > 0``, ``second >= 0``."""
    power = SMOOTH_MAX_POWER
    return first * (1.0 + (second / first) ** power) ** (1.0 / power)


def _grid_lower_bound(columns, rows, ns):
    """``x_c x_r`` when both are >= 0, else the negative one (no grid fits)."""
    low, high = ns.minimum(columns, rows), ns.maximum(columns, rows)
    return ns.maximum(low, 0.0) * high + ns.minimum(low, 0.0)


def _relaxed_bundle(bristles, diameter, clearance, tufts: bool, single_possible, ns):
    """``(holes, largest hole, smallest hole)`` bounds of one branch [-, m, m]."""
    if not tufts:
        hole = diameter + clearance
        return bristles, hole, hole
    per_tuft_low = ns.maximum(PACKING * (TUFT_DIAMETER / diameter) ** 2 - 1.0, 1.0)
    holes = 1.0 + (bristles - 1.0) / per_tuft_low
    in_tuft = bristles * per_tuft_low / (bristles + per_tuft_low)
    ratio = _where(single_possible, in_tuft, in_tuft / PACKING)
    return holes, TUFT_DIAMETER + clearance, diameter * ns.sqrt(ratio) + clearance


def _relaxed_branch(
    tufts: bool, bristles, diameter, inclination, body_length, widths, cad, single_possible, ns
) -> dict:
    holes, hole, hole_low = _relaxed_bundle(
        bristles, diameter, cad.clearance, tufts, single_possible, ns
    )
    wall = mount_wall(cad.min_wall)
    thickness = plate_thickness(hole, inclination, cad.min_wall, maximum=_smooth_max)
    rows = rows_argument(body_length, hole, wall, thickness, inclination)
    out = {
        name: _grid_lower_bound(columns_argument(width, hole, wall), rows, ns) / holes
        for name, width in widths.items()
    }
    out["mount_hole"] = hole_low / (2.0 * cad.nozzle)
    return out


def _exact_branch(bristles, diameter, inclination, body_length, widths, cad, ns) -> dict:
    """The integer rule as margins: smooth in the inclination and the lengths, piecewise
    constant in the bristle count and diameter (use it with those fixed)."""
    per_tuft_max = ns.maximum(ns.floor(PACKING * (TUFT_DIAMETER / diameter) ** 2), 1.0)
    per_tuft = ns.ceil(bristles / ns.ceil(bristles / per_tuft_max))
    rods = _where(diameter >= ROD_DIAMETER, True, bristles < 1.5)
    holes = _where(rods, bristles, ns.ceil(bristles / per_tuft))
    hole = _where(rods, diameter, diameter * ns.sqrt(per_tuft / PACKING)) + cad.clearance
    wall = mount_wall(cad.min_wall)
    thickness = plate_thickness(hole, inclination, cad.min_wall, maximum=ns.maximum)
    rows = rows_argument(body_length, hole, wall, thickness, inclination) + 1.0 + FLOOR_SLACK
    out = {}
    for name, width in widths.items():
        columns = ns.floor(columns_argument(width, hole, wall) + FLOOR_SLACK) + 1.0
        rows_needed = ns.ceil(holes / ns.maximum(columns, 1.0))
        out[name] = _where(columns >= 1.0, rows / rows_needed, ns.minimum(columns, 0.0))
    out["mount_hole"] = hole / (2.0 * cad.nozzle)
    return out


def buildability_margins(layout: str, *args: Any, **kwargs: Any) -> dict:
    """Relaxed (or exact) mount-packing margins of one brush set.

    Same arguments and result as :func:`mount_margins`, restricted to
    :data:`BUILDABILITY_NAMES` ``[layout]``.
    """
    margins = mount_margins(layout, *args, **kwargs)
    return {name: margins[name] for name in BUILDABILITY_NAMES[layout]}


@dataclasses.dataclass(frozen=True, eq=False)
class MountInputs:
    """The arguments of :func:`mount_margins` for one brush set, named as its parameters
    (floats, numpy arrays or CasADi symbols); :meth:`of` reads them from a spec.

    >>> import math
    >>> from brushdesign.spec.model import Cad
    >>> inputs = MountInputs("single", 600, 0.0002, math.radians(40), 0.03, 0.014, None, Cad())
    >>> {name: round(float(m), 3) for name, m in inputs.buildability().items()}
    {'mount_packing': 1.077}
    """

    layout: str
    bristles: Any
    diameter: Any
    inclination: Any
    body_length: Any
    body_width: Any
    track_width: Any
    cad: Any
    diameter_range: tuple | None = None
    bristles_range: tuple | None = None
    exact: bool = False

    @classmethod
    def of(cls, spec: Any, ranges: Mapping | None = None, exact: bool = False) -> MountInputs:
        """The inputs of ``spec``'s brush set: its values as they stand (floats for a fixed
        spec, symbols for the optimizer's), the footprint of its section as the diameter;
        ``ranges`` (the variables' ``(min, max)`` by dotted path) give the diameter and
        bristle-count ranges."""
        robot, brush = spec.robot, spec.brush
        ranges = ranges or {}
        return cls(
            layout=robot.layout,
            bristles=brush.bristles,
            diameter=sections.of(brush.section).footprint_diameter(),
            inclination=brush.inclination,
            body_length=robot.body.length,
            body_width=robot.body.width,
            track_width=robot.track_width,
            cad=spec.cad,
            diameter_range=ranges.get("brush.section.diameter"),
            bristles_range=ranges.get("brush.bristles"),
            exact=exact,
        )

    def margins(self) -> dict:
        """:func:`mount_margins` of these inputs."""
        return mount_margins(**{f.name: getattr(self, f.name) for f in dataclasses.fields(self)})

    def buildability(self) -> dict:
        """:func:`buildability_margins` of these inputs."""
        margins = self.margins()
        return {name: margins[name] for name in BUILDABILITY_NAMES[self.layout]}


def mount_margins(
    layout: str,
    bristles,
    diameter,
    inclination,
    body_length,
    body_width,
    track_width,
    cad,
    diameter_range=None,
    bristles_range=None,
    exact: bool = False,
) -> dict:
    """Relaxed mount margins of one brush set (see the module docstring).

    Parameters
    ----------
    layout : {"single", "differential", "holonomic"}
    bristles : [-]          bristles per set (relaxed or whole)
    diameter : [m]          :func:`bristle_outer_diameter`
    inclination : [rad]
    body_length, body_width : [m]
    track_width : [m] or None   ``W`` (differential only)
    cad : Cad-like          ``clearance``, ``min_wall``, ``nozzle`` [m]
    diameter_range, bristles_range : (low, high) or None
        The variables' ranges (None: fixed at the value given); they choose the
        rods or tufts bounds.
    exact : bool
        Give the integer rule itself instead of the relaxation: ``rows that fit
        / rows needed`` (``ceil(holes / columns)``) with the columns, holes and
        hole size exact.  It is smooth in the inclination, brush length and
        body size but piecewise constant in the bristle count, diameter and
        track width, so the optimizer uses it when those are fixed.

    Any argument may be a float, a numpy array or a CasADi symbol.

    Returns
    -------
    dict
        :data:`BUILDABILITY_NAMES` and :data:`PRINTABILITY_NAMES` ``[layout]`` -> margin
        (all >= 1: the exact rule holds).

    Examples
    --------
    >>> import math
    >>> from brushdesign.spec.model import Cad
    >>> m = mount_margins("single", 600, 0.0002, math.radians(40), 0.03, 0.014,
    ...                          None, Cad())
    >>> round(float(m["mount_packing"]), 3), round(float(m["mount_hole"]), 3)
    (1.077, 2.615)
    """
    widths = footprint_widths(layout, body_width, track_width)
    if not widths:
        return {}
    ns = namespace_for(
        bristles,
        diameter,
        inclination,
        body_length,
        body_width,
        track_width,
        cad.clearance,
        cad.min_wall,
        cad.nozzle,
    )
    if exact:
        margins = _exact_branch(bristles, diameter, inclination, body_length, widths, cad, ns)
        return {name: margins[name] / (1.0 + SAFETY) for name in margins}
    low, high = diameter_range if diameter_range is not None else (diameter, diameter)
    single_possible = (bristles_range[0] if bristles_range is not None else bristles) < 1.5
    args = (bristles, diameter, inclination, body_length, widths, cad, single_possible, ns)
    rods = _relaxed_branch(False, *args)
    tufts = _relaxed_branch(True, *args)
    return {
        name: _where(
            low >= ROD_DIAMETER,
            rods[name],
            _where(
                high < ROD_DIAMETER,
                tufts[name],
                _where(diameter >= ROD_DIAMETER, rods[name], tufts[name]),
            ),
        )
        / (1.0 + SAFETY)
        for name in rods
    }
