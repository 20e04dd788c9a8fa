"""Sweeps and tolerance runs on a Dask cluster give the bytes of the in-process run."""

from __future__ import annotations

import pytest

from brushdesign.io import dumps_json
from brushdesign.optimize import sweep
from brushdesign.optimize.solve import DEFAULT_STARTS
from brushdesign.optimize.sweep import parse_axis, run_sweep, sweep_json
from brushdesign.spec import load_spec
from brushdesign.spec.loader import parse_spec
from brushdesign.tolerance import run_tolerance

TOLERANCED = """
name: dask-test
robot:
  layout: single
  mass: 60 g
  pivot_height: 12 mm
  motor_arm: 15 mm
  gravity_arm: 15 mm
  inertia_about_pivot: 2e-5 kg*m^2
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
  motor.unbalance: {relative_std: 0.05}
"""


@pytest.mark.slow
def test_sweep_and_tolerance_on_local_cluster_match_in_process(monkeypatch):
    """Reference: the same sweep and tolerance run in this process, chunk by chunk."""
    monkeypatch.setattr(sweep, "CHUNK", 3)  # several chunks on two workers
    spec = load_spec("specs/toothbrush-diffdrive.yaml")
    axes = [parse_axis(spec, "target.velocity=2cm/s:5cm/s:6")]
    here = dumps_json(sweep_json(spec, axes, run_sweep(spec, axes)))
    there = dumps_json(sweep_json(spec, axes, run_sweep(spec, axes, workers=2, processes=False)))
    assert here == there
    toleranced = parse_spec(TOLERANCED)
    monkeypatch.setattr("brushdesign.tolerance.analysis.CHUNK", 500)
    here = dumps_json(run_tolerance(toleranced, samples=2000, seed=4).to_json())
    there = dumps_json(
        run_tolerance(toleranced, samples=2000, seed=4, workers=2, processes=False).to_json()
    )
    assert here == there


def test_cli_default_starts_is_the_solver_default():
    """The sweep command's --starts default (kept light for --help) is the solver's."""
    from brushdesign.cli import sweep as cli_sweep

    assert cli_sweep.DEFAULT_STARTS == DEFAULT_STARTS
