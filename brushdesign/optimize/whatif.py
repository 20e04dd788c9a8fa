"""What would make an infeasible spec reachable, found with the already built solver.

* the largest velocity reachable under the limits (resonance ignored);
* with a resonance target, the motor speed / natural frequency ratio closest to 1
  under the limits (velocity ignored);
* for the spec numbers the multipliers point at (and the robot mass when lift-off
  binds, the top motor speed when it binds), the smallest change of that one
  number that makes the targets reachable, kept inside what the spec schema admits.
"""

from __future__ import annotations

import math

import numpy as np

from brushdesign.optimize.result import Sensitivity, Solution
from brushdesign.optimize.solve import TARGET_TOLERANCE, Mode, Solver

#: Spec numbers a user can change, with the admissible open interval of each.
ADJUSTABLE: dict[str, tuple[float, float]] = {
    "robot.mass": (0.0, math.inf),
    "motor.unbalance": (0.0, math.inf),
    "motor.speed": (0.0, math.inf),
    "brush.length": (0.0, math.inf),
    "brush.section.diameter": (0.0, math.inf),
    "brush.bristles": (1.0, 1e5),
    "robot.body.length": (0.0, math.inf),
    "limits.liftoff_margin": (1.0, 1e3),
    "limits.stress_safety_factor": (1.0, 1e3),
    "limits.max_bend_angle": (0.0, math.pi / 4),
    "limits.max_length_to_body": (0.0, 10.0),
    "limits.quasi_static_ratio": (1.0, 1e3),
    "floor.friction": (0.0, 5.0),
}
#: Largest factor tried on one number.
MAX_FACTOR = 1000.0
#: Bisection steps on the log of the factor (about 2 % resolution from a factor 4 bracket).
BISECTIONS = 6


def largest_velocity(solver: Solver, t_floor: float, starts: np.ndarray) -> Solution | None:
    """Fastest design under the limits, the resonance target ignored."""
    mode = Mode(
        "max-velocity",
        velocity=1.0,
        t_lower=t_floor,
        velocity_slack_cap=math.inf,
        resonance_slack_cap=math.inf,
    )
    return solver.best(mode, starts)


def closest_resonance(solver: Solver, t_floor: float, starts: np.ndarray) -> Solution | None:
    """Design nearest to resonance under the limits, the velocity target ignored."""
    mode = Mode(
        "closest-resonance",
        resonance_slack=1.0,
        t_lower=t_floor,
        velocity_slack_cap=math.inf,
        resonance_slack_cap=math.inf,
    )
    return solver.best(mode, starts)


def _admissible(parameter: str) -> tuple[float, float] | None:
    head, _, end = parameter.rpartition(".")
    if parameter in ADJUSTABLE:
        return ADJUSTABLE[parameter]
    if end in ("min", "max") and head in ADJUSTABLE and head != "brush.inclination":
        return ADJUSTABLE[head]
    return None


def _limit(problem, p: np.ndarray, parameter: str, increase: bool) -> float:
    """The farthest admissible value in the chosen direction (a range end stays an end)."""
    low, high = _admissible(parameter)  # type: ignore[misc]
    head, _, end = parameter.rpartition(".")
    value = problem.parameter(p, parameter)
    if end == "min" and increase:
        high = min(high, problem.parameter(p, f"{head}.max"))
    if end == "max" and not increase:
        low = max(low, problem.parameter(p, f"{head}.min"))
    return min(high, value * MAX_FACTOR) if increase else max(low, value / MAX_FACTOR)


def closest_for(solver: Solver, t_floor: float) -> Mode:
    """Least miss of the targets this solver applies, with ``t >= t_floor``."""
    return Mode(
        "closest",
        velocity_slack=1.0 if solver.velocity_target else 0.0,
        resonance_slack=1.0 if solver.resonance else 0.0,
        t_lower=t_floor,
        velocity_slack_cap=math.inf,
        resonance_slack_cap=math.inf,
    )


def reachable(solver: Solver, p: np.ndarray, starts: np.ndarray) -> tuple[bool, np.ndarray]:
    """Whether the targets can be met with every margin >= 1 at parameters ``p``.

    Solves the (always well-posed) least-miss stage rather than the hard-target
    one; returns the verdict and the best point, to warm-start the next trial.
    """
    trial = Solver(solver.problem, p, solver.resonance, solver.tolerance, solver.velocity_target)
    best = trial.best(closest_for(trial, 0.0), starts)
    solver.solves += trial.solves
    solver.iterations += trial.iterations
    if best is None:
        return False, starts[0]
    miss = best.slack if solver.velocity_target else best.slack[2:]
    return float(np.sum(miss)) <= 10 * TARGET_TOLERANCE, best.u


def needed_value(
    solver: Solver, parameter: str, increase: bool, starts: np.ndarray
) -> float | None:
    """Smallest change of one spec number that makes the targets reachable.

    Brackets by factors of 4 up to :data:`MAX_FACTOR` (or the admissible limit),
    then bisects the log of the factor :data:`BISECTIONS` times.

    Returns
    -------
    float or None
        The value needed (SI), or None when no admissible value reaches the targets.
    """
    problem = solver.problem
    index = problem.parameter_names.index(parameter)
    start = float(solver.p[index])
    limit = _limit(problem, solver.p, parameter, increase) if start > 0 else start
    if start <= 0 or ((limit <= start) if increase else (limit >= start)):
        return None
    points = [starts]

    def trial(log_factor: float) -> bool:
        p = solver.p.copy()
        p[index] = start * math.exp(log_factor)
        ok, u = reachable(solver, p, np.vstack([points[-1][:1], starts]))
        points.append(np.atleast_2d(u))
        return ok

    span = math.log(limit / start)
    low, high = 0.0, None
    for log_factor in [*np.arange(1, 8) * math.log(4.0) * np.sign(span), span]:
        if abs(log_factor) >= abs(span):
            log_factor = span * (1 - 1e-9)
        if trial(log_factor):
            high = log_factor
            break
        low = log_factor
        if log_factor == span * (1 - 1e-9):
            break
    if high is None:
        return None
    for _ in range(BISECTIONS):
        middle = 0.5 * (low + high)
        if trial(middle):
            high = middle
        else:
            low = middle
    return start * math.exp(high)


def search_candidates(sensitivity: tuple[Sensitivity, ...], count: int = 3) -> list[Sensitivity]:
    """The adjustable spec numbers with the largest effect on the target miss."""
    return [s for s in sensitivity if _admissible(s.parameter) is not None][:count]
