"""``brushdesign sweep`` through main(argv)."""

from __future__ import annotations

import csv
import json

import pytest

from brushdesign.cli import main


def test_sweep_marks_infeasible_points_and_exits_0(tmp_path, specs_dir, capsys):
    """Reference: the single-point optimizer at the same target (each sweep row is one)."""
    out = tmp_path / "sweep"
    assert (
        main(
            [
                "sweep",
                str(specs_dir / "toothbrush-diffdrive.yaml"),
                "--vary",
                "target.velocity=1cm/s:300cm/s:2",
                "-o",
                str(out),
                "--json",
            ]
        )
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    statuses = [p["status"] for p in data["points"]]
    assert statuses == ["optimal", "infeasible"]
    assert data["points"][0]["velocity_m_s"] == pytest.approx(0.01, rel=1e-6)
    assert data["points"][0]["binding"]
    rows = list(csv.DictReader((out / "sweep.csv").open()))
    assert [r["status"] for r in rows] == statuses
    assert json.loads((out / "sweep.json").read_text())["infeasible_points"] == 1


def test_sweep_two_axes_grid(tmp_path, specs_dir, capsys):
    """Reference: itertools.product of the axes (2 x 2 points, each parsed with units)."""
    out = tmp_path / "sweep"
    assert (
        main(
            [
                "sweep",
                str(specs_dir / "toothbrush-diffdrive.yaml"),
                "--vary",
                "target.velocity=2cm/s:4cm/s:2",
                "--vary",
                "robot.mass=50g:70g:2",
                "-o",
                str(out),
            ]
        )
        == 0
    )
    data = json.loads((out / "sweep.json").read_text())
    masses = sorted({p["robot.mass"] for p in data["points"]})
    assert masses == pytest.approx([0.05, 0.07])
    assert len(data["points"]) == 4


@pytest.mark.parametrize(
    "vary",
    [
        "target.velocity=1cm/s:2cm/s",
        "target.velocity=1:2:3",
        "target.velocity=1cm/s:2cm/s:x",
        "robot.nope=1g:2g:2",
    ],
)
def test_bad_vary_is_exit_2(tmp_path, specs_dir, vary, capsys):
    """Reference: the spec loader's unit and field checks, reached through --vary."""
    assert (
        main(
            [
                "sweep",
                str(specs_dir / "toothbrush-diffdrive.yaml"),
                "--vary",
                vary,
                "-o",
                str(tmp_path / "s"),
            ]
        )
        == 2
    )
    assert "--vary" in capsys.readouterr().err
