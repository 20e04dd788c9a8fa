"""A good optimization whose parts cannot be built is kept: design.json, the failure, exit 3."""

from __future__ import annotations

import json

from brushdesign.cli import main

COIN = """\
name: coin-narrow
model: resonant
robot:
  layout: differential
  mass: 15 g
  track_width: {min: 20 mm, max: 26 mm}
  body: {length: 28 mm, width: 48 mm, height: 8.6 mm}
motor: {unbalance: 2e-7 kg*m, speed: {min: 3000 rpm, max: 14000 rpm}, shape: coin}
brush:
  material: nylon-6-6
  section: {shape: circle, diameter: 0.2 mm}
  bristles: {min: 40, max: 600}
  length: {min: 4 mm, max: 12 mm}
  inclination: {min: 20 deg, max: 75 deg}
target: {velocity: 1 cm/s}
components: {motor: coin-10x3.4, battery: cr2032, board: esp32-c3-supermini}
"""


def test_unbuildable_parts_keep_the_design(tmp_path, capsys, monkeypatch):
    """Reference: the catalogue sizes: a CR2032 (20 mm) and a 22.5 x 18 mm board cannot sit
    between two 10 mm coin motors at most 26 mm apart; the tool keeps the design, names
    the failing geometry and the smallest track width that fits, and exits 3 (not 2)."""
    import brushdesign.cad.slicer as slicer

    monkeypatch.setattr(slicer, "find_slicer", lambda: None)
    spec = tmp_path / "coin.yaml"
    spec.write_text(COIN)
    out = tmp_path / "out"
    assert main(["optimize", str(spec), "-o", str(out), "--starts", "4"]) == 3
    err = capsys.readouterr().err
    assert "robot.track_width" in err and "smallest track width" in err
    design = json.loads((out / "design.json").read_text())
    assert design["status"] == "optimal"
    assert design["build"]["status"] == "not buildable"
    assert design["build"]["parameter"] == "robot.track_width"
    smallest = float(
        design["build"]["message"]
        .split("smallest track width that fits them is ")[1]
        .split(" m")[0]
    )
    assert smallest > 0.026
    report = (out / "report.html").read_text()
    assert "The parts cannot be built" in report
    assert not (out / "cad").exists() or not (out / "cad" / "parts.json").exists()
