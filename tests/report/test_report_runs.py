"""The report's tracking and swarm sections read exactly what ``track`` and ``swarm`` write.

The files come from the real commands (``companions`` and ``run_companions`` in
conftest.py run them through ``main(argv)``), so a key renamed or dropped by
either writer fails here instead of leaving a section quietly empty.
"""

from __future__ import annotations

import copy
import json
import re

import pytest

from brushdesign.errors import DesignFileError
from brushdesign.report import render_report
from brushdesign.report.runs import CONTROLLER_STATS, swarm_run, tracking_runs

from .conftest import SWARM_OPTIONS, run_companions


def test_tracking_reader_takes_every_run_track_writes(companions):
    """Reference: the fixture's speed list of ``track`` (0.5 and 1 cm/s) and its step count."""
    tracking, _ = companions
    runs = tracking_runs(tracking)
    # the speed is the sampled path's length over its duration (a polygon inside the arc)
    assert [run["speed_m_s"] for run in runs] == pytest.approx([0.005, 0.01], rel=1e-4)
    for run in runs:
        n = len(run["t"])
        assert n > 10 and len(run["reference"][0]) == n
        assert run["t"][1] - run["t"][0] == pytest.approx(tracking["step_s"])
        assert set(run["controllers"]) == {"mpc", "point"}
        for ctrl in run["controllers"].values():
            assert len(ctrl["xy"][0]) == len(ctrl["error"]) == n
            assert set(CONTROLLER_STATS) <= set(ctrl["stats"])
            assert ctrl["stats"]["steps"] == n - 1
            assert ctrl["solve_times"] is None  # wall clock is not saved by default
        iterations = run["controllers"]["mpc"]["iterations"]
        assert len(iterations) == n - 1 and min(iterations) >= 1
        assert run["controllers"]["point"]["iterations"] is None  # no QP to count
    # the faster reference is the harder one to follow
    assert (
        runs[1]["controllers"]["mpc"]["stats"]["rms_error_m"]
        > runs[0]["controllers"]["mpc"]["stats"]["rms_error_m"]
    )


def test_swarm_reader_takes_what_swarm_writes(companions):
    _, swarm = companions
    run = swarm_run(swarm)
    robots = int(SWARM_OPTIONS[SWARM_OPTIONS.index("--robots") + 1])
    assert len(run["cells"]) == len(run["paths"]) == robots
    assert len(run["final"][0]) == len(run["start"][0]) == robots
    assert run["domain"] == pytest.approx((1.2, 0.8))
    assert len(run["cost"]) == run["stats"]["steps"] + 1
    assert run["stats"]["robots"] == robots


def test_saved_timings_are_shown(tmp_path):
    """``track --save-timings``: the report shows the file's wall-clock figures."""
    tracking, _ = run_companions(
        tmp_path, "--speed", "7cm/s", "--controller", "mpc", "--save-timings"
    )
    (run,) = tracking_runs(tracking)
    mpc = run["controllers"]["mpc"]
    assert len(mpc["solve_times"]) == mpc["stats"]["steps"]
    assert mpc["stats"]["solve_time_p95_s"] >= mpc["stats"]["solve_time_median_s"] > 0
    html = render_report(tmp_path / "design.json")
    for figure_id in (
        "fig-tracking-paths",
        "fig-tracking-error",
        "fig-solver-iterations",
        "fig-solve-times",
    ):
        assert f'id="{figure_id}"' in html
    assert "holds wall-clock solve times" in html
    assert "one reference speed only" in html


def test_report_shows_both_speeds_and_says_timings_are_not_saved(make_design):
    html = render_report(make_design())
    assert "reference speeds 0.5 and 1 cm/s" in html
    assert 'id="fig-solve-times"' not in html
    assert "printed by &#39;brushdesign track&#39; and not saved" in html
    rows = re.findall(r"<tr><td class=\"num\">([0-9.]+)</td><td class=\"\">(\w+)</td>", html)
    assert rows == [("0.5", "mpc"), ("0.5", "point"), ("1", "mpc"), ("1", "point")]
    (paths,) = re.findall(r'data-target="fig-tracking-paths">(.*?)</script>', html, re.DOTALL)
    titles = [a["text"] for a in json.loads(paths)["layout"]["annotations"]]
    assert titles == ["reference speed 0.5 cm/s", "reference speed 1 cm/s"]


@pytest.mark.parametrize(
    "damage, named",
    [
        (
            lambda d: d["runs"][1]["controllers"]["mpc"].pop("error_m"),
            "runs[1].controllers.mpc.error_m: is missing",
        ),
        (
            lambda d: d["runs"][0].__setitem__("t_s", d["runs"][0]["t_s"][:-1]),
            "runs[0].reference_x_m: has",
        ),
        (lambda d: d.__setitem__("format", 1), "format: is 1"),
    ],
)
def test_a_tracking_file_of_another_shape_is_named(companions, damage, named):
    tracking = copy.deepcopy(companions[0])
    damage(tracking)
    with pytest.raises(DesignFileError, match=re.escape(named)):
        tracking_runs(tracking)


def test_an_unreadable_tracking_file_leaves_the_section_saying_why(make_design):
    path = make_design()
    tracking_file = path.parent / "tracking.json"
    document = json.loads(tracking_file.read_text())
    del document["runs"][0]["reference_x_m"]
    tracking_file.write_text(json.dumps(document))
    html = render_report(path)
    assert "tracking.json: runs[0].reference_x_m: is missing" in html
    assert 'id="fig-tracking-paths"' not in html and 'id="fig-swarm"' in html
