"""Closed-loop tracking experiments: a controller, the physics plant, a reference.

:func:`tracking_design` turns a spec or design into the :class:`Design` the
controllers use: the motor speed is a control input, so a range left for it
is allowed (the range gives the motor's limits); for the holonomic layout the
brush inclination is a control input too (the Stewart platform sets it).
Every other design variable must be fixed.
"""

from __future__ import annotations

import hashlib
import math
import time
from dataclasses import dataclass, field

import numpy as np

from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.control.mpc_diffdrive import DiffDriveMPC, DiffDriveMPCConfig, unicycle_reference
from brushdesign.control.mpc_holonomic import holonomic_setup
from brushdesign.control.plant import DiffDrivePlant, HolonomicPlant
from brushdesign.control.point_tracking import PointAheadTracker
from brushdesign.control.trajectories import Trajectory
from brushdesign.errors import SpecError
from brushdesign.spec.model import Design, Range, Spec

CONTROLLERS = ("mpc", "point")


def tracking_design(spec: Spec) -> Design:
    """The design a tracking experiment runs (see the module docstring).

    Raises
    ------
    SpecError
        For the single layout (one brush set cannot steer), or a design
        variable other than the control inputs still given as a range.
    """
    if spec.robot.layout == "single":
        raise SpecError("is 'single': one brush set cannot steer, so there is nothing to "
                        "track with; use a differential or holonomic layout",
                        path="robot.layout", file=spec.source or None)
    fixed: dict[str, float] = {}
    if isinstance(spec.motor.speed, Range):
        fixed["motor.speed"] = spec.motor.speed.max
    if spec.robot.layout == "holonomic":
        if spec.robot.stewart is None:
            raise SpecError("a holonomic robot needs its Stewart platform dimensions",
                            path="robot.stewart", file=spec.source or None)
        if isinstance(spec.brush.inclination, Range):
            fixed["brush.inclination"] = spec.brush.inclination.max
    return Design.from_spec(spec.with_values(fixed) if fixed else spec)


@dataclass
class ControllerRun:
    """One closed-loop run (SI).

    ``solve_times`` are wall-clock times per step (not deterministic: they are
    printed, saved only on request); everything else is reproducible.

    Attributes
    ----------
    t : ndarray, shape (n,) [s]
    positions : ndarray, shape (n, 2) [m]
    errors : ndarray, shape (n,) [m]           distance to the reference
    motor_speeds : ndarray, shape (n,) [rad/s]
    solve_times : ndarray, shape (n - 1,) [s]  wall-clock time of each controller step
    solver_times : ndarray, shape (n - 1,) [s] OSQP's own solve time (zeros without a QP)
    iterations : ndarray of int, shape (n - 1,), or None
        OSQP (ADMM) iterations of each step; None for a controller that solves
        no QP (the point tracking law).
    """

    name: str
    description: str
    t: np.ndarray
    positions: np.ndarray
    errors: np.ndarray
    motor_speeds: np.ndarray
    solve_times: np.ndarray
    solver_times: np.ndarray
    iterations: np.ndarray | None
    infeasible_steps: int = 0
    saturated_steps: int = 0
    outside_validity_substeps: int = 0
    extra: dict = field(default_factory=dict)

    def metrics(self) -> dict:
        """Deterministic figures of merit."""
        return {
            "rms_error_m": float(np.sqrt(np.mean(self.errors**2))),
            "max_error_m": float(np.max(self.errors)),
            "final_error_m": float(self.errors[-1]),
            "steps": int(len(self.solve_times)),
            "infeasible_steps": int(self.infeasible_steps),
            "saturated_steps": int(self.saturated_steps),
            "outside_validity_substeps": int(self.outside_validity_substeps),
            **self.extra,
        }

    def timing(self) -> dict:
        """Wall-clock statistics of the per-step solve [s]."""
        out = {"solve_time_median_s": float(np.median(self.solve_times)),
               "solve_time_p95_s": float(np.percentile(self.solve_times, 95))}
        if np.any(self.solver_times > 0):
            out["solver_time_median_s"] = float(np.median(self.solver_times))
        return out


@dataclass
class TrackingResult:
    """A tracking experiment: the reference and each controller's run."""

    def __repr__(self) -> str:
        from brushdesign.notebook import short_repr

        return short_repr(self)

    def _repr_html_(self) -> str:
        from brushdesign.notebook import html_table

        return html_table(self)

    def summary(self) -> str:
        """The main numbers in display units, one per line."""
        from brushdesign.notebook import summary_text

        return summary_text(self)

    name: str
    layout: str
    speed: float
    step: float
    trajectory: Trajectory
    reference: np.ndarray
    runs: dict[str, ControllerRun]
    limits: dict


def noise_generator(spec: Spec, controller: str) -> np.random.Generator:
    """A random generator seeded from the spec text and the controller name."""
    digest = hashlib.sha256(f"{spec.name}\n{spec.text}\n{controller}".encode()).digest()
    return np.random.default_rng(int.from_bytes(digest[:8], "little"))


def simulate_tracking(design: Design, trajectory: Trajectory,
                      controllers=CONTROLLERS) -> TrackingResult:
    """Run each controller in closed loop on the physics plant.

    Parameters
    ----------
    design : Design           from :func:`tracking_design`
    trajectory : Trajectory
    controllers : sequence of {"mpc", "point"}
    """
    spec = design.spec
    dt = spec.control.step
    steps = max(int(math.ceil(trajectory.duration / dt - 1e-9)), 1)
    times = dt * np.arange(steps + 1)
    reference = trajectory.position(times)
    runner = _run_holonomic if spec.robot.layout == "holonomic" else _run_diffdrive
    runs, limits = {}, {}
    for name in controllers:
        runs[name], limits = runner(design, trajectory, name, times)
    speed = trajectory.mean_speed()
    return TrackingResult(spec.name, spec.robot.layout, speed, dt, trajectory, reference, runs,
                          limits)


def _noisy(position, sigma: float, rng: np.random.Generator) -> np.ndarray:
    return np.asarray(position, dtype=float) + (rng.normal(0.0, sigma, 2) if sigma > 0 else 0.0)


def _run_holonomic(design: Design, trajectory: Trajectory, name: str, times):
    spec = design.spec
    setup = holonomic_setup(design)
    dt, N, sigma = spec.control.step, spec.control.horizon, spec.control.position_noise
    rng = noise_generator(spec, name)
    plant = HolonomicPlant(setup.geometry, setup.speed_map, spec.motor.time_constant,
                           position=trajectory.position(0.0))
    n = len(times)
    positions, motor = np.zeros((n, 2)), np.zeros(n)
    wall, solver_time, iterations = np.zeros(n - 1), np.zeros(n - 1), np.zeros(n - 1, int)
    saturated, direction = 0, 0.0
    mpc = setup.mpc() if name == "mpc" else None
    for k, t in enumerate(times):
        positions[k], motor[k] = plant.position, plant.omega
        if k == n - 1:
            break
        measured = _noisy(plant.position, sigma, rng)
        start = time.perf_counter()
        if mpc is not None:
            result = mpc.step(measured, trajectory.position(t + dt * np.arange(1, N + 1)),
                              trajectory.velocity(t + dt * np.arange(N)))
            omega, _, cranks, direction, _ = setup.actuation.command(result.input,
                                                                     plant.heading, direction)
            solver_time[k], iterations[k] = result.solver_time, result.iterations
            wall[k] = result.wall_time
        else:
            omega, _, cranks, limited = setup.point.command(measured, plant.heading,
                                                            trajectory.position(t))
            saturated += int(limited)
            wall[k] = time.perf_counter() - start
        plant.step(omega, cranks, dt)
    errors = np.linalg.norm(positions - trajectory.position(times), axis=1)
    run = ControllerRun(name, setup.describe(name), times, positions, errors, motor, wall,
                        solver_time, iterations if mpc else None,
                        infeasible_steps=mpc.infeasible_steps if mpc else 0,
                        saturated_steps=mpc.saturated_steps if mpc else saturated,
                        outside_validity_substeps=plant.invalid_substeps)
    return run, setup.limits_json(trajectory)


def _run_diffdrive(design: Design, trajectory: Trajectory, name: str, times):
    spec = design.spec
    limits = DiffDriveLimits.from_design(design)
    dt, N, sigma = spec.control.step, spec.control.horizon, spec.control.position_noise
    rng = noise_generator(spec, name)
    horizon_times = dt * np.arange(len(times) + N)
    ref_states, ref_sides = unicycle_reference(trajectory, horizon_times, limits.track_width)
    plant = DiffDrivePlant(limits, ref_states[:1])
    config = DiffDriveMPCConfig(N, dt, limits.side_speed_max, limits.track_width)
    mpc = DiffDriveMPC(config) if name == "mpc" else None
    ell = 0.5 * limits.track_width
    point = PointAheadTracker(limits, ell, gain=1.0 / (0.25 * N * dt))
    n = len(times)
    positions, motor = np.zeros((n, 2)), np.zeros(n)
    wall, solver_time, iterations = np.zeros(n - 1), np.zeros(n - 1), np.zeros(n - 1, int)
    saturated = 0
    for k in range(n):
        pose = plant.poses[0]
        positions[k], motor[k] = pose[:2], float(np.max(plant.omegas[0]))
        if k == n - 1:
            break
        measured = np.concatenate([_noisy(pose[:2], sigma, rng), pose[2:]])
        start = time.perf_counter()
        if mpc is not None:
            result = mpc.step(measured, ref_states[k:k + N + 1], ref_sides[k:k + N + 1])
            sides = result.input
            solver_time[k], iterations[k] = result.solver_time, result.iterations
            wall[k] = result.wall_time
        else:
            psi, sides_ref = ref_states[k, 2], ref_sides[k]
            v, w = 0.5 * (sides_ref[0] + sides_ref[1]), (sides_ref[1] - sides_ref[0]) / (
                limits.track_width)
            goal = ref_states[k, :2] + ell * np.array([math.cos(psi), math.sin(psi)])
            goal_velocity = v * np.array([math.cos(psi), math.sin(psi)]) + ell * w * np.array(
                [-math.sin(psi), math.cos(psi)])
            sides, clipped = point.command(measured, goal, goal_velocity)
            saturated += int(clipped)
            wall[k] = time.perf_counter() - start
        omegas, _ = limits.motor_speeds(sides)
        plant.step(omegas[None, :], dt)
    errors = np.linalg.norm(positions - trajectory.position(times), axis=1)
    description = ("LTV MPC about the reference (OSQP)" if mpc else
                   f"point {ell:.3g} m ahead of the axle (near-identity diffeomorphism)")
    run = ControllerRun(name, description, times, positions, errors, motor, wall, solver_time,
                        iterations if mpc else None,
                        infeasible_steps=mpc.infeasible_steps if mpc else 0,
                        saturated_steps=mpc.saturated_steps if mpc else saturated,
                        outside_validity_substeps=plant.invalid_substeps)
    sides_needed = ref_sides[: n]
    info = {
        "side_speed_max_m_s": limits.side_speed_max,
        "limit": limits.speed_map.binding[0],
        "inclination_rad": limits.inclination,
        "reference_side_speed_max_m_s": float(np.max(sides_needed)),
        "reference_side_speed_min_m_s": float(np.min(sides_needed)),
        "reference_exceeds_reachable": bool(np.max(sides_needed) > limits.side_speed_max
                                            or np.min(sides_needed) < 0.0),
    }
    return run, info
