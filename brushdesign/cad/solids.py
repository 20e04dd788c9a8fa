"""Small solid-modelling helpers on top of manifold3d (all lengths in metres).

Every circle is a polygon with a fixed number of sides, circumscribed about
the nominal circle, so a hole is never smaller than asked and the same input
always gives the same triangles.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field

import manifold3d
import numpy as np

#: Sides of every circle (holes, pockets, bosses).  Fixed for deterministic meshes.
CIRCLE_SIDES = 48

Manifold = manifold3d.Manifold


def circumscribed_radius(radius: float, sides: int = CIRCLE_SIDES) -> float:
    """Vertex radius of a regular polygon whose edges touch the circle ``radius`` [m]."""
    return radius / math.cos(math.pi / sides)


def box(size: Sequence[float], centre: Sequence[float] = (0.0, 0.0, 0.0)) -> Manifold:
    """An axis-aligned box of ``size`` (x, y, z) [m] centred at ``centre`` [m]."""
    return Manifold.cube(tuple(float(s) for s in size), True).translate(
        tuple(float(c) for c in centre)
    )


def box_between(low: Sequence[float], high: Sequence[float]) -> Manifold:
    """An axis-aligned box from corner ``low`` to corner ``high`` [m]."""
    low_array, high_array = np.asarray(low, float), np.asarray(high, float)
    return box(high_array - low_array, 0.5 * (low_array + high_array))


def rotation_taking_z_to(direction: Sequence[float]) -> np.ndarray:
    """The minimal rotation matrix taking ``e_z`` to the unit vector ``direction``; (3, 3)."""
    n = np.asarray(direction, float)
    n = n / np.linalg.norm(n)
    k = np.cross([0.0, 0.0, 1.0], n)
    c = float(n[2])
    if np.linalg.norm(k) < 1e-15:
        return np.eye(3) if c > 0 else np.diag([1.0, -1.0, -1.0])
    skew = np.array([[0, -k[2], k[1]], [k[2], 0, -k[0]], [-k[1], k[0], 0]])
    return np.eye(3) + skew + skew @ skew / (1.0 + c)


def cylinder(
    centre: Sequence[float],
    axis: Sequence[float],
    length: float,
    radius: float,
    sides: int = CIRCLE_SIDES,
    radius_top: float | None = None,
) -> Manifold:
    """A (possibly conical) cylinder centred at ``centre`` along ``axis`` [m].

    The polygon is circumscribed about ``radius`` (and ``radius_top``), and the
    new solid is marked as a manifold3d original so its faces can be found
    again in a product.
    """
    top = radius if radius_top is None else radius_top
    solid = Manifold.cylinder(
        float(length),
        circumscribed_radius(radius, sides),
        circumscribed_radius(top, sides),
        sides,
        True,
    )
    transform = np.zeros((3, 4))
    transform[:, :3] = rotation_taking_z_to(axis)
    transform[:, 3] = np.asarray(centre, float)
    return solid.transform(transform).as_original()


def union(solids: Sequence[Manifold]) -> Manifold:
    """Union of several solids (empty solid for none)."""
    if not solids:
        return Manifold()
    return Manifold.batch_boolean(list(solids), manifold3d.OpType.Add)


def on_bed(solid: Manifold) -> Manifold:
    """The solid moved so its lowest point is at ``z = 0`` and its box centred on x, y."""
    low, high = np.asarray(solid.bounding_box()).reshape(2, 3)
    centre = 0.5 * (low + high)
    return solid.translate((-float(centre[0]), -float(centre[1]), -float(low[2])))


@dataclass(frozen=True)
class Hole:
    """A hole of a part whose axis the checks measure back from the mesh.

    Attributes
    ----------
    label : str
        Which hole (e.g. ``tuft 3``).
    original_id : int
        manifold3d original id of the cylinder that cut it.
    diameter : float  [m]
        Nominal diameter (bristle, tuft or rod plus clearance).
    inclination : float  [rad]
        Designed angle of the axis with the bed plane (pi/2 = vertical).
    """

    label: str
    original_id: int
    diameter: float
    inclination: float


@dataclass(frozen=True)
class Part:
    """A printable part: its solid (SI, flat on the bed) and what it is for.

    Attributes
    ----------
    name : str
        File-system-safe part name, e.g. ``brush-mount``.
    solid : manifold3d.Manifold
        The solid in metres, lowest face at ``z = 0``.
    quantity : int
        How many to print.
    description : str
        One line for people.
    holes : tuple of Hole
        Holes whose axes are checked against the design.
    layout : dict
        Design numbers of the part (SI, names with units), recorded in parts.json.
    bodies : int
        Intended number of separate bodies in the mesh.
    """

    def __repr__(self) -> str:
        from brushdesign.notebook import short_repr

        return short_repr(self)

    def _repr_html_(self) -> str:
        from brushdesign.notebook import html_table

        return html_table(self)

    def summary(self) -> str:
        """The main numbers in display units, one per line."""
        from brushdesign.notebook import summary_text

        return summary_text(self)

    name: str
    solid: Manifold
    quantity: int
    description: str
    holes: tuple[Hole, ...] = ()
    layout: dict[str, object] = field(default_factory=dict)
    bodies: int = 1
