"""Benchmark: warm-started sweeps against independent multi-start solves, same grid.

Run: ``python benchmarks/bench_sweep.py``.  The sweep is
``--vary target.velocity=0.8cm/s:1.6cm/s:200`` on ``specs/toothbrush-diffdrive.yaml``
(the range the differential drive reaches: from about 1.6 cm/s up every point is
out of reach and pays for the full staged search, warm or not; the solver is built
before the clock starts, for both).  The warm sweep continues every local optimum
the multi-start reached from point to point (Newton's method on the KKT conditions
of its active set) and runs the starts again where any of them changes its active
set.  The baseline solves every point independently with the full multi-start
(``run_sweep(..., warm=False)``: the same NLP, exact derivatives and tolerances, 8
cold starts and the staged search per point), on every 4th point of the same grid;
the two must agree there to 1e-6 in every design variable (largest relative
difference printed).  Rates are per CPU second (the machine may be shared).

It also prints where the warm sweep's time goes (points with the multi-start
against continued points) and one alternative measured, not used: the 8 cold
starts of one point solved as one separable NLP (``Function.map`` of the NLP over
the starts, one IPOPT run, the same options), against the 8 IPOPT runs.  The last
line is ``RESULT ...`` with the goal of 500 designs/s.
"""

from __future__ import annotations

import time
from pathlib import Path

import casadi
import numpy as np

from brushdesign.optimize import sweep
from brushdesign.optimize.problem import IPOPT_OPTIONS, get_problem
from brushdesign.optimize.solve import DEFAULT_STARTS, ROBUST, native_solve, starting_points
from brushdesign.optimize.sweep import Axis, parse_axis, run_sweep
from brushdesign.spec import Spec, load_spec

SPEC = Path(__file__).resolve().parents[1] / "specs" / "toothbrush-diffdrive.yaml"
GOAL = 500.0


class _Clock:
    """CPU time spent in one function of the sweep module (wrapped for the run)."""

    def __init__(self, name: str) -> None:
        self.name, self.function, self.seconds, self.calls = name, getattr(sweep, name), 0.0, 0
        self.kept: list[float] = []  # CPU seconds of the calls that returned a point

    def __enter__(self) -> _Clock:
        def timed(*args, **kwargs):
            start = time.process_time()
            out = None
            try:
                out = self.function(*args, **kwargs)
                return out
            finally:
                spent = time.process_time() - start
                self.seconds += spent
                self.calls += 1
                if out is not None and out[0] is not None:
                    self.kept.append(spent)

        setattr(sweep, self.name, timed)
        return self

    def __exit__(self, *exc) -> None:
        setattr(sweep, self.name, self.function)


def mapped_starts(point_spec: Spec) -> str:
    """The 8 cold starts of one point as one separable NLP, against 8 IPOPT runs."""
    problem = get_problem(point_spec)
    solver = sweep._solver(problem, point_spec)
    starts = starting_points(problem.n_free, DEFAULT_STARTS)
    start = time.process_time()
    alone = [solver.solve(ROBUST, u0) for u0 in starts]
    alone_time = time.process_time() - start
    oracle = problem.solver.oracle()
    n_w, count = oracle.size1_in(0), len(starts)
    w = casadi.SX.sym("w", n_w * count)
    p = casadi.SX.sym("p", oracle.size1_in(1))
    f, g = oracle.map(count, "serial")(casadi.reshape(w, n_w, count), casadi.repmat(p, 1, count))
    nlp = {"x": w, "p": p, "f": casadi.sum2(f), "g": casadi.vec(g)}
    mapped = casadi.nlpsol("brushdesign_mapped", "ipopt", nlp, IPOPT_OPTIONS)
    lbx, ubx, lbg, ubg = solver.bounds(ROBUST, {})
    x0 = np.concatenate([np.clip(solver.initial(u0, ROBUST), lbx, ubx) for u0 in starts])
    p_all = np.concatenate([solver.p, ROBUST.weights()])
    start = time.process_time()
    out = native_solve(
        mapped,
        x0=x0,
        p=p_all,
        lbx=np.tile(lbx, count),
        ubx=np.tile(ubx, count),
        lbg=np.tile(lbg, count),
        ubg=np.tile(ubg, count),
    )
    mapped_time = time.process_time() - start
    stats = mapped.stats()
    blocks = np.asarray(out["x"]).reshape(count, n_w)[:, : problem.n_free]
    agree = sum(
        bool(s.success and np.max(np.abs(s.u - block)) <= 1e-6)
        for s, block in zip(alone, blocks, strict=True)
    )
    return (
        f"8 starts of the first point as one mapped NLP (Function.map, one IPOPT run): "
        f"{mapped_time * 1e3:.0f} ms CPU, {stats['iter_count']} iterations, "
        f"{stats['return_status']}, {agree} of 8 blocks at their own start's optimum; "
        f"8 separate IPOPT runs: {alone_time * 1e3:.0f} ms CPU, "
        f"{sum(s.iterations for s in alone)} iterations, {sum(s.success for s in alone)} "
        f"converged: not used"
    )


def main() -> None:
    spec = load_spec(SPEC)
    axis = parse_axis(spec, "target.velocity=0.8cm/s:1.6cm/s:200")
    run_sweep(spec, [Axis(axis.path, axis.values[:1])])  # build the solvers
    run_sweep(spec, [Axis(axis.path, axis.values[:2])])
    with _Clock("_full_point") as full, _Clock("_warm_point") as continued_clock:
        start, wall = time.process_time(), time.perf_counter()
        warm = run_sweep(spec, [axis])
        warm_time, warm_wall = time.process_time() - start, time.perf_counter() - wall
    subset = Axis(axis.path, axis.values[::4])
    start = time.process_time()
    cold = run_sweep(spec, [subset], warm=False)
    cold_time = time.process_time() - start
    warm_rate = len(axis.values) / warm_time
    cold_rate = len(subset.values) / cold_time
    worst = 0.0
    same_status = True
    for a, b in zip(warm[::4], cold, strict=True):
        same_status &= a.status == b.status
        for key, value in b.design.items():
            worst = max(worst, abs(a.design[key] - value) / max(abs(value), 1e-300))
    optimal = sum(p.status == "optimal" for p in warm)
    continued = sum(p.warm for p in warm)
    print(
        f"spec: {SPEC.name}, {len(axis.values)} points ({optimal} optimal; {continued} "
        f"continued, {len(axis.values) - continued} with the starts run)"
    )
    print(
        f"warm-started sweep: {warm_rate:8.1f} designs per CPU second ({warm_time * 1e3:.0f} ms "
        f"CPU, {warm_wall * 1e3:.0f} ms wall)"
    )
    share = 100 * full.seconds / warm_time, 100 * continued_clock.seconds / warm_time
    print(
        f"  points with the multi-start: {full.calls}, {full.seconds * 1e3:.0f} ms CPU "
        f"({share[0]:.0f} %); continuing the branches (every point after the first of a "
        f"chunk, kept or not): {continued_clock.calls}, "
        f"{continued_clock.seconds * 1e3:.0f} ms CPU ({share[1]:.0f} %)"
    )
    per_full = full.seconds / max(full.calls, 1)
    kept = continued_clock.kept
    per_continued = sum(kept) / max(len(kept), 1)
    print(
        f"  budget at the goal: {1e3 / GOAL:.1f} ms CPU a point; a point with the "
        f"multi-start costs {per_full * 1e3:.0f} ms, a continued point that is kept "
        f"{per_continued * 1e3:.2f} ms; with the multi-start at the first point "
        f"only, the rate would be at most "
        f"{len(axis.values) / (per_full + (len(axis.values) - 1) * per_continued):.0f} "
        "designs per CPU second"
    )
    print(f"independent 8-start solves on every 4th point: {cold_rate:8.1f} designs per CPU second")
    print(
        f"speed-up {warm_rate / cold_rate:.1f}x; largest relative difference in a design "
        f"variable {worst:.2e}; same status everywhere: {same_status}"
    )
    print(mapped_starts(spec.with_values({axis.path: axis.values[0]})))
    agree = same_status and worst <= 1e-6
    met = warm_rate >= GOAL and agree
    print(
        f"RESULT sweep_designs_per_s={warm_rate:.4g} independent_designs_per_s="
        f"{cold_rate:.4g} speedup={warm_rate / cold_rate:.3g} same_optima="
        f"{'yes' if agree else 'no'} checked_points={len(cold)} goal=500 "
        f"met={'yes' if met else 'no'}"
    )


if __name__ == "__main__":
    main()
