"""``optimize_spec``: from a spec with ranges to an :class:`OptimizationResult`."""

from __future__ import annotations

import dataclasses
import math
import time

import numpy as np

from brushdesign.optimize import explain, whatif
from brushdesign.optimize.buildability import MountInputs, exact_margins
from brushdesign.optimize.problem import LAYOUT_VARIABLES, DesignProblem, get_problem
from brushdesign.optimize.result import INFEASIBLE, OPTIMAL, OptimizationResult, SolverStats
from brushdesign.optimize.solve import (
    DEFAULT_STARTS,
    TARGET_TOLERANCE,
    Progress,
    Solver,
    closest_mode,
    solve_integer,
    starting_points,
)
from brushdesign.optimize.units import number, show
from brushdesign.physics.evaluate import Performance, evaluate, resonance_tolerance
from brushdesign.spec.model import Design, Spec


def fixed_margins(
    fixed_spec: Spec, performance: Performance, ranges: dict | None = None, exact: bool = True
) -> dict[str, float]:
    """Every margin of a fixed design: the physics ones and the buildability ones.

    The buildability margins are the NLP's: the exact rule, or with ``exact``
    false its relaxation (``ranges``: the variables' ``(min, max)`` by path, as
    the NLP saw them), each lowered to the exact rule's value where that fails
    (see :func:`exact_violations`).
    """
    build = MountInputs.of(fixed_spec, ranges, exact).buildability()
    margins = {**performance.margins.by_name(), **{k: float(v) for k, v in build.items()}}
    for name, value in exact_violations(fixed_spec).items():
        margins[name] = min(margins.get(name, value), value)
    return margins


def exact_violations(fixed_spec: Spec) -> dict[str, float]:
    """The exact mount margins (integer hole layout) of a fixed design that are below 1."""
    return {name: value for name, value in exact_margins(fixed_spec).items() if value < 1.0}


def optimize_spec(
    spec: Spec,
    starts: int = DEFAULT_STARTS,
    progress: Progress | None = None,
    explain_infeasible: bool = True,
    problem: DesignProblem | None = None,
) -> OptimizationResult:
    """Choose the free variables of a spec.

    Among the designs that meet the targets (velocity, and resonance when asked)
    with every margin >= 1, the one with the largest smallest margin; when none
    does, the closest achievable design, marked infeasible, with what binds and
    what would make the targets reachable.

    While the bristle diameter, count or track width is free, the mount margins
    are the conservative relaxation of the hole rule; a *layout stage* then
    fixes those at the solution and re-solves the rest with the exact rule
    (which the relaxation cannot see: whole tufts, rows and columns), keeping
    the better of the two designs.

    Parameters
    ----------
    spec : Spec            with at least one free variable
    starts : int           multi-start points (deterministic)
    progress : callable, optional  ``progress(stage, done, total)``
    explain_infeasible : bool      run the what-if searches for an infeasible spec
    problem : DesignProblem, optional  a solver already built for this structure

    Returns
    -------
    OptimizationResult
        Never raises for unreachable targets: check ``result.status``.
    """
    clock = time.perf_counter()
    problem = problem or get_problem(spec)
    if problem.exact_layout:
        result = _optimize(spec, problem, starts, progress, explain_infeasible)
        return dataclasses.replace(
            result,
            timing={
                "build_s": time.perf_counter() - clock - result.timing["solve_s"],
                "solve_s": result.timing["solve_s"],
            },
        )
    stages: dict = {}
    first = _optimize(spec, problem, starts, progress, False, stages)
    fixed = {path: first.values[path] for path in LAYOUT_VARIABLES if path in first.values}
    layout_spec = spec.with_values(fixed)
    chosen, stage = first, ""
    if layout_spec.free_variables():
        second = _optimize(layout_spec, get_problem(layout_spec), starts, progress, False, stages)
        if _rank(second) > _rank(first):
            chosen, stage = (
                second,
                (
                    "Layout stage: with "
                    + ", ".join(
                        f"{path} = {show(path, value)}"
                        if path != "brush.bristles"
                        else f"{path} = {value}"
                        for path, value in sorted(fixed.items())
                    )
                    + " fixed, the exact hole layout allows a better design than its relaxation."
                ),
            )
        solves = first.solver.solves + second.solver.solves
        iterations = first.solver.iterations + second.solver.iterations
    else:
        solves, iterations = first.solver.solves, first.solver.iterations
    if not chosen.feasible and explain_infeasible:
        chosen_spec = spec if chosen is first else layout_spec
        chosen = _optimize(chosen_spec, get_problem(chosen_spec), starts, progress, True, stages)
        solves += chosen.solver.solves
        iterations += chosen.solver.iterations
    values = {
        path: (fixed[path] if path in fixed else chosen.values[path])
        for path in spec.free_variables()
    }
    stats = dataclasses.replace(
        chosen.solver,
        solves=solves,
        iterations=iterations,
        integer_candidates=first.solver.integer_candidates,
    )
    lines = (*chosen.explanation, stage) if stage else chosen.explanation
    total = time.perf_counter() - clock
    solve = first.timing["solve_s"] + (
        second.timing["solve_s"] if layout_spec.free_variables() else 0.0
    )
    return dataclasses.replace(
        chosen,
        spec=spec,
        values=values,
        solver=stats,
        explanation=tuple(lines),
        timing={"build_s": total - solve, "solve_s": solve},
    )


def _rank(result: OptimizationResult) -> tuple:
    """Sort key, larger is better: feasible, then less target miss, then more margin."""
    miss = float(result.objective.get("target_miss", 0.0))
    return (result.feasible, -round(miss, 9), result.min_margin)


def _optimize(
    spec: Spec,
    problem: DesignProblem,
    starts: int,
    progress: Progress | None,
    explain_infeasible: bool,
    stages: dict | None = None,
) -> OptimizationResult:
    """One optimization on one NLP (see :func:`optimize_spec`).

    ``stages``: solved stages by problem, parameters and start count, filled and
    reused across the calls of one :func:`optimize_spec` (the explanation pass
    repeats the solves of the pass before it; the same input gives the same IPOPT
    runs, so they are taken as they are, and the solver statistics count only the
    solves each call makes).
    """
    clock = time.perf_counter()
    built = time.perf_counter()
    p = problem.parameter_values(spec)
    key = (id(problem), p.tobytes(), starts)
    reused = stages is not None and key in stages
    if stages is not None and reused:
        solver, points, count, successful, final, met, candidates, goal_solution = stages[key]
    else:
        solver = Solver(problem, p, spec.target.resonance, float(resonance_tolerance(spec)))
        points = starting_points(problem.n_free, starts)
        relaxed, met, (count, successful) = solver.pipeline(points, progress=progress)
        final, met, candidates = solve_integer(solver, relaxed, met, progress)
        index = problem.bristle_index
        fixed = {index: float(final.u[index])} if candidates and index is not None else {}
        goal_solution = (
            final
            if met
            else solver.solve(closest_mode(min(0.0, final.log_min_margin - 1e-9)), final.u, fixed)
        )
        if not goal_solution.success:
            goal_solution = final
        if stages is not None:
            stages[key] = (solver, points, count, successful, final, met, candidates, goal_solution)
    solves_before, iterations_before = (solver.solves, solver.iterations) if reused else (0, 0)
    values = _values(problem, p, final.u)
    fixed_spec = spec.with_values(values)
    performance = evaluate(Design.from_spec(fixed_spec))
    ranges = {path: (r.min, r.max) for path, r in spec.free_variables().items()}
    margins = fixed_margins(fixed_spec, performance, ranges, problem.exact_layout)
    unbuildable = exact_violations(fixed_spec)
    solved_met, met = met, met and not unbuildable
    resonance, tolerance = spec.target.resonance, float(resonance_tolerance(spec))
    binding = explain.bindings(
        problem,
        p,
        final,
        met=met,
        resonance=resonance,
        tolerance=tolerance,
        multipliers=goal_solution,
    )
    sensitivity = explain.sensitivities(problem, p, goal_solution)
    lines = explain.summary_lines(met, binding, margins)
    lines += [
        f"The exact hole layout of the parts fails: {name} = {value:.4g} (below 1)."
        for name, value in unbuildable.items()
    ]
    if not final.success:
        lines.insert(
            0,
            f"IPOPT did not converge at the kept design (status "
            f"{final.return_status}): this is the best point the solver reached, "
            "not a proof that the targets are out of reach.",
        )
    reachable: dict = {}
    if not solved_met and explain_infeasible:
        more, reachable = _what_if(solver, final, points)
        lines += more
    solved = time.perf_counter()
    stats = SolverStats(
        "ipopt",
        count,
        successful,
        solver.solves - solves_before,
        solver.iterations - iterations_before,
        final.mode,
        final.return_status,
        candidates,
    )
    return OptimizationResult(
        status=OPTIMAL if met else INFEASIBLE,
        spec=spec,
        fixed_spec=fixed_spec,
        values=values,
        predicted=performance,
        margins=margins,
        velocity=performance.velocity_m_s,
        resonance_ratio=performance.resonance_ratio,
        objective=explain.objective_json(met, final, margins),
        binding=binding,
        sensitivities=sensitivity,
        explanation=tuple(lines),
        reachable=reachable,
        solver=stats,
        timing={"build_s": built - clock, "solve_s": solved - built},
    )


def _values(problem: DesignProblem, p: np.ndarray, u: np.ndarray) -> dict:
    x = problem.evaluate(u, p)["x"]
    values: dict = {}
    for path, value in zip(problem.free_paths, x, strict=True):
        values[path] = int(round(float(value))) if path == "brush.bristles" else float(value)
    return values


def _what_if(solver: Solver, final, points: np.ndarray) -> tuple[list[str], dict]:
    """Plain-words lines and numbers on what would make the targets reachable."""
    problem, p = solver.problem, solver.p
    lines: list[str] = []
    found: dict = {}
    margins_solution = solver.margins_solution
    t_floor = 0.0
    if margins_solution is not None and margins_solution.log_min_margin < 0:
        t_floor = margins_solution.log_min_margin - 1e-9
        terms = problem.evaluate(margins_solution.u, p)
        name = min(terms["margins"], key=terms["margins"].get)
        lines.append(
            f"The limits cannot all be met anywhere in the ranges: the best smallest "
            f"margin is {number(math.exp(margins_solution.log_min_margin))} ({name})."
        )
    starts = np.vstack([final.u, points])
    fastest = whatif.largest_velocity(solver, t_floor, starts)
    target = problem.parameter(p, "target.velocity")
    if fastest is not None:
        terms = problem.evaluate(fastest.u, p)
        found["max_velocity_m_s"] = terms["velocity"]
        limited = [
            b.name
            for b in explain.bindings(
                problem, p, fastest, met=False, resonance=False, tolerance=0.0
            )
            if b.kind != "target"
        ]
        lines.append(
            f"The largest velocity reachable under the limits is "
            f"{show('target.velocity', terms['velocity'])} (target "
            f"{show('target.velocity', target)}), limited by "
            f"{', '.join(limited) or 'the variable ranges'}."
        )
    if solver.resonance:
        nearest = whatif.closest_resonance(solver, t_floor, starts)
        if nearest is not None:
            terms = problem.evaluate(nearest.u, p)
            ratio = terms["resonance_error"] + 1.0
            omega = ratio * terms["omega_n"]
            found["closest_resonance_ratio"] = ratio
            found["natural_frequency_rad_s"] = terms["omega_n"]
            lines.append(
                f"Closest to resonance under the limits: motor {show('motor.speed', omega)} "
                f"against a natural frequency of {show('motor.speed', terms['omega_n'])} "
                f"(ratio {number(ratio, 3)}; the target band is 1 +- "
                f"{number(solver.tolerance, 3)})."
            )
    needed: list[dict] = []
    groups = (
        [("the velocity target alone", True, False), ("the resonance target alone", False, True)]
        if solver.resonance
        else [("the velocity target", True, False)]
    )
    alone_met = 0
    while groups:
        words, velocity_on, resonance_on = groups.pop(0)
        sub = Solver(problem, p, resonance_on, solver.tolerance, velocity_on)
        met = _search_group(sub, words, t_floor, starts, lines, needed)
        solver.solves += sub.solves
        solver.iterations += sub.iterations
        alone_met += int(met)
        if met and alone_met == 2:  # each alone is fine: search for both together
            groups.append(("both targets together", True, True))
    found["single_changes"] = needed
    return lines, found


def _search_group(
    sub: Solver,
    words: str,
    t_floor: float,
    starts: np.ndarray,
    lines: list[str],
    needed: list[dict],
) -> bool:
    """What-if searches for one group of targets; returns whether it is met as is."""
    problem, p = sub.problem, sub.p
    closest = sub.best(whatif.closest_for(sub, t_floor), starts[:4])
    if closest is None:
        return False
    miss = closest.slack if sub.velocity_target else closest.slack[2:]
    if float(np.sum(miss)) <= 10 * TARGET_TOLERANCE:
        lines.append(f"{words[0].upper()}{words[1:]} can be met under the limits.")
        return True
    for candidate in _candidates(problem, p, closest):
        increase = candidate.better == "increase"
        value = whatif.needed_value(sub, candidate.parameter, increase, closest.u[None, :])
        needed.append(
            {
                "targets": words,
                "parameter": candidate.parameter,
                "current": candidate.value,
                "needed": value,
            }
        )
        now = show(candidate.parameter, candidate.value)
        if value is None:
            lines.append(
                f"For {words}: changing {candidate.parameter} alone ({now} now) "
                f"does not reach it within its admissible values (up to x"
                f"{number(whatif.MAX_FACTOR)})."
            )
        else:
            lines.append(
                f"For {words}: reachable with {candidate.parameter} = "
                f"{show(candidate.parameter, value)} ({now} now), all else unchanged."
            )
    return False


def _candidates(problem: DesignProblem, p: np.ndarray, closest) -> list:
    """Spec numbers to search: the two most effective, the mass and top speed when binding."""
    sensitivity = explain.sensitivities(problem, p, closest)
    chosen = whatif.search_candidates(sensitivity, 2)
    binding = {
        b.name
        for b in explain.bindings(problem, p, closest, met=False, resonance=False, tolerance=0.0)
    }
    wanted = []
    if "liftoff" in binding:
        wanted.append("robot.mass")
    if "motor.speed.max" in binding:
        wanted.append("motor.speed.max")
    names = {s.parameter for s in chosen}
    for name in wanted:
        extra = [s for s in sensitivity if s.parameter == name and name not in names]
        chosen += extra
    return chosen
