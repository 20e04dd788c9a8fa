"""Property tests: random valid specs either work with finite numbers or raise our own error.

Specs are the bundled ones with values drawn inside the schema's admissible ranges
(log-uniform over wide physical spans, since the schema mostly asks only ``> 0``).
"""

from __future__ import annotations

import math
from pathlib import Path

from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from brushdesign.errors import BrushDesignError
from brushdesign.io import dumps_json
from brushdesign.optimize import optimize_spec
from brushdesign.optimize.designfile import design_json
from brushdesign.physics.evaluate import evaluate
from brushdesign.spec import Design, parse_spec

SPECS = Path(__file__).resolve().parents[2] / "specs"
TEXTS = {path.stem: path.read_text("utf-8") for path in sorted(SPECS.glob("*.yaml"))}


def log_uniform(low: float, high: float) -> st.SearchStrategy[float]:
    """Floats spread evenly in log between ``low`` and ``high`` (both > 0)."""
    return st.floats(math.log10(low), math.log10(high)).map(lambda e: 10.0**e)


#: Fields drawn for every spec: path -> (strategy, unit).
FIXED_FIELDS = {
    "robot.mass": (log_uniform(1e-3, 2.0), "kg"),
    "motor.unbalance": (log_uniform(1e-10, 1e-3), "kg*m"),
    "motor.time_constant": (log_uniform(1e-3, 1.0), "s"),
    "target.velocity": (log_uniform(1e-4, 1.0), "m/s"),
    "limits.liftoff_margin": (st.floats(1.0, 10.0), ""),
    "limits.stress_safety_factor": (st.floats(1.0, 10.0), ""),
}
DESIGN_FIELDS = {
    "motor.speed": (log_uniform(10.0, 1e5), "rad/s"),
    "brush.length": (log_uniform(5e-4, 0.1), "m"),
    "brush.inclination": (st.floats(0.2, 1.55), "rad"),
}


@st.composite
def fixed_specs(draw):
    """A bundled spec with every design variable fixed and its parameters redrawn."""
    name = draw(st.sampled_from(sorted(TEXTS)))
    overrides = {
        path: f"{draw(strategy)!r} {unit}".strip()
        for path, (strategy, unit) in {**FIXED_FIELDS, **DESIGN_FIELDS}.items()
    }
    inclination = float(overrides["brush.inclination"].split()[0])
    overrides["limits.max_bend_angle"] = f"{0.5 * inclination!r} rad"
    overrides["brush.material.damping_ratio"] = repr(draw(log_uniform(1e-6, 0.5)))
    spec_text = TEXTS[name]
    if "material: nylon" in spec_text:  # a named material: spell it out so it can vary
        spec_text = spec_text.replace(
            "material: nylon-6-6" if "nylon-6-6" in spec_text else "material: nylon-6",
            "material: {youngs_modulus: 2.7 GPa, density: 1140 kg/m^3, yield_strength: 70 MPa, "
            "damping_ratio: 0.02}",
        )
    if "diameter: {min" in spec_text:
        overrides["brush.section.diameter"] = f"{draw(log_uniform(5e-5, 3e-3))!r} m"
    if "bristles: {min" in spec_text:
        overrides["brush.bristles"] = str(draw(st.integers(1, 3000)))
    return name, spec_text, overrides


@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(fixed_specs())
def test_analyze_succeeds_finite_or_raises_our_error(drawn) -> None:
    """``evaluate`` on a random valid design: finite JSON, or a BrushDesignError."""
    name, text, overrides = drawn
    try:
        spec = parse_spec(text, source=f"{name}.yaml", overrides=overrides)
        performance = evaluate(Design.from_spec(spec))
    except BrushDesignError:
        return
    dumps_json(performance.to_json())  # raises on NaN or infinity


@st.composite
def ranged_specs(draw):
    """The differential-drive spec with random (valid) ranges and parameters."""
    text = TEXTS["toothbrush-diffdrive"]
    overrides = {
        path: f"{draw(strategy)!r} {unit}".strip()
        for path, (strategy, unit) in FIXED_FIELDS.items()
    }
    for path, (strategy, unit) in DESIGN_FIELDS.items():
        low, high = sorted((draw(strategy), draw(strategy)))
        overrides[path] = {"min": f"{low!r} {unit}", "max": f"{high!r} {unit}"}
    smallest = float(overrides["brush.inclination"]["min"].split()[0])
    overrides["limits.max_bend_angle"] = f"{0.5 * smallest!r} rad"
    return text, overrides


@settings(max_examples=6, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(ranged_specs())
def test_cheap_optimize_succeeds_finite_or_raises_our_error(drawn) -> None:
    """``optimize_spec(spec, starts=1)``: a result whose design.json is finite, or our error."""
    text, overrides = drawn
    try:
        spec = parse_spec(text, source="random.yaml", overrides=overrides)
        result = optimize_spec(spec, starts=1, explain_infeasible=False)
    except BrushDesignError:
        return
    assert result.status in ("optimal", "infeasible")
    dumps_json(design_json(result, {"design": "design.json"}))
