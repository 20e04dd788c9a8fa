"""simulation.json: what the simulation result writes, read back by the strict reader.

Reference: the fields of the hand-built result handed to the writer.
"""

from __future__ import annotations

import json
import re

import pytest

from brushdesign.errors import DesignFileError
from brushdesign.formats.simulation import read_simulation
from brushdesign.io import dumps_json
from brushdesign.sim.run import FastModel, SimulationResult, TipContact


def _result() -> SimulationResult:
    return SimulationResult(
        name="round-trip",
        engine_version="9.9.9",
        duration_s=0.4,
        settle_s=0.1,
        timestep_s=1e-5,
        friction=0.6,
        motor_speed_rad_s=220.0,
        velocity_m_s=0.0049,
        timestep_study=(
            {"timestep_s": 1e-5, "velocity_m_s": 0.0049},
            {"timestep_s": 5e-6, "velocity_m_s": 0.00495},
        ),
        velocity_extrapolated_m_s=0.005,
        extrapolation="first order from two steps",
        velocity_range_m_s=(0.0049, 0.00495),
        spread_m_s=5e-5,
        contact_time_constant_study=({"time_constant_s": 0.002, "velocity_m_s": 0.0047},),
        lateral_velocity_m_s=0.0,
        yaw_rate_rad_s=0.0,
        contact_fraction=0.75,
        stick_fraction=0.6,
        airborne_fraction=0.1,
        bounce_m=6e-5,
        loaded_inclination_rad=1.3,
        tips=(TipContact("tip-0", 0.75, 0.6, 0.1),),
        fast_model=FastModel(0.01, "resonant", "I"),
        ratio=0.49,
        agreement="within a factor of 2",
        mjcf="robot.xml",
    )


def test_round_trip():
    run = read_simulation(json.loads(dumps_json(_result().to_json())))
    assert run.engine_version == "9.9.9" and run.velocity == 0.0049
    assert run.velocity_range == (0.0049, 0.00495) and run.velocity_extrapolated == 0.005
    assert run.timestep_study == ((1e-5, 0.0049), (5e-6, 0.00495))
    assert run.contact_study == ((0.002, 0.0047),)
    assert (run.contact_fraction, run.stick_fraction, run.airborne_fraction) == (0.75, 0.6, 0.1)
    assert (run.friction, run.duration, run.settle, run.timestep) == (0.6, 0.4, 0.1, 1e-5)
    assert (run.fast_velocity, run.fast_model, run.fast_regime) == (0.01, "resonant", "I")
    assert run.extrapolation == "first order from two steps"
    with pytest.raises(AttributeError):
        run.velocity = 1.0  # frozen


@pytest.mark.parametrize(
    ("damage", "named"),
    [
        (lambda d: d.pop("velocity_m_s"), "velocity_m_s: is missing"),
        (lambda d: d["velocity_range_m_s"].pop(), "velocity_range_m_s: has 1 values"),
        (lambda d: d["timestep_study"][1].pop("timestep_s"), "timestep_study[1].timestep_s"),
        (lambda d: d["fast_model"].__setitem__("model", 3), "fast_model.model: has the wrong"),
        (lambda d: d.__setitem__("format", 2), "format: is 2"),
        (
            lambda d: d["timestep_study"][0].__setitem__("converged", "no"),
            "timestep_study[0].converged: has the wrong type",
        ),
    ],
)
def test_reader_names_what_is_wrong(damage, named):
    data = json.loads(dumps_json(_result().to_json()))
    damage(data)
    with pytest.raises(DesignFileError, match=re.escape(named)):
        read_simulation(data)


def _with_converged(*flags: bool) -> dict:
    data = json.loads(dumps_json(_result().to_json()))
    for point, flag in zip(data["timestep_study"], flags, strict=True):
        point.update(standard_error_m_s=1e-5, margin_m_s=3e-5, periods=6, duration_s=0.3)
        point["converged"] = flag
    return data


@pytest.mark.parametrize(
    ("flags", "expected"), [((True, True), True), ((True, False), False), ((False, False), False)]
)
def test_converged_key_is_read(flags, expected):
    """A converged run's study points carry ``converged``; the file is converged only
    when every point is, and a fixed-window run (no key) reads as None."""
    assert read_simulation(_with_converged(*flags)).converged is expected
    assert read_simulation(json.loads(dumps_json(_result().to_json()))).converged is None


def test_report_notes_a_run_that_did_not_converge(tmp_path):
    """The report's simulation section says when the time cap stopped the run."""
    from brushdesign.report.simulation import simulation_context

    rows = {}
    for flags in ((True, True), (True, False)):
        (tmp_path / "simulation.json").write_text(dumps_json(_with_converged(*flags)))
        rows[flags] = dict(simulation_context(tmp_path / "design.json")["rows"])
    assert "not converged" not in rows[(True, True)]
    assert "time cap" in rows[(True, False)]["not converged"]
