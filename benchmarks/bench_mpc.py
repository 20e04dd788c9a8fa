"""Per-step solve time of the holonomic MPC: OSQP direct vs cvxpy vs CasADi/IPOPT.

A closed-loop run of the paper's fully-actuated robot (horizon 20) on a circle
it can reach (70 % of its regime-I-valid speed).  The OSQP controller drives
the plant; at every step the same QP (same state, reference and last input)
is also solved by the cvxpy twin (parameters, compiled once; OSQP and
Clarabel back ends) and by CasADi's IPOPT (function built once, warm-started).
Prints medians, p95, the ratios, the largest disagreement with OSQP, and
where the OSQP step's time goes (OSQP's own solve+update time vs wall time).

Run: /work/venv/bin/python benchmarks/bench_mpc.py [--steps 400]
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

import casadi
import numpy as np

from brushdesign.control.mpc_holonomic import condition_reference, holonomic_setup
from brushdesign.control.plant import HolonomicPlant
from brushdesign.control.qp_cvxpy import HolonomicQP
from brushdesign.control.simulate import tracking_design
from brushdesign.control.trajectories import make_trajectory
from brushdesign.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]


def casadi_qp(config):
    """The same QP as an IPOPT problem; returns a function of the scaled inputs."""
    N, w = config.horizon, config.weights
    x = casadi.SX.sym("x", N, 2)
    u = casadi.SX.sym("u", N, 2)
    x0, last = casadi.SX.sym("x0", 1, 2), casadi.SX.sym("last", 1, 2)
    ref, vel = casadi.SX.sym("ref", N, 2), casadi.SX.sym("vel", N, 2)
    previous_x = casadi.vertcat(x0, x[:-1, :])
    previous_u = casadi.vertcat(last, u[:-1, :])
    change = u - previous_u
    cost = 0.5 * (w.tracking * casadi.sumsqr(x - ref) + w.input * casadi.sumsqr(u - vel)
                  + w.change * casadi.sumsqr(change))
    from brushdesign.control.mpc_holonomic import inscribed_polygon
    G_s, g_s = inscribed_polygon(config.polygon_sides, 1.0)
    G_r, g_r = inscribed_polygon(config.polygon_sides, config.change_max)
    dynamics = casadi.vec(x - previous_x - u)
    speed = casadi.vec(casadi.mtimes(u, casadi.DM(G_s.T)))
    rate = casadi.vec(casadi.mtimes(change, casadi.DM(G_r.T)))
    z = casadi.vertcat(casadi.vec(x), casadi.vec(u))
    p = casadi.vertcat(casadi.vec(x0), casadi.vec(last), casadi.vec(ref), casadi.vec(vel))
    g = casadi.vertcat(dynamics, speed, rate)
    solver = casadi.nlpsol("mpc", "ipopt", {"x": z, "p": p, "f": cost, "g": g},
                           {"ipopt.print_level": 0, "print_time": False, "ipopt.sb": "yes"})
    lbg = np.concatenate([np.zeros(2 * N), np.full(2 * config.polygon_sides * N, -np.inf)])
    ubg = np.concatenate([np.zeros(2 * N), np.repeat(g_s, N), np.repeat(g_r, N)])
    return solver, lbg, ubg


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400)
    args = parser.parse_args()
    design = tracking_design(load_spec(ROOT / "specs/paper-fully-actuated.yaml"))
    setup = holonomic_setup(design)
    c = setup.config
    assert c.horizon == 20
    vmax, dt, N = c.speed_max, c.step, c.horizon
    trajectory = make_trajectory("circle", 0.7 * vmax, size=vmax * 8.0)
    mpc = setup.mpc()
    twins = {"cvxpy+OSQP": HolonomicQP(c, solver="OSQP", solver_options={
                 "eps_abs": 1e-5, "eps_rel": 1e-5, "polish": False}),
             "cvxpy+Clarabel": HolonomicQP(c, solver="CLARABEL")}
    ipopt, lbg, ubg = casadi_qp(c)
    plant = HolonomicPlant(setup.geometry, setup.speed_map, design.spec.motor.time_constant)
    times = {name: [] for name in ("OSQP", *twins, "CasADi+IPOPT")}
    inner, disagreement = [], {name: 0.0 for name in times}
    direction, z_warm = 0.0, np.zeros(4 * N)
    for k in range(args.steps):
        t = k * dt
        ref = trajectory.position(t + dt * np.arange(1, N + 1))
        vel = trajectory.velocity(t + dt * np.arange(N))
        last = mpc.last_input * vmax
        result = mpc.step(plant.position, ref, vel)
        times["OSQP"].append(result.wall_time)
        inner.append(result.solver_time)
        for name, twin in twins.items():
            start = time.perf_counter()
            u0 = twin.solve(plant.position, ref, vel, last)
            times[name].append(time.perf_counter() - start)
            disagreement[name] = max(disagreement[name],
                                     float(np.max(np.abs(u0 - result.input))) / vmax)
        start = time.perf_counter()
        x0 = plant.position / c.length_scale
        ref_s, vel_s = condition_reference(x0, ref / c.length_scale, vel / vmax, N)
        p = np.concatenate([x0, last / vmax, ref_s.ravel(order="F"), vel_s.ravel(order="F")])
        solution = ipopt(x0=z_warm, p=p, lbg=lbg, ubg=ubg)
        times["CasADi+IPOPT"].append(time.perf_counter() - start)
        z_warm = np.asarray(solution["x"]).ravel()
        u_ipopt = z_warm[2 * N:].reshape(2, N).T[0] * vmax
        disagreement["CasADi+IPOPT"] = max(disagreement["CasADi+IPOPT"],
                                           float(np.max(np.abs(u_ipopt - result.input))) / vmax)
        omega, _, cranks, direction, _ = setup.actuation.command(result.input, plant.heading,
                                                                 direction)
        plant.step(omega, cranks, dt)
    own = np.array(times["OSQP"])
    print(f"holonomic MPC, horizon {N}, {args.steps} closed-loop steps "
          f"(paper robot, circle at {0.7 * vmax:.3g} m/s)")
    print(f"{'solver':16s} {'median us':>10s} {'p95 us':>10s} {'ratio':>8s} {'max |du|/v':>11s}")
    for name, values in times.items():
        values = np.array(values)
        print(f"{name:16s} {np.median(values) * 1e6:10.1f} {np.percentile(values, 95) * 1e6:10.1f}"
              f" {np.median(values) / np.median(own):8.1f} {disagreement[name]:11.2e}")
    print(f"OSQP p95 / median: {np.percentile(own, 95) / np.median(own):.2f} (goal < 3)")
    print(f"ratio cvxpy+OSQP / OSQP: {np.median(times['cvxpy+OSQP']) / np.median(own):.1f} "
          f"(goal >= 10); IPOPT / OSQP: "
          f"{np.median(times['CasADi+IPOPT']) / np.median(own):.1f} (goal >= 40)")
    share = np.median(np.array(inner)) / np.median(own)
    print(f"time in OSQP's solve+update: median {np.median(inner) * 1e6:.1f} us "
          f"({share:.0%} of the step); the rest is Python (vectors, update call, result)")


if __name__ == "__main__":
    main()
