"""Coverage control geometry: Voronoi cells in a rectangle, their masses and centroids.

The locational cost of Cortes et al. (2004) for generators ``p_i`` in a domain
``D`` with density ``rho`` is

    H(p) = sum_i  integral over V_i of |q - p_i|^2 rho(q) dq,

with ``V_i`` the Voronoi cell of ``p_i`` inside ``D``.  Its gradient vanishes
when every generator sits at the centroid of its cell (a centroidal Voronoi
configuration); Lloyd's algorithm and the continuous law ``p' = k (C - p)``
drive the generators there.

The domain is the rectangle ``[0, width] x [0, height]`` (lower-left corner at
the origin).  Cells are exact polygons: the Delaunay triangulation of the
generators together with their mirror images across the walls near them (a
mirror image across a wall makes that wall the bisector), whose circumcentres
around each generator are the cell's corners.  Every result is checked to be
closed and inside the rectangle; if not, all generators are mirrored across
all four walls, which is always exact for a rectangle.

Densities
---------
``UniformDensity``: ``rho = 1``; masses, moments and costs by the polygon
(shoelace) formulas, exact up to rounding.

``GaussianDensity``: ``rho(q) = exp(-|q - c|^2 / (2 sigma^2))`` (peak 1).  The
integrals are exact, with no quadrature: in standard coordinates
``u = (q - c) / sigma`` the mass of a fan triangle (origin, a, b) is the
wedge angle over ``2 pi`` minus a difference of Owen's T function
(``scipy.special.owens_t``); the first and second moments follow from the
divergence theorem (``u phi = -grad phi`` and ``|u|^2 phi = lap phi + 2 phi``)
as line integrals of a Gaussian along straight edges, which are error
functions.  Their absolute error is that of ``owens_t`` and ``erf`` (about
1e-15 of the Gaussian's total mass), so a cell's relative error is about
1e-15 over its share of the total; cells whose share is too small for 8
digits (far in the tail) use a 10 x 10 collapsed Gauss-Legendre rule on
their fan triangles instead, whose centroid always lies inside the cell.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np
from scipy.spatial import Delaunay
from scipy.special import erf, erfc, owens_t


@dataclass(frozen=True)
class UniformDensity:
    """``rho = 1`` over the whole domain (the cost is then in m^4)."""

    def value(self, points: np.ndarray) -> np.ndarray:
        """Density at ``points`` (shape ``(..., 2)``, [m]); ones."""
        return np.ones(np.shape(points)[:-1])

    def to_json(self) -> dict:
        """``{"kind": "uniform"}``."""
        return {"kind": "uniform"}


@dataclass(frozen=True)
class GaussianDensity:
    """``rho(q) = exp(-|q - center|^2 / (2 sigma^2))``, dimensionless with peak 1.

    Attributes
    ----------
    center : tuple of float  [m]  ``(x, y)`` in domain coordinates
    sigma : float  [m]            standard deviation, > 0
    """

    center: tuple[float, float]
    sigma: float

    def __post_init__(self) -> None:
        if not (self.sigma > 0 and math.isfinite(self.sigma)):
            raise ValueError(f"gaussian sigma must be positive and finite, got {self.sigma!r}")

    def value(self, points: np.ndarray) -> np.ndarray:
        """Density at ``points`` (shape ``(..., 2)``, [m])."""
        offset = np.asarray(points, dtype=float) - np.asarray(self.center)
        return np.exp(-np.sum(offset**2, axis=-1) / (2.0 * self.sigma**2))

    def to_json(self) -> dict:
        """``{"kind": "gaussian", "center_m": [x, y], "sigma_m": s}``."""
        return {"kind": "gaussian", "center_m": [float(c) for c in self.center],
                "sigma_m": float(self.sigma)}


Density = UniformDensity | GaussianDensity


@dataclass(frozen=True)
class Cells:
    """Bounded Voronoi cells of ``n`` generators, as one flat array of corners.

    Attributes
    ----------
    generators : ndarray, shape (n, 2)  [m]
    vertices : ndarray, shape (k, 2)  [m]
        Cell corners, cell after cell, counter-clockwise within a cell.
    cell_index : ndarray of int, shape (k,)
        The cell (generator) of each corner; non-decreasing.
    offsets : ndarray of int, shape (n + 1,)
        Corners of cell ``i`` are ``vertices[offsets[i]:offsets[i + 1]]``.
    following : ndarray of int, shape (k,), optional
        :meth:`next_vertex`, when already known.
    """

    generators: np.ndarray
    vertices: np.ndarray
    cell_index: np.ndarray
    offsets: np.ndarray
    following: np.ndarray | None = field(default=None, repr=False, compare=False)

    def polygon(self, i: int) -> np.ndarray:
        """Corners of cell ``i``, shape ``(m, 2)`` [m]."""
        return self.vertices[self.offsets[i]:self.offsets[i + 1]]

    def next_vertex(self) -> np.ndarray:
        """Index of the next corner of each corner's cell (wrapping), shape ``(k,)``."""
        if self.following is not None:
            return self.following
        return _following(self.offsets)


def _following(offsets: np.ndarray) -> np.ndarray:
    """Next corner within each cell (wrapping) for cells ``offsets[i]:offsets[i + 1]``."""
    following = np.arange(1, offsets[-1] + 1)
    following[offsets[1:] - 1] = offsets[:-1]
    return following


@dataclass(frozen=True)
class CellMoments:
    """Mass, centroid and locational cost of each cell.

    Attributes
    ----------
    masses : ndarray, shape (n,)  [m^2]          integral of rho over the cell
    centroids : ndarray, shape (n, 2)  [m]        centre of mass with rho
    costs : ndarray, shape (n,)  [m^4]            integral of |q - p_i|^2 rho over the cell
    """

    masses: np.ndarray
    centroids: np.ndarray
    costs: np.ndarray

    @property
    def cost(self) -> float:
        """The locational cost ``H`` [m^4]: the sum of the cells' costs."""
        return float(np.sum(self.costs))

    def centroid_distances(self, generators: np.ndarray) -> np.ndarray:
        """Distance of each generator from its cell's centroid, shape ``(n,)`` [m]."""
        return np.hypot(*(self.centroids - generators).T)


@dataclass(frozen=True)
class Triangulation:
    """The Delaunay triangulation behind a set of cells, for reuse on later steps.

    The triangulated points are ``augmented = points[source] * sign + shift``:
    the ``n`` generators first, then mirror images of some of them across walls.

    Attributes
    ----------
    source : ndarray of int, shape (m,)      generator of each triangulated point
    sign : ndarray, shape (m, 2)             ``+1`` or ``-1`` per coordinate
    shift : ndarray, shape (m, 2)  [m]       ``0``, ``2 width`` or ``2 height``
    simplices : ndarray of int, shape (t, 3) triangles (counter-clockwise after
                                             :meth:`counter_clockwise`)
    neighbors : ndarray of int, shape (t, 3) triangle opposite each corner, -1 on the hull
    """

    source: np.ndarray
    sign: np.ndarray
    shift: np.ndarray
    simplices: np.ndarray
    neighbors: np.ndarray

    def points(self, generators: np.ndarray) -> np.ndarray:
        """The triangulated points for ``generators`` (n, 2) [m], shape (m, 2)."""
        return generators[self.source] * self.sign + self.shift

    def counter_clockwise(self, augmented: np.ndarray) -> Triangulation:
        """The same triangulation with every triangle's corners counter-clockwise."""
        corners = augmented[self.simplices]
        edge_b, edge_c = corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0]
        clockwise = edge_b[:, 0] * edge_c[:, 1] - edge_b[:, 1] * edge_c[:, 0] < 0
        simplices, neighbors = self.simplices.copy(), self.neighbors.copy()
        simplices[clockwise] = simplices[clockwise][:, [0, 2, 1]]
        neighbors[clockwise] = neighbors[clockwise][:, [0, 2, 1]]
        return Triangulation(self.source, self.sign, self.shift, simplices, neighbors)


def voronoi_cells(points: np.ndarray, width: float, height: float) -> Cells:
    """Voronoi cells of ``points`` clipped to ``[0, width] x [0, height]`` (exact).

    Parameters
    ----------
    points : array, shape (n, 2)  [m]
        Distinct generators strictly inside the rectangle, ``n >= 1``.
    width, height : float  [m]

    Returns
    -------
    Cells

    Raises
    ------
    ValueError
        If a point is not strictly inside the rectangle or two points coincide.

    Examples
    --------
    >>> cells = voronoi_cells(np.array([[0.3, 0.4], [0.9, 0.4]]), 1.2, 0.8)
    >>> polygons_json(cells)[0]
    [[0.0, 0.0], [0.6, 0.0], [0.6, 0.8], [0.0, 0.8]]
    """
    return triangulated_cells(points, width, height)[0]


def triangulated_cells(points: np.ndarray, width: float, height: float,
                       ) -> tuple[Cells, Triangulation]:
    """:func:`voronoi_cells` and the triangulation it used (same arguments and errors)."""
    points = np.asarray(points, dtype=float)
    inside = (points > 0) & (points < [width, height])
    if points.ndim != 2 or points.shape[1] != 2 or len(points) == 0 or not inside.all():
        raise ValueError("generators must be an (n, 2) array strictly inside the domain")
    spacing = math.sqrt(width * height / len(points))
    band = 2.5 * spacing
    while True:
        full = band >= max(width, height)
        result = _cells_with_mirrors(points, width, height, None if full else band)
        if result is not None:
            return result
        if full:
            raise ValueError("generators must be distinct")
        band *= 2.0


def _mirrors(points: np.ndarray, width: float, height: float,
             band: float | None) -> tuple[np.ndarray, ...]:
    """``(source, sign, shift)`` of the points, their images across the walls within
    ``band`` of them (all when ``None``) and a frame, as in :class:`Triangulation`.

    The frame is four fixed points at ``width + height`` (at least the
    rectangle's diagonal) outside each wall: every point of the rectangle is
    nearer to every generator than to them, so they cut no cell, and they make
    the hull of the triangulated points a fixed square.
    """
    n = len(points)
    x, y = points[:, 0], points[:, 1]
    walls = ((x, (-1.0, 1.0), (0.0, 0.0)), (width - x, (-1.0, 1.0), (2.0 * width, 0.0)),
             (y, (1.0, -1.0), (0.0, 0.0)), (height - y, (1.0, -1.0), (0.0, 2.0 * height)))
    sources, signs, shifts = [np.arange(n)], [np.ones((n, 2))], [np.zeros((n, 2))]
    for distance, sign, shift in walls:
        near = np.arange(n) if band is None else np.flatnonzero(distance < band)
        sources.append(near)
        signs.append(np.broadcast_to(sign, (len(near), 2)))
        shifts.append(np.broadcast_to(shift, (len(near), 2)))
    far = width + height  # the frame: fixed corners (sign 0), far enough to cut no cell
    sources.append(np.zeros(4, dtype=int))
    signs.append(np.zeros((4, 2)))
    shifts.append(np.array([[-far, -far], [width + far, -far], [width + far, height + far],
                            [-far, height + far]]))
    return np.concatenate(sources), np.concatenate(signs), np.concatenate(shifts)


def _cells_with_mirrors(points, width, height, band) -> tuple[Cells, Triangulation] | None:
    """Cells from one triangulation; ``None`` when a cell is open or leaves the domain."""
    n = len(points)
    source, sign, shift = _mirrors(points, width, height, band)
    augmented = points[source] * sign + shift
    delaunay = Delaunay(augmented)
    triangulation = Triangulation(source, sign, shift, delaunay.simplices, delaunay.neighbors)
    fans = Fans.build(triangulation.simplices, augmented, points)
    if not fans.counts.all():
        return None  # a generator was dropped as a duplicate
    if generator_on_hull(triangulation.simplices, triangulation.neighbors, n):
        return None  # an open cell
    cells = fans.cells(triangulation.simplices, augmented, points, width, height)
    return None if cells is None else (cells, triangulation)


@dataclass(frozen=True)
class Fans:
    """The triangles around each generator, in counter-clockwise order.

    Attributes
    ----------
    triangle : ndarray of int, shape (k,)
        For each cell corner, cell after cell, its triangle (row of the simplices).
    owner : ndarray of int, shape (k,)    generator of each corner, non-decreasing
    counts : ndarray of int, shape (n,)   corners per generator
    following : ndarray of int, shape (k,)  next corner of the same cell (wrapping)
    used : ndarray of int, shape (u,)     triangles with a generator as a corner
    corner_used : ndarray of int, shape (k,)  ``triangle`` as an index into ``used``
    """

    triangle: np.ndarray
    owner: np.ndarray
    counts: np.ndarray
    following: np.ndarray
    used: np.ndarray
    corner_used: np.ndarray

    @classmethod
    def build(cls, simplices: np.ndarray, augmented: np.ndarray, points: np.ndarray) -> Fans:
        """Fans of the generators (the first ``n`` triangulated points)."""
        n = len(points)
        triangle, corner = np.nonzero(simplices < n)
        owner = simplices[triangle, corner]
        order = np.argsort(_fan_keys(simplices, augmented, points, triangle, owner),
                           kind="stable")
        return cls._from_corners(simplices, n, triangle[order], owner[order])

    def updated(self, simplices: np.ndarray, augmented: np.ndarray, points: np.ndarray,
                changed: np.ndarray) -> Fans:
        """The fans after the triangles around the points ``changed`` (indices) changed."""
        n = len(points)
        mark = np.zeros(len(augmented), dtype=bool)
        mark[changed] = True
        mark[n:] = False
        triangle, corner = np.nonzero(mark[simplices])
        owner = simplices[triangle, corner]
        order = np.argsort(_fan_keys(simplices, augmented, points, triangle, owner),
                           kind="stable")
        keep = ~mark[self.owner]
        triangle = np.concatenate([self.triangle[keep], triangle[order]])
        owner = np.concatenate([self.owner[keep], owner[order]])
        order = np.argsort(owner, kind="stable")  # each fan is wholly old or wholly new
        return self._from_corners(simplices, n, triangle[order], owner[order])

    @classmethod
    def _from_corners(cls, simplices, n, triangle, owner) -> Fans:
        used = np.flatnonzero((simplices < n).any(axis=1))
        position = np.zeros(len(simplices), dtype=np.intp)
        position[used] = np.arange(len(used))
        counts = np.bincount(owner, minlength=n)
        offsets = np.zeros(n + 1, dtype=np.intp)
        np.cumsum(counts, out=offsets[1:])
        return cls(triangle, owner, counts, _following(offsets), used, position[triangle])

    def cells(self, simplices, augmented, points, width: float, height: float) -> Cells | None:
        """Cells with the fans' circumcentres as corners; ``None`` if one leaves the domain."""
        corners = simplices[self.used]
        x, y = augmented[:, 0], augmented[:, 1]
        vertices = _circumcentres_xy(x[corners], y[corners])[self.corner_used]
        tolerance = 1e-9 * max(width, height)
        low, high = vertices.min(axis=0), vertices.max(axis=0)
        if min(low) < -tolerance or high[0] > width + tolerance or high[1] > height + tolerance:
            return None
        np.clip(vertices, 0.0, [width, height], out=vertices)
        return _drop_repeated_corners(points, vertices, self, tolerance)


def _fan_keys(simplices, augmented, points, triangle, owner) -> np.ndarray:
    """Sort keys ``owner + angle share``: corners by generator, then counter-clockwise.

    The angle is that of the triangle's barycentre about the generator: the
    fan's sectors are disjoint, so there are no ties even when corners coincide.
    """
    corners = augmented[simplices[triangle]]
    relative = corners[:, 0] + corners[:, 1] + corners[:, 2] - 3.0 * points[owner]
    turn = np.arctan2(relative[:, 1], relative[:, 0])
    return owner + (turn + math.pi) / (2.0 * math.pi * (1 + 1e-9))


def generator_on_hull(simplices: np.ndarray, neighbors: np.ndarray, n: int) -> bool:
    """Whether a generator (index ``< n``) is a corner of a hull edge of the triangulation."""
    outside = neighbors == -1  # the edge opposite corner j of the triangle is on the hull
    rows = np.flatnonzero(outside.any(axis=1))
    outside = outside[rows]
    on_hull = (outside.sum(axis=1)[:, None] - outside) > 0  # corner j lies on such an edge
    return bool((simplices[rows][on_hull] < n).any())


def _drop_repeated_corners(points, vertices, fans: Fans, tolerance) -> Cells:
    """Cells, after dropping each corner equal to its successor (co-circular generators)."""
    n = len(points)
    gap = np.abs(vertices - vertices[fans.following])
    keep = (gap[:, 0] > tolerance) | (gap[:, 1] > tolerance)
    offsets = np.zeros(n + 1, dtype=np.intp)
    if keep.all():
        np.cumsum(fans.counts, out=offsets[1:])
        return Cells(points.copy(), vertices, fans.owner, offsets, fans.following)
    owner = fans.owner[keep]
    np.cumsum(np.bincount(owner, minlength=n), out=offsets[1:])
    return Cells(points.copy(), vertices[keep], owner, offsets)


def _circumcentres_xy(x: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Circumcentres of triangles with corner coordinates ``x, y`` (t, 3) -> ``(t, 2)``."""
    ax, ay = x[:, 0], y[:, 0]
    bx, by = x[:, 1] - ax, y[:, 1] - ay
    cx, cy = x[:, 2] - ax, y[:, 2] - ay
    d = 2.0 * (bx * cy - by * cx)
    b2 = bx * bx + by * by
    c2 = cx * cx + cy * cy
    centre = np.empty((len(x), 2))
    centre[:, 0] = (cy * b2 - by * c2) / d + ax
    centre[:, 1] = (bx * c2 - cx * b2) / d + ay
    return centre


def cell_moments(cells: Cells, density: Density) -> CellMoments:
    """Masses, centroids and locational costs of the cells under ``density``.

    Parameters
    ----------
    cells : Cells
    density : UniformDensity or GaussianDensity

    Returns
    -------
    CellMoments

    Examples
    --------
    Two generators on the long axis of a 1.2 m x 0.8 m rectangle split it in halves:

    >>> cells = voronoi_cells(np.array([[0.2, 0.4], [0.8, 0.4]]), 1.2, 0.8)
    >>> moments = cell_moments(cells, UniformDensity())
    >>> np.round(moments.centroids, 12).tolist(), np.round(moments.masses, 12).tolist()
    ([[0.25, 0.4], [0.85, 0.4]], [0.4, 0.56])
    """
    start = cells.vertices - cells.generators[cells.cell_index]
    end = start[cells.next_vertex()]
    if isinstance(density, GaussianDensity):
        mass, first, second, offsets = _gaussian_moments(start, end, cells, density)
    else:
        mass, first, second = _uniform_moments(start, end, cells.offsets)
        offsets = first / mass[:, None]
    return CellMoments(mass, cells.generators + offsets, second)


def _sum_by_cell(values: np.ndarray, cell_index: np.ndarray, n: int) -> np.ndarray:
    return np.bincount(cell_index, weights=values, minlength=n)


def _uniform_moments(start, end, offsets):
    """Shoelace sums: area, first moment and polar second moment about the generator."""
    cross = start[:, 0] * end[:, 1] - start[:, 1] * end[:, 0]
    terms = np.empty((len(cross), 4))
    terms[:, 0] = cross
    np.multiply(start[:, :2] + end[:, :2], cross[:, None], out=terms[:, 1:3])
    squares = start * (start + end) + end * end
    np.multiply(squares[:, 0] + squares[:, 1], cross, out=terms[:, 3])
    sums = np.add.reduceat(terms, offsets[:-1], axis=0)  # every cell has >= 3 corners
    return 0.5 * sums[:, 0], sums[:, 1:3] / 6.0, sums[:, 3] / 12.0


def _gaussian_moments(start, end, cells: Cells, density: GaussianDensity):
    """Gaussian mass, first and second moments about each generator, and centroid offsets.

    Exact (Owen's T and erf) where the fan sum keeps at least 8 digits; the
    cells far out in the tail, where it does not, use the quadrature of
    :func:`_gaussian_quadrature` instead.
    """
    n = len(cells.generators)
    sigma = density.sigma
    offset = np.asarray(density.center) - cells.generators  # c - p, shape (n, 2)
    a = (start - offset[cells.cell_index]) / sigma  # corners in standard coordinates
    b = (end - offset[cells.cell_index]) / sigma
    mass_u, first_u, second_u, magnitude = _standard_normal_moments(a, b, cells.cell_index, n)
    scale = 2.0 * math.pi * sigma**2  # rho = 2 pi phi(u), dq = sigma^2 du
    mass = scale * mass_u
    first = scale * (offset * mass_u[:, None] + sigma * first_u)
    second = scale * (np.sum(offset**2, axis=1) * mass_u
                      + 2.0 * sigma * np.sum(offset * first_u, axis=1) + sigma**2 * second_u)
    reliable = mass_u > 1e-8 * magnitude
    centroid_offsets = first / np.where(reliable, mass, 1.0)[:, None]
    if not reliable.all():
        tail = ~reliable[cells.cell_index]
        remap = np.cumsum(~reliable) - 1
        q_mass, q_first, q_second, q_offsets = _gaussian_quadrature(
            start[tail], end[tail], remap[cells.cell_index[tail]],
            cells.generators[~reliable], density)
        mass[~reliable], first[~reliable], second[~reliable] = q_mass, q_first, q_second
        centroid_offsets[~reliable] = q_offsets
    return mass, first, second, centroid_offsets


#: Gauss-Legendre nodes and weights on [0, 1] for the tail quadrature.
_NODES = 0.5 * (np.polynomial.legendre.leggauss(10)[0] + 1.0)
_WEIGHTS = 0.5 * np.polynomial.legendre.leggauss(10)[1]


def _gaussian_quadrature(start, end, cell_index, generators, density: GaussianDensity):
    """Moments by a collapsed (Duffy) 10 x 10 Gauss-Legendre rule on each fan triangle.

    Used only in the far tail, where the density is tiny and nearly
    exponential across a cell: the weights are positive, so the centroid
    always lies inside the cell, and densities are scaled by the largest
    corner value so that nothing underflows before the ratio is taken.
    """
    n = len(generators)
    s, t = np.meshgrid(_NODES, _NODES, indexing="ij")
    weight = (np.outer(_WEIGHTS, _WEIGHTS) * s).ravel()  # Jacobian s of the collapse
    s, t = s.ravel(), t.ravel()
    points = s[None, :, None] * (start[:, None, :] + t[None, :, None] * (end - start)[:, None, :])
    area2 = start[:, 0] * end[:, 1] - start[:, 1] * end[:, 0]  # twice the triangle area
    world = points + generators[cell_index][:, None, :]
    exponent = -np.sum((world - np.asarray(density.center)) ** 2, axis=2) / (2 * density.sigma**2)
    reference = np.full(n, -np.inf)
    np.maximum.at(reference, cell_index, exponent.max(axis=1))
    relative = np.exp(exponent - reference[cell_index][:, None]) * weight * area2[:, None]
    mass_r = _sum_by_cell(relative.sum(axis=1), cell_index, n)
    first_r = np.column_stack([_sum_by_cell(np.sum(relative * points[:, :, k], axis=1),
                                            cell_index, n) for k in (0, 1)])
    second_r = _sum_by_cell(np.sum(relative * np.sum(points**2, axis=2), axis=1), cell_index, n)
    level = np.exp(reference)
    return (level * mass_r, level[:, None] * first_r, level * second_r,
            first_r / mass_r[:, None])


def _standard_normal_moments(a, b, cell_index, n):
    """Integrals of ``phi``, ``u phi`` and ``|u|^2 phi`` over polygons given by edges a->b.

    ``phi`` is the standard bivariate normal density; polygons are
    counter-clockwise.  Returns shapes ``(n,)``, ``(n, 2)``, ``(n,)`` and the
    size of the terms summed for the mass (``(n,)``), which bounds its rounding error.
    """
    edge = b - a
    length = np.hypot(edge[:, 0], edge[:, 1])
    safe_length = np.where(length > 0, length, 1.0)
    cross = a[:, 0] * b[:, 1] - a[:, 1] * b[:, 0]  # = a x edge
    distance = np.abs(cross) / safe_length  # origin to the edge's line
    along_a = np.sum(a * edge, axis=1) / safe_length
    along_b = np.sum(b * edge, axis=1) / safe_length  # not along_a + length: tiny fans
    line = (np.exp(-0.5 * distance**2) / (2.0 * math.pi) * math.sqrt(math.pi / 2.0)
            / safe_length * _erf_difference(along_a / math.sqrt(2.0), along_b / math.sqrt(2.0)))
    line = np.where(length > 0, line, 0.0)  # integral of phi along the edge, per unit t
    safe_distance = np.where(distance > 0, distance, 1.0)
    owen = owens_t(safe_distance, along_b / safe_distance) - owens_t(
        safe_distance, along_a / safe_distance)
    sign = np.sign(cross)
    angle = np.where(sign == 0, 0.0, np.arctan2(cross, np.sum(a * b, axis=1)))
    # Fan angles sum to 2 pi times the winding number (0 or 1), or to the interior
    # angle when the centre lies on the boundary; snap to whole turns when close.
    turns = _sum_by_cell(angle, cell_index, n) / (2.0 * math.pi)
    winding = np.where(np.abs(turns - np.rint(turns)) < 1e-9, np.rint(turns), turns)
    mass = winding - _sum_by_cell(sign * owen, cell_index, n)
    first = np.column_stack([
        -_sum_by_cell(edge[:, 1] * line, cell_index, n),
        _sum_by_cell(edge[:, 0] * line, cell_index, n),
    ])
    second = 2.0 * mass - _sum_by_cell(cross * line, cell_index, n)
    magnitude = _sum_by_cell(np.abs(angle) / (2.0 * math.pi) + np.abs(owen), cell_index, n)
    return mass, first, second, magnitude


def _erf_difference(low: np.ndarray, high: np.ndarray) -> np.ndarray:
    """``erf(high) - erf(low)`` for ``high >= low`` without cancellation in the tails."""
    right = low > 0
    left = high < 0
    middle = erf(high) - erf(low)
    return np.where(right, erfc(low) - erfc(high),
                    np.where(left, erfc(-high) - erfc(-low), middle))


def lloyd_step(points: np.ndarray, width: float, height: float,
               density: Density) -> tuple[np.ndarray, CellMoments]:
    """One step of Lloyd's algorithm: every generator jumps to its cell's centroid.

    Returns the new generators (shape ``(n, 2)`` [m]) and the moments of the
    cells of the old ones.  The locational cost never increases along Lloyd
    steps (Cortes et al. 2004, Prop. 2.x; Du, Faber, Gunzburger 1999).
    """
    moments = cell_moments(voronoi_cells(points, width, height), density)
    return moments.centroids, moments


def polygons_json(cells: Cells, digits: int = 5) -> list[list[list[float]]]:
    """Cells as lists of ``[x, y]`` corners [m], rounded, repeated corners dropped."""
    return split_polygons(*rounded_polygons(cells, digits))


def rounded_polygons(cells: Cells, digits: int = 5) -> tuple[np.ndarray, np.ndarray]:
    """The corners of :func:`polygons_json` as arrays: ``(corners (k, 2) [m], ends (n,))``.

    Cell ``i`` is ``corners[ends[i - 1]:ends[i]]`` (from 0 for ``i = 0``).
    """
    n = len(cells.generators)
    corners = np.round(cells.vertices, digits)
    previous = np.empty(len(corners), dtype=np.intp)
    previous[cells.next_vertex()] = np.arange(len(corners))
    keep = np.any(corners != corners[previous], axis=1)
    counts = np.bincount(cells.cell_index[keep], minlength=n)
    if not counts.all():  # a cell rounded to one point keeps its first corner
        keep[cells.offsets[:-1][counts == 0]] = True
        counts = np.bincount(cells.cell_index[keep], minlength=n)
    return corners[keep], np.cumsum(counts)


def split_polygons(corners: np.ndarray, ends: np.ndarray) -> list[list[list[float]]]:
    """Lists of ``[x, y]`` corners from :func:`rounded_polygons`' arrays."""
    flat = corners.tolist()
    ends = ends.tolist()
    return [flat[low:high] for low, high in zip([0, *ends[:-1]], ends, strict=True)]
