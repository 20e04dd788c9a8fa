"""Robot bodies: the single-brush body and the differential-drive body.

Both are boxes of the spec's ``robot.body`` size printed bottom-down, with
pockets open at the top (no overhangs):

* a **motor pocket** per motor, sized from ``spec.motor`` plus clearance: a
  cylinder motor lies along ``x`` in a U-shaped trough (its axis at
  ``height - r``), a coin motor sits in a round pocket as deep as it is thick;
* the differential body puts its two motors over the brush sets at
  ``y = +-W/2`` and a **battery/PCB bay** between them; the brush mounts glue
  under the body, centred under the motors.

Walls and floors keep ``WALL_FACTOR * min_wall``; a body too small for its
pockets is a :class:`~brushdesign.errors.GeometryError` naming the spec field.
"""

from __future__ import annotations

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

#: Walls and floors, in units of the spec's min_wall.
WALL_FACTOR = 1.5
#: Narrowest battery/PCB bay worth making [m].
MIN_BAY_WIDTH = 0.008


def motor_pocket_size(design: Design) -> tuple[float, float, float]:
    """``(length along x, width across, depth)`` of one motor pocket [m]."""
    motor, clearance = design.spec.motor, design.spec.cad.clearance
    diameter = motor.diameter + 2.0 * clearance
    if motor.shape == "coin":
        return diameter, diameter, motor.length + clearance
    return motor.length + 2.0 * clearance, diameter, diameter


def motor_pocket(design: Design, x: float, y: float, part: str) -> Manifold:
    """The cutter of one motor pocket centred at ``(x, y)`` on the body top [m]."""
    body = design.spec.robot.body
    length, width, depth = motor_pocket_size(design)
    wall = WALL_FACTOR * design.spec.cad.min_wall
    if depth > body.height - wall:
        field = "motor.length" if design.spec.motor.shape == "coin" else "motor.diameter"
        raise GeometryError(part, field, f"a {depth:.3g} m deep motor pocket leaves less than "
                            f"{wall:.3g} m of floor in a {body.height:.3g} m high body")
    if length > body.length - 2 * wall or width > body.width - 2 * wall:
        raise GeometryError(part, "motor.length" if length > body.length - 2 * wall
                            else "motor.diameter",
                            f"a {length:.3g} x {width:.3g} m motor pocket does not fit in the "
                            f"{body.length:.3g} x {body.width:.3g} m body with {wall:.3g} m walls")
    top = body.height
    if design.spec.motor.shape == "coin":
        return cylinder((x, y, top - 0.5 * depth + 0.5 * wall), (0, 0, 1), depth + wall,
                        0.5 * width, CIRCLE_SIDES)
    radius = 0.5 * width
    axis_z = top - radius
    trough = cylinder((x, y, axis_z), (1, 0, 0), length, radius, CIRCLE_SIDES)
    above = box_between((x - 0.5 * length, y - radius, axis_z), (x + 0.5 * length, y + radius,
                                                                top + wall))
    return trough + above


def single_body(design: Design) -> Part:
    """The body of a one-brush robot: a box with the motor pocket on top."""
    body = design.spec.robot.body
    solid = box((body.length, body.width, body.height), (0, 0, 0.5 * body.height))
    solid = on_bed(solid - motor_pocket(design, 0.0, 0.0, "body"))
    return Part(name="body", solid=solid, quantity=1,
                description="body with the motor pocket; glue the brush mount underneath",
                layout={"motor_pocket_m": list(motor_pocket_size(design))})


def differential_body(design: Design) -> Part:
    """The differential-drive body: two motor pockets at ``+-W/2`` and a battery bay."""
    spec = design.spec
    body, wall = spec.robot.body, WALL_FACTOR * spec.cad.min_wall
    track = design.track_width
    if track is None:
        raise GeometryError("body", "robot.track_width", "the differential layout needs it")
    length, width, depth = motor_pocket_size(design)
    if 0.5 * track + 0.5 * width + wall > 0.5 * body.width:
        raise GeometryError("body", "robot.track_width",
                            f"motor pockets at +-{0.5 * track:.3g} m reach past the "
                            f"{body.width:.3g} m wide body")
    bay_width = track - width - 2.0 * wall
    if bay_width < MIN_BAY_WIDTH:
        raise GeometryError("body", "robot.track_width",
                            f"only {bay_width:.3g} m between the motor pockets for the battery "
                            f"bay (needs {MIN_BAY_WIDTH:.3g} m)")
    bay_depth = body.height - wall
    bay = box_between((-0.5 * body.length + wall, -0.5 * bay_width, body.height - bay_depth),
                      (0.5 * body.length - wall, 0.5 * bay_width, body.height + wall))
    cutters = [motor_pocket(design, 0.0, side * 0.5 * track, "body") for side in (-1, 1)]
    solid = box((body.length, body.width, body.height), (0, 0, 0.5 * body.height))
    solid = on_bed(solid - union([*cutters, bay]))
    return Part(name="body", solid=solid, quantity=1,
                description="differential-drive body: two motor pockets over the brush sets "
                            "and a battery/PCB bay; glue the brush mounts underneath",
                layout={"track_width_m": track, "motor_pocket_m": [length, width, depth],
                        "battery_bay_m": [body.length - 2 * wall, bay_width, bay_depth]})
