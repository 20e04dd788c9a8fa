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

from brushdesign.control.angles import wrap_angle
from brushdesign.control.mpc_holonomic import MPCWeights
from brushdesign.control.osqp_direct import SOLVED_STATUS, DirectOSQP, StepResult
from brushdesign.control.osqp_settings import osqp_settings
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
    """The LTV MPC (see the module docstring).

    Every index map is fixed in the constructor.  A step evaluates the
    reference's headings once into a small basis (``cos psi``, ``sin psi``,
    ``v sin psi``, ``v cos psi``, 1); the values of ``A`` are that basis taken
    at a fixed index map times fixed coefficients, and ``q``, ``l``, ``u`` are
    written in place into preallocated arrays; then one update (vectors and
    matrix values) and a warm-started solve.
    """

    #: ``loop`` of :data:`~brushdesign.control.osqp_settings.OSQP_SETTINGS` (about 8
    #: iterations a step; each step refactorizes for its new matrix anyway).
    DEFAULT_SETTINGS = osqp_settings("loop")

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
        kinds, steps, coefficients = _value_map(N, config.turn_scale)
        self._value_index = (kinds * N + steps)[self._order]
        self._value_coefficient = coefficients[self._order]
        difference = sparse.identity(N) - sparse.eye(N, k=-1)
        change = sparse.kron(difference.T @ difference, sparse.identity(2)).toarray()
        self._change_hessian = config.weights.change * change  # S D^T D, dense (2N, 2N)
        self.solver: osqp.OSQP | None = None
        self._osqp: DirectOSQP | None = None
        self.last_sides = np.zeros(2)
        self.plan: np.ndarray | None = None
        self.infeasible_steps = 0
        self.saturated_steps = 0
        self._prepare()

    def _prepare(self) -> None:
        """Preallocated buffers and views of the hot path."""
        N, n = self.config.horizon, 5 * self.config.horizon
        self._basis = np.ones((5, N))  # cos, sin, v sin, v cos, 1 (the last row stays 1)
        self._speed = np.empty(N)
        self._matrix_values = np.empty(len(self._value_index))
        self._data = np.zeros(3 * n)
        self._q, self._lower, self._upper = (
            self._data[:n],
            self._data[n : 2 * n],
            self._data[2 * n :],
        )
        self._q_input = self._q[3 * N :]
        self._equality = self._lower[: 3 * N].reshape(N, 3)
        self._lower_box = self._lower[3 * N :].reshape(N, 2)
        self._upper_box = self._upper[3 * N :]
        self._side_reference = np.empty((N, 2))
        self._plan = np.zeros(n)
        self._shift_index = np.concatenate(
            [
                np.arange(3, 3 * N),
                np.arange(3 * N - 3, 3 * N),
                np.arange(3 * N + 2, n),
                [n - 2, n - 1],
            ]
        )
        c = self.config
        self._column_scale = np.array([1.0 / c.length_scale, 1.0 / c.length_scale, 1.0])

    def _hessian(self) -> sparse.csc_matrix:
        c, w, N = self.config, self.config.weights, self.config.horizon
        state_weight = np.tile(
            [w.tracking, w.tracking, c.heading_weight * (c.track_width / c.length_scale) ** 2], N
        )
        difference = sparse.identity(N) - sparse.eye(N, k=-1)
        P_u = sparse.kron(
            w.input * sparse.identity(N) + w.change * (difference.T @ difference),
            sparse.identity(2),
        )
        return sparse.block_diag([sparse.diags(state_weight), P_u], format="csc")

    def _fill_basis(self, reference_states: np.ndarray, reference_sides: np.ndarray) -> None:
        """The basis rows from the headings and speeds (SI) of the first N reference steps."""
        N, basis, speed = self.config.horizon, self._basis, self._speed
        psi = reference_states[:N, 2]
        np.add(reference_sides[:N, 0], reference_sides[:N, 1], out=speed)
        speed *= 0.5 / self.config.side_speed_max
        np.cos(psi, out=basis[0])
        np.sin(psi, out=basis[1])
        np.multiply(speed, basis[1], out=basis[2])
        np.multiply(speed, basis[0], out=basis[3])

    def _fill_matrix(self) -> np.ndarray:
        values = np.take(self._basis, self._value_index, out=self._matrix_values)
        values *= self._value_coefficient
        return values

    def matrices(self, reference_states, reference_sides):
        """Values of the constraint matrix in CSC order, scaled.

        ``reference_states`` (N+1, 3) and ``reference_sides`` (N+1, 2) in SI; the
        order follows :func:`_constraint_pattern`.
        """
        self._fill_basis(
            np.asarray(reference_states, dtype=float), np.asarray(reference_sides, dtype=float)
        )
        return self._fill_matrix().copy()

    def step(self, pose, reference_states, reference_sides) -> StepResult:
        """One MPC step; returns the side speeds to apply [m/s].

        Parameters
        ----------
        pose : (3,)  [m, m, rad]
        reference_states : (N+1, 3), reference_sides : (N+1, 2)   at ``t + k dt``
        """
        start = time.perf_counter()
        c, N = self.config, self.config.horizon
        ref = np.asarray(reference_states, dtype=float)
        sides = np.asarray(reference_sides, dtype=float)
        self._fill_basis(ref, sides)
        matrix_values = self._fill_matrix()
        self._fill_vectors(np.asarray(pose, dtype=float), ref, sides)
        if self.solver is None:
            self._setup(matrix_values)
        else:
            self._osqp.update(self._q, self._lower, self._upper, matrix_values)
            if self.plan is not None:
                self._osqp.warm_start(self.plan)
        info, z = self._osqp.solve()
        solved = info.status_val in SOLVED_STATUS and z is not None and math.isfinite(z.sum())
        left, right = self._side_reference[0].tolist()
        if solved:
            delta_left, delta_right = z[3 * N : 3 * N + 2].tolist()
            left, right = left + delta_left, right + delta_right
            np.take(z, self._shift_index, out=self._plan)
            self.plan = self._plan
        else:
            self.infeasible_steps += 1
        left, right = min(max(left, 0.0), 1.0), min(max(right, 0.0), 1.0)
        saturated = min(left, right) <= 1e-4 or max(left, right) >= 1.0 - 1e-4
        self.saturated_steps += saturated
        self.last_sides = np.array([left, right])
        wall = time.perf_counter() - start
        return StepResult(
            self.last_sides * c.side_speed_max,
            info.status,
            solved,
            info.iter,
            info.solve_time + info.update_time,
            wall,
            saturated,
        )

    def _fill_vectors(self, pose: np.ndarray, ref: np.ndarray, sides: np.ndarray) -> None:
        """``q``, ``l``, ``u`` in place (scaled); the basis is already filled."""
        c, N, w = self.config, self.config.horizon, self.config.weights
        equality, side_reference = self._equality, self._side_reference
        # d_k = x^r_k + f(x^r_k, s^r_k) - x^r_{k+1}, scaled (see _reference_residual)
        np.subtract(ref[:N], ref[1 : N + 1], out=equality)
        equality *= self._column_scale
        equality[:, 0] += self._basis[3]
        equality[:, 1] += self._basis[2]
        np.multiply(sides[:N], 1.0 / c.side_speed_max, out=side_reference)
        equality[:, 2] += c.turn_scale * (side_reference[:, 1] - side_reference[:, 0])
        # the first row also carries A_0 e_0
        error_x, error_y, error_psi = (pose - ref[0]).tolist()
        error_psi = wrap_angle(error_psi)
        v_sin, v_cos = float(self._basis[2, 0]), float(self._basis[3, 0])
        first = equality[0]
        first += (
            error_x / c.length_scale - v_sin * error_psi,
            error_y / c.length_scale + v_cos * error_psi,
            error_psi,
        )
        self._upper[: 3 * N] = self._lower[: 3 * N]
        np.negative(side_reference, out=self._lower_box)
        np.subtract(1.0, side_reference.ravel(), out=self._upper_box)
        np.dot(self._change_hessian, side_reference.ravel(), out=self._q_input)
        self._q_input[:2] -= w.change * self.last_sides

    def _setup(self, matrix_values: np.ndarray) -> None:
        A = sparse.csc_matrix(
            (matrix_values.copy(), self._pattern.indices, self._pattern.indptr),
            shape=self._pattern.shape,
        )
        self.solver = osqp.OSQP()
        self.solver.setup(
            self.P, self._q.copy(), A, self._lower.copy(), self._upper.copy(), **self.settings
        )
        self._osqp = DirectOSQP(self.solver)


def _value_map(N: int, turn_scale: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Each entry of ``A`` (COO order of :func:`_constraint_pattern`) as coefficient x basis.

    Returns the basis row (0 ``cos psi_k``, 1 ``sin psi_k``, 2 ``v_k sin psi_k``,
    3 ``v_k cos psi_k``, 4 one), the step ``k`` and the coefficient of every entry.
    """
    kinds, steps, coefficients = [], [], []

    def add(k: int, entries) -> None:
        for kind, coefficient in entries:
            kinds.append(kind)
            steps.append(k)
            coefficients.append(coefficient)

    for k in range(N):
        if k > 0:  # -A_k on e_{k-1}
            add(k, [(4, -1.0), (4, -1.0), (4, -1.0), (2, 1.0), (3, -1.0)])
        add(k, [(4, 1.0)] * 3)  # e_k
        add(
            k, [(0, -0.5), (0, -0.5), (1, -0.5), (1, -0.5), (4, turn_scale), (4, -turn_scale)]
        )  # -B_k
    for k in range(N):
        add(k, [(4, 1.0), (4, 1.0)])  # the side-speed box
    return np.asarray(kinds), np.asarray(steps), np.asarray(coefficients)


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


def _reference_residual(ref: np.ndarray, sides_ref: np.ndarray, c: DiffDriveMPCConfig):
    """``d_k`` for k = 0..N-1 (scaled), stacked: the plain statement of what the step fills."""
    N, L = c.horizon, c.length_scale
    speed = 0.5 * (sides_ref[:N, 0] + sides_ref[:N, 1])
    turn = (sides_ref[:N, 1] - sides_ref[:N, 0]) * c.turn_scale
    predicted = np.column_stack(
        [
            ref[:N, 0] / L + speed * np.cos(ref[:N, 2]),
            ref[:N, 1] / L + speed * np.sin(ref[:N, 2]),
            ref[:N, 2] + turn,
        ]
    )
    actual = np.column_stack([ref[1:, 0] / L, ref[1:, 1] / L, ref[1:, 2]])
    return (predicted - actual).ravel()
