"""Tolerance analysis: limits with zero and doubled spreads, Sobol sanity, chunking."""

from __future__ import annotations

import json

import numpy as np
import pytest

from brushdesign.errors import InputError, SpecError
from brushdesign.io import dumps_json
from brushdesign.physics.batch import evaluate_batch
from brushdesign.spec.loader import parse_spec
from brushdesign.tolerance import analysis, run_tolerance

# a resonant design inside its model with every margin >= 1 (the smallest, slip, about
# 1.5), so that small spreads keep most built robots covered
SPEC = """
name: tolerance-test
model: resonant
robot:
  layout: differential
  mass: 60 g
  track_width: 40 mm
  pivot_height: 12 mm
  motor_arm: 15 mm
  gravity_arm: 15 mm
  inertia_about_pivot: 2e-5 kg*m^2
  body: {{length: 45 mm, width: 50 mm, height: 18 mm}}
motor:
  unbalance: 1e-7 kg*m
  speed: 5000 rpm
brush:
  material: nylon-6
  section: {{shape: circle, diameter: 0.4 mm}}
  bristles: 60
  length: 4 mm
  inclination: 45 deg
target: {{velocity: {target}}}
tolerances:
{tolerances}
"""

SMALL = {
    "brush.length": ("std", "0.05 mm", 0.05e-3),
    "motor.unbalance": ("relative_std", "0.02", 0.02),
    "brush.inclination": ("half_width", "0.5 deg", None),
    "brush.material.youngs_modulus": ("relative_std", "0.01", 0.01),
}


def _spec(scale: float = 1.0, target: str = "13 cm/s", zero: bool = False):
    lines = []
    for path, (kind, text, _) in SMALL.items():
        value, _, unit = text.partition(" ")
        number = 0.0 if zero else float(value) * scale
        lines.append(f"  {path}: {{{kind}: {number!r} {unit}}}".replace(" }", "}"))
    return parse_spec(SPEC.format(target=target, tolerances="\n".join(lines)))


def _nominal_speed() -> float:
    spec = _spec(zero=True)
    return float(evaluate_batch(spec, motor_speed=[float(spec.motor.speed)]).velocity_m_s[0])


@pytest.mark.parametrize("met", [True, False])
def test_zero_tolerances_give_no_spread_and_yield_zero_or_one(met):
    """Reference: the nominal design's own speed (``evaluate_batch`` of one design): with
    every spread zero each built robot is the nominal one, so the yield is 1 when its
    speed is inside the band and 0 otherwise, and the speed has no spread."""
    nominal = _nominal_speed()
    target = f"{nominal * (1.0 if met else 1.5)} m/s"
    result = run_tolerance(_spec(zero=True, target=target), samples=2000, seed=3)
    assert result.yield_fraction == (1.0 if met else 0.0)
    assert result.velocity["std"] == 0.0
    assert result.velocity["p5"] == result.velocity["p95"] == pytest.approx(nominal, rel=1e-12)
    assert all(v == {"first": 0.0, "total": 0.0} for v in result.sobol.values())


def test_doubling_small_tolerances_doubles_the_speed_std():
    """Reference: first-order propagation, ``std(v) ~ |grad v| std(x)``, linear in the
    spreads when they are small: twice the spreads, twice the std (within 10 %).  A
    quarter of the spreads of ``SMALL`` keeps every robot slipping and inside the model
    (at the full spreads some stick, a jump the linear estimate does not cover)."""
    one = run_tolerance(_spec(0.25), samples=20000, seed=5)
    two = run_tolerance(_spec(0.5), samples=20000, seed=5)
    assert one.velocity["std"] > 0
    assert two.velocity["std"] / one.velocity["std"] == pytest.approx(2.0, rel=0.1)


def test_sobol_indices_single_input_and_inert_input():
    """Reference: with only one varied input all of the speed's variance is due to it
    (first = total = 1), and the material's yield strength enters only the stress margin,
    never the regime I speed (0)."""
    text = SPEC.format(
        target="4 cm/s",
        tolerances="  brush.length: {std: 0.05 mm}\n"
        "  brush.material.yield_strength: "
        "{relative_std: 0.1}",
    )
    result = run_tolerance(parse_spec(text), samples=4000, seed=2)
    assert result.sobol["brush.length"]["first"] == pytest.approx(1.0, abs=0.05)
    assert result.sobol["brush.length"]["total"] == pytest.approx(1.0, abs=0.05)
    assert abs(result.sobol["brush.material.yield_strength"]["total"]) < 0.01


def test_chunks_give_the_same_result(monkeypatch):
    """Reference: the same run in one chunk; cutting the robots into many chunks changes
    nothing in the JSON."""
    spec = _spec()
    whole = dumps_json(run_tolerance(spec, samples=3000, seed=9).to_json())
    monkeypatch.setattr(analysis, "CHUNK", 256)
    cut = dumps_json(run_tolerance(spec, samples=3000, seed=9).to_json())
    assert whole == cut
    data = json.loads(whole)
    assert set(data) >= {
        "samples",
        "seed",
        "yield",
        "velocity_m_s",
        "regime_fractions",
        "sobol",
        "tolerances",
    }
    assert sum(data["regime_fractions"].values()) == pytest.approx(1.0)


def test_a_design_with_ranges_is_refused():
    """A spec that still has design ranges is not a built robot."""
    text = SPEC.format(target="4 cm/s", tolerances="  brush.length: {std: 0.05 mm}").replace(
        "length: 4 mm", "length: {min: 4 mm, max: 25 mm}"
    )
    with pytest.raises(InputError, match="brush.length"):
        run_tolerance(parse_spec(text), samples=100)


@pytest.mark.parametrize(
    ("entry", "message"),
    [
        ("brush.lenght: {std: 1 mm}", "not a numeric spec field"),
        ("brush.length: {std: 1 kg}", "dimension"),
        ("brush.length: {sigma: 1 mm}", "expected one of"),
        ("brush.length: {std: -1 mm}", "out of range"),
        ("name: {std: 1}", "not a numeric spec field"),
    ],
)
def test_bad_tolerance_entries_are_refused(entry, message):
    """Each bad entry names its path."""
    with pytest.raises(SpecError, match=message):
        parse_spec(SPEC.format(target="4 cm/s", tolerances=f"  {entry}"))


def test_tolerances_read_in_si():
    """Reference: the unit conversions 0.2 mm = 2e-4 m and 2 deg = pi/90 rad."""
    text = SPEC.format(
        target="4 cm/s",
        tolerances="  brush.length: {std: 0.2 mm}\n  brush.inclination: {half_width: 2 deg}",
    )
    spec = parse_spec(text)
    values = {t.path: (t.kind, t.value) for t in spec.tolerances}
    assert values["brush.length"] == ("std", pytest.approx(2e-4))
    assert values["brush.inclination"] == ("half_width", pytest.approx(np.pi / 90))
