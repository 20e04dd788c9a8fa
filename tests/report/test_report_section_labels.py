"""The report names a section size by the spec's shape.

Reference: the shapes as written by hand: a circle's ``diameter`` is the bristle's
diameter, a tube's is its outer diameter (not a "bristle diameter").
"""

from __future__ import annotations

from brushdesign.report.sections import design_rows, variable_rows
from brushdesign.spec import parse_spec

SPEC = """\
name: labels
model: resonant
robot: {layout: single, mass: 40 g}
motor: {unbalance: 1e-7 kg*m, speed: 9000 rpm}
brush:
  material: nylon-6
  section: SECTION
  bristles: 40
  length: 8 mm
  inclination: 45 deg
target: {velocity: 2 cm/s, resonance: true}
"""

CIRCLE = "{shape: circle, diameter: {min: 0.15 mm, max: 0.4 mm}}"
TUBE = "{shape: tube, diameter: {min: 0.25 mm, max: 0.6 mm}, thickness: 0.08 mm}"


def _labels(section: str) -> tuple[str, str]:
    """The diameter's label among the variables and among the chosen values."""
    spec = parse_spec(SPEC.replace("SECTION", section), source="labels.yaml")
    fixed = spec.with_values({"brush.section.diameter": 0.0003})
    (row,) = [r for r in variable_rows(spec, fixed) if r["path"] == "brush.section.diameter"]
    (chosen,) = [label for label, value in design_rows(fixed) if value == "0.3 mm"]
    return row["label"], chosen


def test_a_tube_is_labelled_by_its_outer_diameter():
    assert _labels(TUBE) == ("outer diameter of the tube", "outer diameter of the tube")


def test_a_round_bristle_keeps_its_diameter_label():
    assert _labels(CIRCLE) == ("bristle diameter", "bristle diameter")
