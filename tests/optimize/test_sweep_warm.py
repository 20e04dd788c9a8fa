"""Warm-started sweeps against independent multi-start solves."""

from __future__ import annotations

import numpy as np
import pytest

from brushdesign.optimize.sweep import Axis, parse_axis, run_sweep
from brushdesign.spec import load_spec

SPEC = "specs/toothbrush-diffdrive.yaml"


def _assert_same_optima(warm, cold):
    for a, b in zip(warm, cold, strict=True):
        assert a.status == b.status
        assert set(a.binding) == set(b.binding)
        assert a.design.keys() == b.design.keys()
        for key, value in b.design.items():
            assert a.design[key] == pytest.approx(value, rel=1e-6, abs=1e-12), key
        if b.velocity_m_s is not None:
            assert a.velocity_m_s == pytest.approx(b.velocity_m_s, rel=1e-6)


@pytest.mark.slow
@pytest.mark.parametrize(
    ("vary", "every", "count"),
    [
        # from 1.1 cm/s up the optimum keeps one set of binding constraints
        # (resonance, contact, speed)
        ("target.velocity=1.1cm/s:1.6cm/s:6", 1, 6),
        # every 4th point of the benchmark's grid below 1 cm/s: the starts reach two
        # local optima whose order changes (resonance and inclination binding against
        # contact and inclination binding); a warm start that followed one of them
        # alone keeps the worse one from 0.96 cm/s on
        ("target.velocity=0.8cm/s:1.6cm/s:200", 4, 14),
    ],
)
def test_warm_sweep_matches_independent_solves(vary, every, count):
    """Reference: an independent 8-start staged solve at every point (``warm=False``).

    The warm-started sweep must give the same status, the same binding constraints and
    every design variable within 1e-6 (relative), and it must actually warm-start some
    points (else the comparison would be vacuous).
    """
    spec = load_spec(SPEC)
    full = parse_axis(spec, vary)
    axis = Axis(full.path, full.values[::every][:count])
    warm = run_sweep(spec, [axis])
    cold = run_sweep(spec, [axis], warm=False)
    assert sum(p.warm for p in warm) >= 2
    assert not any(p.warm for p in cold)
    _assert_same_optima(warm, cold)


@pytest.mark.slow
def test_two_axis_grid_order_and_warm_rows():
    """Reference: ``itertools.product`` order of the axes (last axis fastest) and an
    independent 8-start solve at every point; a warm point's CSV row has the same keys
    as a fully solved one.  Along a row (the last axis) Newton's method starts from the
    straight-line extrapolation of the two points before; where the last axis wraps
    the parameters turn, and it starts from the neighbour."""
    spec = load_spec(SPEC)
    axes = [
        Axis("target.velocity", (0.012, 0.0125, 0.013)),
        Axis("robot.mass", (0.04, 0.0405, 0.041)),
    ]
    points = run_sweep(spec, axes)
    _assert_same_optima(points, run_sweep(spec, axes, warm=False))
    order = [(p.settings["target.velocity"], p.settings["robot.mass"]) for p in points]
    assert order == [(v, m) for v in axes[0].values for m in axes[1].values]
    rows = [p.row() for p in points]
    assert any(p.warm for p in points)
    assert all(r.keys() == rows[0].keys() for r in rows)
    assert np.all([p.status == "optimal" for p in points])
