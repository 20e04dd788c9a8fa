"""How the parts and components go together, and whether the robot stands.

Robot frame: ``x`` the brushes' tilt direction, ``z`` up, the floor at
``z = 0``, the body's footprint centred on the ``z`` axis.  Each part's mesh
is modelled flat on the bed, centred on ``x, y`` (:func:`~.solids.on_bed`);
its placement is the translation taking it into the robot frame.

**Stance.**  A robot stands when its centre of mass lies inside the convex
hull of its floor contacts (the tips of the tufts or rods) with a margin: at
least ``MIN_STANCE_MARGIN`` from every edge of that support polygon.  So the
tufts of each brush set are laid out front and rear (two rows at least; a
one-set robot also left and right), spread to the edges of the mount, with
the set's bristles shared over them (same number in total, same inclination:
the brush the physics models).  A tilted tuft touches the floor
``t / (2 tan a) + l cos a`` behind its hole (:func:`~.mounts.tip_offset`), so
the mounts sit that far forward of the centre of mass, and two locating pins
on each mount's top face go into recesses in the body's underside (on the
one-brush body behind the coin motor's slot where two fit there, so the slot
keeps its depth).

**Mass.**  The printed parts at the print settings (:mod:`.printmass`), the
components (:mod:`brushdesign.components`) and the bristles (free length plus
the length held in the mount); the centre of mass is the mass-weighted mean of
each one's centre (printed parts: the centre of their solid volume).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field

import numpy as np
import shapely

from brushdesign.cad import units
from brushdesign.cad.bodies import motor_pocket_size, single_motor_x
from brushdesign.cad.mounts import (
    MountLayout,
    hole_centres,
    mount_layout,
    pin_positions,
    tip_offset,
)
from brushdesign.cad.printmass import printed_mass
from brushdesign.cad.registry import PartContext, parts_for
from brushdesign.cad.rules import PIN_DIAMETER, PIN_HEIGHT, body_wall
from brushdesign.cad.solids import Part
from brushdesign.components import resolve
from brushdesign.errors import GeometryError
from brushdesign.mechanism.mounts import mount_footprint
from brushdesign.spec import Design
from brushdesign.spec.model import Component, Components

#: Smallest distance from the centre of mass to an edge of the support polygon [m].
MIN_STANCE_MARGIN = 0.002


@dataclass(frozen=True)
class Placed:
    """A component (or the bristles of a set) placed in the robot frame (SI)."""

    name: str
    kind: str
    mass: float
    position: tuple[float, float, float]
    size: tuple[float, float, float] = (0.0, 0.0, 0.0)
    shape: str = "box"
    component: Component | None = None


@dataclass(frozen=True)
class Assembly:
    """The parts, where they go, and the stance (SI).

    Attributes
    ----------
    parts : list of Part
    placements : dict  part name -> list of (x, y, z) translations, one per copy
    components : list of Placed   components and bristles
    contacts : ndarray (n, 2)     floor contacts
    center_of_mass : ndarray (3,)
    stance_margin : float         signed distance of the centre of mass to the support
        polygon's boundary (positive inside)
    printed_mass, components_mass : float [kg]
    chosen : Components            the components used
    """

    parts: list[Part]
    placements: dict[str, list[tuple[float, float, float]]]
    components: list[Placed]
    contacts: np.ndarray
    center_of_mass: np.ndarray
    stance_margin: float
    printed_mass: float
    components_mass: float
    chosen: Components
    given: Components = field(default_factory=Components)
    part_masses: dict[str, float] = field(default_factory=dict)

    @property
    def total_mass(self) -> float:
        """Printed parts plus components [kg]."""
        return self.printed_mass + self.components_mass


def stance_margin(contacts: np.ndarray, point: np.ndarray) -> float:
    """Signed distance of ``point`` (x, y) to the boundary of the contacts' convex hull [m].

    Positive inside; ``-inf`` when the contacts span no area (fewer than three
    or all on a line).

    >>> round(stance_margin(np.array([[0, 0], [1, 0], [0, 1]]), np.array([0.2, 0.2])), 6)
    0.2
    """
    hull = shapely.MultiPoint([tuple(map(float, c)) for c in contacts]).convex_hull
    if not isinstance(hull, shapely.Polygon) or hull.area <= 0.0:
        return -math.inf
    p = shapely.Point(float(point[0]), float(point[1]))
    distance = float(hull.exterior.distance(p))
    return distance if hull.contains(p) else -distance


def _bristle_mass(design: Design, layout: MountLayout) -> float:
    """Mass of one brush set's bristles, free length plus the length in the mount [kg]."""
    spec = design.spec
    area = design.section.area()
    held = layout.thickness / math.sin(layout.inclination)
    return design.bristle_count * area * (design.brush_length + held) * spec.brush.material.density


def _mesh(part: Part):  # noqa: ANN202
    return units.mesh_in_millimetres(part.solid)[0]


def component_list(
    design: Design, chosen: Components, body_part: Part, z_body: float
) -> list[Placed]:
    spec = design.spec
    out = []
    layout = body_part.layout
    motor = chosen.motor
    if motor is not None:
        centres = layout.get("motor_centres_m") or [layout["motor_centre_m"]]
        for i, c in enumerate(centres):  # type: ignore[union-attr]
            out.append(
                Placed(
                    f"{motor.name} #{i + 1}",
                    "motor",
                    motor.mass,
                    (c[0], c[1], c[2] + z_body),
                    motor.size,
                    motor.shape,
                    motor,
                )
            )
    for kind in ("battery", "board"):
        part = getattr(chosen, kind)
        key = f"{kind}_centre_m"
        if part is not None and key in layout:
            c = layout[key]
            out.append(
                Placed(
                    part.name,
                    kind,
                    part.mass,
                    (c[0], c[1], c[2] + z_body),  # type: ignore[index]
                    part.size,
                    part.shape,
                    part,
                )
            )
        elif part is not None:
            raise GeometryError(
                "body",
                f"components.{kind}",
                f"the {spec.robot.layout} body has no place for the {kind}",
            )
    return out


def _finish(
    design: Design,
    parts: list[Part],
    placements: dict,
    placed: list[Placed],
    contacts: np.ndarray,
    chosen: Components,
) -> Assembly:
    spec = design.spec
    moments, total, printed = np.zeros(3), 0.0, 0.0
    masses = {}
    for part in parts:
        pm = printed_mass(_mesh(part), spec.cad)
        masses[part.name] = pm.mass
        for offset in placements[part.name]:
            moments += pm.mass * (pm.centroid + np.asarray(offset))
            total += pm.mass
            printed += pm.mass
    bought = 0.0
    for item in placed:
        moments += item.mass * np.asarray(item.position)
        total += item.mass
        bought += item.mass
    com = moments / total
    margin = stance_margin(contacts, com[:2])
    return Assembly(
        parts=parts,
        placements=placements,
        components=placed,
        contacts=contacts,
        center_of_mass=com,
        stance_margin=margin,
        printed_mass=printed,
        components_mass=bought,
        chosen=chosen,
        given=spec.components,
        part_masses=masses,
    )


def _check_stance(assembly: Assembly, layout_name: str) -> None:
    if assembly.stance_margin >= MIN_STANCE_MARGIN:
        return
    hull = np.ptp(assembly.contacts, axis=0) if len(assembly.contacts) else np.zeros(2)
    raise GeometryError(
        "assembly",
        "stance",
        f"the centre of mass is {assembly.stance_margin * 1e3:.3g} mm inside the support "
        f"polygon of the {len(assembly.contacts)} tuft tips (needs "
        f"{MIN_STANCE_MARGIN * 1e3:.3g} mm; the tips span {hull[0] * 1e3:.3g} x "
        f"{hull[1] * 1e3:.3g} mm): a longer or wider body, or shorter or steeper brushes, "
        f"widen the {layout_name} robot's stance",
    )


def assemble(design: Design) -> Assembly:
    """Build every part and place parts and components (raises GeometryError when not buildable).

    The parts are the layout's entries of :data:`brushdesign.cad.registry.PARTS`.
    Two passes: the parts built without locating pins give the masses that fix
    where the brush mounts go (tips centred under the centre of mass); the pins
    are laid out there and every part is built again with them.

    Raises
    ------
    GeometryError
        When a part cannot be built, a component does not fit, or the robot
        would not stand (parameter ``stance``).
    """
    spec = design.spec
    layout_name = spec.robot.layout
    if layout_name == "holonomic":
        from brushdesign.cad.stewart_assembly import assemble_holonomic

        return assemble_holonomic(design)
    body = spec.robot.body
    cad = spec.cad
    wall = body_wall(cad.min_wall)
    pin_d = max(PIN_DIAMETER, 4.0 * cad.nozzle)
    pin_h = max(PIN_HEIGHT, 2.0 * cad.layer_height)
    chosen = resolve(spec)
    entries = parts_for(layout_name)
    on_body = [e for e in entries if e.carrier == "body"]
    on_mounts = [e for e in entries if e.carrier == "mounts"]
    context = PartContext(design, chosen)
    first = {e: e.make(context) for e in on_body}  # the body's own failures first
    if layout_name == "single":
        footprint = mount_footprint(layout_name, body.length, body.width)
        layout = mount_layout(
            design, *footprint, min_width=body.width, min_rows=2, min_columns=2, spread=True
        )
        sides: tuple[float, ...] = (0.0,)
    else:
        track = design.track_width
        if track is None:
            raise GeometryError("body", "robot.track_width", "the differential layout needs it")
        footprint = mount_footprint(layout_name, body.length, body.width, track)
        under_motor = motor_pocket_size(design, chosen.motor)[1] + 2.0 * cad.min_wall
        layout = mount_layout(
            design, *footprint, min_width=under_motor, min_rows=2, min_columns=1, spread=True
        )
        sides = (-0.5 * track, 0.5 * track)
    offset = tip_offset(layout, design.brush_length)
    z_mount = design.brush_length * math.sin(layout.inclination)
    z_body = z_mount + layout.thickness
    context = dataclasses.replace(
        context,
        mount=layout,
        footprint=footprint,
        sides=sides,
        pin_diameter=pin_d,
        pin_height=pin_h,
        z_mount=z_mount,
        z_body=z_body,
    )
    # first pass without pins: where does the centre of mass of the rest sit?
    first.update({e: e.make(context) for e in on_mounts})
    rest_parts, rest_x_parts, moving, moving_x = 0.0, 0.0, 0.0, 0.0
    carried_on_body = []
    for entry, part in first.items():
        pm = printed_mass(_mesh(part), cad)
        carried = entry.carried(context, part)
        where = entry.place(context, part)
        if entry.carrier == "mounts":  # moves with the mounts: x relative to the mounts'
            per_copy = sum(item.mass for item in carried) / len(where)  # bristles at the mounts' x
            moving += len(where) * (pm.mass + per_copy)
            moving_x += len(where) * pm.mass * pm.centroid[0]
            moving_x += pm.mass * sum(w[0] - context.shift for w in where)
        else:
            rest_parts += len(where) * pm.mass
            rest_x_parts += pm.mass * sum(pm.centroid[0] + w[0] for w in where)
            carried_on_body += carried
    rest = rest_parts + sum(p.mass for p in carried_on_body)
    rest_x = rest_x_parts + sum(p.mass * p.position[0] for p in carried_on_body)
    # tips centred under the centre of mass: shift s = offset + x_com(s), x_com linear in s
    total = rest + moving
    shift = (offset + (rest_x + moving_x) / total) / (1.0 - moving / total)
    body_range = (
        -0.5 * body.length + wall + 0.5 * pin_d - shift,
        0.5 * body.length - wall - 0.5 * pin_d - shift,
    )
    pins = []
    if layout_name == "single" and chosen.motor is not None and chosen.motor.shape == "coin":
        # pins behind the coin's slot at the front, so the slot keeps its depth over the
        # body wall (bodies.slot_floor); where no two fit there, the slot's floor rises
        slot_rear = single_motor_x(design, chosen.motor)[1]
        clear = slot_rear - wall - 0.5 * pin_d - cad.clearance - shift - 1e-6
        pins = pin_positions(layout, pin_d, (body_range[0], min(body_range[1], clear)))
    pins = pins or pin_positions(layout, pin_d, body_range)
    if not pins:
        raise GeometryError(
            "brush-mount",
            "robot.body.length",
            f"no room for two locating pins of {pin_d:.3g} m between the tuft "
            f"holes under the body (the mounts sit {shift * 1e3:.3g} mm forward "
            "so the tufts' tips are under the centre of mass)",
        )
    context = dataclasses.replace(context, shift=shift, pins=tuple(pins))
    parts = [entry.make(context) for entry in entries]
    placements, placed = {}, []
    for carrier in ("body", "mounts"):  # the body's parts and components first
        for entry, part in zip(entries, parts, strict=True):
            if entry.carrier == carrier:
                placements[part.name] = entry.place(context, part)
                placed += entry.carried(context, part)
    tips = [(x + shift - offset, y + side) for side in sides for x, y in hole_centres(layout)]
    assembly = _finish(design, parts, placements, placed, np.array(tips), chosen)
    _check_stance(assembly, layout_name)
    return assembly
