"""``brushdesign tolerance``: JSON keys, files, refusals."""

from __future__ import annotations

import json

from brushdesign.cli import main

SPEC = """
name: cli-tolerance
robot: {layout: single, mass: 60 g}
motor: {unbalance: 1e-7 kg*m, speed: 6000 rpm}
brush:
  material: nylon-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: 40
  length: 8 mm
  inclination: 45 deg
target: {velocity: 4 cm/s}
tolerances:
  brush.length: {std: 0.1 mm}
  brush.inclination: {half_width: 1 deg}
"""


def test_tolerance_json(tmp_path, capsys):
    """The --json object has the documented keys and is the file written."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    out = tmp_path / "out"
    assert (
        main(["tolerance", str(spec), "--samples", "500", "--seed", "1", "--json", "-o", str(out)])
        == 0
    )
    data = json.loads(capsys.readouterr().out)
    for key in (
        "samples",
        "seed",
        "yield",
        "velocity_m_s",
        "regime_fractions",
        "sobol",
        "tolerances",
    ):
        assert key in data
    assert set(data["velocity_m_s"]) == {"mean", "std", "p5", "p95"}
    assert set(data["sobol"]) == {"brush.length", "brush.inclination"}
    assert data["samples"] == 500 and 0.0 <= data["yield"] <= 1.0
    written = json.loads((out / "tolerance.json").read_text())
    assert written["sobol"] == data["sobol"]


def test_tolerance_table_and_refusals(tmp_path, capsys):
    """A text run names the file; a ranged spec and bad options are exit 2."""
    spec = tmp_path / "spec.yaml"
    spec.write_text(SPEC)
    assert main(["tolerance", str(spec), "--samples", "200", "-o", str(tmp_path / "o")]) == 0
    assert "tolerance.json" in capsys.readouterr().out
    ranged = tmp_path / "ranged.yaml"
    ranged.write_text(SPEC.replace("length: 8 mm", "length: {min: 4 mm, max: 20 mm}"))
    assert main(["tolerance", str(ranged), "-o", str(tmp_path / "r")]) == 2
    assert "brush.length" in capsys.readouterr().err
    assert main(["tolerance", str(spec), "--samples", "3"]) == 2
    assert main(["tolerance", str(spec), "--workers", "2", "--scheduler", "tcp://x:1"]) == 2
