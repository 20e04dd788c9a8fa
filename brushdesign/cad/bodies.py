"""Robot bodies: the single-brush body and the differential-drive body.

Both are boxes of the spec's ``robot.body`` size printed bottom-down, with
pockets open at the top (no overhangs):

* a **motor pocket** per motor, sized from ``spec.motor`` plus clearance, the
  motor's axle along ``x`` so the eccentric mass turns in the vertical ``y-z``
  plane (the vertical part of its force is the force of the fast model): a
  cylinder motor lies in a U-shaped trough (its axis at ``height - r``); a coin
  motor stands on edge in a U-shaped slot as thick as the coin along ``x`` and
  as wide as its diameter across.  The slot is as deep as the coin is across
  where the body is high enough over its floor wall; in a lower body it is as
  deep as the floor wall allows and the coin stands proud of the top, so long
  as the slot still reaches the coin's axle (half its diameter) and holds it.
  Where a locating pin's recess lies under the slot, the floor wall is kept
  over the recess (:func:`slot_floor`);
* the differential body puts its two motors over the brush sets at
  ``y = +-W/2`` and a **cell and board bay** between them, the single body its
  motor at the front and its coin cell at the rear; **wire channels** join the
  pockets;
* the brush mounts **locate** on pins that go into recesses in the body's
  underside (no glue-only joint).

Walls and floors keep the body wall (:func:`~.rules.body_wall`); a body too
small for its pockets is a :class:`~brushdesign.errors.GeometryError` naming
the spec field.  Where the body has room it is hollowed (:mod:`.hollow`): an
open-top cavity with body walls around every pocket, bay, channel and recess.
"""

from __future__ import annotations

import dataclasses
from typing import TYPE_CHECKING

from brushdesign.cad.hollow import cavity
from brushdesign.cad.rules import MIN_BAY_WIDTH, POCKET_SLACK, WIRE_CHANNEL_FACTOR, body_wall
from brushdesign.cad.solids import (
    CIRCLE_SIDES,
    Manifold,
    Part,
    box,
    box_between,
    cylinder,
    on_bed,
    union,
)
from brushdesign.errors import GeometryError
from brushdesign.spec import Design
from brushdesign.spec.model import Component, Components

if TYPE_CHECKING:
    from brushdesign.cad.assembly import Placed
    from brushdesign.cad.registry import PartContext


def _motor_size(design: Design, motor: Component | None) -> tuple[str, float, float]:
    """``(shape, diameter, length)`` of the motor the pocket is for [m]."""
    if motor is not None:
        return motor.shape, motor.size[1], motor.size[0]
    m = design.spec.motor
    return m.shape, m.diameter, m.length


def motor_pocket_size(
    design: Design, motor: Component | None = None, floor: float | None = None
) -> tuple[float, float, float]:
    """``(length along x, width across, depth)`` of one motor pocket [m].

    The motor's catalogue size (or the spec's ``motor.diameter``/``length``)
    plus the spec's clearance on every side, the axle along ``x``: a cylinder
    motor's length or a coin motor's thickness along ``x``, the diameter across
    and down.  A coin's slot is never deeper than the body leaves over its
    ``floor`` (default: the body wall; the coin then stands proud of the top, and
    :func:`motor_pocket` checks that the slot still holds it).
    """
    shape, diameter, length = _motor_size(design, motor)
    clearance = design.spec.cad.clearance
    d = diameter + 2.0 * clearance
    along = length + 2.0 * clearance
    if shape == "coin":
        if floor is None:
            floor = body_wall(design.spec.cad.min_wall)
        return along, d, min(d, design.spec.robot.body.height - floor)
    return along, d, d


def single_motor_x(design: Design, motor: Component | None = None) -> tuple[float, float]:
    """``(centre, rear edge)``: where the one-brush body's motor pocket lies along x [m].

    The pocket sits at the front end (``+x``) behind the body wall.
    """
    length = motor_pocket_size(design, motor)[0]
    front = 0.5 * design.spec.robot.body.length - body_wall(design.spec.cad.min_wall)
    return front - 0.5 * length, front - length


def slot_floor(
    design: Design,
    x: float,
    y: float,
    motor: Component | None,
    pins: list[tuple[float, float]],
    pin_diameter: float,
    pin_height: float,
) -> float:
    """The floor a coin motor's slot at ``(x, y)`` keeps under it [m].

    The body wall over the underside, or over the top of a locating pin's
    recess where the recess, grown by the body wall, reaches under the slot
    (seen from above).  A cylinder's trough is as deep as the motor is across
    whatever its floor; this is the coin's.
    """
    wall = body_wall(design.spec.cad.min_wall)
    if _motor_size(design, motor)[0] != "coin":
        return wall
    clearance = design.spec.cad.clearance
    length, width, _ = motor_pocket_size(design, motor)
    reach = 0.5 * pin_diameter + clearance + wall
    for px, py in pins:
        dx = max(abs(px - x) - 0.5 * length, 0.0)
        dy = max(abs(py - y) - 0.5 * width, 0.0)
        if dx * dx + dy * dy < reach * reach:
            return pin_height + clearance + wall  # the recess's depth (pin_recesses) + wall
    return wall


def motor_centre_z(
    design: Design, motor: Component | None = None, floor: float | None = None
) -> float:
    """Height of the motor's centre over the body's underside [m].

    A cylinder motor lies with its top at the body's top; a coin motor stands
    on the bottom of its slot (over ``floor``, default the body wall), so in a
    body lower than the coin it stands proud.
    """
    shape, diameter, _ = _motor_size(design, motor)
    top = design.spec.robot.body.height
    if shape == "coin":
        return top - motor_pocket_size(design, motor, floor)[2] + 0.5 * diameter
    return top - 0.5 * diameter


def motor_pocket(
    design: Design,
    x: float,
    y: float,
    part: str,
    motor: Component | None = None,
    floor: float | None = None,
) -> Manifold:
    """The cutter of one motor pocket centred at ``(x, y)`` on the body top [m].

    ``floor``: what a coin's slot keeps under it (:func:`slot_floor`; default
    the body wall).
    """
    body = design.spec.robot.body
    length, width, depth = motor_pocket_size(design, motor, floor)
    shape = _motor_size(design, motor)[0]
    wall = body_wall(design.spec.cad.min_wall)
    under = wall if floor is None else floor
    if shape == "coin" and depth < 0.5 * width:
        raise GeometryError(
            part,
            "motor.diameter",
            f"a coin motor {width:.3g} m across (with clearance) stands on edge in a slot "
            f"only {depth:.3g} m deep over a {under:.3g} m floor (the body wall"
            f"{', over a locating pin' if under > wall else ''}) in a {body.height:.3g} m "
            f"high body: the slot must reach the coin's axle to hold it (a body "
            f"{0.5 * width + under:.3g} m high does)",
        )
    if depth > body.height - wall:
        raise GeometryError(
            part,
            "motor.diameter",
            f"a {depth:.3g} m deep motor pocket leaves less than "
            f"{wall:.3g} m of floor in a {body.height:.3g} m high body "
            f"(a body {depth + wall:.3g} m high fits it)",
        )
    if length > body.length - 2 * wall or width > body.width - 2 * wall:
        raise GeometryError(
            part,
            "robot.body.length" if length > body.length - 2 * wall else "robot.body.width",
            f"a {length:.3g} x {width:.3g} m motor pocket does not fit in the "
            f"{body.length:.3g} x {body.width:.3g} m body with {wall:.3g} m walls"
            f" (needs {length + 2 * wall:.3g} x {width + 2 * wall:.3g} m)",
        )
    top = body.height
    radius = 0.5 * width
    axis_z = top - depth + radius  # a coin's slot may be shallower than the coin is across
    trough = cylinder((x, y, axis_z), (1, 0, 0), length, radius, CIRCLE_SIDES)
    above = box_between(
        (x - 0.5 * length, y - radius, axis_z), (x + 0.5 * length, y + radius, top + wall)
    )
    return trough + above


def component_pocket(
    component: Component, x: float, y: float, top: float, floor: float, clearance: float
) -> tuple[Manifold, tuple[float, float, float]]:
    """A pocket open at the top for a battery or board lying flat, and its centre [m].

    Round for a coin cell, rectangular otherwise; the component's own size plus
    the clearance on every side, ``POCKET_SLACK`` deeper than the component.
    Returns the cutter and where the component's centre sits.
    """
    height = component.size[2] if component.shape == "box" else component.size[0]
    bottom = max(floor, top - height - POCKET_SLACK)
    if component.shape == "coin":
        r = 0.5 * component.size[1] + clearance
        cutter = cylinder(
            (x, y, 0.5 * (bottom + top) + 0.001), (0, 0, 1), top - bottom + 0.002, r, CIRCLE_SIDES
        )
    else:
        half = (0.5 * component.size[0] + clearance, 0.5 * component.size[1] + clearance)
        cutter = box_between(
            (x - half[0], y - half[1], bottom), (x + half[0], y + half[1], top + 0.001)
        )
    return cutter, (x, y, bottom + 0.5 * height)


def _footprint(component: Component, clearance: float) -> tuple[float, float]:
    if component.shape == "coin":
        return (component.size[1] + 2 * clearance,) * 2
    return component.size[0] + 2 * clearance, component.size[1] + 2 * clearance


def _height(component: Component) -> float:
    return component.size[2] if component.shape == "box" else component.size[0]


def channel(
    start: tuple[float, float], end: tuple[float, float], top: float, design: Design
) -> Manifold:
    """A wire channel: a groove in the top face from ``start`` to ``end`` (along x or y) [m]."""
    side = WIRE_CHANNEL_FACTOR * design.spec.cad.nozzle
    low = (min(start[0], end[0]) - 0.5 * side, min(start[1], end[1]) - 0.5 * side, top - side)
    high = (max(start[0], end[0]) + 0.5 * side, max(start[1], end[1]) + 0.5 * side, top + 0.001)
    return box_between(low, high)


def pin_recesses(
    design: Design, pins: list[tuple[float, float]], diameter: float, height: float
) -> list[Manifold]:
    """Blind holes in the body's underside for the mounts' locating pins [m]."""
    clearance = design.spec.cad.clearance
    depth = height + clearance
    return [
        cylinder(
            (x, y, 0.5 * depth - 0.0005),
            (0, 0, 1),
            depth + 0.001,
            0.5 * diameter + clearance,
            CIRCLE_SIDES,
        )
        for x, y in pins
    ]


def single_body(
    design: Design,
    components: Components | None = None,
    pins: list[tuple[float, float]] = (),
    pin_diameter: float = 0.0,  # type: ignore[assignment]
    pin_height: float = 0.0,
) -> Part:
    """The body of a one-brush robot: motor pocket, coin-cell pocket, wire channel.

    The motor sits at the front end (``+x``), the cell at the rear; a wire
    channel joins them; the brush mount's pins go into recesses underneath.
    """
    body = design.spec.robot.body
    cad = design.spec.cad
    wall = body_wall(cad.min_wall)
    motor = components.motor if components else None
    length, width, _ = motor_pocket_size(design, motor)
    x_motor = single_motor_x(design, motor)[0]
    floor = slot_floor(design, x_motor, 0.0, motor, list(pins), pin_diameter, pin_height)
    cutters = [motor_pocket(design, x_motor, 0.0, "body", motor, floor)]
    layout: dict[str, object] = {
        "motor_pocket_m": list(motor_pocket_size(design, motor, floor)),
        "motor_centre_m": [x_motor, 0.0, motor_centre_z(design, motor, floor)],
    }
    battery = components.battery if components else None
    if battery is not None:
        bl, bw = _footprint(battery, cad.clearance)
        x_cell = -0.5 * body.length + wall + 0.5 * bl
        room = (body.length - 3 * wall - length, body.width - 2 * wall)
        if bl > room[0] or bw > room[1] or _height(battery) + wall > body.height:
            raise GeometryError(
                "body",
                "robot.body.length",
                f"the {battery.name} cell ({bl:.3g} x {bw:.3g} m with "
                f"clearance) does not fit beside the motor: a body of "
                f"{length + bl + 3 * wall:.3g} x {max(width, bw) + 2 * wall:.3g}"
                f" x {_height(battery) + wall:.3g} m does",
            )
        cutter, centre = component_pocket(battery, x_cell, 0.0, body.height, wall, cad.clearance)
        cutters += [cutter, channel((x_cell, 0.0), (x_motor, 0.0), body.height, design)]
        layout["battery_centre_m"] = list(centre)
    cutters += pin_recesses(design, list(pins), pin_diameter, pin_height)
    solid, layout["cavity_volume_m3"] = _hollowed(design, cutters)
    return Part(
        name="body",
        solid=solid,
        quantity=1,
        description="body: motor pocket, coin-cell pocket and wire channel on top, "
        "recesses for the brush mount's locating pins underneath",
        layout={**layout, "pin_recesses_m": [list(p) for p in pins]},
    )


def differential_body(
    design: Design,
    components: Components | None = None,
    pins: list[tuple[float, float]] = (),
    pin_diameter: float = 0.0,  # type: ignore[assignment]
    pin_height: float = 0.0,
) -> Part:
    """The differential-drive body: motor pockets at ``+-W/2``, a cell and board bay between.

    The bay is two steps: the cell's pocket at the bottom and, above it, the
    board's (as large as the larger of the two, so the board lies on the cell
    or on the ledge around it).  Wire channels run from each motor pocket to
    the bay; the brush mounts' pins go into recesses underneath.
    """
    spec = design.spec
    cad = spec.cad
    body, wall = spec.robot.body, body_wall(cad.min_wall)
    track = design.track_width
    if track is None:
        raise GeometryError("body", "robot.track_width", "the differential layout needs it")
    motor = components.motor if components else None
    length, width, depth = motor_pocket_size(design, motor)
    if 0.5 * track + 0.5 * width + wall > 0.5 * body.width:
        raise GeometryError(
            "body",
            "robot.track_width",
            f"motor pockets at +-{0.5 * track:.3g} m reach past the "
            f"{body.width:.3g} m wide body (the widest track that fits is "
            f"{body.width - width - 2 * wall:.3g} m)",
        )
    bay_width = track - width - 2.0 * wall
    bay_length = body.length - 2 * wall
    battery = components.battery if components else None
    board = components.board if components else None
    needed = [_footprint(c, cad.clearance) for c in (battery, board) if c is not None]
    need_w = max([MIN_BAY_WIDTH, *(min(f) for f in needed)])
    need_l = max([0.0, *(max(f) for f in needed)])
    if bay_width < need_w or bay_length < need_l:
        smallest = need_w + width + 2.0 * wall
        raise GeometryError(
            "body",
            "robot.track_width",
            f"only {bay_width:.3g} x {bay_length:.3g} m between the motor pockets;"
            f" the cell and board need {need_w:.3g} x {need_l:.3g} m: the "
            f"smallest track width that fits them is {smallest:.3g} m "
            f"(body at least {smallest + width + 2 * wall:.3g} m wide and "
            f"{need_l + 2 * wall:.3g} m long)",
        )
    floors = [
        slot_floor(design, 0.0, side * 0.5 * track, motor, list(pins), pin_diameter, pin_height)
        for side in (-1, 1)
    ]
    depth = min(motor_pocket_size(design, motor, f)[2] for f in floors)
    layout: dict[str, object] = {"track_width_m": track, "motor_pocket_m": [length, width, depth]}
    cutters = [
        motor_pocket(design, 0.0, side * 0.5 * track, "body", motor, f)
        for side, f in zip((-1, 1), floors, strict=True)
    ]
    layout["motor_centres_m"] = [
        [0.0, side * 0.5 * track, motor_centre_z(design, motor, f)]
        for side, f in zip((-1, 1), floors, strict=True)
    ]
    top = body.height
    stack = sum(_height(c) + POCKET_SLACK for c in (battery, board) if c is not None)
    if stack > body.height - wall:
        raise GeometryError(
            "body",
            "robot.body.height",
            f"the cell and board stack {stack:.3g} m high; a body "
            f"{stack + wall:.3g} m high holds them",
        )
    if board is not None:
        fl, fw = (max(f[0] for f in needed), max(f[1] for f in needed))
        grown = dataclasses.replace(
            board, size=(fl - 2 * cad.clearance, fw - 2 * cad.clearance, board.size[2]), shape="box"
        )
        fl, fw = _footprint(grown, 0.0)
        if fw > bay_width:
            grown = dataclasses.replace(grown, size=(grown.size[0], bay_width, grown.size[2]))
        cutter, centre = component_pocket(grown, 0.0, 0.0, top, wall, cad.clearance)
        cutters.append(cutter)
        layout["board_centre_m"] = list(centre)
        top = top - _height(board) - POCKET_SLACK
    if battery is not None:
        cutter, centre = component_pocket(battery, 0.0, 0.0, top, wall, cad.clearance)
        cutters.append(cutter)
        layout["battery_centre_m"] = list(centre)
    for side in (-1, 1):
        cutters.append(
            channel(
                (0.0, side * (0.5 * track - 0.5 * width)),
                (0.0, side * 0.25 * bay_width),
                body.height,
                design,
            )
        )
    cutters += pin_recesses(design, list(pins), pin_diameter, pin_height)
    layout["battery_bay_m"] = [bay_length, bay_width, body.height - top]
    solid, layout["cavity_volume_m3"] = _hollowed(design, cutters)
    return Part(
        name="body",
        solid=solid,
        quantity=1,
        description="differential-drive body: two motor pockets over the brush sets, "
        "a cell and board bay between them, wire channels, and recesses "
        "for the brush mounts' locating pins",
        layout={**layout, "pin_recesses_m": [list(p) for p in pins]},
    )


def _hollowed(design: Design, cutters: list[Manifold]) -> tuple[Manifold, float]:
    """The body box minus its cutters and, where it has room, its cavity; the cavity volume."""
    body, cad = design.spec.robot.body, design.spec.cad
    size = (body.length, body.width, body.height)
    solid = box(size, (0, 0, 0.5 * body.height))
    hollow = cavity(size, cutters, body_wall(cad.min_wall), cad)
    removed = 0.0
    if hollow is not None:
        removed = float((solid ^ hollow).volume())
        cutters = [*cutters, hollow]
    return on_bed(solid - union(cutters)), removed


def single_body_part(context: PartContext) -> Part:
    """Registry builder: the single-brush body with the mount's pin recesses."""
    return single_body(
        context.design,
        context.components,
        context.body_pins,
        context.pin_diameter,
        context.pin_height,
    )


def differential_body_part(context: PartContext) -> Part:
    """Registry builder: the differential-drive body with the mounts' pin recesses."""
    return differential_body(
        context.design,
        context.components,
        context.body_pins,
        context.pin_diameter,
        context.pin_height,
    )


def body_placements(context: PartContext, part: Part) -> list[tuple[float, float, float]]:
    """The body sits on the mounts, centred on the z axis."""
    return [(0.0, 0.0, context.z_body)]


def body_components(context: PartContext, part: Part) -> list[Placed]:
    """The motors, the cell and the board in the body's pockets (robot frame)."""
    from brushdesign.cad.assembly import component_list

    return component_list(context.design, context.components, part, context.z_body)
