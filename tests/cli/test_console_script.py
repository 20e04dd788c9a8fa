"""The installed ``brushdesign`` console script, run as a real process."""

from __future__ import annotations

import json
import shutil
import subprocess
import sys
from pathlib import Path


def _script() -> str:
    """The console script beside this interpreter, else the one on PATH."""
    beside = Path(sys.executable).parent / "brushdesign"
    found = str(beside) if beside.exists() else shutil.which("brushdesign")
    assert found, "the brushdesign console script is not installed"
    return found


def test_console_script_bad_input_is_one_line_exit_two(tmp_path):
    """Reference: the CLI contract -- bad input gives exit status 2 and one line naming the
    file, line and field, without a traceback, from the real entry point."""
    spec = tmp_path / "bad.yaml"
    spec.write_text("name: x\nrobot:\n  layout: single\n  mass: 60 mm\n")
    run = subprocess.run(
        [_script(), "analyze", str(spec)], capture_output=True, text=True, timeout=120, check=False
    )
    assert run.returncode == 2
    lines = run.stderr.strip().splitlines()
    assert len(lines) == 1 and "Traceback" not in run.stderr
    assert f"{spec}:4: robot.mass:" in lines[0] and "expected mass" in lines[0]
    assert run.stdout == ""


def test_console_script_analyze_json(specs_dir):
    """Reference: --json prints exactly one JSON object (parsed back here)."""
    run = subprocess.run(
        [
            _script(),
            "analyze",
            str(specs_dir / "paper-fully-actuated.yaml"),
            "--json",
            "--set",
            "motor.speed=1000rpm",
            "--set",
            "brush.inclination=75deg",
        ],
        capture_output=True,
        text=True,
        timeout=120,
        check=False,
    )
    assert run.returncode == 0, run.stderr
    data = json.loads(run.stdout)
    assert data["name"] == "paper-fully-actuated"
    assert data["model"] == "resonant"
    # the steel rods lift the 250 g body off at 1000 rpm already: no regime I speed
    assert data["velocity_m_s"] is None and data["outside_model_reason"]
