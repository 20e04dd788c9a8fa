"""Weighted least squares of the model's speeds against the measured ones.

The residual of run ``i`` is ``(v_model_i(q) - v_measured_i) / sigma_i``, with
``sigma_i`` the run's ``velocity_std`` when the data give it, otherwise
proportional to the run's predicted speed (a constant relative error) with the
common factor estimated from the scatter.  It is minimised over the log factors ``q``
by a projected Levenberg-Marquardt iteration with the exact CasADi Jacobian,
from several starts inside the bounds.  A weak pull toward the spec's values
(:data:`PRIOR_SHARE`) settles the directions the data do not determine (where
only a combination such as ``m r / (E I)`` is known): there the fit stays as
close to the spec's values as the data allow, instead of wandering to a bound.

Runs outside the model's validity (checked with
:func:`brushdesign.physics.evaluate.evaluate` at the run's settings) are left out
and reported; the check is repeated at the fitted values.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from brushdesign.calibrate.data import Measurements
from brushdesign.calibrate.model import (
    DEFAULT_FIT,
    FITTABLE,
    RESONANCE_BAND,
    RunModel,
    build_model,
    parameters,
    resonance_ratios,
    run_spec,
    validity,
)
from brushdesign.calibrate.result import (
    CalibrationResult,
    Combination,
    ParameterEstimate,
    RunResult,
)
from brushdesign.calibrate.stats import (
    OUTLIER_Z,
    FitStatistics,
    combination_vectors,
    correlation,
    fit_statistics,
)
from brushdesign.errors import InfeasibleError, InputError
from brushdesign.physics.brush import brush_set
from brushdesign.spec.model import Design, Spec

MAX_ITERATIONS = 200
#: Spread of the extra starts, in log factor (a factor of 3 either way).
START_SPREAD = math.log(3.0)
#: Strength of the weak pull toward the spec's values, as a share of the largest singular
#: value ``S_max`` of the weighted Jacobian at the spec's values (so it does not depend on
#: how the residuals are scaled).  It settles the directions the data leave free or
#: nearly free (``S_j << PRIOR_SHARE S_max``, e.g. the modulus against the unbalance, told
#: apart only by the tiny sag of the weight) at the spec's values, instead of the
#: ``1 / S_j`` that fitting the noise would move them; a direction with ``S_j`` comparable
#: to ``S_max`` is moved by a share ``(PRIOR_SHARE S_max / S_j)^2`` of its error only.
PRIOR_SHARE = 1e-2
#: Validity re-checks at the fitted values before giving up on a stable set of runs.
MAX_VALIDITY_ROUNDS = 3


@dataclass(frozen=True)
class _Solution:
    q: np.ndarray
    cost: float
    converged: bool
    iterations: int


def least_squares(
    residual,
    q0: np.ndarray,
    lower: np.ndarray,
    upper: np.ndarray,
    max_iterations: int = MAX_ITERATIONS,
) -> _Solution:
    """Projected Levenberg-Marquardt: minimise ``|r(q)|^2 / 2`` in a box.

    Parameters
    ----------
    residual : callable  ``q -> (r (n,), J (n, p))``
    q0, lower, upper : (p,) arrays

    Examples
    --------
    >>> f = lambda q: (np.array([q[0] - 2.0, 10 * (q[1] - q[0] ** 2)]),
    ...                np.array([[1.0, 0.0], [-20 * q[0], 10.0]]))
    >>> s = least_squares(f, np.zeros(2), -5 * np.ones(2), 5 * np.ones(2))
    >>> np.round(s.q, 6).tolist(), s.converged
    ([2.0, 4.0], True)
    """
    q = np.clip(np.asarray(q0, dtype=float), lower, upper)
    r, jac = residual(q)
    cost = 0.5 * float(r @ r)
    damping = 1e-3
    for iteration in range(1, max_iterations + 1):
        gradient = jac.T @ r
        free = ~(((q <= lower) & (gradient > 0)) | ((q >= upper) & (gradient < 0)))
        tolerance = 1e-12 * max(cost, 1e-300) ** 0.5 * (1.0 + np.max(np.abs(jac)))
        if not np.any(free) or np.max(np.abs(gradient[free])) <= tolerance:
            return _Solution(q, cost, True, iteration)
        hessian = jac.T @ jac
        scale = max(float(np.trace(hessian)) / len(q), 1e-300)
        while True:
            matrix = hessian + damping * scale * np.eye(len(q))
            step = np.zeros_like(q)
            step[free] = -np.linalg.solve(matrix[np.ix_(free, free)], gradient[free])
            trial = np.clip(q + step, lower, upper)
            r_trial, jac_trial = residual(trial)
            cost_trial = 0.5 * float(r_trial @ r_trial)
            if np.isfinite(cost_trial) and cost_trial <= cost:
                moved = float(np.max(np.abs(trial - q)))
                decrease = cost - cost_trial
                q, r, jac, cost = trial, r_trial, jac_trial, cost_trial
                damping = max(damping / 3.0, 1e-12)
                if moved < 1e-12 or decrease <= 1e-15 * max(cost, 1e-300):
                    return _Solution(q, cost, True, iteration)
                break
            damping *= 4.0
            if damping > 1e12:
                return _Solution(q, cost, False, iteration)
    return _Solution(q, cost, False, max_iterations)


def _starts(lower: np.ndarray, upper: np.ndarray) -> list[np.ndarray]:
    p = len(lower)
    patterns = [np.zeros(p), np.ones(p), -np.ones(p)]
    if p > 1:
        alternate = np.array([(-1.0) ** i for i in range(p)])
        patterns += [alternate, -alternate]
    return [np.clip(START_SPREAD * pattern, lower, upper) for pattern in patterns]


def default_fit(spec: Spec, model_ratios: list[float]) -> tuple[str, ...]:
    """The modulus and the unbalance, plus the damping when some run is near resonance
    with the spec's resonant model (elsewhere the damping does not change the speed)."""
    near = any(abs(ratio - 1.0) < RESONANCE_BAND for ratio in model_ratios)
    if spec.model == "resonant" and near:
        return (*DEFAULT_FIT, "brush.material.damping_ratio")
    return DEFAULT_FIT


def _weights(measurements: Measurements) -> tuple[np.ndarray, bool]:
    stds = [run.velocity_std for run in measurements.runs]
    if all(s is not None for s in stds):
        return np.asarray(stds, dtype=float), True
    if any(s is not None for s in stds):
        raise InputError(f"{measurements.source}: velocity_std is given for some runs only")
    return np.ones(len(stds)), False


def _relative_weights(model: RunModel, q: np.ndarray, used: np.ndarray) -> np.ndarray:
    """Without stated uncertainties each run's is taken proportional to its predicted
    speed (a constant relative error, as for a speed timed over a fixed distance); the
    common factor is estimated from the scatter.  A floor of 1 % of the largest
    prediction keeps a run predicted near zero from dominating."""
    velocity, _ = model.predict(q)
    scale = np.abs(velocity)
    top = float(np.max(scale[used])) if used.any() else 0.0
    return np.maximum(scale, 0.01 * top) if top > 0 else np.ones_like(scale)


def _solve(
    model: RunModel, measured: np.ndarray, weights: np.ndarray, used: np.ndarray
) -> tuple[_Solution, int]:
    lower = np.array([p.log_bounds[0] for p in model.params])
    upper = np.array([p.log_bounds[1] for p in model.params])

    _, jac0 = model.predict(np.zeros(len(model.params)))
    top = float(np.linalg.norm((jac0 / weights[:, None])[used], 2)) if used.any() else 1.0
    pull = np.eye(len(model.params)) * PRIOR_SHARE * (top if top > 0 else 1.0)

    def residual(q):
        velocity, jac = model.predict(q)
        r = np.concatenate([((velocity - measured) / weights)[used], pull @ q])
        return r, np.vstack([(jac / weights[:, None])[used], pull])

    best, starts = None, _starts(lower, upper)
    for q0 in starts:
        solution = least_squares(residual, q0, lower, upper)
        if not solution.converged:
            continue
        if best is None or solution.cost < best.cost * (1.0 - 1e-9) - 1e-300:
            best = solution
    if best is None:
        raise InfeasibleError(
            f"the fit did not converge from any of {len(starts)} starts; more runs over a wider "
            "motor-speed range, or fewer parameters (--fit), would help",
            binding=("fit",),
        )
    return best, len(starts)


def calibrate(
    spec: Spec, measurements: Measurements, fit: tuple[str, ...] | None = None
) -> CalibrationResult:
    """Fit the spec's parameters to measured runs.

    Parameters
    ----------
    spec : Spec
        The robot as specified; each run sets its own fields on it.
    measurements : Measurements
    fit : tuple of str, optional
        Spec paths to fit (see :data:`~brushdesign.calibrate.model.FITTABLE`); default
        :func:`default_fit`.

    Raises
    ------
    InputError
        Fewer runs than parameters, a bad ``--fit`` path, a design variable the data
        leave open.
    InfeasibleError
        The fit does not converge, a parameter lands on its bound, or too few runs are
        inside the model.
    """
    specs = tuple(run_spec(spec, run) for run in measurements.runs)
    paths = fit or default_fit(spec, resonance_ratios(specs))
    params = parameters(spec, tuple(paths), measurements.varied)
    n, p = len(measurements.runs), len(params)
    weights, known = _weights(measurements)
    if n < p or (n == p and not known):
        raise InputError(
            f"{measurements.source}: {n} runs for {p} fitted parameters; need "
            f"{'at least' if known else 'more than'} {p} (or fit fewer with --fit)"
        )
    model = build_model(spec, measurements, params)
    measured = np.array([run.velocity for run in measurements.runs])
    checks = [validity(s, {}) for s in model.specs]
    for _ in range(MAX_VALIDITY_ROUNDS):
        used = np.array([ok for ok, _ in checks])
        if used.sum() < p or (used.sum() == p and not known):
            raise InfeasibleError(
                f"only {int(used.sum())} of {n} runs are inside the model's validity "
                f"(e.g. row {_first_out(measurements, checks)}); runs in regime I with small "
                "bend angles would help",
                binding=("validity",),
            )
        if not known:
            weights = _relative_weights(model, np.zeros(p), used)
        solution, starts = _solve(model, measured, weights, used)
        if not known:  # weights from the fitted speeds, then the final fit
            weights = _relative_weights(model, solution.q, used)
            solution, starts = _solve(model, measured, weights, used)
        _refuse_bounds(model, solution.q)
        values = model.values(solution.q)
        fresh = [validity(s, values) for s in model.specs]
        if [ok for ok, _ in fresh] == used.tolist():
            checks = fresh
            break
        checks = fresh
    return _result(
        spec, measurements, model, measured, weights, known, used, checks, solution, starts
    )


def _first_out(measurements: Measurements, checks: list) -> int:
    return next(
        (run.row for run, (ok, _) in zip(measurements.runs, checks, strict=True) if not ok), 0
    )


def _refuse_bounds(model: RunModel, q: np.ndarray) -> None:
    """A parameter on its bound is not an estimate: exit 3 with what would help."""
    bounds = [
        i
        for i, prm in enumerate(model.params)
        if q[i] <= prm.log_bounds[0] + 1e-6 or q[i] >= prm.log_bounds[1] - 1e-6
    ]
    if bounds:
        names = ", ".join(
            f"{model.params[i].path} (x{math.exp(q[i]):.3g} of the spec's value)" for i in bounds
        )
        raise InfeasibleError(
            f"the fit puts {names} on its bound: the data ask for a value outside the physical "
            "range; check the spec's values and the units of the data, or add runs over a wider "
            "speed and inclination range",
            binding=tuple(model.params[i].path for i in bounds),
        )


def _expression(paths: list[str], exponents: np.ndarray) -> str:
    def term(path: str, a: float) -> str:
        a = abs(a)
        return path if a == 1.0 else f"{path}^{a:g}"

    top = [term(pt, a) for pt, a in zip(paths, exponents, strict=True) if a > 1e-12]
    bottom = [term(pt, a) for pt, a in zip(paths, exponents, strict=True) if a < -1e-12]
    text = " * ".join(top) or "1"
    if bottom:
        text += " / " + (bottom[0] if len(bottom) == 1 else "(" + " * ".join(bottom) + ")")
    return text


def _combinations(model: RunModel, stats: FitStatistics, q: np.ndarray) -> list[Combination]:
    paths = [prm.path for prm in model.params]
    values = model.values(q)
    out = []
    for exponents in combination_vectors(stats):
        if "motor.unbalance" in paths and exponents[paths.index("motor.unbalance")] < 0:
            exponents = -exponents  # written as m r over the rest, like the paper's ratio
        log_value = sum(a * math.log(values[pt]) for pt, a in zip(paths, exponents, strict=True))
        sd = math.sqrt(max(float(exponents @ stats.covariance @ exponents), 0.0))
        value = math.exp(log_value)
        half = stats.quantile * sd
        used = {pt: float(a) for pt, a in zip(paths, exponents, strict=True) if abs(a) > 1e-12}
        out.append(
            Combination(
                _expression(paths, exponents),
                used,
                value,
                value * sd,
                (value * math.exp(-half), value * math.exp(half)),
            )
        )
        second_moment = _common_second_moment(model)
        ratio = {"motor.unbalance": 1.0, "brush.material.youngs_modulus": -1.0}
        if used == ratio and second_moment:
            out.append(
                Combination(
                    "motor.unbalance / (brush.material.youngs_modulus * I_brush_set)",
                    {**used, "I_brush_set": -1.0},
                    value / second_moment,
                    value * sd / second_moment,
                    (
                        value * math.exp(-half) / second_moment,
                        value * math.exp(half) / second_moment,
                    ),
                )
            )
    return out


def _common_second_moment(model: RunModel) -> float | None:
    """``I`` of the brush set [m^4] when every run has the same one (None otherwise)."""
    moments = set()
    for fixed in model.specs:
        brush = brush_set(Design.from_spec(fixed))
        moments.add(round(brush.bending_stiffness / brush.youngs_modulus, 30))
    return moments.pop() if len(moments) == 1 else None


def _statement(model: RunModel, stats: FitStatistics, combos: list[Combination]) -> str:
    if stats.identifiable.all():
        return (
            "every fitted parameter is identifiable from these runs (the scaled Jacobian has "
            f"full rank {len(model.params)})"
        )
    lost = [prm.path for prm, ok in zip(model.params, stats.identifiable, strict=True) if not ok]
    text = (
        f"not separately identifiable: {', '.join(lost)} (the scaled Jacobian determines "
        f"{stats.determined.shape[1]} of {len(model.params)} directions)"
    )
    if combos:
        text += "; the data determine " + " and ".join(c.expression for c in combos[:1])
        text += (
            " instead; in the quasi-static range the speed depends on m r / (E I) only"
            if "motor.unbalance / brush.material.youngs_modulus" in combos[0].expression
            else " instead"
        )
    return (
        text + ". Their values in the calibrated spec are the smallest change from the "
        "spec's that fits the data."
    )


def _result(
    spec, measurements, model, measured, weights, known, used, checks, solution, starts
) -> CalibrationResult:
    velocity, jac = model.predict(solution.q)
    residual = (velocity - measured) / weights
    stats = fit_statistics((jac / weights[:, None])[used], residual[used], known)
    estimates = []
    for i, prm in enumerate(model.params):
        value = prm.initial * math.exp(solution.q[i])
        if stats.identifiable[i]:
            sd = math.sqrt(max(stats.covariance[i, i], 0.0))
            half = stats.quantile * sd
            estimates.append(
                ParameterEstimate(
                    prm.path,
                    value,
                    prm.initial,
                    value * sd,
                    (value * math.exp(-half), value * math.exp(half)),
                    True,
                )
            )
        else:
            estimates.append(ParameterEstimate(prm.path, value, prm.initial, None, None, False))
    combos = _combinations(model, stats, solution.q)
    corr = correlation(stats)
    paths = [prm.path for prm in model.params]
    standardized = np.zeros(len(measured))
    standardized[used] = stats.standardized
    runs = []
    for k, run in enumerate(measurements.runs):
        ok, note = checks[k]
        runs.append(
            RunResult(
                run.row,
                run.source,
                dict(run.settings),
                run.velocity,
                run.velocity_std,
                float(velocity[k]) if ok else None,
                float(velocity[k] - measured[k]) if ok else None,
                ok,
                bool(used[k]),
                bool(used[k] and abs(standardized[k]) > OUTLIER_Z),
                note
                or (
                    f"outlier: {standardized[k]:+.2g} standard deviations"
                    if used[k] and abs(standardized[k]) > OUTLIER_Z
                    else ""
                ),
            )
        )
    rms = math.sqrt(float(np.mean((velocity - measured)[used] ** 2)))
    return CalibrationResult(
        name=spec.name,
        parameters=tuple(estimates),
        identifiable=bool(stats.identifiable.all()),
        statement=_statement(model, stats, combos),
        combinations=tuple(combos),
        correlation={
            a: {b: round(float(corr[i, j]), 6) for j, b in enumerate(paths)}
            for i, a in enumerate(paths)
        },
        residual_rms=rms,
        runs=tuple(runs),
        sigma_note=stats.note,
        singular_values=tuple(float(s) for s in stats.singular_values),
        condition_number=stats.condition_number,
        solver={
            "method": "projected Levenberg-Marquardt, exact CasADi Jacobian",
            "starts": starts,
            "iterations": solution.iterations,
            "cost": solution.cost,
            "dof": stats.dof,
        },
        data={
            "source": measurements.source,
            "sha256": measurements.sha256,
            "kind": measurements.kind,
        },
        model=spec.model,
    )


__all__ = ["FITTABLE", "calibrate", "default_fit", "least_squares"]
