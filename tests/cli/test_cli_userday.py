"""Everyday habits of the command line: ``python -m``, ``analyze --check``, ``spec``."""

from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

from brushdesign.cli import main
from brushdesign.errors import SpecError
from brushdesign.spec import parse_spec

ROOT = Path(__file__).resolve().parents[2]
BUNDLED = ROOT / "specs" / "toothbrush-diffdrive.yaml"
MINIMAL = """\
name: userday
robot: {layout: differential, mass: 60 g, track_width: 40 mm}
motor: {unbalance: 1e-7 kg*m, speed: {min: 2000 rpm, max: 14000 rpm}}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 40
  length: {min: 4 mm, max: 25 mm}
  inclination: {min: 15 deg, max: 75 deg}
target: {velocity: 3 cm/s}
"""


@pytest.fixture
def spec_file(tmp_path) -> Path:
    path = tmp_path / "userday.yaml"
    path.write_text(MINIMAL)
    return path


OVERSTRESSED = [
    "--set",
    "brush.length=25mm",
    "--set",
    "brush.inclination=20deg",
    "--set",
    "motor.speed=14000rpm",
]


def test_python_dash_m_runs_the_command_line():
    done = subprocess.run(
        [sys.executable, "-m", "brushdesign", "--version"],
        capture_output=True,
        text=True,
        cwd=ROOT,
        timeout=120,
        env={"PYTHONPATH": str(ROOT), "PATH": ""},
    )
    assert done.returncode == 0, done.stderr
    assert done.stdout.startswith("brushdesign ")


def test_analyze_names_every_failed_margin_and_check_exits_3(spec_file, capsys):
    """Reference: the margins of the same design from ``analyze --json``."""
    assert main(["analyze", str(spec_file), *OVERSTRESSED, "--json"]) == 0
    margins = json.loads(capsys.readouterr().out)["margins"]
    failed = sorted(name for name, value in margins.items() if value < 1.0)
    assert failed, "the test design should fail a margin"
    assert main(["analyze", str(spec_file), *OVERSTRESSED]) == 0  # default: numbers, exit 0
    out = capsys.readouterr().out
    for name in failed:
        assert f"FAILS: {name} (" in out
    assert "safety factor" in out and "< 2)" in out
    assert main(["analyze", str(spec_file), *OVERSTRESSED, "--check"]) == 3
    assert "not met" in capsys.readouterr().err


def test_analyze_check_passes_a_sound_design(spec_file, capsys):
    sound = [
        "--set",
        "brush.length=8mm",
        "--set",
        "brush.inclination=45deg",
        "--set",
        "motor.speed=6000rpm",
    ]
    assert main(["analyze", str(spec_file), *sound, "--json"]) == 0
    margins = json.loads(capsys.readouterr().out)["margins"]
    expected = 0 if min(margins.values()) >= 1.0 else 3
    assert main(["analyze", str(spec_file), *sound, "--check"]) == expected
    assert ("FAILS:" in capsys.readouterr().out) == (expected == 3)


def test_spec_example_writes_a_bundled_spec_here(tmp_path, monkeypatch, capsys):
    monkeypatch.chdir(tmp_path)
    assert main(["spec", "--example", "toothbrush-diffdrive"]) == 0
    written = tmp_path / "toothbrush-diffdrive.yaml"
    assert written.read_text() == BUNDLED.read_text()
    assert main(["spec", "--example", "toothbrush-diffdrive"]) == 2  # never overwrites
    assert "--force" in capsys.readouterr().err
    assert main(["spec", "--example", "no-such-robot"]) == 2
    assert "bundled:" in capsys.readouterr().err


def test_spec_schema_and_fields_print(capsys):
    assert main(["spec", "--schema"]) == 0
    schema = json.loads(capsys.readouterr().out)
    assert schema["additionalProperties"] is False and "robot" in schema["properties"]
    assert main(["spec", "--fields"]) == 0
    out = capsys.readouterr().out
    assert "robot.body.height" in out and "unit mm" in out and "default 0.4 mm" in out


@pytest.mark.parametrize(("field", "hint"), [("length", "'6 mm'"), ("mass", "'60 g'")])
def test_unit_hint_uses_the_usual_unit_of_the_field(field, hint):
    text = MINIMAL
    if field == "length":
        text = text.replace("length: {min: 4 mm, max: 25 mm}", "length: 6")
    else:
        text = text.replace("mass: 60 g", "mass: 60")
    with pytest.raises(SpecError) as caught:
        parse_spec(text, source="hint.yaml")
    assert hint in str(caught.value)


def test_completion_script_is_valid_bash_and_names_every_command(capsys):
    """Reference: ``bash -n`` (the shell's own parser) and the parser's command list."""
    import shutil

    from brushdesign.cli import COMMANDS

    assert main(["completion", "bash"]) == 0
    script = capsys.readouterr().out
    for name in COMMANDS:
        assert name in script
    assert "--no-cad" in script and "--check" in script
    if shutil.which("bash"):
        done = subprocess.run(["bash", "-n"], input=script, text=True, capture_output=True)
        assert done.returncode == 0, done.stderr


def test_quiet_and_verbose_are_accepted_before_and_after_the_command(spec_file, capsys):
    sound = [
        "--set",
        "brush.length=8mm",
        "--set",
        "brush.inclination=45deg",
        "--set",
        "motor.speed=6000rpm",
    ]
    assert main(["-q", "analyze", str(spec_file), *sound]) == 0
    assert main(["analyze", "--verbose", str(spec_file), *sound]) == 0
    assert main(["analyze", "-q", "-v", str(spec_file)]) == 2  # one or the other
