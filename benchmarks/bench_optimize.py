"""Benchmark: CasADi/IPOPT design solves against scipy SLSQP on the same problem.

Run: ``python benchmarks/bench_optimize.py``.  Prints, for the differential-drive
spec, the cost of building the CasADi solver, the median time of one design solve
(multi-start, solver already built), and sweep throughput over target
velocities, each beside scipy's SLSQP solving the same NLP (the same epigraph
objective and constraints, evaluated with numpy through ``design_terms``, finite
difference gradients, the same starting points), as ratios.
"""

from __future__ import annotations

import statistics
import time
from pathlib import Path

import numpy as np
from scipy.optimize import minimize

from brushdesign.optimize import optimize_spec
from brushdesign.optimize.buildability import bristle_outer_diameter, buildability_margins
from brushdesign.optimize.problem import DesignProblem
from brushdesign.optimize.solve import DEFAULT_STARTS, starting_points
from brushdesign.physics.brush import brush_properties
from brushdesign.physics.evaluate import design_terms
from brushdesign.spec import load_spec

SPEC = Path(__file__).resolve().parents[1] / "specs" / "toothbrush-diffdrive.yaml"
REPEATS = 7
SWEEP = np.linspace(0.01, 0.08, 15)


def numpy_terms(spec, u):
    """Velocity and margins at ``u`` (numpy floats), the same formulas as the NLP."""
    free = spec.free_variables()
    values = {path: r.min + ui * (r.max - r.min)
              for (path, r), ui in zip(free.items(), u, strict=True)}
    fixed = spec.with_values(values)
    brush = fixed.brush
    size = dict(diameter=brush.section.diameter, width=brush.section.width,
                thickness=brush.section.thickness)
    n = brush.bristles
    stiffness, mass, fiber = brush_properties(brush.section.shape, brush.material, n, brush.length,
                                              **size)
    terms = design_terms(fixed, brush.length, brush.inclination, fixed.motor.speed, stiffness,
                         mass, fiber)
    robot = fixed.robot
    build = buildability_margins(robot.layout, n,
                                 bristle_outer_diameter(brush.section.shape, **size),
                                 brush.inclination, robot.body.length, robot.body.width,
                                 robot.track_width, fixed.cad, exact=True)
    margins = np.array([*terms["margins"].values(), *build.values()], dtype=float)
    return float(terms["velocity"]), margins


def slsqp_design(spec, starts):
    """Best SLSQP solution of max t s.t. m_i exp(-t) >= 1, v = v_target, over ``starts``."""
    target = spec.target.velocity
    n = starts.shape[1]
    best = None
    for u0 in starts:
        t0 = float(np.log(max(numpy_terms(spec, u0)[1].min(), 1e-6)))
        constraints = [
            {"type": "ineq", "fun": lambda z: numpy_terms(spec, z[:n])[1] * np.exp(-z[n]) - 1},
            {"type": "eq", "fun": lambda z: numpy_terms(spec, z[:n])[0] / target - 1},
        ]
        out = minimize(lambda z: -z[n], np.append(u0, t0), method="SLSQP",
                       bounds=[(0, 1)] * n + [(-12, 12)], constraints=constraints,
                       options={"maxiter": 200, "ftol": 1e-10})
        if out.success and (best is None or out.fun < best.fun):
            best = out
    return best


def timed(function, *args):
    start = time.perf_counter()
    value = function(*args)
    return time.perf_counter() - start, value


def main() -> None:
    spec = load_spec(SPEC)
    starts = starting_points(len(spec.free_variables()), DEFAULT_STARTS)
    builds = [timed(DesignProblem, spec)[0] for _ in range(REPEATS)]
    problem = DesignProblem(spec)
    casadi_runs = [timed(optimize_spec, spec, DEFAULT_STARTS, None, True, problem)
                   for _ in range(REPEATS)]
    slsqp_runs = [timed(slsqp_design, spec, starts) for _ in range(REPEATS)]
    casadi_solve = statistics.median(t for t, _ in casadi_runs)
    slsqp_solve = statistics.median(t for t, _ in slsqp_runs)
    casadi_margin = casadi_runs[0][1].min_margin
    slsqp_margin = float(np.exp(-slsqp_runs[0][1].fun)) if slsqp_runs[0][1] else float("nan")
    build = statistics.median(builds)

    start = time.perf_counter()
    for velocity in SWEEP:
        optimize_spec(spec.with_values({"target.velocity": float(velocity)}),
                      explain_infeasible=False, problem=problem)
    casadi_rate = len(SWEEP) / (time.perf_counter() - start)
    start = time.perf_counter()
    for velocity in SWEEP:
        slsqp_design(spec.with_values({"target.velocity": float(velocity)}), starts)
    slsqp_rate = len(SWEEP) / (time.perf_counter() - start)

    print(f"spec: {SPEC.name}, {DEFAULT_STARTS} starts, median of {REPEATS}")
    print(f"smallest margin found: casadi/ipopt {casadi_margin:.6f}, scipy slsqp "
          f"{slsqp_margin:.6f}")
    print(f"build solver (casadi):      {build * 1e3:8.2f} ms  = "
          f"{build / slsqp_solve:.3f} x one SLSQP design solve (SLSQP needs no build)")
    print(f"one design solve:  casadi {casadi_solve * 1e3:8.2f} ms, slsqp "
          f"{slsqp_solve * 1e3:8.2f} ms, ratio slsqp/casadi {slsqp_solve / casadi_solve:.2f}")
    print(f"sweep throughput:  casadi {casadi_rate:8.2f} designs/s, slsqp {slsqp_rate:8.2f} "
          f"designs/s, ratio casadi/slsqp {casadi_rate / slsqp_rate:.2f}")


if __name__ == "__main__":
    main()
