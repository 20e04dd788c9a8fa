"""Short reprs, ``_repr_html_`` and ``summary()`` of the main results.

Reference: the objects' own SI fields, converted by hand (mm, rpm, cm/s).
"""

from __future__ import annotations

import math

from brushdesign.physics.evaluate import evaluate
from brushdesign.spec import Design, parse_spec

SPEC = """\
name: views
model: resonant
robot: {layout: single, mass: 10 g}
motor: {unbalance: 4e-7 kg*m, speed: 2000 rpm}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 400
  length: 8 mm
  inclination: 70 deg
target: {velocity: 2 cm/s}
"""


def test_spec_design_and_performance_have_short_views():
    spec = parse_spec(SPEC, source="views.yaml")
    design = Design.from_spec(spec)
    performance = evaluate(design)
    # the design must sit inside its model, or there is no velocity to show
    assert performance.within_model and performance.velocity_m_s > 0
    for obj in (spec, design, performance):
        text = repr(obj)
        assert len(text) < 400 and text.startswith("<") and "views" in text
        assert obj.summary().count("\n") >= 3
        page = obj._repr_html_()
        assert page.startswith("<table>") and "&#x27;views&#x27;" in page
    assert "brush length 8 mm" in repr(design)
    assert f"{design.motor_speed * 60 / (2 * math.pi):.0f} rpm" in repr(design)
    assert f"{performance.velocity_m_s * 100:.4g}" in performance.summary()
    assert "Hz" in performance.summary()
