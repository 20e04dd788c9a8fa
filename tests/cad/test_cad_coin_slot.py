"""A coin motor stands on edge in its slot, axle along x, as the fast model's motor turns.

Reference throughout: the chosen motor's catalogue size (brushdesign/components.yaml:
a 10 x 3.4 mm coin) and the spec's clearance, against the built body solid probed with
a coin-sized solid made here (manifold3d, 256 sides, nothing from the body's code):
the coin fits where the layout puts it, touches the body when moved past the clearance,
rests on the slot's floor, and would not fit lying flat.
"""

from __future__ import annotations

import math

import pytest
from manifold3d import Manifold

from brushdesign.cad.assembly import assemble
from brushdesign.cad.bodies import differential_body, single_body
from brushdesign.cad.rules import PIN_DIAMETER, PIN_HEIGHT, body_wall
from brushdesign.components import catalogue, resolve
from brushdesign.errors import GeometryError
from brushdesign.spec import Design, parse_spec

COIN = catalogue()["motors"]["coin-10x3.4"]
SINGLE = """
name: coin-slot
model: resonant
robot:
  layout: single
  mass: 8 g
  body: {{length: 30 mm, width: 14 mm, height: {height}}}
motor: {{unbalance: 4e-7 kg*m, speed: 9000 rpm, shape: coin, diameter: 10 mm, length: 3.4 mm}}
brush:
  material: nylon-6-6
  section: {{shape: circle, diameter: 0.2 mm}}
  bristles: 600
  length: 10 mm
  inclination: 40 deg
target: {{velocity: 1 cm/s}}
components: {{motor: coin-10x3.4}}
"""
DIFFERENTIAL = """
name: coin-slot-diff
model: resonant
robot:
  layout: differential
  mass: 15 g
  track_width: 34 mm
  body: {{length: 28 mm, width: 48 mm, height: {height}}}
motor: {{unbalance: 2e-7 kg*m, speed: 9000 rpm, shape: coin, diameter: 10 mm, length: 3.4 mm}}
brush:
  material: nylon-6-6
  section: {{shape: circle, diameter: 0.2 mm}}
  bristles: 300
  length: 8 mm
  inclination: 40 deg
target: {{velocity: 1 cm/s}}
components: {{motor: coin-10x3.4, battery: cr2032, board: esp32-c3-supermini}}
"""


def _design(template: str, height_mm: float) -> Design:
    return Design.from_spec(parse_spec(template.format(height=f"{height_mm} mm"), source="<t>"))


def _coin(centre, axis: str = "x", diameter: float = COIN.size[1]) -> Manifold:
    """A solid coin of the catalogue size, its axle along ``axis``, centred at ``centre``."""
    solid = Manifold.cylinder(COIN.size[0], 0.5 * diameter, 0.5 * diameter, 256, True)
    if axis == "x":
        solid = solid.rotate((0.0, 90.0, 0.0))
    return solid.translate(tuple(float(v) for v in centre))


def _overlap(body: Manifold, solid: Manifold) -> float:
    """Share of ``solid``'s volume inside the body."""
    return (body ^ solid).volume() / solid.volume()


def _centres(part) -> list[list[float]]:
    return part.layout.get("motor_centres_m") or [part.layout["motor_centre_m"]]


@pytest.mark.parametrize(
    ("template", "height_mm"),
    [(SINGLE, 7.0), (SINGLE, 10.0), (SINGLE, 14.0), (DIFFERENTIAL, 8.6)],
)
def test_coin_stands_on_edge_on_the_slot_floor(template, height_mm):
    """Reference: the catalogue coin (10 mm across, 3.4 mm thick) and the clearance: it
    fits standing on edge (axle x), not lying flat; the slot is thickness + 2 clearance
    along x and diameter + 2 clearance across; the coin rests on the slot's floor, as
    deep as the body allows over its floor wall (the depth rule: min(diameter +
    2 clearance, height - wall)), and stands proud of a body lower than that."""
    design = _design(template, height_mm)
    spec = design.spec
    chosen = resolve(spec)
    assert chosen.motor == COIN
    build = single_body if spec.robot.layout == "single" else differential_body
    part = build(design, chosen)
    body = part.solid
    c, wall = spec.cad.clearance, body_wall(spec.cad.min_wall)
    thickness, diameter = COIN.size[0], COIN.size[1]
    depth = min(diameter + 2 * c, spec.robot.body.height - wall)
    for x, y, z in _centres(part):
        assert z == pytest.approx(spec.robot.body.height - depth + 0.5 * diameter)
        assert _overlap(body, _coin((x, y, z))) < 1e-4
        assert _overlap(body, _coin((x, y, z), axis="z")) > 0.05
        assert _overlap(body, _coin((x, y, z - 2e-4))) > 1e-3  # it rests on the floor
        for sign in (-1, 1):  # thickness + 2 clearance along x
            assert _overlap(body, _coin((x + sign * (c - 5e-5), y, z))) < 1e-4
            assert _overlap(body, _coin((x + sign * (c + 1e-4), y, z))) > 1e-4
        # diameter + 2 clearance across, measured at the slot's axle height
        assert _overlap(body, _coin((x, y - (c - 5e-5), z + c))) < 1e-4
        assert _overlap(body, _coin((x, y + (c - 5e-5), z + c))) < 1e-4
        assert _overlap(body, _coin((x, y + c + 1e-4, z + c))) > 1e-5
        proud = z + 0.5 * diameter - spec.robot.body.height
        assert (proud > 0) == (spec.robot.body.height - wall < diameter + 2 * c)
        assert part.layout["motor_pocket_m"][:2] == pytest.approx(
            [thickness + 2 * c, diameter + 2 * c]
        )


def test_slot_too_shallow_to_hold_the_coin_names_the_field():
    """Reference: the catalogue diameter: the slot must reach the coin's axle, half of
    10 mm + 2 clearance (5.2 mm) over the 1.2 mm floor wall, so a 6.2 mm body cannot
    hold it (GeometryError on motor.diameter) and a 6.5 mm body can."""
    wall = body_wall(0.0008)
    radius = 0.5 * (COIN.size[1] + 2 * 0.0002)
    assert (radius + wall) * 1e3 == pytest.approx(6.4)
    low = _design(SINGLE, 6.2)
    with pytest.raises(GeometryError) as caught:
        single_body(low, resolve(low.spec))
    assert caught.value.parameter == "motor.diameter"
    assert "axle" in str(caught.value) and "a body 0.0064 m high" in str(caught.value)
    high = _design(SINGLE, 6.5)
    part = single_body(high, resolve(high.spec))
    x, y, z = part.layout["motor_centre_m"]
    assert _overlap(part.solid, _coin((x, y, z))) < 1e-4


def test_a_pin_recess_under_the_slot_keeps_a_floor_wall():
    """Reference: the recess's own size (pin height + clearance deep) and the body wall:
    with a locating pin under the slot, the solid between the recess and the coin is at
    least a body wall thick (a box that thin, probed there, is all body) and the coin
    still fits on the raised floor."""
    design = _design(SINGLE, 10.0)
    chosen = resolve(design.spec)
    c, wall = design.spec.cad.clearance, body_wall(design.spec.cad.min_wall)
    plain = single_body(design, chosen)
    x, y, z = plain.layout["motor_centre_m"]
    part = single_body(design, chosen, [(x, 0.0)], PIN_DIAMETER, PIN_HEIGHT)
    x2, y2, z2 = part.layout["motor_centre_m"]
    recess_top = PIN_HEIGHT + c
    assert z2 == pytest.approx(recess_top + wall + 0.5 * COIN.size[1])
    assert _overlap(part.solid, _coin((x2, y2, z2))) < 1e-4
    # the slot's polygon is circumscribed about its radius: its corners reach
    # R (1 / cos(pi / sides) - 1), 11 um here, past the nominal floor
    probe = Manifold.cube((5e-4, 5e-4, wall - 4e-5), True).translate(
        (x2, 0.0, recess_top + 0.5 * wall)
    )
    assert _overlap(part.solid, probe) == pytest.approx(1.0)


def test_assembled_pins_stay_behind_the_slot():
    """Reference: the catalogue thickness and the body wall: on the one-brush body the
    mount's pins go behind the coin's slot (each recess, pin radius + clearance, a body
    wall from the slot's rear face), so a 7 mm body keeps the full-depth slot."""
    design = _design(SINGLE, 7.0)
    assembly = assemble(design)
    body = next(p for p in assembly.parts if p.name == "body")
    c, wall = design.spec.cad.clearance, body_wall(design.spec.cad.min_wall)
    rear = 0.5 * design.spec.robot.body.length - wall - (COIN.size[0] + 2 * c)
    pins = body.layout["pin_recesses_m"]
    assert len(pins) == 2
    for px, _ in pins:
        assert px + 0.5 * max(PIN_DIAMETER, 4 * design.spec.cad.nozzle) + c + wall <= rear
    z = body.layout["motor_centre_m"][2]
    assert z == pytest.approx(wall + 0.5 * COIN.size[1])
    assert math.isfinite(assembly.stance_margin)
