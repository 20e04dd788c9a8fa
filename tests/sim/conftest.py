"""A design built here (not a bundled spec) that travels clearly in the engine."""

from __future__ import annotations

import pytest

from brushdesign.spec import Design
from brushdesign.spec.loader import parse_spec

#: Bristles: custom nylon, E = 2.5 GPa, 1140 kg/m^3; 40 per set, 0.2 mm, 5.7 mm, 75 deg.
#: Motor: five times the unbalance of a pager motor, so the tips slip every revolution.
STRONG = """
name: strong-shaker
robot:
  layout: differential
  mass: 60 g
  track_width: 40 mm
  body: {length: 45 mm, width: 50 mm, height: 18 mm}
  body_radius: 32 mm
motor: {unbalance: 5e-7 kg*m, speed: 1000 rad/s, diameter: 7 mm, length: 20 mm}
brush:
  material: {youngs_modulus: 2.5 GPa, density: 1140 kg/m^3, yield_strength: 70 MPa,
             damping_ratio: 0.02}
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 40
  length: 5.7 mm
  inclination: 75 deg
target: {velocity: 3 cm/s}
floor: {friction: 0.6}
"""


@pytest.fixture(scope="module")
def strong_design() -> Design:
    return Design.from_spec(parse_spec(STRONG))
