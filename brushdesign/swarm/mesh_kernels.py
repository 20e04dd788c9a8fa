"""Compiled Voronoi cells of a kept triangulation, and their uniform moments (numba).

:class:`~brushdesign.swarm.cell_tracking.CellTracker` keeps one triangulation from
step to step and repairs it by edge flips.  Its numpy version makes some thirty
whole-array passes per step (triangulated points, orientation check, edge list,
in-circle test, independent flips, fan keys and sorts, circumcentres, repeated
corners, shoelace sums).  ``_repair`` does the same in one compiled call, with the
same arithmetic in the same order, and less work where the result is known:

- the flips are made in the same rounds, each round flipping the same set of
  edges (those not locally Delaunay, in the order of the edge list, that share
  no triangle or outer neighbour with an earlier one of the round), so the
  triangulation after the repair is the numpy one, row for row.  After the
  first round only the edges of flipped triangles and the bad edges left are
  tested again: every other edge has the same four points as before and was
  locally Delaunay;
- the fans of the generators around a flipped edge are sorted again by the
  same keys (generator + barycentre angle), ties by triangle as numpy's stable
  sort leaves them; their triangles are found by walking around the generator,
  not by a search of all triangles; the other fans keep their order;
- every corner is the same circumcentre formula over the same triangle rows.

``_uniform_moments`` sums the shoelace terms of each cell as
``numpy.add.reduceat`` does (the first term plus the pairwise sum of the rest,
eight accumulators), so the masses, centroids and costs are those of
:func:`brushdesign.swarm.coverage.cell_moments` bit for bit.

``tests/swarm/test_mesh_kernels.py`` compares both with the numpy versions.
:func:`mesh_kernels` returns None when numba is not installed.
"""

from __future__ import annotations

import math

import numpy as np

#: Status codes of :func:`_repair`.
REPAIRED, FLAT, TOO_MANY_ROUNDS, OUTSIDE, OPEN = 0, 1, 2, 3, 4

_KERNELS = None
_TRIED = False

#: The divisor of the fan keys of ``voronoi._fan_keys``, computed the same way.
_TURN = 2.0 * math.pi * (1 + 1e-9)


def _augmented(generators, source, sign, shift):
    """``generators[source] * sign + shift`` (the triangulated points of ``voronoi``)."""
    out = np.empty((len(source), 2))
    for i in range(len(source)):
        g = source[i]
        out[i, 0] = generators[g, 0] * sign[i, 0] + shift[i, 0]
        out[i, 1] = generators[g, 1] * sign[i, 1] + shift[i, 1]
    return out


def _in_circle(augmented, a, b, c, d, tolerance):
    """``cell_tracking._in_circle`` for one quadruple."""
    origin_x, origin_y = augmented[d, 0], augmented[d, 1]
    ux, uy = augmented[a, 0] - origin_x, augmented[a, 1] - origin_y
    vx, vy = augmented[b, 0] - origin_x, augmented[b, 1] - origin_y
    wx, wy = augmented[c, 0] - origin_x, augmented[c, 1] - origin_y
    lu, lv, lw = ux * ux + uy * uy, vx * vx + vy * vy, wx * wx + wy * wy
    determinant = ux * (vy * lw - lv * wy) - uy * (vx * lw - lv * wx) + lu * (vx * wy - vy * wx)
    scale = lu + lv + lw
    return determinant > tolerance * scale * scale


def _edge_test(augmented, simplices, neighbors, t, k, tolerance, work, count):
    """Append edge ``(t, k)`` to the bad list (rows 0-3 of ``work``) when it is not
    locally Delaunay; returns the new length of the list."""
    s = neighbors[t, k]
    j = 0
    for q in range(3):
        if neighbors[s, q] == t:
            j = q
            break
    a, b = simplices[t, k], simplices[t, (k + 1) % 3]
    c, d = simplices[t, (k + 2) % 3], simplices[s, j]
    if _in_circle(augmented, a, b, c, d, tolerance):
        work[0, count], work[1, count], work[2, count], work[3, count] = t, k, s, j
        count += 1
    return count


def _first_scan(augmented, simplices, neighbors, flat_area, tolerance, work):
    """The orientation check and the bad edges of the whole edge list.

    The edge list's order is ``cell_tracking._Mesh._edges``': each interior edge
    once, as ``(t, k)`` with ``t`` the lower of its two triangles and ``k`` the
    corner of ``t`` opposite it, by ``t`` then ``k``.  Returns the number of bad
    edges (``(t, k, s, j)`` in rows 0-3 of ``work``), or -1 when a triangle is
    clockwise or flat.  The hottest loop of a step: written out in full.
    """
    count = 0
    for t in range(len(simplices)):
        a, b, c = simplices[t, 0], simplices[t, 1], simplices[t, 2]
        first_x, first_y = augmented[b, 0] - augmented[a, 0], augmented[b, 1] - augmented[a, 1]
        second_x, second_y = augmented[c, 0] - augmented[a, 0], augmented[c, 1] - augmented[a, 1]
        if not first_x * second_y - first_y * second_x > flat_area:
            return -1
        for k in range(3):
            s = neighbors[t, k]
            if s <= t:
                continue
            j = 0
            for q in range(3):
                if neighbors[s, q] == t:
                    j = q
                    break
            a, b = simplices[t, k], simplices[t, (k + 1) % 3]
            c, d = simplices[t, (k + 2) % 3], simplices[s, j]
            origin_x, origin_y = augmented[d, 0], augmented[d, 1]
            ux, uy = augmented[a, 0] - origin_x, augmented[a, 1] - origin_y
            vx, vy = augmented[b, 0] - origin_x, augmented[b, 1] - origin_y
            wx, wy = augmented[c, 0] - origin_x, augmented[c, 1] - origin_y
            lu, lv, lw = ux * ux + uy * uy, vx * vx + vy * vy, wx * wx + wy * wy
            determinant = (
                ux * (vy * lw - lv * wy) - uy * (vx * lw - lv * wx) + lu * (vx * wy - vy * wx)
            )
            scale = lu + lv + lw
            if determinant > tolerance * scale * scale:  # _in_circle
                work[0, count], work[1, count], work[2, count], work[3, count] = t, k, s, j
                count += 1
    return count


def _flip(simplices, neighbors, corner_of, changed, count, work):
    """Flip the bad edges ``work[0:4, :count]`` that ``cell_tracking._independent`` picks.

    As ``cell_tracking._Mesh.flip_round``: in the order of the list, a bad edge
    is flipped when it is the first to claim both its triangles and no earlier
    picked edge owns one of its four outer neighbours.  ``changed`` marks the
    corners of the flipped edges; ``corner_of`` keeps a triangle of each point.
    Returns the flips made; their triangles are ``work[7, :2 * flips]`` and the
    bad edges left are flagged 0 in ``work[6]``.
    """
    triangles = len(simplices)
    bad_t, bad_k, bad_s, bad_j = work[0], work[1], work[2], work[3]
    claim, owner, chosen, modified = work[4], work[5], work[6], work[7]
    none = count
    for t in range(triangles + 1):
        claim[t] = none
        owner[t] = none
    for r in range(count):  # the first (lowest rank) bad edge claims each triangle
        if claim[bad_t[r]] == none:
            claim[bad_t[r]] = r
        if claim[bad_s[r]] == none:
            claim[bad_s[r]] = r
    for r in range(count):
        chosen[r] = 0
        if claim[bad_t[r]] == r and claim[bad_s[r]] == r:
            chosen[r] = 1
            owner[bad_t[r]] = r
            owner[bad_s[r]] = r
    for r in range(count):  # reject a flip whose outer neighbour an earlier one owns
        if not chosen[r]:
            continue
        t, k, s, j = bad_t[r], bad_k[r], bad_s[r], bad_j[r]
        outer = (
            neighbors[t, (k + 1) % 3],
            neighbors[t, (k + 2) % 3],
            neighbors[s, (j + 1) % 3],
            neighbors[s, (j + 2) % 3],
        )
        for u in outer:
            touched = owner[u] if u >= 0 else none
            if touched < r:
                chosen[r] = 0
    flips = 0
    for r in range(count):  # the flips share no row, so one by one is all at once
        if not chosen[r]:
            continue
        t, k, s, j = bad_t[r], bad_k[r], bad_s[r], bad_j[r]
        a, b = simplices[t, k], simplices[t, (k + 1) % 3]
        c, d = simplices[t, (k + 2) % 3], simplices[s, j]
        ca, ab = neighbors[t, (k + 1) % 3], neighbors[t, (k + 2) % 3]
        bd, dc = neighbors[s, (j + 1) % 3], neighbors[s, (j + 2) % 3]
        if bd >= 0:  # bd now faces t, ca faces s
            for q in range(3):
                if neighbors[bd, q] == s:
                    neighbors[bd, q] = t
                    break
        if ca >= 0:
            for q in range(3):
                if neighbors[ca, q] == t:
                    neighbors[ca, q] = s
                    break
        simplices[t, 0], simplices[t, 1], simplices[t, 2] = a, b, d
        simplices[s, 0], simplices[s, 1], simplices[s, 2] = a, d, c
        neighbors[t, 0], neighbors[t, 1], neighbors[t, 2] = bd, s, ab
        neighbors[s, 0], neighbors[s, 1], neighbors[s, 2] = dc, ca, t
        changed[a] = changed[b] = changed[c] = changed[d] = True
        corner_of[a] = corner_of[b] = corner_of[d] = t
        corner_of[c] = s
        modified[2 * flips], modified[2 * flips + 1] = t, s
        flips += 1
    return flips


def _rescan(augmented, simplices, neighbors, count, flips, tolerance, work):
    """The bad edges after a round of flips, in the edge list's order.

    Only edges that may have changed are tested again: those of the flipped
    triangles and the bad edges left unflipped.  Every other edge joins two
    triangles no flip touched, over the same four points, and was locally
    Delaunay in the round before, so it still is.  Returns the new count.
    """
    keys = np.empty(count + 6 * flips, np.intp)  # 3 t + k of each candidate edge
    size = 0
    for r in range(count):
        if not work[6, r]:
            keys[size] = 3 * work[0, r] + work[1, r]
            size += 1
    for q in range(2 * flips):
        t = work[7, q]
        for k in range(3):
            s = neighbors[t, k]
            if s < 0:
                continue
            if t < s:
                keys[size] = 3 * t + k
            else:
                for j in range(3):
                    if neighbors[s, j] == t:
                        keys[size] = 3 * s + j
                        break
            size += 1
    ordered = np.sort(keys[:size])
    count = 0
    for q in range(size):
        if q and ordered[q] == ordered[q - 1]:
            continue
        t, k = ordered[q] // 3, ordered[q] % 3
        if neighbors[t, k] <= t:  # an unflipped edge whose triangle a flip changed
            continue
        count = _edge_test(augmented, simplices, neighbors, t, k, tolerance, work, count)
    return count


def _fan_key(augmented, simplices, generators, t, owner):
    """``voronoi._fan_keys`` for one corner: owner + share of the barycentre's angle."""
    a, b, c = simplices[t, 0], simplices[t, 1], simplices[t, 2]
    rx = augmented[a, 0] + augmented[b, 0] + augmented[c, 0] - 3.0 * generators[owner, 0]
    ry = augmented[a, 1] + augmented[b, 1] + augmented[c, 1] - 3.0 * generators[owner, 1]
    return owner + (math.atan2(ry, rx) + math.pi) / _TURN


def _updated_fans(
    augmented, simplices, neighbors, generators, fan_triangle, fan_offsets, corner_of, changed
):
    """``voronoi.Fans.updated``: changed generators' fans sorted afresh, others kept.

    A changed generator's triangles are found by walking around it from
    ``corner_of`` (a triangle of each point) across its edges, then sorted by
    the fan keys, equal keys by triangle as numpy's stable sort leaves them.
    Returns the new ``(fan_triangle, fan_offsets)``, or empty arrays when a walk
    does not close (a generator on the hull).
    """
    n = len(generators)
    triangles = len(simplices)
    offsets = np.empty(n + 1, np.intp)
    offsets[0] = 0
    walked = np.empty(n, np.intp)  # where each changed fan starts in the scratch
    scratch = np.empty(0, np.intp)
    keys = np.empty(0)
    size = 0
    for i in range(n):
        if not changed[i]:
            offsets[i + 1] = offsets[i] + fan_offsets[i + 1] - fan_offsets[i]
            continue
        if not len(scratch):
            scratch = np.empty(3 * triangles, np.intp)
            keys = np.empty(3 * triangles)
        walked[i] = size
        first = t = corner_of[i]
        while True:
            c = 0
            while simplices[t, c] != i:
                c += 1
            key = _fan_key(augmented, simplices, generators, t, i)
            q = size  # insertion: by key, equal keys by triangle
            while q > walked[i] and (
                keys[q - 1] > key or (keys[q - 1] == key and scratch[q - 1] > t)
            ):
                scratch[q], keys[q] = scratch[q - 1], keys[q - 1]
                q -= 1
            scratch[q], keys[q] = t, key
            size += 1
            t = neighbors[t, (c + 1) % 3]  # across the edge from i to corner c + 2
            if t == first:
                break
            if t < 0 or size - walked[i] > triangles:
                return np.empty(0, np.intp), np.empty(0, np.intp)
        offsets[i + 1] = offsets[i] + size - walked[i]
    triangle = np.empty(offsets[n], np.intp)
    for i in range(n):
        low = fan_offsets[i] if not changed[i] else walked[i]
        source = fan_triangle if not changed[i] else scratch
        for q in range(offsets[i + 1] - offsets[i]):
            triangle[offsets[i] + q] = source[low + q]
    return triangle, offsets


def _cells(augmented, simplices, generators, fan_triangle, fan_offsets, width, height, centres):
    """``voronoi.Fans.cells`` and ``_drop_repeated_corners``.

    Returns ``(vertices, cell_index, offsets)``, or empty arrays when a corner
    leaves the rectangle; ``centres`` (triangles, 2) is scratch.
    """
    n = len(generators)
    triangles = len(simplices)
    tolerance = 1e-9 * max(width, height)
    low_x = low_y = math.inf
    high_x = high_y = -math.inf
    for t in range(triangles):  # the triangles with a generator as a corner
        a, b, c = simplices[t, 0], simplices[t, 1], simplices[t, 2]
        if not (a < n or b < n or c < n):
            continue
        ax, ay = augmented[a, 0], augmented[a, 1]
        bx, by = augmented[b, 0] - ax, augmented[b, 1] - ay
        cx, cy = augmented[c, 0] - ax, augmented[c, 1] - ay
        d = 2.0 * (bx * cy - by * cx)
        b2 = bx * bx + by * by
        c2 = cx * cx + cy * cy
        x = (cy * b2 - by * c2) / d + ax
        y = (bx * c2 - cx * b2) / d + ay
        centres[t, 0], centres[t, 1] = x, y
        low_x, low_y = min(low_x, x), min(low_y, y)
        high_x, high_y = max(high_x, x), max(high_y, y)
    if min(low_x, low_y) < -tolerance or high_x > width + tolerance or high_y > height + tolerance:
        return np.empty((0, 2)), np.empty(0, np.intp), np.empty(0, np.intp)
    for t in range(triangles):  # np.clip(centres, 0, [width, height])
        if simplices[t, 0] < n or simplices[t, 1] < n or simplices[t, 2] < n:
            centres[t, 0] = min(max(centres[t, 0], 0.0), width)
            centres[t, 1] = min(max(centres[t, 1], 0.0), height)
    size = len(fan_triangle)
    vertices = np.empty((size, 2))
    cell_index = np.empty(size, np.intp)
    offsets = np.empty(n + 1, np.intp)
    offsets[0] = 0
    m = 0
    for i in range(n):  # cell after cell; keep a corner unless equal to its successor
        start, stop = fan_offsets[i], fan_offsets[i + 1]
        for q in range(start, stop):
            t, u = fan_triangle[q], fan_triangle[q + 1 if q + 1 < stop else start]
            gap_x = abs(centres[t, 0] - centres[u, 0])
            gap_y = abs(centres[t, 1] - centres[u, 1])
            if gap_x > tolerance or gap_y > tolerance:
                vertices[m, 0], vertices[m, 1] = centres[t, 0], centres[t, 1]
                cell_index[m] = i
                m += 1
        offsets[i + 1] = m
    return vertices[:m], cell_index[:m], offsets


def _repair(
    generators,
    source,
    sign,
    shift,
    simplices,
    neighbors,
    fan_triangle,
    fan_offsets,
    corner_of,
    flat_area,
    max_rounds,
    width,
    height,
    tolerance,
    work,
    changed,
    centres,
):
    """``CellTracker._repaired`` for the compiled mesh, and the cells' uniform moments.

    ``simplices``, ``neighbors`` and ``corner_of`` are repaired in place; ``work``
    (int, (8, 3 triangles + 1)), ``changed`` (bool, per triangulated point) and
    ``centres`` (triangles, 2) are scratch kept from call to call.  Returns
    ``(status, flips, fan_triangle, fan_offsets, vertices, cell_index, offsets,
    masses, centroids, costs)``; status :data:`REPAIRED`, or why the cells must be
    made afresh.
    """
    n = len(generators)
    nothing = np.empty(0, np.intp)
    empty = (np.empty((0, 2)), nothing, nothing, np.empty(0), np.empty((0, 2)), np.empty(0))
    for i in range(n):  # strictly inside the rectangle
        if not (0.0 < generators[i, 0] < width and 0.0 < generators[i, 1] < height):
            return (OUTSIDE, 0, fan_triangle, fan_offsets, *empty)
    augmented = _augmented(generators, source, sign, shift)
    count = _first_scan(augmented, simplices, neighbors, flat_area, tolerance, work)
    if count < 0:
        return (FLAT, 0, fan_triangle, fan_offsets, *empty)
    changed[:] = False
    flips = 0
    rounds = 0
    while count:  # a round with a bad edge flips at least the first one
        flipped = _flip(simplices, neighbors, corner_of, changed, count, work)
        flips += flipped
        rounds += 1
        if rounds == max_rounds:  # flips in the last round allowed: start afresh
            return (TOO_MANY_ROUNDS, flips, fan_triangle, fan_offsets, *empty)
        count = _rescan(augmented, simplices, neighbors, count, flipped, tolerance, work)
    if changed[:n].any():
        fan_triangle, fan_offsets = _updated_fans(
            augmented,
            simplices,
            neighbors,
            generators,
            fan_triangle,
            fan_offsets,
            corner_of,
            changed,
        )
        if not len(fan_offsets):
            return (OPEN, flips, fan_triangle, fan_offsets, *empty)
    vertices, cell_index, offsets = _cells(
        augmented, simplices, generators, fan_triangle, fan_offsets, width, height, centres
    )
    if not len(offsets):
        return (OUTSIDE, flips, fan_triangle, fan_offsets, *empty)
    masses, centroids, costs = _uniform_moments(generators, vertices, cell_index, offsets)
    return (
        REPAIRED,
        flips,
        fan_triangle,
        fan_offsets,
        vertices,
        cell_index,
        offsets,
        masses,
        centroids,
        costs,
    )


def _block_sum(values, start, count, column):
    """``numpy``'s pairwise sum of at most 128 terms ``values[start:start + count, column]``."""
    if count < 8:
        total = 0.0
        for i in range(start, start + count):
            total += values[i, column]
        return total
    r0, r1 = values[start, column], values[start + 1, column]
    r2, r3 = values[start + 2, column], values[start + 3, column]
    r4, r5 = values[start + 4, column], values[start + 5, column]
    r6, r7 = values[start + 6, column], values[start + 7, column]
    i = 8
    while i < count - count % 8:
        q = start + i
        r0 += values[q, column]
        r1 += values[q + 1, column]
        r2 += values[q + 2, column]
        r3 += values[q + 3, column]
        r4 += values[q + 4, column]
        r5 += values[q + 5, column]
        r6 += values[q + 6, column]
        r7 += values[q + 7, column]
        i += 8
    total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
    while i < count:
        total += values[start + i, column]
        i += 1
    return total


def _built_fans(augmented, simplices, neighbors, generators, corner_of):
    """``voronoi.Fans.build``: every generator's fan sorted by its keys.

    Returns ``(fan_triangle, fan_offsets)`` as :func:`_updated_fans` does.
    """
    n = len(generators)
    changed = np.ones(len(augmented), np.bool_)
    none = np.zeros(n + 1, np.intp)
    return _updated_fans(
        augmented, simplices, neighbors, generators, none[:0], none, corner_of, changed
    )


def _pairwise_sum(values, start, count, column):
    """``numpy``'s pairwise sum of ``values[start:start + count, column]``.

    Blocks of at most 128 terms (eight accumulators); longer runs are split in
    two halves (the first a multiple of eight) and the halves' sums added, as
    numpy's recursion does, here with an explicit stack.
    """
    if count <= 128:
        return _block_sum(values, start, count, column)
    starts = np.empty(128, np.intp)
    counts = np.empty(128, np.intp)
    states = np.empty(128, np.intp)
    sums = np.empty(128)
    depth, level = 1, 0
    starts[0], counts[0], states[0] = start, count, 0
    while depth:
        depth -= 1
        s, c, state = starts[depth], counts[depth], states[depth]
        if c <= 128:
            sums[level] = _block_sum(values, s, c, column)
            level += 1
        elif state == 0:
            half = c // 2
            half -= half % 8
            starts[depth], counts[depth], states[depth] = s, c, 1  # then add the halves
            starts[depth + 1], counts[depth + 1], states[depth + 1] = s + half, c - half, 0
            starts[depth + 2], counts[depth + 2], states[depth + 2] = s, half, 0
            depth += 3
        else:
            level -= 1
            sums[level - 1] += sums[level]
    return sums[0]


def _uniform_moments(generators, vertices, cell_index, offsets):
    """``coverage._uniform_moments`` and the centroids: ``(masses, centroids, costs)``.

    Cell by cell: the shoelace terms of its corners, then each sum as
    ``numpy.add.reduceat`` makes it (the first term plus the pairwise sum of the
    rest, which adds fewer than eight terms in order).
    """
    n = len(generators)
    longest = 0
    for i in range(n):
        longest = max(longest, offsets[i + 1] - offsets[i])
    terms = np.empty((longest, 4))
    masses = np.empty(n)
    centroids = np.empty((n, 2))
    costs = np.empty(n)
    for i in range(n):
        low, high = offsets[i], offsets[i + 1]
        gx, gy = generators[i, 0], generators[i, 1]
        first_x, first_y = vertices[low, 0] - gx, vertices[low, 1] - gy
        sx, sy = first_x, first_y
        s0 = s1 = s2 = s3 = 0.0
        for q in range(high - low):
            if q + 1 < high - low:
                ex, ey = vertices[low + q + 1, 0] - gx, vertices[low + q + 1, 1] - gy
            else:
                ex, ey = first_x, first_y
            cross = sx * ey - sy * ex
            t0, t1, t2 = cross, (sx + ex) * cross, (sy + ey) * cross
            t3 = ((sx * (sx + ex) + ex * ex) + (sy * (sy + ey) + ey * ey)) * cross
            terms[q, 0], terms[q, 1], terms[q, 2], terms[q, 3] = t0, t1, t2, t3
            if q:
                s0 += t0
                s1 += t1
                s2 += t2
                s3 += t3
            sx, sy = ex, ey
        if high - low - 1 >= 8:
            s0 = _pairwise_sum(terms, 1, high - low - 1, 0)
            s1 = _pairwise_sum(terms, 1, high - low - 1, 1)
            s2 = _pairwise_sum(terms, 1, high - low - 1, 2)
            s3 = _pairwise_sum(terms, 1, high - low - 1, 3)
        mass = 0.5 * (terms[0, 0] + s0)
        masses[i] = mass
        centroids[i, 0] = gx + ((terms[0, 1] + s1) / 6.0) / mass
        centroids[i, 1] = gy + ((terms[0, 2] + s2) / 6.0) / mass
        costs[i] = (terms[0, 3] + s3) / 12.0
    return masses, centroids, costs


def mesh_kernels():
    """``(repair, uniform_moments, built_fans)`` compiled (numba, cached on disk), or None."""
    global _KERNELS, _TRIED
    if not _TRIED:
        _TRIED = True
        try:
            import numba
        except ImportError:  # pragma: no cover - numba is a dependency
            return None
        jit = numba.njit(cache=True, nogil=True, error_model="numpy")
        inline = numba.njit(
            cache=True, nogil=True, error_model="numpy", inline="always"
        )  # per edge or corner
        global _augmented, _in_circle, _edge_test, _first_scan, _flip, _rescan
        global _fan_key, _updated_fans, _cells, _block_sum, _pairwise_sum, _uniform_moments
        _in_circle, _edge_test, _fan_key = (inline(f) for f in (_in_circle, _edge_test, _fan_key))
        _augmented, _first_scan, _flip, _rescan = (
            jit(f) for f in (_augmented, _first_scan, _flip, _rescan)
        )
        _block_sum = jit(_block_sum)
        _updated_fans, _cells, _pairwise_sum, _uniform_moments = (
            jit(f) for f in (_updated_fans, _cells, _pairwise_sum, _uniform_moments)
        )
        _KERNELS = (jit(_repair), _uniform_moments, jit(_built_fans))
    return _KERNELS
