"""Per-step solve time of the MPCs: OSQP direct vs cvxpy vs CasADi/IPOPT, interleaved.

Holonomic: a closed-loop run of the paper's fully-actuated robot (horizon 20)
on a circle it can reach (70 % of its regime-I-valid speed).  The OSQP
controller drives the plant; at every step the same QP (same state, reference
and last input) is solved by every baseline in the same loop iteration, in an
order rotated from step to step, so that machine load and cache state fall on
all of them alike:

* cvxpy with ``Parameter`` objects (DPP, compiled once), warm-started, on OSQP
  with the controller's own OSQP settings, and on Clarabel;
* CasADi's IPOPT, the function built once: with IPOPT's default options, and
  told what a QP allows (constant Hessian and Jacobians) and warm-started
  from the previous primal and dual solution.

Differential drive: the LTV MPC of the toothbrush robot (its matrix is
re-linearized each step) against its cvxpy twin on OSQP, the same way.

For each solver: wall-clock median and p95, thread CPU time median and p95
(CPU time leaves out the time the scheduler gave other processes), the ratio
of medians to OSQP, and the largest disagreement with OSQP.  For OSQP: where
the step's time goes (OSQP's own ``update_time + solve_time`` against the
wall time), its iterations, garbage collections during its steps, and the
steps in which the thread was preempted.

Run: /work/venv/bin/python benchmarks/bench_mpc.py [--steps 400]
"""

from __future__ import annotations

import argparse
import gc
import os
import resource
import time
from pathlib import Path

import casadi
import numpy as np

from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.control.mpc_diffdrive import DiffDriveMPC, DiffDriveMPCConfig, unicycle_reference
from brushdesign.control.mpc_holonomic import (
    condition_reference,
    holonomic_setup,
    inscribed_polygon,
    polygon_rows,
)
from brushdesign.control.plant import DiffDrivePlant, HolonomicPlant
from brushdesign.control.qp_cvxpy import DiffDriveQP, HolonomicQP
from brushdesign.control.simulate import tracking_design
from brushdesign.control.trajectories import make_trajectory
from brushdesign.spec import load_spec

ROOT = Path(__file__).resolve().parents[1]
#: IPOPT told that the problem is a QP, and warm-started (primal, multipliers, small mu).
IPOPT_QP_WARM = {"ipopt.hessian_constant": "yes", "ipopt.jac_c_constant": "yes",
                 "ipopt.jac_d_constant": "yes", "ipopt.warm_start_init_point": "yes",
                 "ipopt.mu_init": 1e-4, "ipopt.warm_start_bound_push": 1e-6,
                 "ipopt.warm_start_mult_bound_push": 1e-6}


class IpoptQP:
    """The holonomic QP as a CasADi/IPOPT problem, built once (same scaled units).

    ``options`` go to ``nlpsol``; with ``warm`` the previous primal and dual
    solution start the next solve.  The polygons are range rows, as in OSQP.
    """

    def __init__(self, config, options: dict | None = None, warm: bool = False) -> None:
        self.config, self.warm = config, warm
        N, w = config.horizon, config.weights
        x, u = casadi.SX.sym("x", N, 2), casadi.SX.sym("u", N, 2)
        x0, last = casadi.SX.sym("x0", 1, 2), casadi.SX.sym("last", 1, 2)
        ref, vel = casadi.SX.sym("ref", N, 2), casadi.SX.sym("vel", N, 2)
        change = u - casadi.vertcat(last, u[:-1, :])
        cost = 0.5 * (w.tracking * casadi.sumsqr(x - ref) + w.input * casadi.sumsqr(u - vel)
                      + w.change * casadi.sumsqr(change))
        G_s, lo_s, hi_s = polygon_rows(*inscribed_polygon(config.polygon_sides, 1.0))
        G_r, lo_r, hi_r = polygon_rows(*inscribed_polygon(config.polygon_sides,
                                                          config.change_max))
        g = casadi.vertcat(casadi.vec(x - casadi.vertcat(x0, x[:-1, :]) - u),
                           casadi.vec(casadi.mtimes(u, casadi.DM(G_s.T))),
                           casadi.vec(casadi.mtimes(change, casadi.DM(G_r.T))))
        z = casadi.vertcat(casadi.vec(x), casadi.vec(u))
        p = casadi.vertcat(casadi.vec(x0), casadi.vec(last), casadi.vec(ref), casadi.vec(vel))
        self.solver = casadi.nlpsol("mpc", "ipopt", {"x": z, "p": p, "f": cost, "g": g},
                                    {"ipopt.print_level": 0, "print_time": False,
                                     "ipopt.sb": "yes", **(options or {})})
        self.lbg = np.concatenate([np.zeros(2 * N), np.repeat(lo_s, N), np.repeat(lo_r, N)])
        self.ubg = np.concatenate([np.zeros(2 * N), np.repeat(hi_s, N), np.repeat(hi_r, N)])
        self.start = {"x0": np.zeros(4 * N)}

    def solve(self, position, reference, reference_velocity, last_input) -> np.ndarray:
        """First input [m/s], same arguments as :meth:`HolonomicQP.solve`."""
        c, N = self.config, self.config.horizon
        x0 = np.asarray(position, dtype=float) / c.length_scale
        ref, vel = condition_reference(x0, np.asarray(reference) / c.length_scale,
                                       np.asarray(reference_velocity) / c.speed_max, N)
        p = np.concatenate([x0, np.asarray(last_input) / c.speed_max, ref.ravel(order="F"),
                            vel.ravel(order="F")])
        solution = self.solver(p=p, lbg=self.lbg, ubg=self.ubg, **self.start)
        z = np.asarray(solution["x"]).ravel()
        self.start = ({"x0": z, "lam_x0": solution["lam_x"], "lam_g0": solution["lam_g"]}
                      if self.warm else {"x0": z})
        return z[2 * N:].reshape(2, N).T[0] * c.speed_max


class Timer:
    """Wall and thread CPU time, preemption and GC of each call, by solver name."""

    def __init__(self, names) -> None:
        self.wall = {name: [] for name in names}
        self.cpu = {name: [] for name in names}
        self.preempted = {name: [] for name in names}
        self.collections = dict.fromkeys(names, 0)
        self._collecting = 0
        gc.callbacks.append(self._on_gc)

    def _on_gc(self, phase: str, info: dict) -> None:
        self._collecting += phase == "start"

    def close(self) -> None:
        gc.callbacks.remove(self._on_gc)

    def __call__(self, name: str, function, *args):
        collections = self._collecting
        switches = _involuntary_switches()
        cpu, wall = time.thread_time(), time.perf_counter()
        value = function(*args)
        wall, cpu = time.perf_counter() - wall, time.thread_time() - cpu
        self.wall[name].append(wall)
        self.cpu[name].append(cpu)
        self.preempted[name].append(_involuntary_switches() > switches)
        self.collections[name] += self._collecting - collections
        return value


def _involuntary_switches() -> int:
    who = getattr(resource, "RUSAGE_THREAD", resource.RUSAGE_SELF)
    return resource.getrusage(who).ru_nivcsw


def _rotated(names: list, k: int) -> list:
    k %= len(names)
    return names[k:] + names[:k]


def run_holonomic(steps: int) -> None:
    design = tracking_design(load_spec(ROOT / "specs/paper-fully-actuated.yaml"))
    setup = holonomic_setup(design)
    c = setup.config
    vmax, dt, N = c.speed_max, c.step, c.horizon
    trajectory = make_trajectory("circle", 0.7 * vmax, size=vmax * 8.0)
    mpc = setup.mpc()
    osqp_settings = {k: v for k, v in mpc.settings.items() if k != "verbose"}
    twins = {"cvxpy+OSQP": HolonomicQP(c, solver="OSQP", solver_options=osqp_settings),
             "cvxpy+Clarabel": HolonomicQP(c, solver="CLARABEL"),
             "IPOPT defaults": IpoptQP(c),
             "IPOPT QP+warm": IpoptQP(c, IPOPT_QP_WARM, warm=True)}
    plant = HolonomicPlant(setup.geometry, setup.speed_map, design.spec.motor.time_constant)
    names = ["OSQP", *twins]
    timer = Timer(names)
    solver_time, iterations, rho_updates = [], [], 0
    disagreement = dict.fromkeys(names, 0.0)
    direction = 0.0
    for k in range(steps):
        t = k * dt
        ref = trajectory.position(t + dt * np.arange(1, N + 1))
        vel = trajectory.velocity(t + dt * np.arange(N))
        last = mpc.last_input * vmax
        inputs = {}
        for name in _rotated(names, k):
            if name == "OSQP":
                result = timer(name, mpc.step, plant.position, ref, vel)
                inputs[name] = result.input
            else:
                inputs[name] = timer(name, twins[name].solve, plant.position, ref, vel, last)
        solver_time.append(result.solver_time)
        iterations.append(result.iterations)
        rho_updates += int(result.iterations > mpc.settings["adaptive_rho_interval"])
        for name, u0 in inputs.items():
            disagreement[name] = max(disagreement[name],
                                     float(np.max(np.abs(u0 - result.input))) / vmax)
        omega, _, cranks, direction, _ = setup.actuation.command(result.input, plant.heading,
                                                                 direction)
        plant.step(omega, cranks, dt)
    timer.close()
    print(f"holonomic MPC, horizon {N}, {steps} closed-loop steps (paper robot, circle at "
          f"{0.7 * vmax:.3g} m/s); solvers interleaved per step, order rotated")
    _table(timer, disagreement)
    osqp_wall = np.median(timer.wall["OSQP"])
    for name, goal in (("cvxpy+OSQP", 10.0), ("IPOPT defaults", 40.0),
                       ("IPOPT QP+warm", 40.0)):
        ratio = np.median(timer.wall[name]) / osqp_wall
        print(f"ratio {name} / OSQP: {ratio:.1f} (goal >= {goal:g}: "
              f"{'met' if ratio >= goal else 'not met'})")
    _steadiness(timer, "OSQP")
    _breakdown(timer, "OSQP", solver_time, iterations)
    print(f"  steps longer than the rho-update interval ({mpc.settings['adaptive_rho_interval']}"
          f" iterations, a refactorization): {rho_updates}; fallback steps: "
          f"{mpc.infeasible_steps}")


def run_diffdrive(steps: int) -> None:
    design = tracking_design(load_spec(ROOT / "specs/toothbrush-diffdrive.yaml"))
    spec, limits = design.spec, DiffDriveLimits.from_design(design)
    dt, N = spec.control.step, spec.control.horizon
    config = DiffDriveMPCConfig(N, dt, limits.side_speed_max, limits.track_width)
    trajectory = make_trajectory("circle", 0.35 * limits.side_speed_max,
                                 size=40.0 * limits.track_width)
    states, sides = unicycle_reference(trajectory, dt * np.arange(steps + N + 1),
                                       limits.track_width)
    mpc = DiffDriveMPC(config)
    osqp_settings = {k: v for k, v in mpc.settings.items() if k != "verbose"}
    twin = DiffDriveQP(config, solver="OSQP", solver_options=osqp_settings)
    plant = DiffDrivePlant(limits, states[:1])
    names = ["OSQP", "cvxpy+OSQP"]
    timer = Timer(names)
    solver_time, iterations = [], []
    disagreement = dict.fromkeys(names, 0.0)
    for k in range(steps):
        pose = plant.poses[0].copy()
        last = mpc.last_sides * config.side_speed_max
        window = (states[k:k + N + 1], sides[k:k + N + 1])
        inputs = {}
        for name in _rotated(names, k):
            if name == "OSQP":
                result = timer(name, mpc.step, pose, *window)
                inputs[name] = result.input
            else:
                inputs[name] = timer(name, twin.solve, pose, *window, last)
        solver_time.append(result.solver_time)
        iterations.append(result.iterations)
        for name, value in inputs.items():
            disagreement[name] = max(disagreement[name], float(
                np.max(np.abs(value - result.input))) / config.side_speed_max)
        omegas, _ = limits.motor_speeds(result.input)
        plant.step(omegas[None, :], dt)
    timer.close()
    print(f"\ndifferential-drive LTV MPC, horizon {N}, {steps} closed-loop steps (toothbrush "
          f"robot, circle at {0.35 * limits.side_speed_max:.3g} m/s); interleaved, rotated")
    _table(timer, disagreement)
    ratio = np.median(timer.wall["cvxpy+OSQP"]) / np.median(timer.wall["OSQP"])
    print(f"ratio cvxpy+OSQP / OSQP: {ratio:.1f}")
    _steadiness(timer, "OSQP")
    _breakdown(timer, "OSQP", solver_time, iterations)


def _table(timer: Timer, disagreement: dict) -> None:
    print(f"{'solver':16s} {'median us':>10s} {'p95 us':>9s} {'p95/med':>8s} "
          f"{'cpu med us':>11s} {'cpu p95 us':>11s} {'ratio':>7s} {'max |du|/v':>11s}")
    own = np.median(timer.wall["OSQP"])
    for name, wall in timer.wall.items():
        wall, cpu = np.array(wall), np.array(timer.cpu[name])
        median, p95 = np.median(wall), np.percentile(wall, 95)
        print(f"{name:16s} {median * 1e6:10.1f} {p95 * 1e6:9.1f} {p95 / median:8.2f} "
              f"{np.median(cpu) * 1e6:11.1f} {np.percentile(cpu, 95) * 1e6:11.1f} "
              f"{median / own:7.1f} {disagreement[name]:11.2e}")


def _steadiness(timer: Timer, name: str) -> None:
    wall, cpu = np.array(timer.wall[name]), np.array(timer.cpu[name])
    preempted = np.array(timer.preempted[name])
    wall_ratio = np.percentile(wall, 95) / np.median(wall)
    print(f"{name} p95 / median: wall {wall_ratio:.2f} (goal < 3: "
          f"{'met' if wall_ratio < 3 else 'not met'}), thread CPU "
          f"{np.percentile(cpu, 95) / np.median(cpu):.2f}")
    if np.any(~preempted):
        calm = wall[~preempted]
        print(f"  {int(preempted.sum())} of {len(wall)} steps were preempted (involuntary "
              f"context switch); the other steps: p95 / median "
              f"{np.percentile(calm, 95) / np.median(calm):.2f}")


def _breakdown(timer: Timer, name: str, solver_time: list, iterations: list) -> None:
    wall, inner = np.median(timer.wall[name]), np.median(solver_time)
    its = np.array(iterations)
    print(f"where {name}'s step goes (medians): {wall * 1e6:.1f} us wall = {inner * 1e6:.1f} us "
          f"in OSQP's update+solve ({inner / wall:.0%}) + {(wall - inner) * 1e6:.1f} us of Python "
          f"(vectors, calls, result); OSQP p95 {np.percentile(solver_time, 95) * 1e6:.1f} us")
    print(f"  iterations: median {np.median(its):.0f}, p95 {np.percentile(its, 95):.0f}, max "
          f"{its.max()}; garbage collections during these steps: {timer.collections[name]} "
          f"(all solvers: {sum(timer.collections.values())})")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--steps", type=int, default=400)
    parser.add_argument("--diffdrive-steps", type=int, default=None,
                        help="steps of the differential-drive run (default: --steps; 0 skips)")
    args = parser.parse_args()
    load = os.getloadavg()[0]
    run_holonomic(args.steps)
    diffdrive_steps = args.steps if args.diffdrive_steps is None else args.diffdrive_steps
    if diffdrive_steps > 0:
        run_diffdrive(diffdrive_steps)
    print(f"\nload average (1 min) {load:.2f} at the start, {os.getloadavg()[0]:.2f} at the end, "
          f"on {os.cpu_count()} cores")


if __name__ == "__main__":
    main()
