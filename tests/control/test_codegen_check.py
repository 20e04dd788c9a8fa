"""``track --codegen DIR``: the generated C, compiled with the system compiler, against Python."""

from __future__ import annotations

import math
import shutil
import subprocess
from pathlib import Path

import numpy as np
import pytest

from brushdesign.cli import main
from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.control.mpc_holonomic import holonomic_setup
from brushdesign.control.simulate import tracking_design
from brushdesign.spec.loader import parse_spec

COMPILER = shutil.which("cc") or shutil.which("gcc")

#: A fully-actuated brushbot in regime I (built here): the bundled paper robot is a regime II
#: design whose regime I reach (below lift-off) is only micrometres per second.
HOLONOMIC = """
name: test-holonomic
model: resonant
robot:
  layout: holonomic
  mass: 250 g
  pivot_height: 30 mm
  motor_arm: 25 mm
  gravity_arm: 25 mm
  body: {length: 70 mm, width: 70 mm, height: 45 mm}
  stewart:
    crank_length: 10 mm
    link_length: 20 mm
    joint_radius: 22 mm
    servo_range: 60 deg
    servo_rate: 600 deg/s
    height: 17 mm
motor:
  unbalance: 1e-5 kg*m
  speed: {min: 1000 rpm, max: 20000 rpm}
  diameter: 12 mm
  length: 25 mm
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.3 mm}
  bristles: 100
  length: 10 mm
  inclination: {min: 73 deg, max: 88 deg}
target:
  velocity: 5 mm/s
  resonance: true
limits:
  liftoff_margin: 1.5
  max_bend_angle: 8 deg
  stress_safety_factor: 2
"""


def _build_and_compare(folder: Path, bound: float) -> int:
    subprocess.run(["make", "-s", "-C", str(folder)], check=True, capture_output=True)
    out = subprocess.run(
        [str(folder / "mpc_check")], cwd=folder, check=True, capture_output=True, text=True
    ).stdout
    got = np.array([[float(v) for v in line.split()] for line in out.splitlines()])
    expected = np.loadtxt(folder / "check_expected.txt", ndmin=2)
    assert got.shape == expected.shape
    assert np.all(np.isfinite(got))
    assert np.max(np.abs(got - expected)) <= 1e-6 * bound
    return len(got)


@pytest.mark.slow
@pytest.mark.skipif(COMPILER is None or shutil.which("make") is None, reason="no C compiler")
def test_generated_c_matches_python_differential(diffdrive_text, tmp_path):
    """Reference: the Python MPC's QP solved by OSQP from Python for the same recorded
    closed-loop states (a second implementation of the vector and matrix fill, in C)."""
    spec_file = tmp_path / "robot.yaml"
    spec_file.write_text(diffdrive_text)
    design = tracking_design(parse_spec(diffdrive_text, source="<test>"))
    limits = DiffDriveLimits.from_design(design)
    speed = 0.5 * limits.side_speed_max
    size = speed * 150 * 0.05 / (2 * math.pi)  # a circle of 150 control steps
    code = tmp_path / "c code"
    status = main(
        [
            "track",
            str(spec_file),
            "--controller",
            "mpc",
            "--speed",
            f"{speed}m/s",
            "--size",
            f"{size}m",
            "--codegen",
            str(code),
            "-o",
            str(tmp_path / "out"),
        ]
    )
    assert status in (0, 3)
    assert _build_and_compare(code, limits.side_speed_max) >= 100


@pytest.mark.slow
@pytest.mark.skipif(COMPILER is None or shutil.which("make") is None, reason="no C compiler")
def test_generated_c_matches_python_holonomic(diffdrive_text, tmp_path):
    """Reference: as above, for the holonomic QP (vector updates only)."""
    spec_file = tmp_path / "holonomic.yaml"
    spec_file.write_text(HOLONOMIC)
    setup = holonomic_setup(tracking_design(parse_spec(HOLONOMIC, source="<test>")))
    speed = 0.5 * setup.actuation.speed_max
    size = speed * 110 * 0.05 / (2 * math.pi)
    code = tmp_path / "c"
    status = main(
        [
            "track",
            str(spec_file),
            "--controller",
            "mpc",
            "--plant",
            "ideal",
            "--speed",
            f"{speed}m/s",
            "--size",
            f"{size}m",
            "--codegen",
            str(code),
            "-o",
            str(tmp_path / "out"),
        ]
    )
    assert status in (0, 3)
    assert _build_and_compare(code, setup.actuation.speed_max) >= 100


def test_codegen_target_checked_before_writing(diffdrive_text, tmp_path, capsys):
    """Reference: the exit-status convention (2, one line naming the option); nothing written."""
    spec_file = tmp_path / "robot.yaml"
    spec_file.write_text(diffdrive_text)
    blocker = tmp_path / "a file"
    blocker.write_text("x")
    out = tmp_path / "out"
    assert main(["track", str(spec_file), "--codegen", str(blocker), "-o", str(out)]) == 2
    assert "--codegen" in capsys.readouterr().err
    assert not out.exists()
