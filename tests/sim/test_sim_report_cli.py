"""The report's comparison and the mjcf/simulate command lines."""

from __future__ import annotations

import json

import mujoco
import pytest

from brushdesign.cli import main
from brushdesign.cli.simulate import parse_sweep
from brushdesign.errors import InputError
from brushdesign.report.simulation import simulation_context

from .conftest import STRONG


def _write(tmp_path, fast, speed, band):
    data = {
        "engine": "mujoco",
        "engine_version": "x",
        "velocity_m_s": speed,
        "velocity_range_m_s": list(band),
        "timestep_s": 1e-5,
        "timestep_study": [{"timestep_s": 1e-5, "velocity_m_s": speed}],
        "velocity_extrapolated_m_s": speed,
        "extrapolation": "richardson",
        "contact_time_constant_study": [{"time_constant_s": 0.002, "velocity_m_s": speed}],
        "contact_fraction": 1.0,
        "stick_fraction": 0.5,
        "airborne_fraction": 0.0,
        "friction": 0.6,
        "duration_s": 1.0,
        "settle_s": 0.2,
        "fast_model": {"velocity_m_s": fast, "model": "quasi-static", "regime": "I"},
    }
    (tmp_path / "simulation.json").write_text(json.dumps(data))
    return simulation_context(tmp_path / "design.json")


@pytest.mark.parametrize(
    "fast, speed, band, warn",
    [
        (0.03, 0.012, (0.008, 0.035), False),  # inside the spread: never a disagreement
        (0.03, 0.012, (0.010, 0.014), True),  # 2.5x apart, outside the spread
        (0.03, -0.01, (-0.012, -0.008), True),  # opposite direction
        (0.03, -0.001, (-0.01, 0.008), True),  # band straddles zero: 30x apart, not opposite
        (0.03, 0.02, (0.019, 0.021), False),  # within 2x
        (None, 0.02, (0.019, 0.021), False),  # outside the fast model: nothing to compare
    ],
)
def test_report_warns_only_outside_the_spread(tmp_path, fast, speed, band, warn):
    """Reference: the stated rule (a factor of 2 or the sign, outside the band)
    applied by hand to each case."""
    context = _write(tmp_path, fast, speed, band)
    assert context["warn"] is warn
    assert context["rows"] and not context["reason"]


def test_report_without_simulation_says_why(tmp_path):
    """Reference: an empty folder holds no simulation.json."""
    context = simulation_context(tmp_path / "design.json")
    assert "brushdesign simulate" in context["reason"]


def test_sweep_parsing():
    """Reference: the unit conversion 60 rpm = 2 pi rad/s, written out."""
    assert parse_sweep("motor.speed=60rpm:120rpm:3") == pytest.approx(
        [6.283185307179586, 9.42477796076938, 12.566370614359172]
    )
    for bad in ("motor.speed=1:2:3", "brush.length=1rad/s:2rad/s:2", "motor.speed=2rad/s:1rad/s:2"):
        with pytest.raises(InputError):
            parse_sweep(bad)


@pytest.mark.slow
def test_mjcf_command_writes_a_loadable_file(tmp_path, capsys):
    """Reference: MuJoCo's compiler loads the written file with its keyframe."""
    spec = tmp_path / "strong.yaml"
    spec.write_text(STRONG)
    out = tmp_path / "out" / "strong.xml"
    assert main(["mjcf", str(spec), "-o", str(out)]) == 0
    m = mujoco.MjModel.from_xml_path(str(out))
    assert m.nkey == 1 and m.nu == 2


def test_simulate_bad_input_exit_codes(tmp_path, capsys):
    """Reference: the exit-code contract (2 for bad input, one line on stderr)."""
    spec = tmp_path / "strong.yaml"
    spec.write_text(STRONG)
    assert main(["simulate", str(spec), "--duration", "2"]) == 2
    assert main(["simulate", str(spec), "--friction", "-1"]) == 2
    assert main(["simulate", str(spec), "--sweep", "motor.speed=1:2"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 3 and all(line.startswith("error:") for line in err)


@pytest.mark.slow
def test_validity_map_over_motor_speed(tmp_path, capsys):
    """Reference: the fast model's own speed at each point (evaluate on the same
    design) and MuJoCo's runs; the map covers every requested speed."""
    spec = tmp_path / "strong.yaml"
    spec.write_text(STRONG)
    status = main(
        [
            "simulate",
            str(spec),
            "--duration",
            "0.15 s",
            "--json",
            "-o",
            str(tmp_path / "map"),
            "--sweep",
            "motor.speed=300rad/s:1000rad/s:2",
        ]
    )
    assert status == 0
    out = json.loads(capsys.readouterr().out)
    assert [p["motor_speed_rad_s"] for p in out["points"]] == pytest.approx([300.0, 1000.0])
    assert all(p["velocity_m_s"] == p["velocity_m_s"] for p in out["points"])
    assert (tmp_path / "map" / "validity_map.json").is_file()


@pytest.mark.slow
def test_optimize_writes_mjcf_and_simulation_unless_told_not_to(tmp_path, specs_dir, capsys):
    """Reference: the files on disk and design.json's own file list."""
    spec = str(specs_dir / "toothbrush-diffdrive.yaml")
    quick = ["--no-cad", "--no-report", "--starts", "1", "--json"]
    assert main(["optimize", spec, "-o", str(tmp_path / "with"), *quick]) == 0
    document = json.loads((tmp_path / "with" / "design.json").read_text())
    assert document["files"]["mjcf"] == "robot.xml"
    assert document["files"]["simulation"] == "simulation.json"
    simulated = json.loads((tmp_path / "with" / "simulation.json").read_text())
    assert simulated["mjcf"] == "robot.xml" and len(simulated["timestep_study"]) == 2
    mujoco.MjModel.from_xml_path(str(tmp_path / "with" / "robot.xml"))
    assert (
        main(
            [
                "optimize",
                spec,
                "-o",
                str(tmp_path / "without"),
                "--no-mjcf",
                "--no-simulate",
                *quick,
            ]
        )
        == 0
    )
    assert not (tmp_path / "without" / "robot.xml").exists()
    assert not (tmp_path / "without" / "simulation.json").exists()
    capsys.readouterr()
