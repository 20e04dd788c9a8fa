"""The compiled swarm passes (brushdesign.swarm.kernels) against the numpy step.

Reference everywhere: the numpy passes of :mod:`brushdesign.swarm.stepper` and
:mod:`brushdesign.swarm.contacts` (``SwarmStepper(..., fused=False)``), run on the
same random swarm.
"""

from __future__ import annotations

import numpy as np
import pytest

from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.swarm.contacts import contact_neighbours, count_overlaps, resolve_contacts
from brushdesign.swarm.filters import ContactFilter, FilterContext
from brushdesign.swarm.kernels import kernels
from brushdesign.swarm.stepper import SwarmConfig, SwarmStepper, coverage_commands, initial_state

pytestmark = pytest.mark.skipif(kernels() is None, reason="numba is not installed")


@pytest.fixture(scope="module")
def limits(diffdrive_design) -> DiffDriveLimits:
    return DiffDriveLimits.from_design(diffdrive_design)


def test_commands_match_the_numpy_coverage_law(limits):
    """Random points, headings and centroids: inside the box, on its edges, targets behind."""
    rng = np.random.default_rng(11)
    n = 5000
    points = rng.uniform(0.0, 1.0, size=(n, 2))
    headings = rng.uniform(-np.pi, np.pi, size=n)
    centroids = points + rng.normal(scale=0.05, size=(n, 2))
    centroids[:50] = points[:50]  # at the centroid already
    lookahead = 0.3 * limits.track_width
    expected = coverage_commands(points, headings, centroids, limits, 1.0, lookahead, 0.01)
    out = np.empty((n, 2))
    kernels()[1](
        points,
        headings,
        centroids,
        1.0,
        limits.side_speed_max,
        lookahead,
        limits.track_width,
        0.01,
        out,
        np.empty((0, 2)),
    )
    cap = limits.side_speed_max
    on_edge = np.any((expected == 0.0) | (expected == cap), axis=1)
    assert 0.2 * n < np.count_nonzero(on_edge) < n  # both branches are exercised
    np.testing.assert_allclose(out, expected, rtol=0.0, atol=1e-12)


def test_contact_passes_match_the_projection_with_rebuilds():
    """A crowded random start: many passes, and robots pushed past the list's skin."""
    rng = np.random.default_rng(5)
    context = FilterContext(0.02, 0.5, 0.4, 1e-3, 0.01, 0.04, 0.05, 0.05)
    axles = rng.uniform([0.0, 0.0], [0.5, 0.4], size=(120, 2))
    fused = ContactFilter(context)
    moved, contacts, collisions = fused.positions(axles)
    expected, expected_contacts = resolve_contacts(axles, 0.02, 0.5, 0.4)
    reference = contact_neighbours(0.02)
    resolve_contacts(axles, 0.02, 0.5, 0.4, neighbours=reference)
    assert fused.neighbours.builds == reference.builds > 1
    assert contacts == expected_contacts > 50
    assert collisions == count_overlaps(expected, 0.02, 1e-3) > 0
    np.testing.assert_allclose(moved, expected, rtol=0.0, atol=1e-12)


def test_pairs_of_each_robot_kept_with_the_list():
    """Each robot's pairs against a brute-force scan of the pair list (``np.nonzero``
    per robot); the kept table is built once per list and cleared by a rebuild, and
    the filter's moves over two calls match the numpy projection run the same way."""
    rng = np.random.default_rng(11)
    context = FilterContext(0.02, 0.5, 0.4, 1e-3, 0.01, 0.04, 0.05, 0.05)
    axles = rng.uniform([0.05, 0.05], [0.45, 0.35], size=(80, 2))
    fused = ContactFilter(context)
    reference = contact_neighbours(0.02)
    pairs = reference.rebuild(axles)
    first, incident = kernels()[5](len(axles), pairs)
    assert len(pairs) > 20
    for robot in range(len(axles)):
        expected = np.nonzero((pairs[:, 0] == robot) | (pairs[:, 1] == robot))[0]
        np.testing.assert_array_equal(incident[first[robot] : first[robot + 1]], expected)
    for _ in range(2):
        moved, contacts, _ = fused.positions(axles)
        kept = fused.neighbours.derived
        assert kept is not None
        np.testing.assert_array_equal(kept[1], kernels()[5](len(axles), fused.neighbours.pairs)[1])
        expected_moved, expected_contacts = resolve_contacts(
            axles, 0.02, 0.5, 0.4, neighbours=reference
        )
        assert contacts == expected_contacts > 0
        np.testing.assert_allclose(moved, expected_moved, rtol=0.0, atol=1e-12)
        axles = moved + rng.normal(0.0, 1e-3, moved.shape)
    fused.neighbours.rebuild(axles)
    assert fused.neighbours.derived is None


@pytest.mark.parametrize("gains", [False, True])
def test_fused_step_matches_the_numpy_step(diffdrive_design, limits, gains):
    """Forty steps of 300 robots (per-robot speed gains or none), step by step."""
    radius = float(diffdrive_design.spec.robot.body_radius)
    robots = 300
    speed_gains = (
        tuple(np.random.default_rng(3).uniform(0.7, 1.3, robots).tolist()) if gains else None
    )
    config = SwarmConfig(robots=robots, width=3.0, height=2.0, seed=7, speed_gains=speed_gains)
    lookahead = min(0.5 * limits.track_width, 0.75 * radius)
    dt = float(diffdrive_design.spec.control.step)
    steppers = [SwarmStepper(config, limits, radius, lookahead, dt, fused=f) for f in (True, False)]
    assert steppers[0].kernels is not None and steppers[1].kernels is None
    axles, headings = initial_state(config, radius)
    states = [(axles, headings, np.zeros((robots, 2))) for _ in steppers]
    touching = [0, 0]
    for _ in range(40):
        for k, stepper in enumerate(steppers):
            a, h, s = states[k]
            points = stepper.points(a, h)
            _, moments = stepper.partition(points)
            a, h, s, contacts, _ = stepper.move(a, h, s, points, moments.centroids)
            states[k] = (a, h, s)
            touching[k] += contacts
        for fused, reference in zip(states[0], states[1], strict=True):
            np.testing.assert_allclose(fused, reference, rtol=0.0, atol=1e-12)
    assert touching[0] == touching[1]
    assert np.max(np.abs(states[0][0] - axles)) > 0.01  # the robots did move


def test_one_call_move_is_commands_then_advance(limits):
    """Reference: the commands kernel then the numpy motor lag and arc
    (:func:`~brushdesign.swarm.stepper.advance`), the two passes the one call replaces."""
    from brushdesign.swarm.stepper import advance

    rng = np.random.default_rng(8)
    n = 400
    axles = rng.uniform(0.0, 1.0, size=(n, 2))
    headings = rng.uniform(-np.pi, np.pi, size=n)
    sides = rng.uniform(0.0, limits.side_speed_max, size=(n, 2))
    centroids = axles + rng.normal(scale=0.05, size=(n, 2))
    lookahead, dt = 0.3 * limits.track_width, 0.05
    turn = np.column_stack([np.cos(headings), np.sin(headings)])
    shape = (1.0, limits.side_speed_max, lookahead, limits.track_width, 0.01)
    commands = np.empty((n, 2))
    kernels()[1](axles, headings, centroids, *shape, commands, turn)
    expected = advance(axles, headings, sides, commands, limits, dt)
    tau = limits.time_constant
    decay = np.exp(-dt / tau)
    kept = axles.copy(), headings.copy(), sides.copy()
    got = kernels()[4](
        axles,
        headings,
        centroids,
        *shape,
        turn,
        axles,
        sides,
        np.empty(0),
        decay,
        tau / dt * (1.0 - decay),
        dt,
    )
    for value, reference in zip(got, expected, strict=True):
        np.testing.assert_allclose(value, reference, rtol=0.0, atol=1e-12)
    for value, before in zip((axles, headings, sides), kept, strict=True):
        np.testing.assert_array_equal(value, before)  # the inputs are kept
