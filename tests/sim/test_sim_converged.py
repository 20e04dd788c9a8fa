"""The converged MuJoCo run (whole revolutions until the mean speed settles) against a
long run of plain MuJoCo stepping on the written file."""

from __future__ import annotations

import math

import mujoco
import numpy as np
import pytest

from brushdesign.formats.simulation import read_simulation
from brushdesign.sim.run import (
    MIN_PERIODS,
    START_PERIODS,
    run_periods,
    settled_mjcf,
    simulate,
    t_quantile,
)
from brushdesign.spec import Design
from brushdesign.spec.loader import parse_spec

from .conftest import STRONG

#: Revolutions of the long reference run.
LONG_REVOLUTIONS = 60
#: Start-up revolutions the long reference run discards (its own choice, fixed here).
REFERENCE_START = 3


def long_run(xml: str, revolutions: int) -> dict[str, float]:
    """Speed, its error and how the tips meet the floor over whole revolutions, by
    plain MuJoCo on the file.

    Reset to key 'run', step to each revolution's nearest step, and average the
    revolutions' speeds after the first ``REFERENCE_START`` (twice the error of batch
    means of five revolutions, so a slow wander counts); 32 times a revolution, count
    each tip pressed on the floor (normal force > 0), sticking (tangential force
    inside 95 % of the Coulomb cone), and the samples with no tip on the floor.
    """
    m = mujoco.MjModel.from_xml_string(xml)
    d = mujoco.MjData(m)
    mujoco.mj_resetDataKeyframe(m, d, 0)
    period = 2 * math.pi / float(d.ctrl[0])
    dt = m.opt.timestep
    tips = {i for i in range(m.ngeom) if (m.geom(i).name or "").endswith("_tip")}
    done, xs, force = 0, [float(d.xpos[1][0])], np.zeros(6)
    touch = stick = airborne = samples = 0
    for p in range(1, revolutions + 1):
        for j in range(1, 33):
            target = round((p - 1 + j / 32) * period / dt)
            mujoco.mj_step(m, d, nstep=target - done)
            done = target
            if p <= REFERENCE_START:
                continue
            pressed = set()
            for i in range(d.ncon):
                c = d.contact[i]
                tip = c.geom1 if c.geom1 in tips else c.geom2 if c.geom2 in tips else None
                mujoco.mj_contactForce(m, d, i, force)
                if tip is None or tip in pressed or force[0] <= 0.0:
                    continue
                pressed.add(tip)
                stick += math.hypot(force[1], force[2]) < 0.95 * c.friction[0] * force[0]
            samples += 1
            touch += len(pressed)
            airborne += not pressed
        xs.append(float(d.xpos[1][0]))
    speeds = np.diff(xs)[REFERENCE_START:] / period
    batches = speeds[: len(speeds) // 5 * 5].reshape(-1, 5).mean(axis=1)
    return {
        "velocity_m_s": float(speeds.mean()),
        "error_m_s": float(2 * batches.std(ddof=1) / math.sqrt(len(batches))),
        "contact_fraction": touch / samples / len(tips),
        "stick_fraction": stick / samples / len(tips),
        "airborne_fraction": airborne / samples,
    }


@pytest.fixture(scope="module")
def strong(strong_design):
    return settled_mjcf(strong_design)


def test_the_run_measures_whole_revolutions(strong):
    """Reference: the run's own definition; start-up and measured time are whole
    revolutions (to the step), at least the minimum, and the error is finite."""
    model, keyframe, _ = strong
    run = run_periods(model, keyframe, 0.3)
    period = 2 * math.pi / model.motor_speed
    for time in (run.settle_s, run.duration_s - run.settle_s):
        assert abs(time / period - round(time / period)) * period <= run.timestep_s
    assert run.settle_s >= START_PERIODS * period - run.timestep_s
    assert run.periods >= MIN_PERIODS
    assert run.duration_s - run.settle_s == pytest.approx(run.periods * period, abs=1e-5)
    assert 0.0 < run.standard_error_m_s < math.inf


def test_a_loose_tolerance_stops_early_and_none_runs_to_the_end(strong):
    """Reference: the stopping rule; no tolerance runs to the longest time, a loose
    one stops at the fewest revolutions."""
    model, keyframe, _ = strong
    full = run_periods(model, keyframe, 0.5, tolerance=0.0)
    early = run_periods(model, keyframe, 0.5, tolerance=10.0)
    period = 2 * math.pi / model.motor_speed
    assert full.duration_s > 0.5 - period
    assert early.duration_s < full.duration_s and early.periods < full.periods


def test_converged_simulation_reports_its_errors(strong_design, strong):
    """Reference: the band's definition; it spans every study speed and its 95 %
    half-width (at least twice its error), and simulation.json keeps its layout (the
    strict reader takes it, with the added ``converged`` flag)."""
    model, keyframe, _ = strong
    result = simulate(
        strong_design,
        duration=0.2,
        study=(1, 2),
        contact_study=False,
        model=model,
        keyframe=keyframe,
        converge=True,
    )
    out = result.to_json()
    low, high = out["velocity_range_m_s"]
    for point in out["timestep_study"]:
        margin = point["margin_m_s"]
        assert margin >= 1.96 * point["standard_error_m_s"]
        assert low <= point["velocity_m_s"] - margin
        assert point["velocity_m_s"] + margin <= high
        assert point["periods"] >= MIN_PERIODS
        assert isinstance(point["converged"], bool)
    assert out["duration_s"] == result.timestep_study[0]["duration_s"]
    read = read_simulation(out)
    assert read.velocity == out["velocity_m_s"]
    assert read.converged is all(p["converged"] for p in out["timestep_study"])


def test_t_quantiles_match_scipy():
    """Reference: scipy.stats.t.ppf(0.975, dof) (the table is to 4 decimals), and the
    normal 1.96 beyond 30 degrees of freedom."""
    from scipy.stats import t

    for dof in range(1, 31):
        assert t_quantile(dof) == pytest.approx(t.ppf(0.975, dof), abs=6e-5)
    assert t_quantile(31) == 1.96 and t_quantile(500) == 1.96


def test_a_slow_motor_still_measures_the_fewest_revolutions():
    """Reference: the run's definition against its clock.  At 70 rad/s a revolution
    lasts 90 ms, so a 0.4 s cap would end before the start-up and the fewest
    revolutions (9 x 90 ms = 0.81 s): the run goes on to them anyway, and a run the
    cap stopped (no tolerance can be met) says it did not converge, one that met its
    rule says it did."""
    design = Design.from_spec(parse_spec(STRONG.replace("speed: 1000 rad/s", "speed: 70 rad/s")))
    model, keyframe, _ = settled_mjcf(design)
    assert model.motor_speed == pytest.approx(70.0)
    period = 2 * math.pi / model.motor_speed
    run = run_periods(model, keyframe, 0.4, tolerance=0.0)
    assert run.periods >= MIN_PERIODS
    assert run.duration_s >= (START_PERIODS + MIN_PERIODS) * period - run.timestep_s > 0.4
    assert run.converged is False
    assert run.margin_m_s >= 1.96 * run.standard_error_m_s > 0.0
    loose = run_periods(model, keyframe, 0.4, tolerance=1e6)  # any scatter meets it
    assert loose.converged is True and loose.periods == run.periods == MIN_PERIODS


@pytest.mark.slow
def test_optimize_second_opinion_agrees_with_a_long_run(specs_dir):
    """Reference: a long run (60 revolutions, about 1.7 s) of plain MuJoCo on the
    written robot.xml of the optimized toothbrush-diffdrive design.  The short
    converged run that optimize makes agrees with it within the uncertainty both
    report (speed), and the tips touch, stick and leave the floor as often (within
    5 % of the time: the same regime)."""
    from brushdesign.cli.simulate import OPTIMIZE_DURATION, OPTIMIZE_STUDY
    from brushdesign.optimize import optimize_spec
    from brushdesign.spec import Design
    from brushdesign.spec.loader import load_spec

    fixed = optimize_spec(load_spec(specs_dir / "toothbrush-diffdrive.yaml"), starts=1)
    design = Design.from_spec(fixed.fixed_spec)
    model, keyframe, xml = settled_mjcf(design)
    short = simulate(
        design,
        duration=OPTIMIZE_DURATION,
        study=OPTIMIZE_STUDY,
        contact_study=False,
        model=model,
        keyframe=keyframe,
        converge=True,
    )
    reference = long_run(xml, LONG_REVOLUTIONS)
    low, high = short.velocity_range_m_s
    error = reference["error_m_s"]
    assert low - error <= reference["velocity_m_s"] <= high + error
    assert short.duration_s < OPTIMIZE_DURATION
    for name in ("contact_fraction", "stick_fraction", "airborne_fraction"):
        assert getattr(short, name) == pytest.approx(reference[name], abs=0.05), name
