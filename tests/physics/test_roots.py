"""Brent's root finder gives scipy's floats, bit for bit.

Independent reference: ``scipy.optimize.brentq`` on the same functions and brackets, and
regime II's hopping run once with it swapped in.
"""

from __future__ import annotations

import functools
import math

import pytest
from scipy.optimize import brentq as scipy_brentq

from brushdesign.physics import regime2
from brushdesign.physics.roots import brentq

CASES = [
    (lambda x: x * x - 2.0, 0.0, 2.0),
    (lambda x: math.cos(x) - x, 0.0, 1.0),
    (lambda x: math.exp(x) - 5.0, -3.0, 4.0),
    (lambda x: (x - 0.3) ** 3, -1.0, 1.0),
    (lambda x: math.sin(40.0 * x) + 0.2, 0.0, 0.1),
    (lambda x: math.tanh(1e3 * (x - 1e-4)), -1.0, 1.0),
    (lambda x: x, -1.0, 1.0),
    (lambda x: x - 1.0, 1.0, 3.0),  # a root at the bracket's end
    (lambda x: 1e-300 * (x - 0.7), 0.0, 1.0),
]


@pytest.mark.parametrize("case", range(len(CASES)))
@pytest.mark.parametrize(
    "tolerances", [(2e-12, 8.881784197001252e-16), (1e-14, 1e-12), (1e-3, 1e-6)]
)
def test_same_float_as_scipy(case, tolerances):
    func, a, b = CASES[case]
    xtol, rtol = tolerances
    for left, right in ((a, b), (b, a)):
        for maxiter in (100, 1000):
            try:
                expected = scipy_brentq(func, left, right, xtol=xtol, rtol=rtol, maxiter=maxiter)
            except RuntimeError:  # scipy does not converge: neither may we
                with pytest.raises(RuntimeError):
                    brentq(func, left, right, xtol=xtol, rtol=rtol, maxiter=maxiter)
                continue
            assert brentq(func, left, right, xtol=xtol, rtol=rtol, maxiter=maxiter) == expected


def test_refusals_match_scipy():
    for call in (brentq, scipy_brentq):
        with pytest.raises(ValueError):
            call(lambda x: x * x + 1.0, -1.0, 1.0)
        with pytest.raises(ValueError):
            call(lambda x: x, -1.0, 1.0, rtol=1e-17)
        with pytest.raises(ValueError):
            call(lambda x: math.nan if x > 0 else -1.0, -1.0, 1.0)
        with pytest.raises(RuntimeError):
            call(lambda x: math.tanh(1e3 * (x - 1e-4)), -1.0, 1.0, xtol=1e-300, maxiter=3)


def test_hopping_is_unchanged_with_scipys_brentq(monkeypatch):
    arguments = dict(
        unbalance=2e-5,
        omega=2 * math.pi * 120,
        mass=0.03,
        motor_arm=0.015,
        gravity_arm=0.015,
        pivot_inertia=2e-5,
        pivot_height=0.012,
        revolutions=40,
        settle_revolutions=10,
    )
    ours = regime2.simulate_hopping(**arguments)
    monkeypatch.setattr(regime2, "brentq", scipy_brentq)
    assert regime2.simulate_hopping(**arguments) == ours


def test_the_compiled_kernel_steps_give_scipys_float():
    """Reference: ``scipy.optimize.brentq`` on the kernel's angle and rate (their plain
    Python functions) in brackets found on a grid: the regime II kernel compiles the same
    steps as :func:`brentq`, with its own function, and must return the same float."""
    from brushdesign.physics import hopping_kernel as kernel

    a, b, w, t0 = 6.0e4, 1.0e4, 1000.0, 2.0e-4
    parameters = (a, b, w, t0, math.sin(w * t0), math.cos(w * t0))
    cases = ((0, kernel._angle, 1e-14, 1e-12), (1, kernel._rate, 1e-15, 1e-13))
    checked = 0
    for kind, compiled, xtol, rtol in cases:
        func = functools.partial(_in_time, compiled.py_func, parameters)
        grid = [t0 + 1e-6 + 1e-5 * i for i in range(4000)]
        values = [func(x) for x in grid]
        for x0, x1, f0, f1 in zip(grid, grid[1:], values, values[1:], strict=False):
            if f0 * f1 < 0:
                expected = scipy_brentq(func, x0, x1, xtol=xtol, rtol=rtol)
                assert kernel._brentq(kind, x0, x1, f0, f1, xtol, rtol, *parameters) == expected
                assert brentq(func, x0, x1, xtol=xtol, rtol=rtol) == expected
                checked += 1
    assert checked >= 4


def _in_time(function, parameters, x):
    return function(x, *parameters)
