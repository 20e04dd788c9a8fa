"""Fixtures of the control tests: a differential-drive design built here, not bundled."""

from __future__ import annotations

import pytest

#: A differential-drive brushbot with every design variable fixed (built here, not bundled).
SPEC = """
name: test-diffdrive
model: quasi-static
robot:
  layout: differential
  mass: 60 g
  track_width: 40 mm
  pivot_height: 12 mm
  motor_arm: 15 mm
  gravity_arm: 15 mm
  inertia_about_pivot: 2e-5 kg*m^2
  body: {length: 45 mm, width: 50 mm, height: 18 mm}
  body_radius: 32 mm
motor:
  unbalance: 1e-7 kg*m
  speed: {min: 2000 rpm, max: 14000 rpm}
  time_constant: 40 ms
  shape: cylinder
  diameter: 7 mm
  length: 20 mm
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 80  # 40 of them would overstress under the weight's sag alone
  length: 6 mm
  inclination: 45 deg
target:
  velocity: 3 cm/s
"""


@pytest.fixture
def diffdrive_text() -> str:
    """:data:`SPEC`: a differential-drive spec with every design variable fixed."""
    return SPEC
