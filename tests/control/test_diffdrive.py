"""Differential-drive kinematics and the forward-only projection."""

from __future__ import annotations

import math

import numpy as np

from brushdesign.control.diffdrive import (
    DiffDriveLimits,
    point_ahead_jacobian,
    project_sides,
    unicycle_rates,
)
from brushdesign.control.plant import motor_lag, unicycle_arc


def test_project_sides_matches_brute_force():
    """Reference: a 401 x 401 grid search of the box for min |J s - target|."""
    rng = np.random.default_rng(5)
    jacobians = point_ahead_jacobian(rng.uniform(-3, 3, 6), 0.02, 0.04)
    targets = rng.normal(size=(6, 2)) * 0.05
    sides, _ = project_sides(jacobians, targets, 0.04)
    grid = np.linspace(0.0, 0.04, 401)
    S = np.stack(np.meshgrid(grid, grid, indexing="ij"), -1).reshape(-1, 2)
    for J, target, found in zip(jacobians, targets, sides, strict=True):
        costs = np.sum((S @ J.T - target) ** 2, 1)
        found_cost = np.sum((J @ found - target) ** 2)
        assert found_cost <= costs.min() + 1e-12
        assert np.all(found >= 0) and np.all(found <= 0.04)


def test_point_ahead_jacobian_is_the_derivative():
    """Reference: a finite difference of the point ahead along the unicycle motion."""
    pose, sides = np.array([[0.1, -0.2, 0.7]]), np.array([[0.01, 0.03]])
    ell, W, h = 0.02, 0.04, 1e-7
    moved = unicycle_arc(pose, sides, W, h)

    def point(p):
        return p[0, :2] + ell * np.array([math.cos(p[0, 2]), math.sin(p[0, 2])])

    fd = (point(moved) - point(pose)) / h
    assert np.allclose(point_ahead_jacobian(0.7, ell, W) @ sides[0], fd, rtol=1e-5)


def test_unicycle_arc_matches_fine_integration():
    """Reference: 20000 explicit Euler steps of eq:unicycle."""
    pose, sides, W = np.array([[0.0, 0.0, 0.3]]), np.array([[0.02, 0.05]]), 0.04
    fine = pose.copy()
    for _ in range(20000):
        fine = fine + 1e-4 * unicycle_rates(fine[:, 2], sides, W)
    assert np.allclose(unicycle_arc(pose, sides, W, 2.0), fine, atol=2e-5)


def test_motor_lag_is_the_exact_first_order_response():
    """Reference: the closed form omega(t) = c + (omega0 - c) exp(-t / tau)."""
    omega = 0.0
    for _ in range(10):
        omega = motor_lag(omega, 100.0, 0.005, 0.04)
    assert math.isclose(omega, 100.0 * (1.0 - math.exp(-0.05 / 0.04)), rel_tol=1e-12)


def test_limits_of_the_design(diffdrive_design):
    """Reference: the speed curve at omega_max equals the side limit; W from the spec."""
    limits = DiffDriveLimits.from_design(diffdrive_design)
    assert limits.track_width == diffdrive_design.track_width
    omega, _ = limits.motor_speeds(np.array([limits.side_speed_max, 0.0]))
    assert np.allclose(limits.side_speeds(omega), [limits.side_speed_max, 0.0], rtol=1e-8)
