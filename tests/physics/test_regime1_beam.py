"""Regime I: the lumped brush and the paper's beam formulas against independent references."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_bvp
from scipy.optimize import brentq

from brushdesign.physics import regime1 as r1

# The paper's rod (Sec. "Design and control"): l = 0.01 m, m r = 1e-4 kg m,
# E = 2.1e11 N/m^2, I = (1/4) pi (1.2 mm)^4.
PAPER_LENGTH = 0.01
PAPER_UNBALANCE = 1e-4
PAPER_EI = 2.1e11 * 0.25 * math.pi * (1.2e-3) ** 4
STEEL_DENSITY = 7850.0
PAPER_AREA = math.pi * (1.2e-3) ** 2


def _guided_pinned_matrix(beta_l: float) -> np.ndarray:
    """Boundary-condition matrix of ``v = A cos bx + B sin bx + C cosh bx + D sinh bx``.

    Rows: ``v'(0) = 0`` and ``v'''(0) = 0`` (guide), ``v(l) = 0`` and ``v''(l) = 0``
    (pin); each row is divided by the power of ``beta`` it carries, and the
    ``cosh``/``sinh`` columns by ``cosh(beta l)`` to keep the matrix well scaled.
    """
    c, s = math.cos(beta_l), math.sin(beta_l)
    ch, sh = math.cosh(beta_l), math.sinh(beta_l)
    scale = 1.0 / ch
    return np.array(
        [
            [0.0, 1.0, 0.0, 1.0 * scale],  # v'(0)   = b (-A sin0 + B cos0 + C sinh0 + D cosh0)
            [0.0, -1.0, 0.0, 1.0 * scale],  # v'''(0) = b^3 (A sin0 - B cos0 + C sinh0 + D cosh0)
            [c, s, ch * scale, sh * scale],  # v(l)
            [-c, -s, ch * scale, sh * scale],  # v''(l) = b^2 (-A cos - B sin + C cosh + D sinh)
        ]
    )


def _first_guided_pinned_root() -> float:
    """First positive root of the characteristic determinant, found numerically."""
    grid = np.linspace(0.05, 6.0, 600)
    values = np.array([np.linalg.det(_guided_pinned_matrix(x)) for x in grid])
    change = np.nonzero(np.sign(values[:-1]) != np.sign(values[1:]))[0]
    assert change.size, "no root of the frequency equation in (0.05, 6)"
    i = change[0]
    return brentq(
        lambda x: np.linalg.det(_guided_pinned_matrix(x)), grid[i], grid[i + 1], xtol=1e-14
    )


def test_frequency_equation_root_is_found_numerically():
    """Reference: the guided-pinned characteristic determinant, solved by root finding.

    The root must come out as ``beta l = pi / 2`` without being assumed.
    """
    assert _first_guided_pinned_root() == pytest.approx(math.pi / 2, rel=1e-10)


@pytest.mark.parametrize(
    ("bending_stiffness", "mass_per_length", "length"),
    [
        (PAPER_EI, STEEL_DENSITY * PAPER_AREA, PAPER_LENGTH),  # the paper's rod
        (40 * 2.5e9 * math.pi * 0.2e-3**4 / 64, 40 * 1140 * math.pi * 0.1e-3**2, 0.006),  # nylon
        (1.0, 1.0, 1.0),
    ],
)
def test_lumped_natural_frequency_matches_exact_first_mode(
    bending_stiffness, mass_per_length, length
):
    """Reference: exact first mode of a guided-pinned Euler-Bernoulli beam.

    ``omega_1 = (beta_1 l)^2 / l^2 * sqrt(E I / (rho A))`` with ``beta_1 l`` the first
    root of the frequency equation (computed above).  The lumped model must be within
    1 % at every inclination.
    """
    beta_l = _first_guided_pinned_root()
    exact = beta_l**2 / length**2 * math.sqrt(bending_stiffness / mass_per_length)
    brush_mass = mass_per_length * length
    for inclination in (0.0, 1e-6, 0.8, 1.4):
        lumped = float(r1.natural_frequency(length, inclination, bending_stiffness, brush_mass))
        assert abs(lumped / exact - 1.0) < 0.01
    # and it is not the paper's dimensionally broken eq:natfrebrush, whose value
    # sqrt(6 E I / (M_b l^4)) differs from the exact mode by a factor 1/sqrt(l)
    if length != 1.0:
        broken = math.sqrt(6 * bending_stiffness / (brush_mass * length**4))
        assert abs(broken / exact - 1.0) > 0.5


def test_natural_frequency_inclination_convention():
    """Reference: a beam's bending mode does not depend on its tilt (the exact
    guided-pinned mode has no ``a`` in it), so ``omega_n`` is the same at 0 and 60 deg;
    ``t_bar = pi / (2 omega_n)``."""
    args = (0.01, PAPER_EI, STEEL_DENSITY * PAPER_AREA * 0.01)
    base = float(r1.natural_frequency(args[0], 0.0, *args[1:]))
    tilted = float(r1.natural_frequency(args[0], math.radians(60), *args[1:]))
    assert tilted == base
    assert float(r1.return_time(args[0], 0.0, *args[1:])) == pytest.approx(math.pi / (2 * base))


def test_motor_robot_speed_as_published():
    """Reference: ``eq:motorrobotspeeds`` evaluated by hand for the paper's parameters.

    ``omega = 2000 rad/s, alpha = 45 deg``:
    ``E I = 2.1e11 * pi/4 * 1.2e-3^4 = 0.342006 N m^2``, ``F = m r w^2 = 400 N``,
    ``theta = F l^2 cos a / (3 E I) = 0.0275670``,
    ``v = w / (2 pi) (l cos(a - theta) - l cos a) = 0.0611845 m/s``.
    """
    assert PAPER_EI == pytest.approx(0.342006, rel=1e-5)
    theta = float(
        r1.bend_angle_static(PAPER_UNBALANCE, 2000.0, PAPER_LENGTH, math.pi / 4, PAPER_EI)
    )
    assert theta == pytest.approx(0.0275670, rel=1e-5)
    speed = float(
        r1.velocity_quasi_static(PAPER_UNBALANCE, 2000.0, PAPER_LENGTH, math.pi / 4, PAPER_EI)
    )
    assert speed == pytest.approx(0.0611845, rel=1e-5)


@pytest.mark.parametrize("omega", [300.0, 1000.0, 1570.8])
@pytest.mark.parametrize("alpha_deg", [15.0, 45.0, 75.0])
def test_motor_robot_speed_formula_written_out(omega, alpha_deg):
    """Reference: ``eq:motorrobotspeeds`` written out literally with ``math``."""
    alpha = math.radians(alpha_deg)
    l, mr, EI = PAPER_LENGTH, PAPER_UNBALANCE, PAPER_EI
    theta = mr * omega**2 * l**2 * math.cos(alpha) / (3 * EI)
    expected = omega / (2 * math.pi) * (l * math.cos(alpha - theta) - l * math.cos(alpha))
    got = float(r1.velocity_quasi_static(mr, omega, l, alpha, EI))
    assert got == pytest.approx(expected, rel=1e-13)


def test_paper_beam_solution_satisfies_the_bvp():
    """Reference: the BVP ``eq:eb`` itself, checked on the paper's polynomial solution
    ``v = F cos a / (6 E I) xi^3 - F l cos a / (2 E I) xi^2`` (``np.polynomial``)."""
    force, alpha, l, EI = 250.0, math.radians(30), PAPER_LENGTH, PAPER_EI
    fc = force * math.cos(alpha)
    v = np.polynomial.Polynomial([0.0, 0.0, -fc * l / (2 * EI), fc / (6 * EI)])
    scale = fc * l**3 / EI
    assert abs(v.deriv(4)(0.3 * l)) == 0.0
    assert EI * v.deriv(3)(l) == pytest.approx(fc, rel=1e-12)
    assert abs(EI * v.deriv(2)(l)) < 1e-12 * fc * l
    assert abs(v.deriv(1)(0.0)) < 1e-15 * scale / l
    assert abs(v(0.0)) < 1e-15 * scale
    tip = float(r1.tip_deflection(force / 1e6, 1e3, l, alpha, EI))  # F = m r w^2 = 250 N
    assert abs(v(l)) == pytest.approx(tip, rel=1e-12)


def test_tip_deflection_against_numerical_bvp():
    """Reference: ``scipy.integrate.solve_bvp`` on ``eq:eb`` (clamped root, tip shear)."""
    force, alpha, l, EI = 120.0, math.radians(50), PAPER_LENGTH, PAPER_EI
    fc = force * math.cos(alpha)

    def rhs(x, y):
        return np.vstack([y[1], y[2], y[3], np.zeros_like(x)])

    def bc(ya, yb):
        return np.array([ya[0], ya[1], yb[2], EI * yb[3] - fc])

    x = np.linspace(0.0, l, 21)
    sol = solve_bvp(rhs, bc, x, np.zeros((4, x.size)), tol=1e-10)
    assert sol.success
    tip = float(r1.tip_deflection(force / 1e4, 1e2, l, alpha, EI))
    assert abs(sol.sol(l)[0]) == pytest.approx(tip, rel=1e-8)


def test_static_angle_of_lumped_model_is_vertdisp():
    """Reference: ``eq:vertdisp`` -- the torque spring ``k_theta = 3 E I / l`` forced by the
    moment ``F l cos a`` has the static angle ``F l^2 cos a / (3 E I)``, i.e.
    ``eq:vertdisp / l`` (one ``cos a``, not ``cos^2 a``)."""
    mr, omega, l, alpha, EI = PAPER_UNBALANCE, 800.0, PAPER_LENGTH, math.radians(40), PAPER_EI
    force = mr * omega**2
    spring = float(r1.lumped_stiffness(l, alpha, EI))
    vertdisp = force * l**3 * math.cos(alpha) / (3 * EI)
    assert force * l * math.cos(alpha) / spring == pytest.approx(vertdisp / l, rel=1e-13)
    assert float(r1.bend_angle_static(mr, omega, l, alpha, EI)) == pytest.approx(vertdisp / l)


def test_root_stress_closed_form():
    """Reference: cantilever root moment ``M = F cos(a) l`` and ``sigma = M c / I``."""
    mr, omega, l, alpha = PAPER_UNBALANCE, 500.0, PAPER_LENGTH, math.radians(45)
    E, c = 2.1e11, 1.2e-3
    second_moment = math.pi * c**4 / 4
    theta = float(r1.bend_angle_static(mr, omega, l, alpha, E * second_moment))
    moment = mr * omega**2 * math.cos(alpha) * l
    assert float(r1.root_stress(theta, l, E, c)) == pytest.approx(moment * c / second_moment)


def test_liftoff_ratio_and_speed():
    """Reference: ``m r w^2 / (M g)`` and ``sqrt(M g / (m r))`` with g = 9.80665."""
    assert float(r1.liftoff_ratio(1e-7, 1000.0, 0.05)) == pytest.approx(0.1 / (0.05 * 9.80665))
    speed = r1.liftoff_speed(1e-7, 0.05)
    assert float(r1.liftoff_ratio(1e-7, speed, 0.05)) == pytest.approx(1.0)
