"""Offset-free MPC on a perturbed plant, against the plain MPC and the paper's point tracker."""

from __future__ import annotations

import math

import numpy as np
import pytest

from brushdesign.control.offset_free import DiffDriveEstimator
from brushdesign.control.plant import unicycle_arc
from brushdesign.control.plant_perturbed import PlantSettings
from brushdesign.control.simulate import reachable_speed, simulate_tracking, tracking_design
from brushdesign.control.trajectories import resolve_trajectory
from brushdesign.spec.loader import parse_spec


def design(text: str):
    return tracking_design(parse_spec(text, source="<test>"))


@pytest.mark.slow
def test_offset_free_removes_the_steady_error_of_a_side_mismatch(diffdrive_text):
    """Reference: the perturbed plant (15 % slower right set, 1 mm pose noise, one period of
    latency, speed noise, stick-slip steps), never the controllers' own model; the paper's
    point tracker and the plain MPC run on the same plant with the same noise."""
    d = design(diffdrive_text)
    probe = resolve_trajectory("circle", d.spec.target.velocity, 0.25)
    reach, _ = reachable_speed(d, probe)
    speed = min(d.spec.target.velocity, 0.9 * reach)  # the design's target, inside its reach
    trajectory = resolve_trajectory("circle", speed, 0.25)
    plant = PlantSettings(side_gain_error=0.15, pose_noise=1e-3)
    result = simulate_tracking(d, trajectory, ("mpc", "offset-free", "point"), plant)
    metrics = {name: run.metrics() for name, run in result.runs.items()}
    offset_free, point, plain = metrics["offset-free"], metrics["point"], metrics["mpc"]
    assert offset_free["rms_error_m"] <= 0.7 * point["rms_error_m"], metrics
    assert offset_free["steady_state_error_m"] < 1e-3, metrics
    # the plain MPC plans with the wrong gains: a steady error the estimate removes
    assert plain["steady_state_error_m"] > offset_free["steady_state_error_m"], metrics
    assert result.plant["kind"] == "perturbed" and result.plant["side_gain_error"] == 0.15
    assert result.plant["step_quantization_m"] > 0.0


def test_estimator_finds_a_constant_gain_error():
    """Reference: a brute-force simulation of exact unicycle arcs with known side gains
    (0.85 on the right), measured one period late with noise; the filter must recover the
    gain ratio it was never told."""
    rng = np.random.default_rng(3)
    dt, W, smax, sigma = 0.05, 0.04, 0.1, 5e-4
    estimator = DiffDriveEstimator(dt, 0.0, 1, W, smax, sigma, sigma / (0.5 * W), 0.0)
    pose, measured = np.zeros((1, 3)), []
    gains = np.array([1.0, 0.85])
    for k in range(600):
        measured.append(pose[0] + rng.normal(0.0, [sigma, sigma, sigma / (0.5 * W)]))
        seen = measured[max(k - 1, 0)]
        estimator.update(seen)
        command = np.array([0.04, 0.04 + 0.01 * math.sin(0.01 * k)])
        estimator.applied(command)
        pose = unicycle_arc(pose, (command * gains)[None, :], W, dt)
    state = estimator.x
    assert state[4] / state[3] == pytest.approx(0.85, abs=0.02)


def test_compiled_fill_matches_numpy(diffdrive_text):
    """Reference: the numpy fill of the same QP (the plain statement of each vector), step by
    step on a noisy circle with gain and disturbance estimates."""
    from brushdesign.control.diffdrive import DiffDriveLimits
    from brushdesign.control.mpc_diffdrive import DiffDriveMPCConfig, unicycle_reference
    from brushdesign.control.offset_free import OffsetFreeDiffDriveMPC

    class NumpyFill(OffsetFreeDiffDriveMPC):
        compiled = False

    limits = DiffDriveLimits.from_design(design(diffdrive_text))
    N, dt = 20, 0.05
    config = DiffDriveMPCConfig(N, dt, limits.side_speed_max, limits.track_width)
    trajectory = resolve_trajectory("circle", 0.3 * limits.side_speed_max, 0.1)
    states, sides = unicycle_reference(trajectory, dt * np.arange(80 + N + 1), limits.track_width)
    compiled, plain = OffsetFreeDiffDriveMPC(config), NumpyFill(config)
    if compiled._kernel is None:
        pytest.skip("numba is not installed: only the numpy fill exists")
    rng = np.random.default_rng(5)
    for k in range(80):
        pose = states[k] + rng.normal(0.0, [1e-3, 1e-3, 0.05])
        args = (
            pose,
            states[k : k + N + 1],
            sides[k : k + N + 1],
            1.0 + rng.normal(0.0, 0.1, 2),
            rng.normal(0.0, 1e-3, 2),
        )
        a, b = compiled.step_estimated(*args), plain.step_estimated(*args)
        np.testing.assert_allclose(compiled._data, plain._data, atol=1e-12)
        np.testing.assert_allclose(compiled._matrix_values, plain._matrix_values, atol=1e-12)
        np.testing.assert_allclose(a.input, b.input, atol=1e-9 * limits.side_speed_max)
