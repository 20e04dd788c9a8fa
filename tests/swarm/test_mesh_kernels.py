"""The compiled cells of a kept triangulation (brushdesign.swarm.mesh_kernels).

References: the numpy implementation of the same algorithm
(``CellTracker(..., fused=False)`` and :func:`brushdesign.swarm.coverage.cell_moments`),
which the compiled kernels must reproduce bit for bit, and ``numpy.add.reduceat``
for the pairwise sums; the numpy tracker itself is checked against fresh qhull
triangulations and GEOS in ``test_coverage_cells.py``.
"""

from __future__ import annotations

import numpy as np
import pytest

from brushdesign.swarm.cell_tracking import CellTracker
from brushdesign.swarm.coverage import UniformDensity, cell_moments, voronoi_cells
from brushdesign.swarm.mesh_kernels import mesh_kernels

pytestmark = pytest.mark.skipif(mesh_kernels() is None, reason="numba is not installed")


def _drift(seed: int, n: int, width: float, height: float, steps: int, speed: float):
    """Positions of ``n`` generators drifting and bouncing off the walls, step by step."""
    rng = np.random.default_rng(seed)
    box = np.array([width, height])
    margin = 1e-3 * min(width, height)
    points = rng.uniform(margin, box - margin, (n, 2))
    velocity = rng.normal(0.0, speed, (n, 2))
    for step in range(steps):
        if step % 37 == 36:  # a few generators jump: many flips, or a rebuild
            jumpers = rng.choice(n, max(1, n // 20), replace=False)
            points[jumpers] = rng.uniform(margin, box - margin, (len(jumpers), 2))
        points = points + velocity
        bounce = (points < margin) | (points > box - margin)
        velocity = np.where(bounce, -velocity, velocity)
        points = np.clip(points, margin, box - margin)
        yield points


@pytest.mark.parametrize(
    ("seed", "n", "width", "height", "speed", "max_rounds"),
    [
        (1, 30, 1.2, 0.8, 0.004, 30),
        (2, 300, 3.0, 2.0, 0.002, 30),
        (3, 120, 1.0, 1.0, 0.0005, 2),  # two rounds allowed: the repair often gives up
    ],
)
def test_compiled_repair_equals_the_numpy_tracker(seed, n, width, height, speed, max_rounds):
    """Same cells (every corner, bit for bit), same flips, reuses and rebuilds.

    Reference: ``CellTracker(fused=False)`` on the same positions.  The
    generators drift, bounce off the walls and now and then jump, so edges
    flip in several rounds, mirror images go missing (corners leave the
    rectangle) and triangles turn over; the test fails unless both trackers
    reuse their triangulation, flip edges and rebuild.
    """
    compiled = CellTracker(width, height, max_rounds=max_rounds, fused=True)
    reference = CellTracker(width, height, max_rounds=max_rounds, fused=False)
    assert compiled.repair is not None and reference.repair is None
    for points in _drift(seed, n, width, height, 150, speed):
        ours, theirs = compiled.cells(points), reference.cells(points)
        np.testing.assert_array_equal(ours.offsets, theirs.offsets)
        np.testing.assert_array_equal(ours.cell_index, theirs.cell_index)
        np.testing.assert_array_equal(ours.vertices, theirs.vertices)
        np.testing.assert_array_equal(ours.next_vertex(), theirs.next_vertex())
        masses, centroids, costs = compiled.uniform_moments(ours)
        expected = cell_moments(theirs, UniformDensity())
        np.testing.assert_array_equal(masses, expected.masses)
        np.testing.assert_array_equal(centroids, expected.centroids)
        np.testing.assert_array_equal(costs, expected.costs)
    counts = [(t.rebuilds, t.reuses, t.flips) for t in (compiled, reference)]
    assert counts[0] == counts[1]
    rebuilds, reuses, flips = counts[0]
    assert rebuilds > 1 and reuses > 50 and flips > 100


def test_compiled_uniform_moments_equal_numpy_on_many_sided_cells():
    """Masses, centroids and costs bit for bit, cells of 3 to over 30 corners.

    Reference: :func:`cell_moments` with the uniform density (shoelace sums by
    ``numpy.add.reduceat``, whose pairwise summation starts at nine corners).
    A ring of generators around a centre gives the centre a cell of as many
    corners as the ring has generators.
    """
    rng = np.random.default_rng(6)
    moments = mesh_kernels()[1]
    sides = []
    for ring in (5, 9, 12, 17, 33):
        angle = np.linspace(0, 2 * np.pi, ring, endpoint=False) + rng.uniform(0, 0.1)
        ring_points = 0.5 + 0.3 * np.column_stack([np.cos(angle), np.sin(angle)])
        others = rng.uniform(0.02, 0.98, (60, 2))
        others = others[np.hypot(*(others - 0.5).T) > 0.4]  # outside the ring
        points = np.vstack([[0.5, 0.5], ring_points, others])
        cells = voronoi_cells(points, 1.0, 1.0)
        sides.append(cells.offsets[1] - cells.offsets[0])
        masses, centroids, costs = moments(
            cells.generators, cells.vertices, cells.cell_index, cells.offsets
        )
        expected = cell_moments(cells, UniformDensity())
        np.testing.assert_array_equal(masses, expected.masses)
        np.testing.assert_array_equal(centroids, expected.centroids)
        np.testing.assert_array_equal(costs, expected.costs)
    assert min(sides) <= 8 and max(sides) >= 30


def test_pairwise_sum_equals_reduceat():
    """``numpy.add.reduceat`` over one run: its first term plus the pairwise rest.

    Reference: numpy itself, on runs of 1 to 300 terms and a few long ones
    (the split into halves above 128), over 60 orders of magnitude.
    """
    from brushdesign.swarm import mesh_kernels as module

    rng = np.random.default_rng(2)
    for count in [*range(1, 300), 1000, 4097, 20000]:
        values = rng.standard_normal((count, 4)) * np.exp(rng.uniform(-30, 30, (count, 1)))
        expected = np.add.reduceat(values, [0], axis=0)[0]
        ours = [values[0, c] + module._pairwise_sum(values, 1, count - 1, c) for c in range(4)]
        np.testing.assert_array_equal(ours, expected)
