"""Compiled per-robot passes of a swarm step (numba, compiled on first use and cached).

The numpy step of :class:`~brushdesign.swarm.stepper.SwarmStepper` makes about ten
whole-array passes for the motion (coverage law, box projection, motor lag,
unicycle arc) and, per contact pass, a dozen more (neighbour check, offsets,
push, two ``bincount`` sums, clip).  At a thousand robots each pass costs tens of
microseconds of Python and memory traffic.  The kernels here do the same
arithmetic robot by robot and pair by pair in one compiled loop each, in the same
order (the push sums accumulate pair by pair as ``bincount`` does), so they give
the numpy step's numbers; ``tests/swarm/test_swarm_kernels.py`` compares them.

:func:`kernels` returns None when numba is not installed; the numpy path is used
instead.
"""

from __future__ import annotations

import math

import numpy as np

_KERNELS = None
_TRIED = False


def _points(axles, headings, lookahead, out, turn):
    """Points ahead; ``turn`` (n, 2) gets ``(cos, sin)`` of the headings (unless empty)."""
    keep = len(turn) > 0
    for i in range(len(headings)):
        cos, sin = math.cos(headings[i]), math.sin(headings[i])
        out[i, 0] = axles[i, 0] + lookahead * cos
        out[i, 1] = axles[i, 1] + lookahead * sin
        if keep:
            turn[i, 0], turn[i, 1] = cos, sin


def _commands(points, headings, centroids, gain, cap, lookahead, track, turn_distance, out, turn):
    """:func:`~brushdesign.swarm.stepper.coverage_commands` with its box projection.

    ``turn``: ``(cos, sin)`` of the headings from :func:`_points` (the same
    numbers), or empty to compute them here.
    """
    k = lookahead / track
    other_norm = 0.25 + k * k
    known = len(turn) > 0
    for i in range(len(headings)):
        ex = centroids[i, 0] - points[i, 0]
        ey = centroids[i, 1] - points[i, 1]
        distance = math.hypot(ex, ey)
        speed = min(gain * distance, cap)
        scale = speed / max(distance, 1e-300)
        if known:
            cos, sin = turn[i, 0], turn[i, 1]
        else:
            cos, sin = math.cos(headings[i]), math.sin(headings[i])
        behind = (ex * cos + ey * sin < 0.0) and (distance > turn_distance)
        side = speed if ex * -sin + ey * cos >= 0.0 else -speed
        if behind:
            wx, wy = -sin * side, cos * side
        else:
            wx, wy = ex * scale, ey * scale
        left_x, left_y = 0.5 * cos + k * sin, 0.5 * sin - k * cos
        right_x, right_y = 0.5 * cos - k * sin, 0.5 * sin + k * cos
        free_l = (right_y * wx - right_x * wy) / k
        free_r = (left_x * wy - left_y * wx) / k
        if 0.0 <= free_l <= cap and 0.0 <= free_r <= cap:
            out[i, 0], out[i, 1] = free_l, free_r
            continue
        best, best_cost, best_fixed, best_other = 0, math.inf, 0.0, 0.0
        for edge in range(4):
            fixed = 0.0 if edge % 2 == 0 else cap
            if edge < 2:
                fx, fy, ox, oy = left_x, left_y, right_x, right_y
            else:
                fx, fy, ox, oy = right_x, right_y, left_x, left_y
            rx, ry = wx - fx * fixed, wy - fy * fixed
            other = min(max((ox * rx + oy * ry) / other_norm, 0.0), cap)
            error_x, error_y = ox * other - rx, oy * other - ry
            cost = error_x * error_x + error_y * error_y
            if cost < best_cost or edge == 0:
                best, best_cost, best_fixed, best_other = edge, cost, fixed, other
        if best < 2:
            out[i, 0], out[i, 1] = best_fixed, best_other
        else:
            out[i, 0], out[i, 1] = best_other, best_fixed


def _advance(axles, headings, sides, commands, gains, decay, mean_factor, track, dt):
    """:func:`~brushdesign.swarm.stepper.advance` in place (``gains`` empty: identical robots)."""
    two_pi = 2.0 * math.pi
    eps = np.finfo(np.float64).eps
    for i in range(len(headings)):
        left, right = commands[i, 0], commands[i, 1]
        if len(gains):
            left, right = left * gains[i], right * gains[i]
        mean_l = left + (sides[i, 0] - left) * mean_factor
        mean_r = right + (sides[i, 1] - right) * mean_factor
        sides[i, 0] = left + (sides[i, 0] - left) * decay
        sides[i, 1] = right + (sides[i, 1] - right) * decay
        v, omega = (mean_l + mean_r) / 2.0, (mean_r - mean_l) / track
        turn = omega * dt
        y = math.pi * (turn / two_pi)
        if y == 0.0:
            y = eps
        chord = v * dt * (math.sin(y) / y)
        middle = headings[i] + 0.5 * turn
        axles[i, 0] = axles[i, 0] + chord * math.cos(middle)
        axles[i, 1] = axles[i, 1] + chord * math.sin(middle)
        headings[i] = (headings[i] + turn + math.pi) % two_pi - math.pi


def _move(
    points,
    headings,
    centroids,
    gain,
    cap,
    lookahead,
    track,
    turn_distance,
    turn,
    axles,
    sides,
    gains,
    decay,
    mean_factor,
    dt,
):
    """:func:`_commands` then :func:`_advance` in one call, for a filter that passes the
    commands unchanged.  Returns new ``(axles, headings, sides)``; the inputs are kept."""
    n = len(headings)
    commands = np.empty((n, 2))
    _commands(
        points, headings, centroids, gain, cap, lookahead, track, turn_distance, commands, turn
    )
    moved, turned, followed = axles.copy(), headings.copy(), sides.copy()
    _advance(moved, turned, followed, commands, gains, decay, mean_factor, track, dt)
    return moved, turned, followed


def _incidence(n, pairs):
    """The pairs of each robot, in the list's order: ``(first (n + 1,), incident (2 m,))``;
    robot ``i``'s pairs are ``incident[first[i]:first[i + 1]]``."""
    m = len(pairs)
    first = np.zeros(n + 1, np.intp)
    for p in range(m):
        first[pairs[p, 0] + 1] += 1
        first[pairs[p, 1] + 1] += 1
    for i in range(n):
        first[i + 1] += first[i]
    incident = np.empty(2 * m, np.intp)
    fill = first[:n].copy()
    for p in range(m):
        for i in (pairs[p, 0], pairs[p, 1]):
            incident[fill[i]] = p
            fill[i] += 1
    return first, incident


def _incident_passes(
    positions,
    pairs,
    first,
    incident,
    anchor,
    half_skin2,
    reach2,
    radius,
    low_x,
    low_y,
    high_x,
    high_y,
    start,
    stop,
    overlap2,
):
    """Passes ``start``.. of :func:`~brushdesign.swarm.contacts.resolve_contacts` in place.

    ``first`` and ``incident`` are the pairs of each robot (:func:`_incidence` of
    ``pairs``), kept with the neighbour list and rebuilt only when it is.

    The positions are first clipped inside the walls (as ``resolve_contacts`` does
    before its passes).  Returns ``(pass reached, contacts of the first pass or -1,
    done, collisions)``; not done when some robot has moved half the neighbour
    list's skin (the list must be rebuilt).  ``collisions`` counts the pairs at
    most ``sqrt(overlap2)`` apart at the end (:func:`_count_within`), or is -1 when
    some robot ends half the skin away (the count needs a rebuilt list).

    After the first pass only the pairs that can be in contact are visited: those
    in contact in the pass before and those with a robot that moved in it (a pair
    out of contact whose robots both stayed put is still out of contact).  They are
    visited in the list's order, so every push sum adds the same terms in the same
    order as a pass over the whole list.
    """
    n, m = len(positions), len(pairs)
    for i in range(n):  # np.clip(positions, low, high)
        positions[i, 0] = min(max(positions[i, 0], low_x), high_x)
        positions[i, 1] = min(max(positions[i, 1], low_y), high_y)
    plus = np.zeros((n, 2))
    minus = np.zeros((n, 2))
    far = np.empty(n, np.bool_)  # moved half the skin since the list was built
    far_count = 0
    for i in range(n):
        dx, dy = positions[i, 0] - anchor[i, 0], positions[i, 1] - anchor[i, 1]
        far[i] = not dx * dx + dy * dy < half_skin2
        far_count += int(far[i])
    visit = np.arange(m)  # the pairs to visit in this pass, in the list's order
    visits = m
    following = np.empty(m, np.intp)  # the next pass's pairs (distinct: at most m)
    stamp = np.full(m, -1, np.intp)
    touched = np.empty(n, np.intp)
    seen = np.zeros(n, np.bool_)
    contacts = -1
    two_r = 2 * radius
    k, count = start, 0
    for k in range(start, stop):
        if far_count:
            return k, contacts, False, -1
        count = touches = 0
        for q in range(visits):
            p = visit[q]
            i, j = pairs[p, 0], pairs[p, 1]
            ox, oy = positions[j, 0] - positions[i, 0], positions[j, 1] - positions[i, 1]
            if not ox * ox + oy * oy <= reach2:
                continue
            distance = math.hypot(ox, oy)
            if distance > 0:
                push = 0.5 * (two_r - distance) * (1 + 1e-9) / distance
                push_x, push_y = ox * push, oy * push
            else:
                push_x, push_y = 0.5 * (two_r - distance) * (1 + 1e-9) / 1.0, 0.0
            plus[j, 0] += push_x
            plus[j, 1] += push_y
            minus[i, 0] += push_x
            minus[i, 1] += push_y
            for r in (i, j):
                if not seen[r]:
                    seen[r] = True
                    touched[touches] = r
                    touches += 1
            following[count] = p  # in contact: visited again in the next pass
            stamp[p] = k
            count += 1
        if contacts < 0:
            contacts = count
        if count == 0:
            break
        kept = count
        for t in range(touches):  # only robots in a contact move (0 - 0 = 0 elsewhere)
            i = touched[t]
            seen[i] = False
            x = min(max(positions[i, 0] + (plus[i, 0] - minus[i, 0]), low_x), high_x)
            y = min(max(positions[i, 1] + (plus[i, 1] - minus[i, 1]), low_y), high_y)
            plus[i, 0] = plus[i, 1] = minus[i, 0] = minus[i, 1] = 0.0
            if x == positions[i, 0] and y == positions[i, 1]:
                continue
            positions[i, 0], positions[i, 1] = x, y
            dx, dy = x - anchor[i, 0], y - anchor[i, 1]
            now_far = not dx * dx + dy * dy < half_skin2
            far_count += int(now_far) - int(far[i])
            far[i] = now_far
            for q in range(first[i], first[i + 1]):  # its pairs may come into contact
                p = incident[q]
                if stamp[p] != k:
                    stamp[p] = k
                    following[kept] = p
                    kept += 1
        visit = np.sort(following[:kept])
        visits = kept
    if far_count:
        return k + 1 if count else k, contacts, True, -1
    return k + 1 if count else k, contacts, True, _count_within(positions, pairs, overlap2)


def _count_within(positions, pairs, distance2):
    count = 0
    for p in range(len(pairs)):
        i, j = pairs[p, 0], pairs[p, 1]
        ox, oy = positions[j, 0] - positions[i, 0], positions[j, 1] - positions[i, 1]
        if ox * ox + oy * oy <= distance2:
            count += 1
    return count


def kernels():
    """``(points, commands, advance, count_within, move, incidence, incident_passes)``
    compiled, or None.

    The cells' kernels are in :mod:`brushdesign.swarm.mesh_kernels`."""
    global _KERNELS, _TRIED
    if not _TRIED:
        _TRIED = True
        try:
            import numba
        except ImportError:  # pragma: no cover - numba is a dependency
            return None
        jit = numba.njit(cache=True, nogil=True, error_model="numpy")
        global _count_within, _commands, _advance  # called by other kernels: the compiled ones
        global _incidence, _incident_passes
        _count_within, _commands, _advance = (jit(f) for f in (_count_within, _commands, _advance))
        _incidence, _incident_passes = jit(_incidence), jit(_incident_passes)
        _KERNELS = (
            jit(_points),
            _commands,
            _advance,
            _count_within,
            jit(_move),
            _incidence,
            _incident_passes,
        )
    return _KERNELS
