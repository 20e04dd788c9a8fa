"""cvxpy twins of the two MPC quadratic programs, written from the formulas.

They are built once with ``cvxpy.Parameter`` objects (DPP, compiled on the
first solve) and serve as an independent check of the OSQP formulations (the
tests compare the solutions) and as the baseline of ``benchmarks/bench_mpc.py``.
Same scaled units as :mod:`~brushdesign.control.mpc_holonomic` and
:mod:`~brushdesign.control.mpc_diffdrive`.
"""

from __future__ import annotations

import math

import cvxpy as cp
import numpy as np

from brushdesign.control.angles import wrap_angle
from brushdesign.control.mpc_diffdrive import DiffDriveMPCConfig
from brushdesign.control.mpc_holonomic import (
    HolonomicMPCConfig,
    condition_reference,
    inscribed_polygon,
)


class HolonomicQP:
    """The holonomic MPC QP in cvxpy; :meth:`solve` takes SI inputs, returns ``u_0`` [m/s]."""

    def __init__(
        self,
        config: HolonomicMPCConfig,
        solver: str = "CLARABEL",
        solver_options: dict | None = None,
    ) -> None:
        self.config = config
        self.solver, self.solver_options = solver, dict(solver_options or {})
        N, w = config.horizon, config.weights
        self.x0 = cp.Parameter(2)
        self.reference = cp.Parameter((N, 2))
        self.reference_velocity = cp.Parameter((N, 2))
        self.last_input = cp.Parameter(2)
        self.x = cp.Variable((N, 2))
        self.u = cp.Variable((N, 2))
        G_s, g_s = inscribed_polygon(config.polygon_sides, 1.0)
        G_r, g_r = inscribed_polygon(config.polygon_sides, config.change_max)
        previous_x = cp.vstack([cp.reshape(self.x0, (1, 2), order="C"), self.x[:-1]])
        previous_u = cp.vstack([cp.reshape(self.last_input, (1, 2), order="C"), self.u[:-1]])
        change = self.u - previous_u
        cost = (
            w.tracking * cp.sum_squares(self.x - self.reference)
            + w.input * cp.sum_squares(self.u - self.reference_velocity)
            + w.change * cp.sum_squares(change)
        )
        constraints = [
            self.x == previous_x + self.u,
            self.u @ G_s.T <= np.tile(g_s, (N, 1)),
            change @ G_r.T <= np.tile(g_r, (N, 1)),
        ]
        self.problem = cp.Problem(cp.Minimize(0.5 * cost), constraints)

    def solve(self, position, reference, reference_velocity, last_input) -> np.ndarray:
        """First input [m/s] for SI ``position (2,)``, ``reference (N, 2)``, velocities."""
        c = self.config
        x0 = np.asarray(position, dtype=float) / c.length_scale
        conditioned, velocity = condition_reference(
            x0,
            np.asarray(reference, dtype=float) / c.length_scale,
            np.asarray(reference_velocity, dtype=float) / c.speed_max,
            c.horizon,
        )
        self.x0.value = x0
        self.reference.value = conditioned
        self.reference_velocity.value = velocity
        self.last_input.value = np.asarray(last_input, dtype=float) / c.speed_max
        self.problem.solve(solver=self.solver, **self.solver_options)
        return np.asarray(self.u.value[0]) * c.speed_max


class DiffDriveQP:
    """The LTV differential-drive MPC QP in cvxpy; :meth:`solve` returns the sides [m/s]."""

    def __init__(
        self,
        config: DiffDriveMPCConfig,
        solver: str = "CLARABEL",
        solver_options: dict | None = None,
    ) -> None:
        self.config, self.solver = config, solver
        self.solver_options = dict(solver_options or {})
        N, w = config.horizon, config.weights
        self.start = cp.Parameter(3)  # A_0 e_0 (scaled), so the problem stays DPP
        self.sin_term = cp.Parameter(N)  # v_r sin(psi_r), scaled
        self.cos_term = cp.Parameter(N)  # v_r cos(psi_r), scaled
        self.half_cos = cp.Parameter(N)
        self.half_sin = cp.Parameter(N)
        self.residual = cp.Parameter((N, 3))
        self.side_reference = cp.Parameter((N, 2))
        self.last_sides = cp.Parameter(2)
        self.side_upper = cp.Parameter((N, 2))  # 1, or the estimated gains (offset-free)
        self.e = cp.Variable((N, 3))
        self.ds = cp.Variable((N, 2))
        kappa = config.turn_scale
        constraints = []
        for k in range(N):
            total = self.ds[k, 0] + self.ds[k, 1]
            if k == 0:
                free = [self.start[0], self.start[1], self.start[2]]
            else:
                e = self.e[k - 1]
                free = [e[0] - self.sin_term[k] * e[2], e[1] + self.cos_term[k] * e[2], e[2]]
            constraints += [
                self.e[k, 0] == free[0] + self.half_cos[k] * total + self.residual[k, 0],
                self.e[k, 1] == free[1] + self.half_sin[k] * total + self.residual[k, 1],
                self.e[k, 2]
                == free[2] + kappa * (self.ds[k, 1] - self.ds[k, 0]) + self.residual[k, 2],
            ]
        sides = self.ds + self.side_reference
        constraints += [sides >= 0.0, sides <= self.side_upper]
        previous_sides = cp.vstack([cp.reshape(self.last_sides, (1, 2), order="C"), sides[:-1]])
        heading = config.heading_weight * (config.track_width / config.length_scale) ** 2
        cost = (
            w.tracking * cp.sum_squares(self.e[:, :2])
            + heading * cp.sum_squares(self.e[:, 2])
            + w.input * cp.sum_squares(self.ds)
            + w.change * cp.sum_squares(sides - previous_sides)
        )
        self.problem = cp.Problem(cp.Minimize(0.5 * cost), constraints)

    def solve(
        self,
        pose,
        reference_states,
        reference_sides,
        last_sides,
        gains=(1.0, 1.0),
        disturbance=(0.0, 0.0),
    ) -> np.ndarray:
        """Side speeds [m/s] for SI inputs, as :meth:`DiffDriveMPC.step`.

        ``gains`` and ``disturbance`` [m/s] as
        :meth:`~brushdesign.control.offset_free.OffsetFreeDiffDriveMPC.step_estimated`
        (then the result is the actual side speeds, before dividing by the gains).
        """
        c, N = self.config, self.config.horizon
        L, smax = c.length_scale, c.side_speed_max
        ref = np.asarray(reference_states, dtype=float)
        sides_ref = np.asarray(reference_sides, dtype=float) / smax
        speed = 0.5 * (sides_ref[:, 0] + sides_ref[:, 1])
        psi = ref[:, 2]
        self.sin_term.value = speed[:N] * np.sin(psi[:N])
        self.cos_term.value = speed[:N] * np.cos(psi[:N])
        self.half_cos.value = 0.5 * np.cos(psi[:N])
        self.half_sin.value = 0.5 * np.sin(psi[:N])
        turn = (sides_ref[:N, 1] - sides_ref[:N, 0]) * c.turn_scale
        predicted = np.column_stack(
            [
                ref[:N, 0] / L + speed[:N] * np.cos(psi[:N]),
                ref[:N, 1] / L + speed[:N] * np.sin(psi[:N]),
                psi[:N] + turn,
            ]
        )
        residual = predicted - np.column_stack([ref[1 : N + 1, :2] / L, ref[1 : N + 1, 2]])
        residual[:, :2] += np.asarray(disturbance, dtype=float) * (c.step / L)
        self.residual.value = residual
        self.side_upper.value = np.tile(np.asarray(gains, dtype=float), (N, 1))
        heading_error = wrap_angle(pose[2] - ref[0, 2])
        e0 = np.array([(pose[0] - ref[0, 0]) / L, (pose[1] - ref[0, 1]) / L, heading_error])
        self.start.value = e0 + np.array(
            [-speed[0] * math.sin(psi[0]) * e0[2], speed[0] * math.cos(psi[0]) * e0[2], 0.0]
        )
        self.side_reference.value = sides_ref[:N]
        self.last_sides.value = np.asarray(last_sides, dtype=float) / smax
        self.problem.solve(solver=self.solver, **self.solver_options)
        return (np.asarray(self.ds.value[0]) + sides_ref[0]) * smax
