"""Physics sanity of the MuJoCo runs, against facts the brushdesign code did not write.

The engine's own Coulomb contact is the reference: without friction, or without the
motor, nothing pushes the robot along the floor.
"""

from __future__ import annotations

import math

import mujoco
import pytest

from brushdesign.sim.mjcf import mjcf_xml
from brushdesign.sim.run import run_model, settle, settled_mjcf, simulate

DURATION = 0.3


@pytest.fixture(scope="module")
def settled(strong_design):
    model, keyframe, _ = settled_mjcf(strong_design)
    return model, keyframe


@pytest.fixture(scope="module")
def moving(strong_design, settled):
    model, keyframe = settled
    return simulate(
        strong_design,
        duration=DURATION,
        study=(1,),
        contact_study=False,
        model=model,
        keyframe=keyframe,
    )


def test_the_strong_design_travels_forward(moving):
    """Reference: the bristles lean backward, so Coulomb stick-slip pushes the body
    forward (+x), and the tips slip part of each revolution.  The motors lie along x,
    so their force also shakes the body sideways, turning one way: the robot is not
    its own mirror image in y and may drift aside, but by far less than it travels."""
    assert moving.velocity_m_s > 1e-3
    assert 0.0 < moving.stick_fraction < moving.contact_fraction
    assert abs(moving.lateral_velocity_m_s) < 0.05 * moving.velocity_m_s


def test_no_friction_no_travel(strong_design, moving):
    """Reference: Coulomb contact with mu = 0 transmits no force along the floor, so
    the mean speed falls below 10 % of the frictional case."""
    slippery = simulate(
        strong_design, duration=DURATION, friction=0.0, study=(1,), contact_study=False
    )
    assert slippery.friction == 0.0
    assert abs(slippery.velocity_m_s) < 0.1 * moving.velocity_m_s


def test_motor_stopped_no_travel(settled, moving):
    """Reference: a body at rest on the floor with nothing driving it stays at rest."""
    model, _ = settled
    stopped = model.with_settings(motor_speed=0.0)
    still = run_model(stopped, settle(stopped), DURATION, DURATION / 4)
    assert abs(still.velocity_m_s) < 0.01 * moving.velocity_m_s
    assert still.stick_fraction == pytest.approx(1.0)


@pytest.mark.slow
def test_doubling_the_duration_keeps_the_mean_speed(strong_design, settled):
    """Reference: a steady gait has a mean speed independent of the averaging time
    (within 10 %); the body rocks slowly on its brushes, so both runs average several
    rocking periods after the same start-up time."""
    model, keyframe = settled
    runs = [
        simulate(
            strong_design,
            duration=duration,
            settle_s=0.1,
            study=(1,),
            contact_study=False,
            model=model,
            keyframe=keyframe,
        )
        for duration in (0.5, 1.0)
    ]
    assert runs[1].velocity_m_s == pytest.approx(runs[0].velocity_m_s, rel=0.1)


def test_keyframe_reproduces_the_run(settled, moving, tmp_path):
    """Reference: plain MuJoCo on the written file: reset to key 'run', mj_step
    duration / timestep times, displacement of body 'robot' after settle_s over the time."""
    model, keyframe = settled
    path = tmp_path / "robot.xml"
    path.write_text(mjcf_xml(model, keyframe))
    m = mujoco.MjModel.from_xml_path(str(path))
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    dt = m.opt.timestep
    start = round(moving.settle_s / dt)
    mujoco.mj_step(m, d, nstep=start)
    x0 = d.xpos[1][0]
    mujoco.mj_step(m, d, nstep=round(moving.duration_s / dt) - start)
    speed = (d.xpos[1][0] - x0) / (moving.duration_s - moving.settle_s)
    assert speed == pytest.approx(moving.velocity_m_s, rel=1e-9)


def test_same_design_same_numbers(settled):
    """Reference: a second identical run (MuJoCo single-threaded is deterministic)."""
    model, keyframe = settled
    first = run_model(model, keyframe, 0.1, 0.02)
    assert run_model(model, keyframe, 0.1, 0.02) == first


@pytest.mark.slow
def test_timestep_study_is_reported(strong_design, settled):
    """Reference: the study's own definition: the file's step and two halvings, an
    extrapolated speed inside or beyond them, a spread, and the contact time-constant
    runs at half and twice the file's value."""
    model, keyframe = settled
    result = simulate(strong_design, duration=0.2, model=model, keyframe=keyframe)
    out = result.to_json()
    steps = [p["timestep_s"] for p in out["timestep_study"]]
    assert steps == pytest.approx([model.timestep, model.timestep / 2, model.timestep / 4])
    assert out["velocity_m_s"] == out["timestep_study"][0]["velocity_m_s"]
    speeds = [p["velocity_m_s"] for p in out["timestep_study"]]
    low, high = out["velocity_range_m_s"]
    assert low <= min(speeds) and max(speeds) <= high
    assert out["spread_m_s"] == pytest.approx(high - low)
    assert all(math.isfinite(p["velocity_m_s"]) for p in out["contact_time_constant_study"])
    assert [p["time_constant_s"] for p in out["contact_time_constant_study"]] == pytest.approx(
        [model.contact_time_constant / 2, model.contact_time_constant * 2]
    )
    assert out["engine"] == "mujoco" and out["fast_model"]["model"] == "quasi-static"
