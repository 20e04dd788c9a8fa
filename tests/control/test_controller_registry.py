"""The controller registry: a controller registered in the test runs in closed loop.

The extra controller is a few lines (the worked example of CONTRIBUTING.md):
a proportional correction of the reference's side speeds from the measured
pose.  Its plant is the perturbed simulated robot (side gain error, noise,
latency, stick-slip steps), not the controller's model.
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

from brushdesign.cli.track import CONTROLLER_CHOICES
from brushdesign.control import registry
from brushdesign.control.registry import Command, ControllerEntry, LoopContext
from brushdesign.control.simulate import simulate_tracking, tracking_design
from brushdesign.control.trajectories import resolve_trajectory
from brushdesign.formats.tracking import read_tracking, tracking_document
from brushdesign.io import dumps_json
from brushdesign.spec.loader import parse_spec


class SideCorrection:
    """Reference side speeds plus a correction proportional to the pose error."""

    solves_qp = False
    infeasible_steps = 0

    def __init__(self, context: LoopContext, along: float = 1.0, across: float = 20.0) -> None:
        assert context.layout == "differential"
        self.context, self.along, self.across = context, along, across
        self.saturated_steps = 0
        self.description = f"side-speed correction (gains {along:g}, {across:g})"

    def command(self, k: int, t: float, measured: np.ndarray, heading: float) -> Command:
        c = self.context
        width, top = c.limits.track_width, c.limits.side_speed_max
        goal, sides = c.reference_states[k], c.reference_sides[k]
        error = goal[:2] - measured[:2]
        psi = measured[2]
        forward = error @ np.array([math.cos(psi), math.sin(psi)])
        lateral = error @ np.array([-math.sin(psi), math.cos(psi)])
        v = 0.5 * (sides[0] + sides[1]) + self.along * forward
        w = (sides[1] - sides[0]) / width + self.across * lateral
        wanted = np.array([v - 0.5 * w * width, v + 0.5 * w * width])
        out = np.clip(wanted, 0.0, top)
        self.saturated_steps += int(not np.allclose(out, wanted))
        return Command(sides=out, saturated=not np.allclose(out, wanted))


@pytest.fixture
def design(diffdrive_text):
    return tracking_design(parse_spec(diffdrive_text, "registry-test.yaml"))


def test_a_registered_controller_runs_in_closed_loop(design, monkeypatch):
    """Reference: the same law with zero gains (open loop on the reference's side speeds)
    run on the same perturbed plant; closing the loop must track clearly better."""
    monkeypatch.setitem(
        registry.CONTROLLERS,
        "correction",
        ControllerEntry("correction", "side-speed correction", "#9c36b5", SideCorrection),
    )
    monkeypatch.setitem(
        registry.CONTROLLERS,
        "open-loop",
        ControllerEntry(
            "open-loop", "reference side speeds", "#c2255c", lambda c: SideCorrection(c, 0.0, 0.0)
        ),
    )
    trajectory = resolve_trajectory("circle", 0.02, 0.1)
    result = simulate_tracking(design, trajectory, ("correction", "open-loop", "point"))
    closed, open_ = result.runs["correction"], result.runs["open-loop"]
    assert closed.iterations is None and closed.description.startswith("side-speed correction")
    rms_closed = closed.metrics()["rms_error_m"]
    rms_open = open_.metrics()["rms_error_m"]
    assert math.isfinite(rms_closed) and rms_closed < 0.5 * rms_open
    assert rms_closed < 0.2 * 0.1  # within a fifth of the circle's radius
    # the new controller goes through tracking.json like the built-in ones
    document = read_tracking(json.loads(dumps_json(tracking_document([result]))))
    saved = document.runs[0].controllers["correction"]
    assert saved.description == closed.description and saved.iterations is None
    assert saved.stats["rms_error_m"] == pytest.approx(rms_closed)


def test_the_track_choices_and_the_report_read_the_registry():
    from brushdesign.report.figures_runs import _color, _label

    assert set(CONTROLLER_CHOICES) == {*registry.CONTROLLERS, "both", "all"}
    assert CONTROLLER_CHOICES["all"] == tuple(registry.CONTROLLERS)
    for key, entry in registry.CONTROLLERS.items():
        assert _color(key, 0) == entry.colour and _label(key) == entry.label


def test_an_unknown_controller_is_named(design):
    from brushdesign.errors import SpecError

    with pytest.raises(SpecError, match="unknown controller 'nope'"):
        simulate_tracking(design, resolve_trajectory("circle", 0.02, 0.1), ("mpc", "nope"))
