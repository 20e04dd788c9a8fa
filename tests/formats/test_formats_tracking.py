"""tracking.json: the writer's object read back by the strict reader, field by field.

Reference: the plain arrays handed to the writer (rounded to 9 significant
digits, as the file keeps them).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field

import numpy as np
import pytest

from brushdesign.errors import DesignFileError
from brushdesign.formats.tracking import (
    CONTROLLER_STATS,
    TRACKING_FORMAT,
    read_tracking,
    tracking_document,
)
from brushdesign.io import dumps_json


@dataclass(frozen=True)
class _Trajectory:
    name: str = "circle"


@dataclass(frozen=True)
class _Run:
    description: str
    t: np.ndarray
    positions: np.ndarray
    errors: np.ndarray
    motor_speeds: np.ndarray
    iterations: np.ndarray | None
    solve_times: np.ndarray

    def metrics(self) -> dict:
        return {
            "rms_error_m": float(np.sqrt(np.mean(self.errors**2))),
            "max_error_m": float(self.errors.max()),
            "final_error_m": float(self.errors[-1]),
            "steps": len(self.t) - 1,
            "infeasible_steps": 0,
            "saturated_steps": 1,
            "outside_validity_substeps": 0,
        }

    def timing(self) -> dict:
        return {
            "solve_time_median_s": float(np.median(self.solve_times)),
            "solve_time_p95_s": float(np.percentile(self.solve_times, 95)),
        }


@dataclass(frozen=True)
class _Result:
    runs: dict
    reference: np.ndarray
    speed: float = 0.035
    name: str = "round-trip"
    layout: str = "differential"
    step: float = 0.05
    trajectory: _Trajectory = field(default_factory=_Trajectory)
    limits: dict = field(default_factory=lambda: {"side_speed_max_m_s": 0.1, "limit": "liftoff"})
    plant: dict = field(default_factory=lambda: {"kind": "perturbed", "seed": 3})


def _result(speed: float) -> _Result:
    rng = np.random.default_rng(7)
    t = 0.05 * np.arange(6)
    xy = rng.normal(size=(6, 2)) * 0.1
    runs = {
        name: _Run(
            f"{name} law",
            t,
            xy + 1e-3 * i,
            np.abs(rng.normal(size=6)) * 1e-3,
            rng.uniform(500, 1400, 6),
            iterations,
            rng.uniform(1e-5, 1e-4, 5),
        )
        for i, (name, iterations) in enumerate((("mpc", np.arange(1, 6)), ("point", None)))
    }
    return _Result(runs, xy / 3.0, speed=speed)


@pytest.mark.parametrize("timings", [False, True])
def test_round_trip(timings):
    results = [_result(0.035), _result(0.07)]
    verdicts = [{"followed": True, "reasons": []}, {"followed": False, "reasons": ["slow"]}]
    text = dumps_json(
        tracking_document(results, timings=timings, design_sha256="ab" * 32, verdicts=verdicts)
    )
    assert text == dumps_json(
        tracking_document(results, timings=timings, design_sha256="ab" * 32, verdicts=verdicts)
    )
    data = json.loads(text)
    assert data["format"] == TRACKING_FORMAT
    document = read_tracking(data)
    assert (document.name, document.layout, document.trajectory) == (
        "round-trip",
        "differential",
        "circle",
    )
    assert document.step == 0.05 and document.timings is timings
    assert document.design_sha256 == "ab" * 32 and document.plant["seed"] == 3
    for result, run, verdict in zip(results, document.runs, verdicts, strict=True):
        assert run.speed == result.speed and dict(run.verdict) == verdict
        np.testing.assert_allclose(run.reference_x, result.reference[:, 0], rtol=1e-8)
        assert list(run.controllers) == ["mpc", "point"]
        for name, saved in run.controllers.items():
            written = result.runs[name]
            assert saved.description == written.description
            np.testing.assert_allclose(saved.x, written.positions[:, 0], rtol=1e-8)
            np.testing.assert_allclose(saved.error, written.errors, rtol=1e-8)
            np.testing.assert_allclose(saved.motor_speed, written.motor_speeds, rtol=1e-8)
            assert set(CONTROLLER_STATS) <= set(saved.stats)
            assert (saved.solve_times is not None) is timings
            assert ("solve_time_p95_s" in saved.stats) is timings
        assert run.controllers["mpc"].iterations == (1, 2, 3, 4, 5)
        assert run.controllers["point"].iterations is None
    with pytest.raises(AttributeError):
        document.name = "other"  # frozen


@pytest.mark.parametrize(
    "damage, named",
    [
        (lambda d: d.pop("layout"), "layout: is missing"),
        (
            lambda d: d["runs"][0]["controllers"]["point"].pop("controller"),
            "runs[0].controllers.point.controller: is missing",
        ),
        (
            lambda d: d["runs"][0]["controllers"]["mpc"]["motor_speed_rad_s"].pop(),
            "runs[0].controllers.mpc.motor_speed_rad_s: has 5 values, expected 6",
        ),
        (lambda d: d.__setitem__("design_sha256", 3), "design_sha256: has the wrong type"),
        (lambda d: d.__setitem__("format", 3), "format: is 3"),
    ],
)
def test_reader_names_what_is_wrong(damage, named):
    data = json.loads(dumps_json(tracking_document([_result(0.035)])))
    damage(data)
    with pytest.raises(DesignFileError, match=named.replace("[", r"\[").replace("]", r"\]")):
        read_tracking(data)
