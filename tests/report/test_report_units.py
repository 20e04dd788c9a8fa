"""Display units and log-axis ticks of the report.

Reference: hand conversions (1 rpm = 2 pi / 60 rad/s, 1 Hz = 1 /s) and the 1-2-5 ticks
counted by hand for each range.
"""

from __future__ import annotations

import math

from brushdesign.report.sections import binding_label, reachable_view, regime2_rows
from brushdesign.report.style import log_ticks
from brushdesign.spec import display, parse_spec

SPEC = """\
name: units
model: resonant
robot: {layout: single, mass: 40 g}
motor: {unbalance: 1e-7 kg*m, speed: 9000 rpm}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 40
  length: 8 mm
  inclination: 45 deg
target: {velocity: 2 cm/s, resonance: true}
"""


def test_log_ticks_are_written_out_in_full():
    assert log_ticks(300.0, 2500.0)["ticktext"] == ["500", "1,000", "2,000"]
    assert log_ticks(1.0, 10.0)["tickvals"] == [1.0, 2.0, 5.0, 10.0]
    wide = log_ticks(1e-3, 1e6)
    assert all(
        text.lstrip("0.,").startswith("1") or text.startswith("1") for text in wide["ticktext"]
    )
    assert log_ticks(0.0, 10.0) == {}


def test_display_units_come_from_the_schema_dimensions():
    assert display.show("brush.length", 0.012) == "12 mm"
    assert display.show("motor.speed.max", 2 * math.pi * 14000 / 60) == "14000 rpm"
    assert display.show("robot.mass", 0.06) == "60 g"
    assert display.show("natural_frequency", 125.0) == "125 Hz"
    assert display.show("brush.material.youngs_modulus", 2.8e9) == "2800 MPa"
    assert display.unit_of("cad.nozzle") == "mm" and display.unit_of("limits.liftoff_margin") == ""


def test_reachable_view_is_sentences_and_rows_in_user_units():
    spec = parse_spec(SPEC, source="units.yaml")
    document = {
        "reachable": {
            "max_velocity_m_s": 0.015,
            "closest_resonance_ratio": 0.5,
            "natural_frequency_rad_s": 2 * math.pi * 200.0,
            "single_changes": [
                {
                    "targets": "the velocity target alone",
                    "parameter": "brush.length",
                    "current": 0.008,
                    "needed": 0.012,
                },
                {
                    "targets": "the velocity target alone",
                    "parameter": "motor.speed.max",
                    "current": 2 * math.pi * 9000 / 60,
                    "needed": None,
                },
            ],
        }
    }
    view = reachable_view(document, spec)
    assert "1.5 cm/s" in view["lines"][0] and "2 cm/s" in view["lines"][0]
    assert "200 Hz" in view["lines"][1]
    first, second = view["changes"]
    assert (first["current"], first["needed"]) == ("8 mm", "12 mm")
    assert second["label"] == "motor speed (upper bound)" and second["current"] == "9000 rpm"
    assert second["needed"].startswith("not reachable")
    assert reachable_view({}, spec) == {"lines": [], "changes": []}


def test_regime_two_rows_say_when_the_body_stays_down():
    rows = dict(
        regime2_rows(
            {"regime2": {"steps_per_second": 0.0, "velocity_m_s": 0.0, "lifts_off": False}}
        )
    )
    assert rows["regime II body speed"].startswith("not in regime II")
    rows = dict(
        regime2_rows(
            {"regime2": {"steps_per_second": 40.0, "velocity_m_s": 0.05, "lifts_off": True}}
        )
    )
    assert rows["regime II body speed"] == "5 cm/s"
    assert binding_label("brush.inclination.min") == "brush inclination (lower bound)"
    assert binding_label("liftoff") == "liftoff margin"
