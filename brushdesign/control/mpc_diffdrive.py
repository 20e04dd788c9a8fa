"""Linear time-varying MPC for the forward-only differential drive, on OSQP.

State ``x = (X, Y, psi)`` of the axle centre, input the side speeds
``s = (v_L, v_R)`` with hard bounds ``0 <= s <= s_max``.  The unicycle
(``eq:unicycle``, Euler step ``dt``) is linearized about the reference
``(x^r_k, s^r_k)`` at every step of the horizon (Kuehne et al. 2004):

``e_{k+1} = A_k e_k + B_k (s_k - s^r_k) + d_k``, ``e = x - x^r``,
``d_k = x^r_k + dt f(x^r_k, s^r_k) - x^r_{k+1}`` (zero for a consistent reference).

Cost ``sum |e_k|_Q^2 + |s_k - s^r_k|_R^2 + |s_k - s_{k-1}|_S^2``.  Scaled units:
speeds in ``s_max``, positions in ``s_max dt``.  The sparsity of the QP is fixed,
so each step updates the matrix values (``Ax``) and the vectors and re-solves,
warm-started.  A step OSQP does not solve falls back to the previous plan
shifted (or the reference sides clipped to the box) and is counted.
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np
import osqp
from scipy import sparse

from brushdesign.control.mpc_holonomic import MPCWeights, StepResult
from brushdesign.control.trajectories import Trajectory
from brushdesign.physics.brush_sets import sides_from_unicycle


@dataclass(frozen=True)
class DiffDriveMPCConfig:
    """Settings of the differential-drive MPC.

    Attributes
    ----------
    horizon : int, step : float [s]
    side_speed_max : float [m/s]
    track_width : float [m]
    heading_weight : float    ``Q`` on heading error [per rad^2], relative to position
    weights : MPCWeights
    """

    horizon: int
    step: float
    side_speed_max: float
    track_width: float
    heading_weight: float = 0.1
    weights: MPCWeights = field(default_factory=MPCWeights)

    @property
    def length_scale(self) -> float:
        """``s_max dt`` [m]."""
        return self.side_speed_max * self.step

    @property
    def turn_scale(self) -> float:
        """``kappa = s_max dt / W``: heading change per scaled side-speed difference."""
        return self.side_speed_max * self.step / self.track_width


def unicycle_reference(trajectory: Trajectory, times, track_width: float):
    """Reference poses (n, 3) and side speeds (n, 2) [m, rad, m/s] at ``times``.

    Heading from the direction of the path's velocity (held where it stops),
    turn rate by differentiating the unwrapped heading.
    """
    times = np.asarray(times, dtype=float)
    xy = trajectory.position(times)
    dt = float(times[1] - times[0]) if len(times) > 1 else 1.0
    velocity = np.gradient(xy, dt, axis=0)
    speed = np.linalg.norm(velocity, axis=1)
    heading = np.arctan2(velocity[:, 1], velocity[:, 0])
    moving = speed > 1e-9
    if np.any(moving):
        index = np.maximum.accumulate(np.where(moving, np.arange(len(times)), 0))
        first = int(np.argmax(moving))
        index[:first] = first
        heading = np.unwrap(heading[index])
    else:
        heading = np.zeros(len(times))
    turn = np.gradient(heading, dt)
    left, right = sides_from_unicycle(speed, turn, track_width)
    return np.column_stack([xy, heading]), np.column_stack([left, right])


class DiffDriveMPC:
    """The LTV MPC (see the module docstring)."""

    DEFAULT_SETTINGS = {"eps_abs": 1e-5, "eps_rel": 1e-5, "max_iter": 4000, "polishing": False,
                        "verbose": False, "warm_starting": True,
                        "adaptive_rho_interval": 25}

    def __init__(self, config: DiffDriveMPCConfig, settings: dict | None = None) -> None:
        self.config = config
        self.settings = {**self.DEFAULT_SETTINGS, **(settings or {})}
        N = config.horizon
        self.n_state, self.n_input = 3 * N, 2 * N
        self._coo_rows, self._coo_cols = _constraint_pattern(N)
        probe = np.arange(1, len(self._coo_rows) + 1, dtype=float)
        shape = (3 * N + 2 * N, 5 * N)
        marked = sparse.csc_matrix((probe, (self._coo_rows, self._coo_cols)), shape=shape)
        self._order = marked.data.astype(int) - 1  # CSC position -> COO entry
        self._pattern = marked
        self.P = self._hessian()
        difference = sparse.identity(N) - sparse.eye(N, k=-1)
        self._difference = sparse.kron(difference, sparse.identity(2), format="csr")
        self._difference_t = self._difference.T.tocsr()
        self.solver: osqp.OSQP | None = None
        self.last_sides = np.zeros(2)
        self.plan: np.ndarray | None = None
        self.infeasible_steps = 0
        self.saturated_steps = 0

    def _hessian(self) -> sparse.csc_matrix:
        c, w, N = self.config, self.config.weights, self.config.horizon
        state_weight = np.tile([w.tracking, w.tracking, c.heading_weight * (
            c.track_width / c.length_scale) ** 2], N)
        difference = sparse.identity(N) - sparse.eye(N, k=-1)
        P_u = sparse.kron(w.input * sparse.identity(N) + w.change * (difference.T @ difference),
                          sparse.identity(2))
        return sparse.block_diag([sparse.diags(state_weight), P_u], format="csc")

    def matrices(self, reference_states, reference_sides):
        """Values of the constraint matrix in CSC order, scaled.

        ``reference_states`` (N+1, 3) and ``reference_sides`` (N+1, 2) in SI; the
        order follows :func:`_constraint_pattern`.
        """
        c, N = self.config, self.config.horizon
        psi = reference_states[:N, 2]
        speed = 0.5 * (reference_sides[:N, 0] + reference_sides[:N, 1]) / c.side_speed_max
        cos_half, sin_half = 0.5 * np.cos(psi), 0.5 * np.sin(psi)
        ones = np.ones(N)
        input_block = np.stack([-cos_half, -cos_half, -sin_half, -sin_half,
                                c.turn_scale * ones, -c.turn_scale * ones], 1)
        coupling = np.stack([-ones, -ones, -ones, speed * np.sin(psi), -speed * np.cos(psi)], 1)
        first = np.concatenate([np.ones(3), input_block[0]])
        rest = np.concatenate([coupling[1:], np.ones((N - 1, 3)), input_block[1:]], 1)
        values = np.concatenate([first, rest.ravel(), np.ones(2 * N)])
        return values[self._order]

    def step(self, pose, reference_states, reference_sides) -> StepResult:
        """One MPC step; returns the side speeds to apply [m/s].

        Parameters
        ----------
        pose : (3,)  [m, m, rad]
        reference_states : (N+1, 3), reference_sides : (N+1, 2)   at ``t + k dt``
        """
        start = time.perf_counter()
        c, N, w = self.config, self.config.horizon, self.config.weights
        L, smax = c.length_scale, c.side_speed_max
        ref = np.array(reference_states, dtype=float)
        sides_ref = np.asarray(reference_sides, dtype=float) / smax
        Ax = self.matrices(ref, np.asarray(reference_sides, dtype=float))
        residual = _reference_residual(ref, sides_ref, c)
        error0 = np.array([(pose[0] - ref[0, 0]) / L, (pose[1] - ref[0, 1]) / L,
                           _wrap(pose[2] - ref[0, 2])])
        A0 = _state_jacobian(ref[0, 2], 0.5 * (sides_ref[0, 0] + sides_ref[0, 1]))
        equality = residual.copy()
        equality[:3] += A0 @ error0
        s_ref = sides_ref[:N].ravel()
        lower = np.concatenate([equality, -s_ref])
        upper = np.concatenate([equality, 1.0 - s_ref])
        b = np.zeros(2 * N)
        b[:2] = self.last_sides
        q_u = w.change * (self._difference_t @ (self._difference @ s_ref - b))
        q = np.concatenate([np.zeros(3 * N), q_u])
        if self.solver is None:
            A = sparse.csc_matrix((Ax, self._pattern.indices, self._pattern.indptr),
                                  shape=self._pattern.shape)
            self.solver = osqp.OSQP()
            self.solver.setup(self.P, q, A, lower, upper, **self.settings)
        else:
            self.solver.update(q=q, l=lower, u=upper, Ax=Ax)
            if self.plan is not None:
                self.solver.warm_start(x=self.plan)
        result = self.solver.solve(raise_error=False)
        solved = result.info.status_val in (1, 2) and result.x is not None and bool(
            np.all(np.isfinite(result.x)))
        if solved:
            z = np.asarray(result.x, dtype=float)
            sides = np.clip(z[3 * N:3 * N + 2] + s_ref[:2], 0.0, 1.0)
            self.plan = _shift_plan(z, N)
        else:
            self.infeasible_steps += 1
            sides = np.clip(s_ref[:2], 0.0, 1.0)
        saturated = bool(np.any(sides <= 1e-4) or np.any(sides >= 1.0 - 1e-4))
        self.saturated_steps += int(saturated)
        self.last_sides = sides
        return StepResult(sides * smax, str(result.info.status), bool(solved),
                          int(result.info.iter),
                          float(result.info.solve_time + result.info.update_time),
                          time.perf_counter() - start, saturated)


def _constraint_pattern(N: int) -> tuple[np.ndarray, np.ndarray]:
    """Rows and columns of the constraint matrix, in the order :meth:`matrices` fills.

    Variables ``[e_1..e_N (3 each), ds_0..ds_{N-1} (2 each)]``; rows: dynamics
    (3 per step), then the side-speed box (identity on the inputs).
    """
    rows, cols = [], []
    for k in range(N):
        r, e_now, e_prev, u = 3 * k, 3 * k, 3 * (k - 1), 3 * N + 2 * k
        if k > 0:
            rows += [r, r + 1, r + 2, r, r + 1]
            cols += [e_prev, e_prev + 1, e_prev + 2, e_prev + 2, e_prev + 2]
        rows += [r, r + 1, r + 2]
        cols += [e_now, e_now + 1, e_now + 2]
        rows += [r, r, r + 1, r + 1, r + 2, r + 2]
        cols += [u, u + 1, u, u + 1, u, u + 1]
    rows += list(range(3 * N, 5 * N))
    cols += list(range(3 * N, 5 * N))
    return np.asarray(rows), np.asarray(cols)


def _state_jacobian(psi: float, speed: float) -> np.ndarray:
    """``A_k`` in scaled units (speed in units of ``s_max``)."""
    return np.array([[1.0, 0.0, -speed * math.sin(psi)], [0.0, 1.0, speed * math.cos(psi)],
                     [0.0, 0.0, 1.0]])


def _reference_residual(ref: np.ndarray, sides_ref: np.ndarray, c: DiffDriveMPCConfig):
    """``d_k`` for k = 0..N-1 (scaled), stacked."""
    N, L = c.horizon, c.length_scale
    speed = 0.5 * (sides_ref[:N, 0] + sides_ref[:N, 1])
    turn = (sides_ref[:N, 1] - sides_ref[:N, 0]) * c.turn_scale
    predicted = np.column_stack([ref[:N, 0] / L + speed * np.cos(ref[:N, 2]),
                                 ref[:N, 1] / L + speed * np.sin(ref[:N, 2]),
                                 ref[:N, 2] + turn])
    actual = np.column_stack([ref[1:, 0] / L, ref[1:, 1] / L, ref[1:, 2]])
    return (predicted - actual).ravel()


def _shift_plan(z: np.ndarray, N: int) -> np.ndarray:
    e, u = z[:3 * N].reshape(N, 3), z[3 * N:].reshape(N, 2)
    return np.concatenate([np.vstack([e[1:], e[-1:]]).ravel(), np.vstack([u[1:], u[-1:]]).ravel()])


def _wrap(angle: float) -> float:
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
