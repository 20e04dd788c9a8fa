"""Benchmark: CasADi/IPOPT design solves against scipy SLSQP on the same NLP.

Run: ``python benchmarks/bench_optimize.py``.  Both solvers get the NLP that
``brushdesign optimize`` solves for the spec (:class:`brushdesign.optimize.problem.DesignProblem`:
the epigraph objective, the margin and target constraints with the spec's own
resonance target and band, the bounds of the ``robust`` stage) with exact
derivatives: IPOPT through CasADi, SLSQP through CasADi functions of the same
expressions (objective, its gradient, the constraints and their Jacobian), from
the same starting points, with the same tolerance (SLSQP's ``ftol`` is IPOPT's
``tol``; IPOPT may also stop at its looser ``acceptable_tol``, which SLSQP has no
equivalent of: that favours IPOPT, the tool, not the baseline), the same iteration
limit and the same test of a solution (bounds and constraints met to 1e-6).  Prints
the cost of building the solver, the median time of one multi-start robust solve
with the IPOPT iterations and the share of its time spent evaluating the NLP's
functions, the full ``optimize_spec`` time for reference, and sweep throughput,
each as a ratio.  The last line is
``RESULT ...``.
"""

from __future__ import annotations

import math
import statistics
import time
from pathlib import Path

import casadi
import numpy as np
from scipy.optimize import minimize

from brushdesign.optimize import optimize_spec
from brushdesign.optimize.problem import IPOPT_OPTIONS, DesignProblem
from brushdesign.optimize.solve import DEFAULT_STARTS, ROBUST, Solver, starting_points
from brushdesign.physics.evaluate import resonance_tolerance
from brushdesign.spec import load_spec

SPEC = Path(__file__).resolve().parents[1] / "specs" / "toothbrush-diffdrive.yaml"
REPEATS = 7
SPECS = sorted((Path(__file__).resolve().parents[1] / "specs").glob("*.yaml"))
SWEEP = np.linspace(0.01, 0.08, 15)
#: What makes a solve a solution for both solvers (the tool's own test, ``Solver.solve``).
VIOLATION = 1e-6


class SlsqpNlp:
    """The problem's NLP as numpy callables with exact CasADi derivatives."""

    def __init__(self, problem: DesignProblem) -> None:
        oracle = problem.solver.oracle()
        x = casadi.SX.sym("x", oracle.size1_in(0))
        p = casadi.SX.sym("p", oracle.size1_in(1))
        f, g = oracle(x, p)
        self.f = casadi.Function("f", [x, p], [f, casadi.gradient(f, x)])
        self.g = casadi.Function("g", [x, p], [g, casadi.jacobian(g, x)])

    def solve(self, solver: Solver, u0: np.ndarray):
        lbx, ubx, lbg, ubg = solver.bounds(ROBUST, {})
        x0 = np.clip(solver.initial(np.asarray(u0, dtype=float), ROBUST), lbx, ubx)
        p = np.concatenate([solver.p, ROBUST.weights()])
        eq = np.flatnonzero(lbg == ubg)
        low = np.flatnonzero((lbg != ubg) & np.isfinite(lbg))
        high = np.flatnonzero((lbg != ubg) & np.isfinite(ubg))
        cache: dict = {}

        def g_and_jac(z):
            key = z.tobytes()
            if key not in cache:
                value, jac = self.g(z, p)
                cache.clear()
                cache[key] = (np.asarray(value).ravel(), np.asarray(jac))
            return cache[key]

        def fun(z):
            value, grad = self.f(z, p)
            return float(value), np.asarray(grad).ravel()

        constraints = [
            {
                "type": "eq",
                "fun": lambda z: g_and_jac(z)[0][eq] - lbg[eq],
                "jac": lambda z: g_and_jac(z)[1][eq],
            },
            {
                "type": "ineq",
                "fun": lambda z: np.concatenate(
                    [g_and_jac(z)[0][low] - lbg[low], ubg[high] - g_and_jac(z)[0][high]]
                ),
                "jac": lambda z: np.vstack([g_and_jac(z)[1][low], -g_and_jac(z)[1][high]]),
            },
        ]
        out = minimize(
            fun,
            x0,
            jac=True,
            method="SLSQP",
            bounds=list(zip(lbx, ubx, strict=True)),
            constraints=constraints,
            options={
                "maxiter": IPOPT_OPTIONS["ipopt.max_iter"],
                "ftol": IPOPT_OPTIONS["ipopt.tol"],
            },
        )
        g = g_and_jac(out.x)[0]
        violation = max(
            np.max(lbg - g, initial=0.0),
            np.max(g - ubg, initial=0.0),
            np.max(lbx - out.x, initial=0.0),
            np.max(out.x - ubx, initial=0.0),
        )
        out.success = bool(out.success and np.all(np.isfinite(out.x)) and violation < VIOLATION)
        return out

    def best(self, solver: Solver, starts: np.ndarray):
        """Best successful SLSQP solution over ``starts`` (lowest objective)."""
        best = None
        for u0 in starts:
            out = self.solve(solver, u0)
            if out.success and (best is None or out.fun < best.fun - 1e-12):
                best = out
        return best


def ipopt_profile(solver: Solver, starts: np.ndarray) -> tuple[list[int], float]:
    """IPOPT iterations per start and the share of IPOPT's time in the NLP functions."""
    iterations, functions, total = [], 0.0, 0.0
    for u0 in starts:
        solution = solver.solve(ROBUST, u0)
        stats = solver.problem.solver.stats()
        iterations.append(solution.iterations)
        functions += sum(v for k, v in stats.items() if k.startswith("t_wall_nlp_"))
        total += stats["t_wall_total"]
    return iterations, functions / total


def bundled_optima(starts_count: int = DEFAULT_STARTS) -> tuple[int, int]:
    """Both solvers' robust multi-start on every bundled spec: ``(SLSQP worse, compared)``.

    A spec where neither solver reaches a successful solve is printed but not
    compared.  "Worse" is a best objective higher than IPOPT's by more than 1e-6
    (or no solution where IPOPT has one).
    """
    print("\nrobust multi-start on every bundled spec (same NLP, same starts, exact derivatives):")
    worse = compared = 0
    for path in SPECS:
        spec = load_spec(path)
        problem = DesignProblem(spec)
        starts = starting_points(problem.n_free, starts_count)
        p = problem.parameter_values(spec)
        solver = Solver(problem, p, spec.target.resonance, float(resonance_tolerance(spec)))
        ipopt_time, ipopt = timed(solver.best, ROBUST, starts)
        nlp = SlsqpNlp(problem)
        slsqp_time, slsqp = timed(nlp.best, solver, starts)
        ipopt_f = ipopt.objective if ipopt is not None else None
        slsqp_f = float(slsqp.fun) if slsqp is not None else None
        verdict = "neither solves it"
        if ipopt_f is not None or slsqp_f is not None:
            compared += 1
            if ipopt_f is None:
                verdict = "only slsqp solves it"
            elif slsqp_f is None or slsqp_f > ipopt_f + 1e-6:
                worse += 1
                verdict = "slsqp worse"
            elif slsqp_f < ipopt_f - 1e-6:
                verdict = "slsqp better"
            else:
                verdict = "same optimum"
        print(
            f"  {path.stem:22s} ipopt best {_shown(ipopt_f):>10s} in {ipopt_time * 1e3:7.1f} "
            f"ms, slsqp best {_shown(slsqp_f):>10s} in {slsqp_time * 1e3:7.1f} ms: {verdict}"
        )
    return worse, compared


def _shown(objective: float | None) -> str:
    return "none" if objective is None else f"{objective:.6f}"


def timed(function, *args):
    start = time.perf_counter()
    value = function(*args)
    return time.perf_counter() - start, value


def main() -> None:
    spec = load_spec(SPEC)
    starts = starting_points(len(spec.free_variables()), DEFAULT_STARTS)
    builds = [timed(DesignProblem, spec)[0] for _ in range(REPEATS)]
    problem = DesignProblem(spec)
    slsqp = SlsqpNlp(problem)

    def solver_for(velocity=None):
        point = spec if velocity is None else spec.with_values({"target.velocity": velocity})
        return Solver(
            problem,
            problem.parameter_values(point),
            point.target.resonance,
            float(resonance_tolerance(point)),
        )

    ipopt_runs, slsqp_runs = [], []
    for _ in range(REPEATS):  # interleaved, same load on both
        ipopt_runs.append(timed(solver_for().best, ROBUST, starts))
        slsqp_runs.append(timed(slsqp.best, solver_for(), starts))
    ipopt_solve = statistics.median(t for t, _ in ipopt_runs)
    slsqp_solve = statistics.median(t for t, _ in slsqp_runs)
    ipopt_margin = math.exp(ipopt_runs[0][1].log_min_margin)
    slsqp_margin = math.exp(-slsqp_runs[0][1].fun) if slsqp_runs[0][1] else float("nan")
    full = statistics.median(
        timed(optimize_spec, spec, DEFAULT_STARTS, None, True, problem)[0] for _ in range(3)
    )
    build = statistics.median(builds)

    start = time.perf_counter()
    for velocity in SWEEP:
        solver_for(float(velocity)).best(ROBUST, starts)
    ipopt_rate = len(SWEEP) / (time.perf_counter() - start)
    start = time.perf_counter()
    for velocity in SWEEP:
        slsqp.best(solver_for(float(velocity)), starts)
    slsqp_rate = len(SWEEP) / (time.perf_counter() - start)

    ratio = slsqp_solve / ipopt_solve
    iterations, share = ipopt_profile(solver_for(), starts)
    slsqp_iterations = [slsqp.solve(solver_for(), u0).nit for u0 in starts]
    print(
        f"spec: {SPEC.name}, {DEFAULT_STARTS} starts, median of {REPEATS}; same NLP, exact "
        f"CasADi derivatives, tolerance {IPOPT_OPTIONS['ipopt.tol']:g} for both"
    )
    print(
        f"iterations per start: ipopt {iterations} (sum {sum(iterations)}; "
        f"{100 * share:.0f} % of its time in the NLP functions), slsqp {slsqp_iterations}"
    )
    print(f"smallest margin found: casadi/ipopt {ipopt_margin:.6f}, scipy slsqp {slsqp_margin:.6f}")
    print(f"build solver (casadi):      {build * 1e3:8.2f} ms")
    print(
        f"robust multi-start solve: ipopt {ipopt_solve * 1e3:8.2f} ms, slsqp "
        f"{slsqp_solve * 1e3:8.2f} ms, ratio slsqp/ipopt {ratio:.2f}"
    )
    print(f"full optimize_spec (stages, evaluation, explanations): {full * 1e3:8.2f} ms")
    print(
        f"robust sweep throughput: ipopt {ipopt_rate:8.2f} designs/s, slsqp {slsqp_rate:8.2f} "
        f"designs/s, ratio ipopt/slsqp {ipopt_rate / slsqp_rate:.2f}"
    )
    agree = abs(ipopt_margin - slsqp_margin) <= 1e-4 * ipopt_margin
    worse, compared = bundled_optima()
    print(
        f"RESULT optimize_slsqp_over_ipopt={ratio:.3g} sweep_ipopt_over_slsqp="
        f"{ipopt_rate / slsqp_rate:.3g} same_optimum={'yes' if agree else 'no'} "
        f"slsqp_worse_specs={worse}/{compared} "
        f"met={'yes' if ratio >= 1.0 and agree else 'no'}"
    )


if __name__ == "__main__":
    main()
