"""Solves the optimizer shares between its passes, and the NLP cache key, against independent runs.

* A start given twice to the multi-start is solved once: the reference is a fresh
  :class:`Solver` solving each distinct start on its own, and the same multi-start
  without the repeated row.
* The explanation pass of :func:`optimize_spec` reuses the stages solved before it:
  the reference is ``_optimize`` run afresh (without the stages), which must give
  the same design, margins and explanation.
* Two specs that differ only in the regime II pivot arms get different NLPs: the
  reference is the numeric physics, :func:`brushdesign.physics.evaluate.evaluate`
  of the fixed design, whose lift-off margin (the moment ratio about the pivot)
  each NLP must reproduce.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

from brushdesign.optimize import get_problem, optimize_spec
from brushdesign.optimize.optimizer import _optimize, _rank
from brushdesign.optimize.problem import structure_key
from brushdesign.optimize.solve import ROBUST, Solver, starting_points
from brushdesign.physics.evaluate import evaluate, resonance_tolerance
from brushdesign.spec import Design, load_spec
from brushdesign.spec.model import Range, replace_path

SPECS = Path(__file__).resolve().parents[2] / "specs"


def _solver(spec) -> Solver:
    problem = get_problem(spec)
    return Solver(
        problem,
        problem.parameter_values(spec),
        spec.target.resonance,
        float(resonance_tolerance(spec)),
    )


def test_a_repeated_start_is_solved_once_with_the_same_answer():
    spec = load_spec(SPECS / "toothbrush-diffdrive.yaml")
    n_free = len(spec.free_variables())
    unique = starting_points(n_free, 3)
    repeated = np.vstack([unique[:1], unique, unique[1:2]])  # rows 0 and 1 given twice
    multi = _solver(spec)
    best, count = multi._best_and_count(ROBUST, repeated, None, None)
    assert multi.solves == len(unique)
    # reference: every distinct start solved on its own by a fresh solver
    alone = [_solver(spec).solve(ROBUST, u0) for u0 in unique]
    successes = {i for i, s in enumerate(alone) if s.success}
    assert successes, "no start succeeded: the comparison would be vacuous"
    rows = [0, 0, 1, 2, 1]
    assert count == sum(1 for i in rows if i in successes)
    expected = None  # the multi-start's rule: the first of those within 1e-12 of the lowest
    for i in rows:
        if i in successes and (expected is None or alone[i].objective < expected.objective - 1e-12):
            expected = alone[i]
    assert best.objective == expected.objective
    np.testing.assert_array_equal(best.u, expected.u)
    without = _solver(spec).best(ROBUST, unique)
    np.testing.assert_array_equal(best.u, without.u)


@pytest.mark.slow
def test_the_explanation_pass_reuses_the_solved_stages():
    # an unreachable velocity with the bristle diameter free: infeasible and a relaxed
    # layout, so optimize_spec solves, then explains what it solved
    base = load_spec(SPECS / "toothbrush-diffdrive.yaml")
    diameter = base.brush.section.diameter
    spec = base.with_values(
        {
            "target.velocity": 10.0 * base.target.velocity,
            "brush.section.diameter": Range(0.8 * diameter, 1.2 * diameter),
        }
    )
    problem = get_problem(spec)
    assert not problem.exact_layout
    result = optimize_spec(spec, explain_infeasible=True)
    assert not result.feasible
    # reference: the same passes run afresh, nothing reused
    first = _optimize(spec, problem, 8, None, False)
    layout_spec = spec.with_values(
        {"brush.section.diameter": first.values["brush.section.diameter"]}
    )
    second = _optimize(layout_spec, get_problem(layout_spec), 8, None, False)
    chosen = layout_spec if _rank(second) > _rank(first) else spec
    fresh = _optimize(chosen, get_problem(chosen), 8, None, True)
    assert fresh.reachable, "no what-if search ran: the comparison would be vacuous"
    for path, value in fresh.values.items():
        assert result.values[path] == value
    assert result.margins == fresh.margins
    assert result.reachable == fresh.reachable
    assert result.explanation == fresh.explanation
    repeated = first.solver.solves + second.solver.solves + fresh.solver.solves
    assert result.solver.solves < repeated


def test_specs_differing_in_the_pivot_arms_get_their_own_nlp():
    spec = load_spec(SPECS / "toothbrush-diffdrive.yaml")
    assert spec.robot.has_regime2_geometry
    longer = replace_path(spec, "robot.motor_arm", 2.0 * spec.robot.motor_arm)
    no_pivot = replace_path(spec, "robot.pivot_height", None)
    keys = {structure_key(s) for s in (spec, longer, no_pivot)}
    assert len(keys) == 3
    for variant in (no_pivot, spec, longer):  # the first builds; the others must not reuse it
        problem = get_problem(variant)
        p = problem.parameter_values(variant)
        u = np.full(problem.n_free, 0.4)
        values = problem.values(problem.evaluate(u, p)["x"])
        fixed = variant.with_values(values)
        reference = evaluate(Design.from_spec(fixed)).margins.liftoff
        assert problem.evaluate(u, p)["margins"]["liftoff"] == pytest.approx(reference, rel=1e-12)
