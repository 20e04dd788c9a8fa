"""Brent's bracketing root finder on plain floats, without importing scipy.optimize.

Regime II refines every touch-down and every flight's peak with a bracketed root.
``scipy.optimize`` takes longer to import than an ``optimize`` run spends in those
roots, so the method is written here: Brent's inverse quadratic interpolation, secant
steps and bisection (R. P. Brent, *Algorithms for Minimization without Derivatives*,
1973, ch. 4), in the arrangement of scipy's ``brentq`` (the one regime II used before),
step for step and with the same floating-point operations, so it returns the same
float; ``tests/physics/test_roots.py`` checks that against ``scipy.optimize.brentq``.
The steps (:func:`brent_steps_for`) are written so that numba compiles the same function
for the compiled regime II kernel (:mod:`brushdesign.physics.hopping_kernel`).
"""

from __future__ import annotations

import math
from collections.abc import Callable

#: The smallest relative tolerance allowed (as scipy: four machine epsilons).
MIN_RTOL = 4 * 2.220446049250313e-16


def brentq(
    func: Callable[[float], float],
    a: float,
    b: float,
    xtol: float = 2e-12,
    rtol: float = MIN_RTOL,
    maxiter: int = 100,
) -> float:
    """A root of ``func`` in ``[a, b]``, where ``func(a)`` and ``func(b)`` differ in sign.

    Parameters
    ----------
    func : callable  float -> float
    a, b : float     the bracket
    xtol, rtol : float
        The root is within ``xtol + rtol * |root|`` of the returned value.
    maxiter : int

    Returns
    -------
    float

    Raises
    ------
    ValueError
        When the signs at ``a`` and ``b`` agree, a tolerance is too small, or
        ``func`` returns NaN.
    RuntimeError
        When ``maxiter`` steps do not converge.

    Examples
    --------
    >>> round(brentq(lambda x: x * x - 2.0, 0.0, 2.0, xtol=1e-14, rtol=1e-12), 12)
    1.414213562373
    """
    if xtol <= 0:
        raise ValueError(f"xtol too small ({xtol:g} <= 0)")
    if rtol < MIN_RTOL:
        raise ValueError(f"rtol too small ({rtol:g} < {MIN_RTOL:g})")

    def value(x: float) -> float:
        fx = float(func(x))
        if math.isnan(fx):
            raise ValueError(f"the function value at x={x:f} is NaN; the root cannot be found")
        return fx

    previous, current = float(a), float(b)
    f_previous, f_current = value(previous), value(current)
    if f_previous * f_current > 0:
        raise ValueError("f(a) and f(b) must have different signs")
    steps = brent_steps_for(value)
    root, converged = steps((), previous, current, f_previous, f_current, xtol, rtol, maxiter)
    if not converged:
        raise RuntimeError(f"Brent's method did not converge in {maxiter} steps")
    return root


def brent_steps_for(func: Callable[..., float]) -> Callable[..., tuple[float, bool]]:
    """Brent's steps with the function ``func(x, *args)``:
    ``steps(args, a, b, f_a, f_b, xtol, rtol, maxiter) -> (root, converged)`` on
    ``[a, b]`` from the values ``f_a``, ``f_b`` at its ends (of opposite signs, or one
    zero); the last estimate, not converged, when ``maxiter`` steps do not converge.

    The one implementation of the method here: :func:`brentq` runs it in Python, and
    :mod:`brushdesign.physics.hopping_kernel` compiles the same function with numba for
    its compiled ``func`` (so it is written in the part of Python numba compiles:
    floats, a tuple of arguments, no exceptions; ``func`` is a closure variable, not an
    argument, so the compiled kernel can be cached).  numba's cache follows only the
    file a compiled function is defined in: after editing this function, delete the
    ``hopping_kernel`` entries of ``brushdesign/physics/__pycache__`` (``*.nbi``,
    ``*.nbc``), or the kernel keeps the steps it was compiled with.
    """

    def steps(
        args: tuple,
        a: float,
        b: float,
        f_a: float,
        f_b: float,
        xtol: float,
        rtol: float,
        maxiter: int,
    ) -> tuple[float, bool]:
        previous, current = a, b
        f_previous, f_current = f_a, f_b
        if f_previous == 0:
            return previous, True
        if f_current == 0:
            return current, True
        # ``current`` is the best estimate, ``other`` the far end of the bracket, and
        # ``step``/``step_before`` the last two steps taken.
        other = f_other = step = step_before = 0.0
        for _ in range(maxiter):
            # the signs by their sign bits (-0.0 counts as negative, as C's ``signbit``)
            signs_differ = math.copysign(1.0, f_previous) != math.copysign(1.0, f_current)
            if f_previous != 0 and f_current != 0 and signs_differ:
                other, f_other = previous, f_previous
                step_before = step = current - previous
            if abs(f_other) < abs(f_current):
                previous, current, other = current, other, current
                f_previous, f_current, f_other = f_current, f_other, f_current
            delta = (xtol + rtol * abs(current)) / 2
            half = (other - current) / 2
            if f_current == 0 or abs(half) < delta:
                return current, True
            if abs(step_before) > delta and abs(f_current) < abs(f_previous):
                if previous == other:  # secant through the two ends
                    trial = -f_current * (current - previous) / (f_current - f_previous)
                else:  # inverse quadratic through the three points
                    slope_previous = (f_previous - f_current) / (previous - current)
                    slope_other = (f_other - f_current) / (other - current)
                    trial = (
                        -f_current
                        * (f_other * slope_other - f_previous * slope_previous)
                        / (slope_other * slope_previous * (f_other - f_previous))
                    )
                if 2 * abs(trial) < min(abs(step_before), 3 * abs(half) - delta):
                    step_before, step = step, trial
                else:
                    step_before = step = half
            else:
                step_before = step = half
            previous, f_previous = current, f_current
            current += step if abs(step) > delta else (delta if half > 0 else -delta)
            f_current = func(current, *args)
        return current, False

    return steps
