"""Regime II hopping for many designs at once, compiled (numba).

The flight-by-flight hybrid solution of ``eq:regime2`` of
:func:`brushdesign.physics.regime2.simulate_hopping`, on floats with ``math``:
each flight from lift-off has the closed form of
:class:`brushdesign.physics.regime2._Flight`.  Nothing is sampled: the angular
acceleration ``a sin(w t) - b`` does not depend on the angle, so its zeros are
known in closed form, the rate is monotone between two of them and the angle is
monotone between two roots of the rate.  The peak candidates are the roots of
the rate where it turns from rising to falling, the touch-down is the root of
the angle on the first falling stretch that reaches zero; both are refined by
Brent's method (a transcription of scipy's ``brentq`` with the tolerances of the
scalar solver).  It holds where the scalar solver holds: rigid brushes, plastic
touch-down, no tip-over (a flight past ``tip_angle`` is flagged, not solved).
Once two flights in a row lift off from rest at the lift-off phase, every
further one that does is the same flight revolutions later: its pieces are
shifted instead of walked again (its touch-down and peaks are still refined
afresh in the scalar solver's brackets).  Compiled loops over the designs
instead of Python calls per flight make 10^5 designs affordable; the tests
check it against the scalar solver.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from brushdesign.physics.regime1 import GRAVITY
from brushdesign.physics.roots import brent_steps_for

_SAMPLES_PER_REVOLUTION = 48
_GRID = 256
_MAX_PEAKS = 2000

#: Status codes of :func:`hop_many`.
OK, TIPS_OVER, NO_TOUCHDOWN = 0, 1, 2


@njit(cache=True)
def _angle(x, a, b, w, t0, s0, c0):
    tau = x - t0
    return 0.0 + (0.0 + a / w * c0) * tau - a / w**2 * (math.sin(w * x) - s0) - 0.5 * b * tau**2


@njit(cache=True)
def _rate(x, a, b, w, t0, s0, c0):
    tau = x - t0
    return 0.0 - a / w * (math.cos(w * x) - c0) - b * tau


@njit(cache=True)
def _value(x, kind, a, b, w, t0, s0, c0):
    if kind == 0:
        return _angle(x, a, b, w, t0, s0, c0)
    return _rate(x, a, b, w, t0, s0, c0)


#: Brent's steps of :mod:`brushdesign.physics.roots` on :func:`_value`, compiled.
_brent_steps = njit(cache=True)(brent_steps_for(_value))


@njit(cache=True)
def _brentq(kind, xa, xb, fa, fb, xtol, rtol, a, b, w, t0, s0, c0):
    """A root of the angle (``kind`` 0) or the rate (1) in ``[xa, xb]``: scipy's ``brentq``
    (:func:`brushdesign.physics.roots.brent_steps_for`, 100 steps at most).

    ``fa`` and ``fb`` are the function's values at ``xa`` and ``xb`` (evaluated by
    the caller, which needed them to bracket the root).
    """
    return _brent_steps((kind, a, b, w, t0, s0, c0), xa, xb, fa, fb, xtol, rtol, 100)[0]


@njit(cache=True)
def _next_liftoff(a, b, w, t):
    ratio = b / a
    if math.sin(w * t) >= ratio:
        return t
    phase = math.asin(ratio)
    k = math.ceil((w * t - phase) / (2 * math.pi))
    return (phase + 2 * math.pi * k) / w


@njit(cache=True)
def _next_turn(x, w, phase, root):
    """``(t, cos(w t))`` at the first zero of the acceleration ``a sin(w t) - b`` after ``x``.

    The zeros are at ``w t = phase + 2 pi k`` (the rate starts to rise, ``cos(w t)
    = root``) and ``w t = pi - phase + 2 pi k`` (it starts to fall, ``cos(w t) =
    -root``); ``sin(w t) = b / a`` at both, ``root = sqrt(1 - (b / a)^2)``.  Between
    two of them the rate is monotone.
    """
    turn = 2 * math.pi
    k = math.floor((w * x - phase) / turn)
    rise = (phase + turn * k) / w
    while rise <= x:
        fall = (math.pi - phase + turn * k) / w
        if fall > x:
            return fall, -root
        k += 1
        rise = (phase + turn * k) / w
    return rise, root


@njit(cache=True)
def _at_turn(e, cosine, ratio, a, b, w, t0, s0, c0):
    """Angle and rate at a zero of the acceleration, from its closed-form sine and cosine."""
    tau = e - t0
    angle = (a / w * c0) * tau - a / w**2 * (ratio - s0) - 0.5 * b * tau**2
    return angle, -a / w * (cosine - c0) - b * tau


@njit(cache=True)
def _tangents_meet(x, fx, rx, e, fe, re):
    """The angle where the tangents at ``x`` and ``e`` cross (rates of opposite signs).

    On a piece where the angle is concave (falling rate) it bounds the largest
    angle from above, where it is convex (rising rate) the smallest from below.
    """
    if rx == re:
        return fx
    cross = (fe - fx + rx * x - re * e) / (rx - re)
    return fx + rx * (cross - x)


@njit(cache=True)
def _flight(a, b, w, t0, s0, c0, start, step, limit, ceiling, crossings):
    """``(touch-down time, status, count, sample)`` of the flight lifting off at ``t0``.

    The flight is walked from one zero of the angular acceleration to the next
    (:func:`_next_turn`): on each such piece the rate is monotone, so it changes
    sign at most once and splits the piece into at most two stretches on which the
    angle is monotone.  The pieces where the rate turns from + to - hold the peak
    candidates: the first ``count`` rows of ``crossings`` get their ends.  The
    touch-down is on the first stretch where one of the scalar solver's samples is
    at or below zero (:func:`_touch_sample`; ``sample`` is its index).  The rate's
    root on a piece is found (:func:`_brentq`) only where the tangents cannot
    bound the angle there away from zero and from ``ceiling``.
    """
    ratio = b / a
    phase = math.asin(ratio)
    root = math.sqrt(1.0 - ratio * ratio)
    x = start
    fx = _angle(x, a, b, w, t0, s0, c0)
    rx = _rate(x, a, b, w, t0, s0, c0)
    count = 0
    while x < limit:
        e, cosine = _next_turn(x, w, phase, root)
        fe, re = _at_turn(e, cosine, ratio, a, b, w, t0, s0, c0)
        j = -1
        if (rx > 0.0) != (re > 0.0):  # the rate changes sign once on the piece
            falling = rx > 0.0
            if falling and count < crossings.shape[0]:
                crossings[count, 0], crossings[count, 1] = x, e
                count += 1
            bound = _tangents_meet(x, fx, rx, e, fe, re)
            if falling:  # concave angle: the tangents bound its peak from above
                split = bound > ceiling or fx <= 0.0
            else:  # convex angle: they bound its low point from below
                split = bound <= 0.0 or fx <= 0.0 or fe <= 0.0
            if split:
                r = _brentq(1, x, e, rx, re, 1e-15, 1e-13, a, b, w, t0, s0, c0)
                fr = _angle(r, a, b, w, t0, s0, c0)
                if falling and fr > ceiling:
                    return 0.0, TIPS_OVER, count, -1
                j = _touch_sample(x, fx, r, fr, falling, start, step, a, b, w, t0, s0, c0)
                if j < 0:
                    j = _touch_sample(r, fr, e, fe, not falling, start, step, a, b, w, t0, s0, c0)
            elif fe <= 0.0:  # concave from above zero: the samples below zero end the piece
                j = _touch_sample(x, fx, e, fe, False, start, step, a, b, w, t0, s0, c0)
        else:  # the rate keeps its sign: the angle is monotone on the piece
            if fe > ceiling:
                return 0.0, TIPS_OVER, count, -1
            j = _touch_sample(x, fx, e, fe, rx > 0.0, start, step, a, b, w, t0, s0, c0)
        if j >= 0:
            return _land(j, start, step, a, b, w, t0, s0, c0, False)[0], OK, count, j
        x, fx, rx = e, fe, re
    return 0.0, NO_TOUCHDOWN, count, -1


@njit(cache=True)
def _peak(a, b, w, t0, s0, c0, t1, dt, crossings, count):
    """Largest angle of the flight ``[t0, t1]`` at its rate's + to - roots.

    Each root lies on a piece of ``crossings`` (falling rate); it is bracketed by
    the cell of the scalar solver's grid (``linspace(t0, t1, n + 1)``, as
    ``i h + t0`` with the last point ``t1``) where the rate's sign changes, found by
    bisection over the grid points of the piece, and refined by :func:`_brentq` on
    that cell, as the scalar solver does.
    """
    n = max(8, int(math.ceil((t1 - t0) / dt)) * 2)
    h = (t1 - t0) / n
    best = 0.0
    for k in range(count):
        lo = int(crossings[k, 2])  # the cell of the same crossing in a repeated flight
        if lo >= 1 and lo <= n:
            x0, x1 = _grid(lo - 1, n, h, t0, t1), _grid(lo, n, h, t0, t1)
            f0, f1 = _rate(x0, a, b, w, t0, s0, c0), _rate(x1, a, b, w, t0, s0, c0)
            if f0 > 0.0 and f1 <= 0.0:
                root = _brentq(1, x0, x1, f0, f1, 1e-15, 1e-13, a, b, w, t0, s0, c0)
                best = max(best, _angle(root, a, b, w, t0, s0, c0))
                continue
        crossings[k, 2] = -1.0
        left, right = crossings[k, 0], min(crossings[k, 1], t1)
        lo = max(1, int((left - t0) / h) - 1)
        while lo <= n and _grid(lo, n, h, t0, t1) <= left:
            lo += 1
        hi = min(n, int((right - t0) / h) + 1)
        while hi >= lo and _grid(hi, n, h, t0, t1) > right:
            hi -= 1
        if hi < lo or _rate(_grid(hi, n, h, t0, t1), a, b, w, t0, s0, c0) > 0.0:
            continue  # the grid steps over this crossing, as in the scalar solver
        while lo < hi:  # the first grid point of the piece with the rate <= 0
            middle = (lo + hi) // 2
            if _rate(_grid(middle, n, h, t0, t1), a, b, w, t0, s0, c0) <= 0.0:
                hi = middle
            else:
                lo = middle + 1
        x0, x1 = _grid(lo - 1, n, h, t0, t1), _grid(lo, n, h, t0, t1)
        f0 = _rate(x0, a, b, w, t0, s0, c0)
        if f0 > 0.0:
            f1 = _rate(x1, a, b, w, t0, s0, c0)
            root = _brentq(1, x0, x1, f0, f1, 1e-15, 1e-13, a, b, w, t0, s0, c0)
            best = max(best, _angle(root, a, b, w, t0, s0, c0))
            crossings[k, 2] = lo
    return best


@njit(cache=True)
def _grid(i, n, h, t0, t1):
    return t1 if i == n else i * h + t0


@njit(cache=True)
def _sample(j, start, step):
    """Sample ``j`` (from 0) of the scalar solver's touch-down search after ``start``.

    That search evaluates the angle in chunks of :data:`_GRID` samples at
    ``t + step k`` (``k = 1 .. _GRID``), each chunk starting at the last sample of
    the one before; the same floating-point operations give the same samples
    (``j = -1`` is ``start``).
    """
    if j < 0:
        return start
    t = start
    for _ in range(j // _GRID):
        t = t + step * _GRID
    return t + step * (j % _GRID + 1)


@njit(cache=True)
def _touch_sample(left, f_left, right, f_right, rising, start, step, a, b, w, t0, s0, c0):
    """The first sample in ``(left, right]`` at or below zero, or -1.

    The angle is monotone on the stretch (``rising`` or falling).  Rising, only the
    first sample can be at or below zero (when ``f_left`` is); falling, the samples
    at or below zero end the stretch and the first is found by bisection.  None is
    found for a dip below zero shorter than a sample step, which the scalar
    solver steps over too.
    """
    if (f_left > 0.0) if rising else (f_right > 0.0):
        return -1
    lo = max(0, int((left - start) / step) - 2)
    while _sample(lo, start, step) <= left:
        lo += 1
    if rising:
        x = _sample(lo, start, step)
        return lo if x <= right and _angle(x, a, b, w, t0, s0, c0) <= 0.0 else -1
    hi = max(lo, int((right - start) / step) + 1)
    while hi >= lo and _sample(hi, start, step) > right:
        hi -= 1
    if hi < lo or _angle(_sample(hi, start, step), a, b, w, t0, s0, c0) > 0.0:
        return -1
    while lo < hi:
        middle = (lo + hi) // 2
        if _angle(_sample(middle, start, step), a, b, w, t0, s0, c0) <= 0.0:
            hi = middle
        else:
            lo = middle + 1
    return lo


@njit(cache=True)
def _land(j, start, step, a, b, w, t0, s0, c0, repeated):
    """``(touch-down, found)`` in the scalar solver's bracket: sample ``j`` and the one before.

    For a ``repeated`` flight (``j`` from the one before) it is found only if sample
    ``j`` is still the first at or below zero (rounding may move it); otherwise it
    is, and the touch-down is the sample before where that is at or below zero too
    (as in the scalar solver).
    """
    x = _sample(j, start, step)
    fx = _angle(x, a, b, w, t0, s0, c0)
    if j < 0 or fx > 0.0:
        return 0.0, False
    previous = _sample(j - 1, start, step)
    f_previous = _angle(previous, a, b, w, t0, s0, c0)
    if f_previous <= 0.0:
        return previous, not repeated
    return _brentq(0, previous, x, f_previous, fx, 1e-14, 1e-12, a, b, w, t0, s0, c0), True


@njit(cache=True)
def _hop_one(design, revolutions, settle_revolutions, tip_angle, out):
    """One design (the 7 inputs of :func:`hop_many`) into ``out`` (its 8 numbers)."""
    unbalance, omega, mass, motor_arm = design[0], design[1], design[2], design[3]
    gravity_arm, pivot_inertia, pivot_height = design[4], design[5], design[6]
    out[:] = 0.0
    a = unbalance * omega**2 * motor_arm / pivot_inertia
    b = mass * GRAVITY * gravity_arm / pivot_inertia
    if a <= b:
        out[4] = math.inf
        return
    period = 2 * math.pi / omega
    dt = period / _SAMPLES_PER_REVOLUTION
    max_flight = 2 * (2 * a / omega) / b + 2 * math.sqrt(4 * a / omega**2 / b) + 2 * period
    start_measure = settle_revolutions * period
    end_measure = start_measure + revolutions * period
    t = _next_liftoff(a, b, omega, 0.0)
    crossings = np.empty((int(max_flight / period) + 4, 3))  # at most one per revolution
    first_time, last_time, last_peak = 0.0, 0.0, 0.0
    total_peak, total_step = 0.0, 0.0
    count = 0
    ratio = b / a
    previous_waited = True  # the first flight lifts off from rest at the phase
    repeats = False  # this flight repeats the last one (both lift off from rest at the phase)
    previous_t, crossed, sample = 0.0, 0, -1
    while True:
        s0, c0 = math.sin(omega * t), math.cos(omega * t)
        measured = t >= start_measure  # the settling flights' peaks are never used
        start = t + 1e-6 * period
        found = False
        if repeats:  # the same flight revolutions later: the touch-down in the same
            # sample step (refined afresh, as the scalar solver does), the pieces shifted
            touch, found = _land(sample, start, dt, a, b, omega, t, s0, c0, True)
            if found:
                crossings[:crossed, :2] += t - previous_t
                status = OK
        if not found:
            crossings[:, 2] = -1.0
            touch, status, crossed, sample = _flight(
                a, b, omega, t, s0, c0, start, dt, t + max_flight, tip_angle, crossings
            )
        if status != OK:
            out[:4] = math.nan
            out[4] = math.nan
            out[6], out[7] = 1.0, status
            return
        if measured:
            peak = _peak(a, b, omega, t, s0, c0, touch, dt, crossings, crossed)
            if count == 0:
                first_time = t
            else:  # every measured flight but the last one counts
                total_peak += last_peak
                total_step += pivot_height * math.sin(last_peak)
            last_peak, last_time = peak, t
            count += 1
        if (t >= end_measure and count > 10) or count >= _MAX_PEAKS:
            break
        # a touch-down clearly before the phase where the drive beats gravity again: the
        # body rests and lifts off at that phase, from rest as this flight did
        waits = math.sin(omega * touch) < ratio - 1e-9
        repeats = waits and (repeats or previous_waited)
        previous_waited = waits
        previous_t = t
        t = _next_liftoff(a, b, omega, touch)
    window = last_time - first_time
    flights = count - 1
    out[6] = 1.0
    if window <= 0 or flights <= 0:
        out[0] = last_peak if count else 0.0
        out[4] = math.inf
        return
    mean_peak = total_peak / flights
    steps_per_second = flights / window
    out[0] = mean_peak
    out[1] = steps_per_second
    out[2] = total_step / window
    out[3] = omega * pivot_height * mean_peak / (2 * math.pi)
    out[4] = omega / (2 * math.pi) / steps_per_second
    out[5] = float(flights)


@njit(cache=True)
def _hop_loop(inputs, revolutions, settle_revolutions, tip_angle, out):
    for i in range(inputs.shape[0]):
        _hop_one(inputs[i], revolutions, settle_revolutions, tip_angle, out[i])


def hop_many(
    unbalance,
    omega,
    mass,
    motor_arm,
    gravity_arm,
    pivot_inertia,
    pivot_height,
    revolutions: int = 120,
    settle_revolutions: int = 20,
    tip_angle: float = math.inf,
) -> np.ndarray:
    """Steady hopping of many designs (arguments broadcast; SI as in ``simulate_hopping``).

    Returns
    -------
    ndarray, shape (n, 8)
        Columns: peak angle [rad], steps per second, velocity [m/s], the paper's
        one-step-per-revolution velocity [m/s], revolutions per step, flights,
        lifts off (0/1), status (:data:`OK`, :data:`TIPS_OVER`, :data:`NO_TOUCHDOWN`;
        NaN numbers unless OK).
    """
    inputs = np.stack(  # one owned, contiguous (n, 7) array
        np.broadcast_arrays(
            *(
                np.asarray(v, dtype=float)
                for v in (
                    unbalance,
                    omega,
                    mass,
                    motor_arm,
                    gravity_arm,
                    pivot_inertia,
                    pivot_height,
                )
            )
        ),
        axis=-1,
    ).reshape(-1, 7)
    out = np.empty((inputs.shape[0], 8))
    _hop_loop(inputs, int(revolutions), int(settle_revolutions), float(tip_angle), out)
    return out
