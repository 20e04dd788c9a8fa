"""Report fixtures: a realistic design.json built from a fixed spec, and the
tracking, swarm and parts files the report reads beside it."""

from __future__ import annotations

import hashlib
import json
import math
from pathlib import Path

import numpy as np
import pytest
import trimesh

from brushdesign import __version__
from brushdesign.io import OutputDir
from brushdesign.physics.evaluate import evaluate
from brushdesign.spec import Design, parse_spec

ROOT = Path(__file__).resolve().parents[2]

#: The differential-drive robot at 10000 rpm, 45 deg, 6 mm brushes (regime I).
DIFFDRIVE_VALUES = {
    "motor.speed": 10000 * 2 * math.pi / 60,
    "brush.inclination": math.radians(45),
    "brush.length": 0.006,
}


def design_document(spec_text: str, values: dict, status: str = "optimal",
                    source: str = "specs/toothbrush-diffdrive.yaml") -> dict:
    """A design.json (format 1) for a spec text with the given values fixed."""
    spec = parse_spec(spec_text, source=source).with_values(values)
    design = Design.from_spec(spec)
    predicted = evaluate(design).to_json()
    margins = predicted["margins"]
    smallest = min(margins, key=margins.get)
    return {
        "tool": "brushdesign", "version": __version__, "format": 1, "status": status,
        "name": spec.name,
        "design": design.values(),
        "values": dict(values),
        "predicted": predicted,
        "margins": margins,
        "binding_constraints": [smallest],
        "sensitivities": [
            {"constraint": smallest, "multiplier": 0.0123, "objective_gain_per_unit": 0.0123},
            {"constraint": "motor.speed upper bound", "multiplier": 0.0,
             "objective_gain_per_unit": 0.0},
        ],
        "solver": {"name": "ipopt", "status": "Solve_Succeeded", "iterations": 27,
                   "starts": 8, "wall_time_s": 0.21},
        "objective": {"kind": "target velocity, then the largest smallest margin",
                      "value": 0.0},
        "spec": {"source": source, "sha256": hashlib.sha256(spec_text.encode()).hexdigest(),
                 "text": spec_text},
        "files": {"design": "design.json", "report": "report.html", "cad": "cad"},
    }


def tracking_document() -> dict:
    """Two synthetic runs on a circle (the shape ``brushdesign track`` saves)."""
    runs = []
    for speed in (0.035, 0.07):
        t = np.linspace(0.0, 20.0, 401)
        radius = 0.2
        phase = speed / radius * t
        ref_x, ref_y = radius * np.cos(phase), radius * np.sin(phase)
        controllers = {}
        for name, lag in (("mpc", 0.004), ("point", 0.015)):
            wobble = lag * (1 + speed * 10) * np.sin(3 * phase)
            x, y = (radius + wobble) * np.cos(phase - lag), (radius + wobble) * np.sin(phase - lag)
            error = np.hypot(x - ref_x, y - ref_y)
            solve = 0.0004 + 0.0001 * np.abs(np.sin(7 * t)) if name == "mpc" else 2e-6 + 0 * t
            controllers[name] = {
                "t": t.tolist(), "x": x.tolist(), "y": y.tolist(), "error": error.tolist(),
                "solve_times_s": solve.tolist(), "rms_error_m": float(np.sqrt(np.mean(error**2))),
                "max_error_m": float(error.max()), "solve_time_median_s": float(np.median(solve)),
                "solve_time_p95_s": float(np.percentile(solve, 95)), "infeasible_steps": 0,
            }
        runs.append({"speed_m_s": speed, "trajectory": "circle",
                     "reference": {"t": t.tolist(), "x": ref_x.tolist(), "y": ref_y.tolist()},
                     "controllers": controllers})
    return {"runs": runs}


def swarm_document() -> dict:
    """Two robots in a 1.2 m x 0.8 m rectangle ending at the centres of its halves."""
    steps = 60
    s = np.linspace(0.0, 1.0, steps)[:, None]
    starts = np.array([[0.1, 0.1], [0.2, 0.7]])
    ends = np.array([[0.3, 0.4], [0.9, 0.4]])
    paths = [(starts[i] + (ends[i] - starts[i]) * s).tolist() for i in range(2)]
    return {
        "robots": 2, "steps": steps,
        "domain_m": [1.2, 0.8],
        "positions_m": ends.tolist(),
        "start_positions_m": starts.tolist(),
        "cells": [[[0, 0], [0.6, 0], [0.6, 0.8], [0, 0.8]],
                  [[0.6, 0], [1.2, 0], [1.2, 0.8], [0.6, 0.8]]],
        "paths": paths,
        "coverage_cost": (0.2 * np.exp(-np.arange(steps) / 15.0) + 0.05).tolist(),
        "max_centroid_distance_m": 0.001, "collisions": 0,
    }


def write_parts(folder: Path) -> None:
    """Two STL parts (mm) and their parts.json, written through OutputDir."""
    out = OutputDir(folder)
    box = trimesh.creation.box(extents=(45.0, 50.0, 6.0))
    box.apply_translation(-box.bounds[0])
    mount = trimesh.creation.cylinder(radius=6.0, height=8.0, sections=48)
    mount.apply_translation(-mount.bounds[0])
    parts = []
    for name, mesh in (("body", box), ("brush mount", mount)):
        file_name = name.replace(" ", "-") + ".stl"
        out.write_bytes(file_name, mesh.export(file_type="stl"))
        parts.append({"name": name, "file": file_name, "volume_m3": mesh.volume * 1e-9,
                      "mass_kg": mesh.volume * 1e-9 * 1240.0, "print_time_s": 1800.0,
                      "thinnest_wall_m": 0.0012,
                      "bounding_box_mm": (mesh.bounds[1] - mesh.bounds[0]).tolist()})
    out.write_json("parts.json", {"parts": parts})


@pytest.fixture
def make_design(tmp_path):
    """Factory: ``make_design(name=None, status="optimal", extras=True) -> design.json path``."""

    def make(name: str | None = None, status: str = "optimal", extras: bool = True,
             folder: Path | None = None) -> Path:
        text = (ROOT / "specs" / "toothbrush-diffdrive.yaml").read_text("utf-8")
        if name is not None:
            text = text.replace("name: toothbrush-diffdrive", "name: " + json.dumps(name), 1)
        out = OutputDir(folder or tmp_path / "reports")
        document = design_document(text, DIFFDRIVE_VALUES, status=status)
        path = out.write_json("design.json", document)
        if extras:
            out.write_json("tracking.json", tracking_document())
            out.write_json("swarm.json", swarm_document())
            out.subdir("cad")
            write_parts(out.path / "cad")
        return path

    return make
