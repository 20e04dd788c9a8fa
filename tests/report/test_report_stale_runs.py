"""The report refuses tracking and swarm runs of another design."""

from __future__ import annotations

import json

from brushdesign.io import OutputDir
from brushdesign.report.inputs import gather


def test_runs_of_another_design_are_stale(make_design, companions, tmp_path):
    """Reference: the sha256 of each design.json (hashlib over the file's bytes); the
    companions were written by ``track`` and ``swarm`` run on the fixture design."""
    tracking, swarm = companions
    assert isinstance(tracking["design_sha256"], str) and swarm["design_sha256"]
    other = make_design(name="another robot", extras=False, folder=tmp_path / "other")
    out = OutputDir(other.parent)
    out.write_json("tracking.json", tracking)
    out.write_json("swarm.json", swarm)
    inputs = gather(other)
    assert inputs.tracking.data is None and inputs.swarm.data is None
    assert "tracking.json is stale" in inputs.tracking.reason
    assert "swarm.json is stale" in inputs.swarm.reason
    # the same files beside the design they were run on are shown
    same = make_design(folder=tmp_path / "same")
    assert gather(same).tracking.data is not None
    # a run without a recorded design is stale too
    out.write_json("tracking.json", {**tracking, "design_sha256": None})
    assert "records no design.json" in gather(other).tracking.reason
    assert json.loads((other.parent / "tracking.json").read_text())["format"] == 2
