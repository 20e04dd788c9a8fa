"""Newton continuation of a local optimum against IPOPT at the new parameters."""

from __future__ import annotations

import numpy as np
import pytest

from brushdesign.optimize.problem import get_problem
from brushdesign.optimize.solve import ROBUST, Solver, continue_solution, starting_points
from brushdesign.physics.evaluate import resonance_tolerance
from brushdesign.spec import load_spec

SPEC = "specs/toothbrush-diffdrive.yaml"


def _solver(spec):
    problem = get_problem(spec)
    p = problem.parameter_values(spec)
    return Solver(problem, p, spec.target.resonance, float(resonance_tolerance(spec)))


def test_continued_optimum_matches_ipopt_at_the_new_parameters():
    """Reference: IPOPT (the tool's own solver, exact Hessian, tol 1e-9) started at
    the continued point's neighbour at the new parameters.  The continued solution
    is the same local optimum to 1e-6 in every variable, with the same objective and
    multipliers of the same signs; it is a strict local optimum (success)."""
    spec = load_spec(SPEC)
    before = _solver(spec.with_values({"target.velocity": 0.0125}))
    after = _solver(spec.with_values({"target.velocity": 0.0127}))
    starts = starting_points(before.problem.n_free, 8)
    seed = before.best(ROBUST, starts)
    assert seed is not None and before.is_met(seed)
    continued = continue_solution(after, ROBUST, seed)
    assert continued is not None and continued.success
    reference = after.solve(ROBUST, seed.u)
    assert reference.success
    assert np.allclose(continued.u, reference.u, rtol=0, atol=1e-6)
    assert continued.log_min_margin == pytest.approx(reference.log_min_margin, abs=1e-6)
    assert continued.objective == pytest.approx(reference.objective, abs=1e-6)
    active = np.abs(reference.lam_g) > 1e-4
    assert np.all(np.sign(continued.lam_g[active]) == np.sign(reference.lam_g[active]))
    assert np.allclose(
        continued.lam_p, reference.lam_p, rtol=1e-3, atol=1e-3 * np.max(np.abs(reference.lam_p))
    )


def test_continuation_refuses_an_active_set_change():
    """Reference: the independent multi-start solves (IPOPT) at 0.89 and 1.4 cm/s bind
    different constraints (the inclination range at its top, then not); continuing the
    first optimum to the second point must refuse rather than return a point that keeps
    the old active set."""
    spec = load_spec(SPEC)
    before = _solver(spec.with_values({"target.velocity": 0.0089}))
    far = _solver(spec.with_values({"target.velocity": 0.0140}))
    starts = starting_points(before.problem.n_free, 8)
    seed = before.best(ROBUST, starts)
    reference = far.best(ROBUST, starts)
    assert seed.u[1] == pytest.approx(1.0) and reference.u[1] < 1.0 - 1e-3
    assert continue_solution(far, ROBUST, seed) is None


def test_a_secant_guess_moves_the_start_not_the_optimum():
    """Reference: the continuation from the neighbour's own point (no guess) and IPOPT
    at the new parameters.  Started from the secant extrapolation of two earlier
    points, Newton's method reaches the same local optimum in fewer steps; a guess
    outside the variable box falls back to the neighbour's point."""
    spec = load_spec(SPEC)
    solvers = [_solver(spec.with_values({"target.velocity": v})) for v in (0.0123, 0.0125, 0.0127)]
    starts = starting_points(solvers[0].problem.n_free, 8)
    first = solvers[0].best(ROBUST, starts)
    second = continue_solution(solvers[1], ROBUST, first)
    assert first is not None and second is not None

    def primal(s):
        return np.concatenate([s.u, [s.log_min_margin], s.slack])

    guess = (2 * primal(second) - primal(first), 2 * second.lam_g - first.lam_g)
    plain = continue_solution(solvers[2], ROBUST, second)
    guessed = continue_solution(solvers[2], ROBUST, second, guess)
    reference = solvers[2].solve(ROBUST, second.u)
    assert plain is not None and guessed is not None and reference.success
    assert np.allclose(guessed.u, plain.u, rtol=0, atol=1e-9)
    assert np.allclose(guessed.u, reference.u, rtol=0, atol=1e-6)
    assert guessed.iterations < plain.iterations
    outside = (np.full_like(guess[0], -5.0), guess[1])
    fallback = continue_solution(solvers[2], ROBUST, second, outside)
    assert fallback is not None and np.allclose(fallback.u, plain.u, rtol=0, atol=1e-12)
