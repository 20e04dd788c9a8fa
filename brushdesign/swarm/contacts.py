"""Disc contacts of a swarm: a Verlet neighbour list and a projection contact model.

Bodies are discs of one radius.  :func:`resolve_contacts` pushes overlapping
pairs apart along their line of centres and keeps the discs inside the walls
(brushbots bump and slide); :func:`count_overlaps` counts the pairs still
overlapping.  Both ask a :class:`NeighbourList` for the near pairs, which
rebuilds its KD-tree only after some disc has moved half its skin.
"""

from __future__ import annotations

import numpy as np
from scipy.spatial import cKDTree


class NeighbourList:
    """Pairs of robots that may be within ``reach`` of each other (a Verlet list).

    The pairs within ``reach + skin`` are found with a KD-tree and kept until
    some robot has moved more than ``skin / 2`` since; until then every pair
    nearer than ``reach`` is among them (two robots close in by at most
    ``skin``), so a query over the list is exact.

    Parameters
    ----------
    reach : float [m]     largest distance asked for
    skin : float [m]      margin, > 0
    """

    def __init__(self, reach: float, skin: float) -> None:
        self.reach = reach
        self.skin = skin
        self.builds = 0
        self._anchor: np.ndarray | None = None
        self._pairs = np.empty((0, 2), dtype=np.intp)
        #: Per-list data a user derives from the pairs (the compiled contact passes
        #: keep each robot's pairs here); cleared at every rebuild.
        self.derived: tuple[np.ndarray, ...] | None = None

    @property
    def anchor(self) -> np.ndarray | None:
        """The positions (n, 2) [m] at the last rebuild (None before the first)."""
        return self._anchor

    def candidates(self, positions: np.ndarray) -> np.ndarray:
        """Pairs ``(i, j)``, ``i < j``, holding every pair nearer than ``reach``; (m, 2)."""
        anchor = self._anchor
        if anchor is not None and len(anchor) == len(positions):
            moved = positions - anchor
            if np.max(moved[:, 0] ** 2 + moved[:, 1] ** 2) < (0.5 * self.skin) ** 2:
                return self._pairs
        return self.rebuild(positions)

    def rebuild(self, positions: np.ndarray) -> np.ndarray:
        """Rebuild the list at ``positions`` (n, 2) [m] now; returns the pairs, as
        :meth:`candidates`."""
        self._anchor = positions.copy()
        self._pairs = (
            cKDTree(positions)
            .query_pairs(self.reach + self.skin, output_type="ndarray")
            .astype(np.intp)
        )
        self.builds += 1
        self.derived = None
        return self._pairs

    @property
    def pairs(self) -> np.ndarray:
        """The pairs of the last rebuild (m, 2), without checking who has moved."""
        return self._pairs

    def pairs_within(self, positions: np.ndarray, distance: float) -> tuple[np.ndarray, ...]:
        """Pairs at most ``distance`` (<= ``reach``) apart: ``(pairs (m, 2), offsets (m, 2))``.

        ``offsets`` are ``positions[j] - positions[i]`` [m].
        """
        if distance > self.reach:
            raise ValueError(f"distance {distance!r} m beyond the list's reach {self.reach!r} m")
        pairs = self.candidates(positions)
        offset = positions[pairs[:, 1]] - positions[pairs[:, 0]]
        near = offset[:, 0] ** 2 + offset[:, 1] ** 2 <= distance**2
        return pairs[near], offset[near]


def contact_neighbours(radius: float) -> NeighbourList:
    """The neighbour list of the contact model for discs of ``radius`` [m] (skin ``2 radius``)."""
    return NeighbourList(2.0 * radius, 2.0 * radius)


def resolve_contacts(
    positions,
    radius: float,
    width: float,
    height: float,
    iterations: int = 50,
    neighbours: NeighbourList | None = None,
) -> tuple[np.ndarray, int]:
    """Push overlapping discs apart and inside the walls (projection contact model).

    Each pass moves both discs of every overlapping pair half the overlap
    apart along their line of centres (coincident centres: along ``+x``),
    then clips them inside the walls; passes repeat until no pair overlaps
    or ``iterations`` passes.  ``neighbours`` (a list made by
    :func:`contact_neighbours`, kept from step to step) only saves work.

    Returns the new positions (n, 2) [m] and the number of pairs in contact
    before the projection.
    """
    neighbours = neighbours or contact_neighbours(radius)
    low = np.array([radius, radius])
    high = np.array([width, height]) - radius
    positions = np.clip(positions, low, high)
    n = len(positions)
    contacts = -1
    for _ in range(iterations):
        pairs, offset = neighbours.pairs_within(positions, 2 * radius * (1 - 1e-12))
        if contacts < 0:
            contacts = len(pairs)
        if not len(pairs):
            break
        distance = np.hypot(offset[:, 0], offset[:, 1])
        apart = distance > 0
        push = 0.5 * (2 * radius - distance) * (1 + 1e-9) / np.where(apart, distance, 1.0)
        push_x = np.where(apart, offset[:, 0] * push, push)
        push_y = np.where(apart, offset[:, 1] * push, 0.0)
        shift = np.empty((n, 2))
        shift[:, 0] = np.bincount(pairs[:, 1], push_x, n) - np.bincount(pairs[:, 0], push_x, n)
        shift[:, 1] = np.bincount(pairs[:, 1], push_y, n) - np.bincount(pairs[:, 0], push_y, n)
        positions = np.clip(positions + shift, low, high)
    return positions, max(contacts, 0)


def count_overlaps(
    positions, radius: float, tolerance: float, neighbours: NeighbourList | None = None
) -> int:
    """Pairs whose discs overlap by more than ``tolerance`` [m]."""
    neighbours = neighbours or contact_neighbours(radius)
    return len(neighbours.pairs_within(positions, 2 * radius - tolerance)[0])
