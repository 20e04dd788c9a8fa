"""The OSQP MPCs against their cvxpy twins (Clarabel) and against discrete LQR."""

from __future__ import annotations

import numpy as np
from scipy.linalg import solve_discrete_are

from brushdesign.control.mpc_diffdrive import DiffDriveMPC, DiffDriveMPCConfig, unicycle_reference
from brushdesign.control.mpc_holonomic import (
    HolonomicMPC,
    HolonomicMPCConfig,
    MPCWeights,
    unconstrained_gain,
)
from brushdesign.control.qp_cvxpy import DiffDriveQP, HolonomicQP
from brushdesign.control.trajectories import make_trajectory

TIGHT = {"eps_abs": 1e-9, "eps_rel": 1e-9, "polishing": True, "max_iter": 50000}


def test_holonomic_osqp_matches_cvxpy():
    """Reference: the same QP written in cvxpy and solved by Clarabel, random states."""
    config = HolonomicMPCConfig(horizon=12, step=0.05, speed_max=0.02, change_max=0.4)
    mpc, twin = HolonomicMPC(config, TIGHT), HolonomicQP(config)
    rng = np.random.default_rng(7)
    active = 0
    for _ in range(8):
        position = rng.normal(size=2) * 0.004
        reference = rng.normal(size=(12, 2)) * 0.02
        velocity = rng.normal(size=(12, 2)) * 0.03
        last = rng.uniform(-0.01, 0.01, 2)
        mpc.reset(last)
        ours = mpc.step(position, reference, velocity)
        theirs = twin.solve(position, reference, velocity, last)
        assert ours.solved
        assert np.allclose(ours.input, theirs, atol=1e-6 * config.speed_max)
        change = mpc.qp["G_change"] @ (ours.input - last) / config.speed_max
        active += int(ours.saturated or np.max(change - mpc.qp["g_change"]) > -1e-6)
    assert active > 0  # the constraints were exercised


def test_diffdrive_osqp_matches_cvxpy():
    """Reference: the LTV QP in cvxpy (Clarabel) on random poses near a circle."""
    config = DiffDriveMPCConfig(horizon=10, step=0.05, side_speed_max=0.05, track_width=0.04)
    mpc, twin = DiffDriveMPC(config, TIGHT), DiffDriveQP(config)
    trajectory = make_trajectory("circle", 0.03, size=0.2)
    states, sides = unicycle_reference(trajectory, np.arange(0, 20, 0.05), 0.04)
    rng = np.random.default_rng(3)
    bounded = 0
    for _ in range(8):
        k = int(rng.integers(0, 300))
        pose = states[k] + rng.normal(size=3) * [0.01, 0.01, 0.3]
        last = rng.uniform(0.0, 0.05, 2)
        mpc.last_sides = last / config.side_speed_max
        ours = mpc.step(pose, states[k:k + 11], sides[k:k + 11])
        theirs = twin.solve(pose, states[k:k + 11], sides[k:k + 11], last)
        assert np.allclose(ours.input, theirs, atol=1e-6 * config.side_speed_max)
        bounded += int(ours.saturated)
    assert bounded > 0


def test_long_horizon_gain_approaches_lqr():
    """Reference: scipy's discrete Riccati solver with the cross term of the input change."""
    weights = MPCWeights(tracking=1.0, input=0.3, change=2.0)
    config = HolonomicMPCConfig(horizon=200, step=0.05, speed_max=1.0, change_max=1.0,
                                weights=weights)
    I, Z = np.eye(2), np.zeros((2, 2))
    A = np.block([[I, Z], [Z, Z]])
    B = np.vstack([I, I])
    Q = np.block([[weights.tracking * I, Z], [Z, weights.change * I]])
    R = (weights.tracking + weights.input + weights.change) * I
    N = np.vstack([weights.tracking * I, -weights.change * I])
    X = solve_discrete_are(A, B, Q, R, s=N)
    lqr = np.linalg.solve(R + B.T @ X @ B, B.T @ X @ A + N.T)
    assert np.allclose(unconstrained_gain(config), lqr, atol=1e-8)
    short = unconstrained_gain(HolonomicMPCConfig(2, 0.05, 1.0, 1.0, weights=weights))
    assert not np.allclose(short, lqr, atol=1e-3)


def test_unsolved_step_falls_back_and_is_counted():
    """Reference: the defined fallback (previous plan shifted) with OSQP cut at 1 iteration."""
    config = HolonomicMPCConfig(horizon=10, step=0.05, speed_max=0.02, change_max=0.4)
    mpc = HolonomicMPC(config, {"max_iter": 1})
    reference = np.tile([0.01, 0.0], (10, 1))
    result = mpc.step([0.0, 0.0], reference, np.zeros((10, 2)))
    assert not result.solved and mpc.infeasible_steps == 1
    assert np.all(np.isfinite(result.input))
    assert np.linalg.norm(result.input) <= config.speed_max * (1 + 1e-12)
