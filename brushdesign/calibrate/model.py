"""The predicted speed of each run as a CasADi function of the fitted parameters.

The prediction is :func:`brushdesign.physics.evaluate.design_terms`, the code
``analyze`` and ``optimize`` use, evaluated on a spec whose fitted fields are
CasADi expressions: a thin proxy forwards every attribute to the run's real spec
except the fitted ones.  The bending stiffness of the brush set is passed
explicitly, scaled by the modulus factor, and the brush mass by the density
factor.  Each parameter enters as ``value = initial * exp(q)``, so ``q`` is the
log of the factor on the spec's value and the Jacobian columns are relative
sensitivities.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass

import casadi
import numpy as np

from brushdesign.calibrate.data import Measurements, Run
from brushdesign.errors import InputError, SpecError
from brushdesign.physics.brush import brush_set
from brushdesign.physics.evaluate import design_terms, evaluate
from brushdesign.spec.model import Design, Spec, replace_path

#: What can be fitted: path -> (smallest factor, largest factor, largest value or None, words).
FITTABLE: dict[str, tuple[float, float, float | None, str]] = {
    "motor.unbalance": (1e-2, 1e2, None, "m r of the eccentric mass"),
    "brush.material.youngs_modulus": (1e-2, 1e2, None, "effective Young's modulus E"),
    "brush.material.damping_ratio": (1e-2, 1e2, 0.99, "damping ratio of the brush mode"),
    "brush.material.density": (1e-1, 1e1, None, "density of the bristles"),
    "robot.mass": (1e-1, 1e1, None, "robot mass M"),
}
#: Default parameters: the modulus and the unbalance (damping is added near resonance).
DEFAULT_FIT = ("brush.material.youngs_modulus", "motor.unbalance")
#: A run counts as near resonance (so the data say something about damping) within this.
RESONANCE_BAND = 0.3


@dataclass(frozen=True)
class Parameter:
    """A fitted parameter: its path, the spec's value and its bounds (SI)."""

    path: str
    initial: float
    lower: float
    upper: float

    @property
    def log_bounds(self) -> tuple[float, float]:
        """Bounds on ``q = log(value / initial)``."""
        return math.log(self.lower / self.initial), math.log(self.upper / self.initial)


def parameters(
    spec: Spec, paths: tuple[str, ...], varied: tuple[str, ...]
) -> tuple[Parameter, ...]:
    """The parameters of a fit, checked against the spec and the data.

    Raises
    ------
    InputError
        An unknown path, a path the data vary from run to run, or a spec value
        that is not a positive number.
    """
    out = []
    for path in paths:
        if path not in FITTABLE:
            raise InputError(
                f"--fit: {path!r} is not a parameter calibrate can fit "
                f"(choose from {', '.join(FITTABLE)})"
            )
        if path in varied:
            raise InputError(
                f"--fit: {path} is a column of the data (it was set per run); "
                "a fitted parameter must be the same in every run"
            )
        value = spec.get(path)
        if not isinstance(value, (int, float)) or not value > 0:
            raise InputError(
                f"--fit: {path} must be a positive number in the spec to be "
                "fitted as a factor on it"
            )
        low, high, ceiling, _ = FITTABLE[path]
        upper = value * high if ceiling is None else min(value * high, ceiling)
        out.append(Parameter(path, float(value), float(value) * low, float(upper)))
    if len({p.path for p in out}) != len(out):
        raise InputError("--fit: a parameter is named twice")
    return tuple(out)


def run_spec(spec: Spec, run: Run) -> Spec:
    """The spec with the run's settings; it must be a fixed design.

    Raises
    ------
    InputError
        When a design variable is a range in the spec and not set by the data.
    """
    try:
        fixed = spec.with_values(run.settings)
    except SpecError as exc:
        raise InputError(f"{run.source}: {exc}") from None
    try:
        Design.from_spec(fixed)
    except SpecError as exc:
        raise InputError(
            f"{run.source}: {exc.path} is a range in the spec and not a column "
            "of the data; give it a value (in the spec or as a column)"
        ) from None
    return fixed


def symbolic_velocity(fixed: Spec, params: tuple[Parameter, ...], q: casadi.SX) -> casadi.SX:
    """The spec model's speed of one run [m/s] as an expression in ``q``."""
    design = Design.from_spec(fixed)
    brush = brush_set(design)
    factors = {p.path: casadi.exp(q[i]) for i, p in enumerate(params)}
    overrides = {p.path: p.initial * factors[p.path] for p in params}
    one = casadi.SX(1.0)
    stiffness = brush.bending_stiffness * factors.get("brush.material.youngs_modulus", one)
    mass = brush.brush_mass * factors.get("brush.material.density", one)
    symbolic = fixed
    for path, value in overrides.items():
        symbolic = replace_path(symbolic, path, value)
    terms = design_terms(
        symbolic,
        design.brush_length,
        design.inclination,
        design.motor_speed,
        stiffness,
        mass,
        brush.fiber_distance,
    )
    return casadi.SX(terms.velocity)


@dataclass(frozen=True)
class RunModel:
    """Predictions of a set of runs: ``predict(q) -> (v [m/s], dv/dq)``."""

    params: tuple[Parameter, ...]
    specs: tuple[Spec, ...]
    function: casadi.Function

    def predict(self, q: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Predicted speeds (n,) and their Jacobian (n, p) at log factors ``q`` (p,)."""
        values, jacobian = self.function(np.asarray(q, dtype=float))
        return np.asarray(values, dtype=float).ravel(), np.asarray(jacobian, dtype=float).reshape(
            len(self.specs), len(self.params)
        )

    def values(self, q: np.ndarray) -> dict[str, float]:
        """Parameter values (SI) at ``q``."""
        return {
            p.path: p.initial * math.exp(float(qi)) for p, qi in zip(self.params, q, strict=True)
        }


def build_model(spec: Spec, measurements: Measurements, params: tuple[Parameter, ...]) -> RunModel:
    """The CasADi prediction of every run (exact derivatives by algorithmic differentiation).

    The same spec, settings and parameters give the same model, so a repeated fit
    (new measured speeds at the same settings) reuses it.
    """
    settings = tuple(tuple(sorted(run.settings.items())) for run in measurements.runs)
    try:
        return _cached_model(spec, settings, params)
    except TypeError:  # an unhashable spec (built in code with a mutable field)
        return _model(spec, settings, params)


@functools.lru_cache(maxsize=8)
def _cached_model(spec: Spec, settings: tuple, params: tuple[Parameter, ...]) -> RunModel:
    return _model(spec, settings, params)


def _model(spec: Spec, settings: tuple, params: tuple[Parameter, ...]) -> RunModel:
    q = casadi.SX.sym("q", len(params))
    specs = tuple(
        run_spec(spec, Run(i + 1, f"run {i + 1}", dict(items), 0.0, None))
        for i, items in enumerate(settings)
    )
    velocities = casadi.vertcat(*[symbolic_velocity(s, params, q) for s in specs])
    function = casadi.Function(
        "calibration_runs", [q], [velocities, casadi.jacobian(velocities, q)]
    )
    return RunModel(params, specs, function)


def validity(fixed: Spec, values: dict[str, float]) -> tuple[bool, str]:
    """Whether a run, with the parameters at ``values``, is inside regime I's model.

    Uses :func:`brushdesign.physics.evaluate.evaluate` on the run's design: a design it
    refuses, one whose regime is not I, or one outside the regime I model is not
    explained by the fitted model.  A run the model says should not travel (the tips
    hold on the floor) is kept, with a note.
    """
    try:
        performance = evaluate(Design.from_spec(fixed.with_values(values)), hopping=True)
    except SpecError as exc:
        return False, f"the model refuses this run: {exc.message}"
    report = performance.to_json()
    regime1 = report.get("regime1") or {}
    if report.get("regime") != "I":
        detail = report.get("regime_detail") or {}
        return False, f"regime {report.get('regime')}: {detail.get('reason') or 'not regime I'}"
    if report.get("within_model") is False or regime1.get("within_model") is False:
        return False, str(
            report.get("outside_model_reason")
            or regime1.get("model_note")
            or "outside the regime I model"
        )
    if report.get("slips") is False:
        return True, (
            "the model's slip condition says the tips hold on the floor here; the "
            "step model is fitted to the measured motion regardless"
        )
    return True, ""


def resonance_ratios(specs: tuple[Spec, ...]) -> list[float]:
    """``omega / omega_n`` of each run's fixed spec at the spec's values."""
    out = []
    for fixed in specs:
        design = Design.from_spec(fixed)
        brush = brush_set(design)
        terms = design_terms(
            fixed,
            design.brush_length,
            design.inclination,
            design.motor_speed,
            brush.bending_stiffness,
            brush.brush_mass,
            brush.fiber_distance,
        )
        out.append(float(terms.resonance_error) + 1.0)
    return out
