"""Voronoi cells of moving generators: one triangulation kept and repaired by edge flips.

Between two steps of a swarm the generators move a few millimetres, so the
Delaunay triangulation of the generators and their mirror images (see
:mod:`brushdesign.swarm.voronoi`) changes by a few edge flips, or not at
all.  :class:`CellTracker` keeps the last triangulation and, for the new
positions of the same points (the same mirror images of the same
generators):

1. checks that it is still a triangulation of their convex hull: every
   triangle counter-clockwise with a non-negligible area.  The hull is the
   fixed square of the four frame points (see ``voronoi._mirrors``), so the
   triangles then cover it exactly once (the covering number of a point is
   the winding number of the boundary, 1);
2. flips every edge that is not locally Delaunay (Lawson's algorithm, in
   rounds of flips that share no triangle or neighbour) until all are.  A
   triangulation of the hull whose edges are all locally Delaunay is the
   Delaunay triangulation (the Delaunay lemma; de Berg et al., Computational
   Geometry, Thm 9.8);
3. takes the circumcentres around each generator as its cell's corners and
   checks, as the fresh computation does, that they lie in the rectangle
   (which makes the cells those of the generators clipped to the rectangle).

If a check fails it triangulates afresh (:func:`voronoi.triangulated_cells`).
The cells are then those of :func:`voronoi.voronoi_cells` up to rounding
and to the tie tolerance of step 2: an edge counts as locally Delaunay when
the in-circle determinant is at most ``1e-12 (|a-d|^2 + |b-d|^2 + |c-d|^2)^2``
(mirror images make co-circular quadruples exactly, and either diagonal of
those gives the same corner), which moves a corner by about ``1e-12`` of the
local spacing.  The corners of a cell may start at another corner of the
same polygon than the fresh computation's.

With ``fused`` (the default) steps 1-3 and the cells' uniform moments run in one
compiled call of :mod:`brushdesign.swarm.mesh_kernels`, which gives the numpy
version's cells and moments bit for bit; the numpy version stays as its reference.
"""

from __future__ import annotations

import numpy as np

from brushdesign.swarm.mesh_kernels import REPAIRED, mesh_kernels
from brushdesign.swarm.voronoi import Cells, Fans, Triangulation, triangulated_cells

#: In-circle determinants below this share of their scale count as co-circular.
INCIRCLE_TOLERANCE = 1e-12
#: Triangles of less than this share of ``(width + height)^2`` (twice their area) are flat.
ORIENTATION_TOLERANCE = 1e-13


class CellTracker:
    """Cells of generators that move a little between calls (same count each call).

    Parameters
    ----------
    width, height : float [m]   the rectangle ``[0, width] x [0, height]``
    max_rounds : int            flip rounds before triangulating afresh
    fused : bool                the repair (orientation check, flips, fans, corners) in one
                                compiled call of :mod:`brushdesign.swarm.mesh_kernels` (same
                                numbers); False: numpy

    Attributes
    ----------
    rebuilds, reuses, flips : int
        Fresh triangulations, calls answered from the kept one, edges flipped.
    """

    def __init__(
        self, width: float, height: float, max_rounds: int = 30, fused: bool = True
    ) -> None:
        compiled = mesh_kernels() if fused else None
        self.repair = compiled[0] if compiled is not None else None
        self.moments = compiled[1] if compiled is not None else None
        self.built_fans = compiled[2] if compiled is not None else None
        self._moments: tuple | None = None
        self.width = width
        self.height = height
        self.max_rounds = max_rounds
        self.rebuilds = self.reuses = self.flips = 0
        self._mesh: _Mesh | None = None

    def cells(self, points: np.ndarray) -> Cells:
        """The cells of ``points`` (n, 2) [m], as :func:`voronoi.voronoi_cells`.

        Raises
        ------
        ValueError
            As :func:`voronoi.voronoi_cells`.
        """
        points = np.asarray(points, dtype=float)
        mesh = self._mesh
        if (
            mesh is not None
            and points.shape == (mesh.n, 2)
            and (
                self.repair is not None  # the compiled repair checks this itself
                or ((points > 0) & (points < [self.width, self.height])).all()
            )
        ):
            cells = self._repaired(mesh, points)
            if cells is not None:
                self.reuses += 1
                return cells
        cells, triangulation = triangulated_cells(points, self.width, self.height)
        mesh = _Mesh(triangulation, points, self.width, self.height, self.built_fans)
        self._mesh = mesh if mesh.reusable else None
        self.rebuilds += 1
        return cells

    def _repaired(self, mesh: _Mesh, points: np.ndarray) -> Cells | None:
        if self.repair is not None:
            return self._repaired_compiled(mesh, points)
        augmented = mesh.triangulation.points(points)
        if not mesh.positively_oriented(augmented):
            return None
        for _ in range(self.max_rounds):
            flipped = mesh.flip_round(augmented)
            if not flipped:
                break
            self.flips += flipped
        else:
            return None
        return mesh.fans(augmented, points).cells(
            mesh.simplices, augmented, points, self.width, self.height
        )

    def _repaired_compiled(self, mesh: _Mesh, points: np.ndarray) -> Cells | None:
        """:meth:`_repaired` in one compiled call (the mesh is repaired in place)."""
        assert self.repair is not None  # only called with the compiled repair
        triangulation = mesh.triangulation
        status, flips, mesh.fan_triangle, mesh.fan_offsets, *cells, masses, centroids, costs = (
            self.repair(
                points,
                triangulation.source,
                triangulation.sign,
                triangulation.shift,
                mesh.simplices,
                mesh.neighbors,
                mesh.fan_triangle,
                mesh.fan_offsets,
                mesh.corner_of,
                mesh.flat_area,
                self.max_rounds,
                self.width,
                self.height,
                INCIRCLE_TOLERANCE,
                *mesh.scratch,
            )
        )
        self.flips += flips
        if status != REPAIRED:
            return None
        result = Cells(points.copy(), *cells)
        self._moments = (result, (masses, centroids, costs))
        return result

    def uniform_moments(self, cells: Cells) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """``(masses, centroids, costs)`` of ``cells`` with the uniform density, as
        :func:`brushdesign.swarm.coverage.cell_moments` (compiled; kept from the
        repair that made these cells).  Needs ``fused``."""
        if self._moments is not None and self._moments[0] is cells:
            return self._moments[1]
        assert self.moments is not None  # only called with the compiled kernels
        return self.moments(cells.generators, cells.vertices, cells.cell_index, cells.offsets)


class _Mesh:
    """A counter-clockwise triangulation with its interior edges, for flipping."""

    def __init__(
        self,
        triangulation: Triangulation,
        points: np.ndarray,
        width: float,
        height: float,
        built_fans=None,
    ) -> None:
        self.n = len(points)
        augmented = triangulation.points(points)
        self.triangulation = triangulation.counter_clockwise(augmented)
        self.simplices = self.triangulation.simplices
        self.neighbors = self.triangulation.neighbors
        frame = np.flatnonzero((triangulation.sign == 0).all(axis=1))
        hull = self.simplices[np.nonzero(self.neighbors == -1)[0]]
        # the hull must be the fixed frame square: its four edges, between frame corners
        self.reusable = len(hull) == 4 and bool(np.isin(hull, frame).sum() == 8)
        self.flat_area = ORIENTATION_TOLERANCE * (width + height) ** 2
        #: a triangle of each triangulated point (-1: in none), for walks around it
        self.corner_of = np.full(len(augmented), -1, np.intp)
        self.corner_of[self.simplices] = np.arange(len(self.simplices))[:, None]
        triangles = len(self.simplices)
        self.scratch = (  # the compiled repair's work arrays, kept from step to step
            np.empty((8, 3 * triangles + 1), np.intp),
            np.zeros(len(augmented), bool),
            np.empty((triangles, 2)),
        )
        self._changed: list[np.ndarray] = []
        if built_fans is not None:  # the compiled repair's fans (corners' triangles, offsets)
            self.fan_triangle, self.fan_offsets = built_fans(
                augmented, self.simplices, self.neighbors, points, self.corner_of
            )
            self.reusable = self.reusable and len(self.fan_offsets) == self.n + 1
            return
        self._fans = Fans.build(self.simplices, augmented, points)
        self.fan_triangle = self._fans.triangle.astype(np.intp)
        self.fan_offsets = np.zeros(self.n + 1, np.intp)
        np.cumsum(self._fans.counts, out=self.fan_offsets[1:])
        self._edges()

    def _edges(self) -> None:
        """Each interior edge once: triangles ``t`` (corners ``a, b, c``) and ``s`` (apex ``d``).

        ``a`` is corner ``k`` of ``t``, opposite the shared edge ``b-c``; ``d`` is corner
        ``j`` of ``s``.
        """
        simplices, neighbors = self.simplices, self.neighbors
        t, k = np.nonzero(neighbors > np.arange(len(neighbors))[:, None])
        s = neighbors[t, k]
        j = np.argmax(neighbors[s] == t[:, None], axis=1)
        corners = (
            simplices[t, k],
            simplices[t, (k + 1) % 3],
            simplices[t, (k + 2) % 3],
            simplices[s, j],
        )
        self.edge = (t, k, s, j, *corners)

    def positively_oriented(self, augmented: np.ndarray) -> bool:
        """Whether every triangle is counter-clockwise (and not flat) at these positions.

        The hull is the fixed frame square, convex whatever the generators do.
        """
        corners = augmented[self.simplices]
        first, second = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
        cross = first[:, 0] * second[:, 1] - first[:, 1] * second[:, 0]
        return bool(cross.min() > self.flat_area)

    def flip_round(self, augmented: np.ndarray) -> int:
        """Flip a set of non-locally-Delaunay edges sharing no triangle or neighbour.

        Returns the number flipped (0: every edge is locally Delaunay).
        """
        t, k, s, j, a, b, c, d = self.edge
        bad = np.flatnonzero(_in_circle(augmented, a, b, c, d))
        if not len(bad):
            return 0
        simplices, neighbors = self.simplices, self.neighbors
        t, k, s, j, a, b, c, d = (array[bad] for array in self.edge)
        outer = np.stack(
            [
                neighbors[t, (k + 1) % 3],
                neighbors[t, (k + 2) % 3],  # c-a, a-b
                neighbors[s, (j + 1) % 3],
                neighbors[s, (j + 2) % 3],
            ]
        )  # b-d, d-c
        chosen = _independent(t, s, outer, len(simplices))
        t, s, a, b, c, d = (array[chosen] for array in (t, s, a, b, c, d))
        ca, ab, bd, dc = outer[:, chosen]
        # back-pointers of the two outer triangles that change sides: bd now faces t, ca faces s
        updates = []
        for rows, old, new in ((bd, s, t), (ca, t, s)):
            present = rows >= 0
            rows, old, new = rows[present], old[present], new[present]
            updates.append((rows, np.argmax(neighbors[rows] == old[:, None], axis=1), new))
        simplices[t] = np.column_stack([a, b, d])
        simplices[s] = np.column_stack([a, d, c])
        neighbors[t] = np.column_stack([bd, s, ab])
        neighbors[s] = np.column_stack([dc, ca, t])
        for rows, columns, new in updates:
            neighbors[rows, columns] = new
        self._edges()
        self._changed.append(np.concatenate([a, b, c, d]))
        return len(t)

    def fans(self, augmented: np.ndarray, points: np.ndarray) -> Fans:
        """The generators' fans, updated around the corners of flipped edges."""
        if self._changed:
            changed = np.concatenate(self._changed)
            self._fans = self._fans.updated(self.simplices, augmented, points, changed)
            self._changed = []
        return self._fans


def _in_circle(augmented, a, b, c, d) -> np.ndarray:
    """Whether ``d`` is strictly inside the circle through counter-clockwise ``a, b, c``."""
    x, y = augmented[:, 0], augmented[:, 1]
    origin_x, origin_y = x[d], y[d]
    ux, uy = x[a] - origin_x, y[a] - origin_y
    vx, vy = x[b] - origin_x, y[b] - origin_y
    wx, wy = x[c] - origin_x, y[c] - origin_y
    lu, lv, lw = ux * ux + uy * uy, vx * vx + vy * vy, wx * wx + wy * wy
    determinant = ux * (vy * lw - lv * wy) - uy * (vx * lw - lv * wx) + lu * (vx * wy - vy * wx)
    scale = lu + lv + lw
    return determinant > INCIRCLE_TOLERANCE * scale * scale


def _independent(t, s, outer, triangles: int) -> np.ndarray:
    """Flips (by position) whose triangles and outer neighbours no earlier flip touches.

    The first flip always qualifies, so every round makes progress.
    """
    rank = np.arange(len(t))
    claim = np.full(triangles, len(t))
    np.minimum.at(claim, t, rank)
    np.minimum.at(claim, s, rank)
    chosen = (claim[t] == rank) & (claim[s] == rank)
    owner = np.full(triangles + 1, len(t))  # index -1 (no neighbour) maps to "none"
    owner[t[chosen]] = rank[chosen]
    owner[s[chosen]] = rank[chosen]
    touched = owner[outer]  # (4, f): the flip owning each outer neighbour
    return chosen & ~((touched < rank) & (touched != len(t))).any(axis=0)
