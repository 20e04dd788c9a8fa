"""Regime II hopping for many designs at once, compiled (numba).

The same flight-by-flight hybrid solution of ``eq:regime2`` as
:func:`brushdesign.physics.regime2.simulate_hopping`, step for step: each flight
from lift-off has the closed form of :class:`brushdesign.physics.regime2._Flight`,
the touch-down is the first sign change on a grid of 256 samples of
``period / 48`` refined by Brent's method (a transcription of scipy's ``brentq``
with the same tolerances), the peak is the largest angle at a sign change of the
rate.  It holds where the scalar solver holds: rigid brushes, plastic touch-down,
no tip-over (a flight past ``tip_angle`` is flagged, not solved).  Compiled
loops over the designs instead of Python calls per flight make 10^5 designs
affordable; the tests check it against the scalar solver.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from brushdesign.physics.regime1 import GRAVITY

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
def _value(kind, x, a, b, w, t0, s0, c0):
    if kind == 0:
        return _angle(x, a, b, w, t0, s0, c0)
    return _rate(x, a, b, w, t0, s0, c0)


@njit(cache=True)
def _brentq(kind, xa, xb, xtol, rtol, a, b, w, t0, s0, c0):
    """scipy's ``brentq`` (Brent 1973, as in scipy/optimize/Zeros/brentq.c)."""
    xpre, xcur = xa, xb
    xblk, fblk, spre, scur = 0.0, 0.0, 0.0, 0.0
    fpre = _value(kind, xpre, a, b, w, t0, s0, c0)
    fcur = _value(kind, xcur, a, b, w, t0, s0, c0)
    if fpre == 0.0:
        return xpre
    if fcur == 0.0:
        return xcur
    for _ in range(100):
        if fpre != 0.0 and fcur != 0.0 and (math.copysign(1.0, fpre) != math.copysign(1.0, fcur)):
            xblk, fblk = xpre, fpre
            spre = scur = xcur - xpre
        if abs(fblk) < abs(fcur):
            xpre, xcur, xblk = xcur, xblk, xcur
            fpre, fcur, fblk = fcur, fblk, fcur
        delta = (xtol + rtol * abs(xcur)) / 2.0
        sbis = (xblk - xcur) / 2.0
        if fcur == 0.0 or abs(sbis) < delta:
            return xcur
        if abs(spre) > delta and abs(fcur) < abs(fpre):
            if xpre == xblk:
                stry = -fcur * (xcur - xpre) / (fcur - fpre)
            else:
                dpre = (fpre - fcur) / (xpre - xcur)
                dblk = (fblk - fcur) / (xblk - xcur)
                stry = -fcur * (fblk * dblk - fpre * dpre) / (dblk * dpre * (fblk - fpre))
            if 2.0 * abs(stry) < min(abs(spre), 3.0 * abs(sbis) - delta):
                spre, scur = scur, stry
            else:
                spre, scur = sbis, sbis
        else:
            spre, scur = sbis, sbis
        xpre, fpre = xcur, fcur
        if abs(scur) > delta:
            xcur += scur
        else:
            xcur += delta if sbis > 0 else -delta
        fcur = _value(kind, xcur, a, b, w, t0, s0, c0)
    return xcur


@njit(cache=True)
def _next_liftoff(a, b, w, t):
    ratio = b / a
    if math.sin(w * t) >= ratio:
        return t
    phase = math.asin(ratio)
    k = math.ceil((w * t - phase) / (2 * math.pi))
    return (phase + 2 * math.pi * k) / w


@njit(cache=True)
def _angle_safe_until(x, value, rate, a, b, ceiling):
    """A time up to which the angle provably stays in ``(0, ceiling]`` (``value > 0``).

    ``|th''| <= a + b`` bounds the angle between ``value + rate d -+ (a + b) d^2 / 2``;
    a tenth is kept off the bound for rounding.
    """
    c = a + b
    d = (rate + math.sqrt(rate * rate + 2.0 * c * value)) / c
    if value + abs(rate) * d + 0.5 * c * d * d > ceiling:
        return x
    return x + 0.9 * d


@njit(cache=True)
def _rate_safe_until(x, rate, accel, a, w):
    """A time up to which the rate provably keeps the sign of ``rate`` (> 0, or <= 0).

    ``|th'''| <= a w`` bounds the rate between ``rate + accel d -+ a w d^2 / 2``.
    """
    c = a * w
    if rate > 0:
        d = (accel + math.sqrt(accel * accel + 2.0 * c * rate)) / c
    else:
        d = (-accel + math.sqrt(accel * accel - 2.0 * c * rate)) / c
    return x + 0.9 * d


@njit(cache=True)
def _touchdown(a, b, w, t0, s0, c0, start, step, limit, ceiling):
    """``(time, status)`` of the first sign change of the angle after ``start``.

    The samples are those of the scalar solver (chunks of 256 at ``t + step k``); a
    sample is evaluated only where the bound of :func:`_angle_safe_until` cannot
    rule out a sign change or the tip-over angle since the last one evaluated.
    """
    t = start
    safe = start
    while t < limit:
        k = 0
        while k < _GRID:
            x = t + step * (k + 1)
            if x <= safe:  # skip to the last sample known positive, then evaluate the next
                jump = min(_GRID - 1, int((safe - t) / step) - 1)
                while jump > k and t + step * (jump + 1) > safe:
                    jump -= 1
                k = max(k, jump) + 1
                continue
            value = _angle(x, a, b, w, t0, s0, c0)
            if value <= 0.0:
                left = t + step * k if k > 0 else t
                if _angle(left, a, b, w, t0, s0, c0) <= 0.0:
                    return left, OK
                return _brentq(0, left, x, 1e-14, 1e-12, a, b, w, t0, s0, c0), OK
            if value > ceiling:
                return 0.0, TIPS_OVER
            safe = _angle_safe_until(x, value, _rate(x, a, b, w, t0, s0, c0), a, b, ceiling)
            k += 1
        t = t + step * _GRID
    return 0.0, NO_TOUCHDOWN


@njit(cache=True)
def _peak(a, b, w, t0, s0, c0, t1, dt):
    """Largest angle at a + to - sign change of the rate on ``linspace(t0, t1, n + 1)``.

    The grid is the one of numpy linspace (``i h + t0``, last point ``t1``) as in
    the scalar solver; samples whose sign :func:`_rate_safe_until` already fixes
    are not evaluated.
    """
    n = max(8, int(math.ceil((t1 - t0) / dt)) * 2)
    h = (t1 - t0) / n
    best = 0.0
    previous = _rate(t0, a, b, w, t0, s0, c0)
    safe = _rate_safe_until(t0, previous, a * s0 - b, a, w)
    i = 0
    while i < n:
        right = t1 if i + 1 == n else (i + 1) * h + t0
        if right <= safe:  # samples up to ``safe`` share the sign of ``previous``
            jump = min(n - 1, int((safe - t0) / h) - 1)
            while jump > i and (jump + 1) * h + t0 > safe:
                jump -= 1
            i = max(i, jump) + 1
            continue
        current = _rate(right, a, b, w, t0, s0, c0)
        if previous > 0 and current <= 0:
            root = _brentq(1, i * h + t0, right, 1e-15, 1e-13, a, b, w, t0, s0, c0)
            best = max(best, _angle(root, a, b, w, t0, s0, c0))
        previous = current
        safe = _rate_safe_until(right, current, a * math.sin(w * right) - b, a, w)
        i += 1
    return best


@njit(cache=True)
def _store(out, v0, v1, v2, v3, v4, v5, v6, v7):
    out[0], out[1], out[2], out[3] = v0, v1, v2, v3
    out[4], out[5], out[6], out[7] = v4, v5, v6, v7


@njit(cache=True)
def _hop_one(
    unbalance,
    omega,
    mass,
    motor_arm,
    gravity_arm,
    pivot_inertia,
    pivot_height,
    revolutions,
    settle_revolutions,
    tip_angle,
    out,
):
    """One design into ``out`` (8 numbers, see :func:`hop_many`)."""
    a = unbalance * omega**2 * motor_arm / pivot_inertia
    b = mass * GRAVITY * gravity_arm / pivot_inertia
    if a <= b:
        _store(out, 0.0, 0.0, 0.0, 0.0, math.inf, 0.0, 0.0, 0.0)
        return
    period = 2 * math.pi / omega
    dt = period / _SAMPLES_PER_REVOLUTION
    max_flight = 2 * (2 * a / omega) / b + 2 * math.sqrt(4 * a / omega**2 / b) + 2 * period
    start_measure = settle_revolutions * period
    end_measure = start_measure + revolutions * period
    t = _next_liftoff(a, b, omega, 0.0)
    peaks = np.empty(_MAX_PEAKS)
    first_time, last_time = 0.0, 0.0
    count = 0
    while True:
        s0, c0 = math.sin(omega * t), math.cos(omega * t)
        touch, status = _touchdown(
            a, b, omega, t, s0, c0, t + 1e-6 * period, dt, t + max_flight, tip_angle
        )
        if status != OK:
            _store(out, math.nan, math.nan, math.nan, math.nan, math.nan, 0.0, 1.0, status)
            return
        if t >= start_measure:  # the settling flights' peaks are never used
            if count == 0:
                first_time = t
            peaks[count] = _peak(a, b, omega, t, s0, c0, touch, dt)
            last_time = t
            count += 1
        if t >= end_measure and count > 10:
            break
        if count >= _MAX_PEAKS:
            break
        t = _next_liftoff(a, b, omega, touch)
    window = last_time - first_time
    flights = count - 1
    if window <= 0 or flights <= 0:
        _store(out, peaks[0] if count else 0.0, 0.0, 0.0, 0.0, math.inf, 0.0, 1.0, 0.0)
        return
    total_peak, total_step = 0.0, 0.0
    for i in range(flights):
        total_peak += peaks[i]
        total_step += pivot_height * math.sin(peaks[i])
    mean_peak = total_peak / flights
    steps_per_second = flights / window
    _store(
        out,
        mean_peak,
        steps_per_second,
        total_step / window,
        omega * pivot_height * mean_peak / (2 * math.pi),
        omega / (2 * math.pi) / steps_per_second,
        float(flights),
        1.0,
        0.0,
    )


@njit(cache=True)
def _hop_loop(
    unbalance,
    omega,
    mass,
    motor_arm,
    gravity_arm,
    pivot_inertia,
    pivot_height,
    revolutions,
    settle_revolutions,
    tip_angle,
    out,
):
    for i in range(omega.size):
        _hop_one(
            unbalance[i],
            omega[i],
            mass[i],
            motor_arm[i],
            gravity_arm[i],
            pivot_inertia[i],
            pivot_height[i],
            revolutions,
            settle_revolutions,
            tip_angle,
            out[i],
        )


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
    arrays = np.broadcast_arrays(
        *(
            np.asarray(v, dtype=float)
            for v in (unbalance, omega, mass, motor_arm, gravity_arm, pivot_inertia, pivot_height)
        )
    )
    flat = [np.array(v, dtype=float).ravel() for v in arrays]  # owned, contiguous copies
    out = np.empty((flat[0].size, 8))
    _hop_loop(
        *flat,
        int(revolutions),
        int(settle_revolutions),
        float(tip_angle),  # type: ignore[call-arg]
        out,
    )
    return out
