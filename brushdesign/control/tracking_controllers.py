"""The built-in tracking controllers, as :class:`~brushdesign.control.registry.TrackingController`.

Each class serves both steerable layouts: the plain MPC on the model
(``mpc``), the MPC with an extended Kalman filter of the gain error and a
disturbance (``offset-free``, :mod:`brushdesign.control.offset_free`) and the
paper's point tracking law (``point``, :mod:`brushdesign.control.point_tracking`).
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from brushdesign.control.mpc_diffdrive import DiffDriveMPC
from brushdesign.control.offset_free import (
    DiffDriveEstimator,
    HolonomicEstimator,
    OffsetFreeDiffDriveMPC,
    OffsetFreeHolonomicMPC,
)
from brushdesign.control.point_tracking import PointAheadTracker
from brushdesign.control.registry import Command, LoopContext


class _MPCBase:
    """Shared by the two MPCs: counters, the holonomic actuation and the horizon's reference."""

    solves_qp = True
    mpc: Any
    estimator: Any

    def __init__(self, context: LoopContext) -> None:
        self.context = context
        self._direction = 0.0

    @property
    def infeasible_steps(self) -> int:
        return self.mpc.infeasible_steps

    @property
    def saturated_steps(self) -> int:
        return self.mpc.saturated_steps

    def _horizon(self, k: int, t: float):
        c = self.context
        if c.layout == "holonomic":
            dt, N = c.step, c.horizon
            return (
                c.trajectory.position(t + dt * np.arange(1, N + 1)),
                c.trajectory.velocity(t + dt * np.arange(N)),
            )
        N = c.horizon
        return c.reference_states[k : k + N + 1], c.reference_sides[k : k + N + 1]

    def _command(self, result, heading: float, wall_time: float | None) -> Command:
        c = self.context
        if c.layout == "holonomic":
            omega, _, cranks, self._direction, _ = c.setup.actuation.command(
                result.input, heading, self._direction
            )
            return Command(
                omega=omega,
                cranks=cranks,
                solver_time=result.solver_time,
                iterations=result.iterations,
                wall_time=wall_time,
            )
        return Command(
            sides=result.input,
            solver_time=result.solver_time,
            iterations=result.iterations,
            wall_time=wall_time,
        )


class ModelMPCController(_MPCBase):
    """The MPC on the controllers' model (OSQP), no estimation."""

    def __init__(self, context: LoopContext) -> None:
        super().__init__(context)
        if context.layout == "holonomic":
            self.mpc = context.setup.mpc()
            self.description = context.setup.describe("mpc")
        else:
            self.mpc = DiffDriveMPC(context.config)
            self.description = "LTV MPC about the reference (OSQP)"

    def command(self, k: int, t: float, measured: np.ndarray, heading: float) -> Command:
        c, mpc = self.context, self.mpc
        first, second = self._horizon(k, t)
        if c.recorder is not None:
            if c.layout == "holonomic":
                c.recorder.append(
                    (measured.copy(), first, second, mpc.last_input * c.setup.config.speed_max)
                )
            else:
                c.recorder.append(
                    (
                        measured.copy(),
                        first.copy(),
                        second.copy(),
                        mpc.last_sides * c.limits.side_speed_max,
                    )
                )
        result = mpc.step(measured, first, second)
        return self._command(result, heading, result.wall_time)


class OffsetFreeController(_MPCBase):
    """The MPC planning with an extended Kalman filter's gain and disturbance estimates."""

    def __init__(self, context: LoopContext) -> None:
        super().__init__(context)
        c, settings = context, context.plant
        spec = c.design.spec
        if c.layout == "holonomic":
            self.mpc = OffsetFreeHolonomicMPC(c.setup.config)
            self.estimator = HolonomicEstimator(
                c.step,
                spec.motor.time_constant,
                settings.latency_steps,
                c.setup.config.speed_max,
                settings.pose_noise,
                settings.speed_noise,
            )
            self.description = c.setup.describe("offset-free")
        else:
            limits = c.limits
            self.mpc = OffsetFreeDiffDriveMPC(c.config)
            self.estimator = DiffDriveEstimator(
                c.step,
                limits.time_constant,
                settings.latency_steps,
                limits.track_width,
                limits.side_speed_max,
                settings.pose_noise,
                c.heading_noise,
                settings.speed_noise,
            )
            self.description = "LTV MPC with an EKF of the side gains and disturbance (OSQP)"

    def command(self, k: int, t: float, measured: np.ndarray, heading: float) -> Command:
        first, second = self._horizon(k, t)
        state = self.estimator.update(measured)
        if self.context.layout == "holonomic":
            result = self.mpc.step_estimated(state[:2], first, second, state[2], state[3:5])
        else:
            result = self.mpc.step_estimated(state[:3], first, second, state[3:5], state[5:7])
        self.estimator.applied(result.input)
        return self._command(result, heading, None)


class PointController:
    """The paper's point tracking law (no QP)."""

    solves_qp = False
    infeasible_steps = 0

    def __init__(self, context: LoopContext) -> None:
        self.context = context
        self.saturated_steps = 0
        if context.layout == "holonomic":
            self.description = context.setup.describe("point")
        else:
            limits, N = context.limits, context.horizon
            self.ell = 0.5 * limits.track_width
            self.point = PointAheadTracker(limits, self.ell, gain=1.0 / (0.25 * N * context.step))
            self.description = (
                f"point {self.ell:.3g} m ahead of the axle (near-identity diffeomorphism)"
            )

    def command(self, k: int, t: float, measured: np.ndarray, heading: float) -> Command:
        c = self.context
        if c.layout == "holonomic":
            omega, _, cranks, limited = c.setup.point.command(
                measured, heading, c.trajectory.position(t)
            )
            self.saturated_steps += int(limited)
            return Command(omega=omega, cranks=cranks, saturated=bool(limited))
        ell, width = self.ell, c.limits.track_width
        psi, sides_ref = c.reference_states[k, 2], c.reference_sides[k]
        v, w = 0.5 * (sides_ref[0] + sides_ref[1]), (sides_ref[1] - sides_ref[0]) / width
        goal = c.reference_states[k, :2] + ell * np.array([math.cos(psi), math.sin(psi)])
        goal_velocity = v * np.array([math.cos(psi), math.sin(psi)]) + ell * w * np.array(
            [-math.sin(psi), math.cos(psi)]
        )
        sides, clipped = self.point.command(measured, goal, goal_velocity)
        self.saturated_steps += int(clipped)
        return Command(sides=sides, saturated=bool(clipped))
