"""Why a design is what it is: binding constraints, sensitivities, and what would help.

All numbers come from the solution's multipliers (CasADi's convention:
``d objective / d bound = -lam``).  The *goal* of a stage is what it improves:
the log of the smallest margin for a feasible spec, minus the target miss for
an infeasible one, so a positive gain always means "better".
"""

from __future__ import annotations

import math

import numpy as np

from brushdesign.optimize.problem import DesignProblem
from brushdesign.optimize.result import Binding, Sensitivity, Solution
from brushdesign.optimize.units import base_path, number, show

#: A margin is active when ``m exp(-t) - 1`` is below this.
ACTIVE_TOLERANCE = 1e-5
#: Sensitivities with a smaller elasticity are left out.
ELASTICITY_FLOOR = 1e-6

_MARGIN_WORDS = {
    "liftoff": "lift-off (the weight's moment about the pivot, or the weight, against the "
    "limit times the motor's: regime I needs the body on the ground)",
    "bend_static": "static bend angle against max_bend_angle",
    "bend_dynamic": "dynamic bend amplitude against max_bend_angle",
    "stress": "root bending stress against yield_strength / stress_safety_factor",
    "brush_length": "brush length against max_length_to_body times the body length",
    "sag": "static bend under the robot's weight against max_bend_angle",
    "slip": "peak tip force against the floor's friction hold (the tips must slip once a "
    "cycle for the robot to travel)",
    "contact": "robot weight against the swing of the floor's normal force (the tips stay on "
    "the floor)",
    "quasi_static": "first mode of the body on its brushes over quasi_static_ratio against the "
    "motor speed (where the quasi-static model holds)",
    "mount_packing": "tuft or rod holes against those the mount holds at printable spacing",
    "mount_packing_inner": "tuft or rod holes against a mount no wider than the track width",
    "mount_packing_outer": "tuft or rod holes against a mount inside the body beside the track",
    "mount_hole": "mount hole diameter against two nozzle widths",
}


def margin_words(name: str) -> str:
    """Plain words for a margin name."""
    return _MARGIN_WORDS.get(name, name)


def bindings(
    problem: DesignProblem,
    p: np.ndarray,
    solution: Solution,
    *,
    met: bool,
    resonance: bool,
    tolerance: float,
    multipliers: Solution | None = None,
) -> tuple[Binding, ...]:
    """The constraints that limit the solution, most costly first.

    ``multipliers`` (default ``solution``) is the solve whose multipliers give the
    gains: for an infeasible spec, the least-miss stage at the same point.
    """
    terms = problem.evaluate(solution.u, p)
    t = solution.log_min_margin
    lam = multipliers or solution
    out: list[Binding] = []
    for i, name in enumerate(problem.margin_names):
        margin = terms["margins"][name]
        if margin * math.exp(-t) - 1.0 < ACTIVE_TOLERANCE:
            where = "is the smallest margin" if met else "is at its limit"
            out.append(
                Binding(
                    name,
                    "margin",
                    margin,
                    1.0,
                    float(-lam.lam_g[i]),
                    f"{name} margin {number(margin)} {where}: {margin_words(name)}",
                )
            )
    for i, path in enumerate(problem.free_paths):
        for end, at in (("min", 0.0), ("max", 1.0)):
            name = f"{path}.{end}"
            gain = float(lam.lam_p[problem.parameter_names.index(name)])
            value = problem.parameter(p, name)
            if abs(solution.u[i] - at) < 1e-6 and abs(gain * value) > ELASTICITY_FLOOR:
                out.append(
                    Binding(
                        name,
                        "bound",
                        float(terms["x"][i]),
                        value,
                        gain,
                        f"{path} at the {'bottom' if end == 'min' else 'top'} of "
                        f"its range ({show(path, value)})",
                    )
                )
    out += _target_bindings(
        problem, p, solution, lam, terms, met=met, resonance=resonance, tolerance=tolerance
    )
    return tuple(sorted(out, key=lambda b: -abs(b.gain)))


def _target_bindings(
    problem, p, solution, lam, terms, *, met, resonance, tolerance
) -> list[Binding]:
    n_margins = problem.n_margins
    target = problem.parameter(p, "target.velocity")
    velocity = terms["velocity"]
    lam_velocity = float(-lam.lam_g[n_margins])
    out = []
    if met:
        out.append(
            Binding(
                "target.velocity",
                "target",
                velocity,
                target,
                lam_velocity,
                f"velocity held at the target {show('target.velocity', target)}",
            )
        )
    elif solution.slack[0] + solution.slack[1] > 1e-6:
        out.append(
            Binding(
                "target.velocity",
                "target",
                velocity,
                target,
                lam_velocity,
                f"velocity {show('target.velocity', velocity)} misses the target "
                f"{show('target.velocity', target)} by "
                f"{number(100 * abs(velocity / target - 1), 3)} %",
            )
        )
    if not resonance:
        return out
    ratio = terms["resonance_error"] + 1.0
    lam_resonance = float(lam.lam_g[n_margins + 1])
    if not met and solution.slack[2] + solution.slack[3] > 1e-6:
        out.append(
            Binding(
                "target.resonance",
                "target",
                ratio,
                1.0,
                abs(lam_resonance),
                f"motor speed / first mode is {number(ratio, 3)}, outside "
                f"1 +- {number(tolerance, 3)}",
            )
        )
    elif abs(abs(ratio - 1.0) - tolerance) < 1e-6 and abs(lam_resonance) > ELASTICITY_FLOOR:
        out.append(
            Binding(
                "target.resonance",
                "target",
                ratio,
                1.0,
                abs(lam_resonance),
                f"motor speed / first mode at the edge of the band ({number(ratio, 4)})",
            )
        )
    return out


def sensitivities(
    problem: DesignProblem, p: np.ndarray, solution: Solution
) -> tuple[Sensitivity, ...]:
    """How the goal moves per unit of every spec parameter, largest effect first."""
    out = []
    for i, name in enumerate(problem.parameter_names):
        gain = float(solution.lam_p[i])
        value = float(p[i])
        elasticity = gain * value
        if abs(elasticity) > ELASTICITY_FLOOR and math.isfinite(elasticity):
            out.append(
                Sensitivity(name, value, gain, elasticity, "increase" if gain > 0 else "decrease")
            )
    return tuple(sorted(out, key=lambda s: (-abs(s.elasticity), s.parameter)))


def objective_json(met: bool, solution: Solution, margins: dict) -> dict:
    """What was optimized, in words and numbers."""
    smallest = min(margins, key=lambda name: margins[name])
    if met:
        return {
            "kind": "max_min_margin",
            "statement": "among the designs that meet the targets, the one with the largest "
            "smallest margin (robust design)",
            "min_margin": margins[smallest],
            "min_margin_name": smallest,
        }
    return {
        "kind": "closest_to_target",
        "statement": "the targets cannot be met under the limits; this is the design that "
        "comes closest to them with every limit respected where possible, and "
        "among those the one with the largest smallest margin",
        "min_margin": margins[smallest],
        "min_margin_name": smallest,
        "target_miss": float(solution.target_miss),
    }


def describe_sensitivity(s: Sensitivity, met: bool) -> str:
    """One line for a sensitivity: what a 1 % change of the parameter does to the goal.

    For a feasible design the goal is the log of the smallest margin, so the
    elasticity is the percent change of the smallest margin per percent of the
    parameter; for an infeasible one it is the target miss in percentage points.
    """
    effect = number(abs(s.elasticity), 3)
    if met:
        gain = f"smallest margin +{effect} %"
    else:
        gain = f"target miss -{effect} percentage points"
    return f"{s.better} {s.parameter} ({display_value(s.parameter, s.value)}) by 1 %: {gain}"


def summary_lines(met: bool, binding: tuple[Binding, ...], margins: dict) -> list[str]:
    """Plain-words lines on the outcome."""
    smallest = min(margins, key=lambda name: margins[name])
    if met:
        names = [b.name for b in binding if b.kind == "margin"]
        lines = [
            f"Robust design: among the designs that meet the targets, this one has the "
            f"largest smallest margin, {number(margins[smallest], 4)} ({smallest})."
        ]
        if len(names) > 1:
            lines.append("It balances " + ", ".join(names) + " against each other.")
        return lines
    lines = [
        "The targets cannot be met under the limits; the design written is the closest "
        "achievable one and is marked infeasible."
    ]
    for b in binding:
        lines.append(f"binding: {b.message}")
    return lines


def display_value(parameter: str, value: float) -> str:
    """A parameter value for messages (:func:`show` with the base path)."""
    return show(base_path(parameter), value)
