"""The damped forced response of the brush alone (massless body) against a numerical
integration."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from brushdesign.physics import regime1 as r1

# A nylon brush set (40 bristles of 0.2 mm, 6 mm long, 45 deg), written out here.
LENGTH = 0.006
INCLINATION = math.radians(45)
BENDING_STIFFNESS = 40 * 2.5e9 * math.pi * 0.2e-3**4 / 64
BRUSH_MASS = 40 * 1140 * math.pi * 0.1e-3**2 * LENGTH
DAMPING = 0.02
UNBALANCE = 1e-7


def _lumped_parameters() -> tuple[float, float, float]:
    """``k_theta = 3 E I / l``, ``I_theta = M_b l^2 / 2``, ``c = 2 zeta sqrt(k I)``."""
    stiffness = 3 * BENDING_STIFFNESS / LENGTH
    inertia = BRUSH_MASS * LENGTH**2 / 2
    return stiffness, inertia, 2 * DAMPING * math.sqrt(stiffness * inertia)


def _integrated_amplitude(omega: float) -> float:
    """Steady amplitude of ``I th'' + c th' + k th = m r w^2 l cos(a) sin(w t)`` from rest
    (DOP853)."""
    stiffness, inertia, damping = _lumped_parameters()
    force = UNBALANCE * omega**2 * LENGTH * math.cos(INCLINATION)
    omega_n = math.sqrt(stiffness / inertia)
    settle = 16.0 / (DAMPING * omega_n)  # transient down by exp(-16)
    period = 2 * math.pi / omega
    end = settle + 3 * period

    def rhs(t, y):
        return [y[1], (force * math.sin(omega * t) - damping * y[1] - stiffness * y[0]) / inertia]

    sol = solve_ivp(
        rhs,
        (0.0, end),
        [0.0, 0.0],
        method="DOP853",
        rtol=1e-10,
        atol=1e-12 * force / stiffness,
        dense_output=True,
    )
    assert sol.success
    window = np.linspace(end - 2 * period, end, 4001)
    return float(np.max(np.abs(sol.sol(window)[0])))


@pytest.mark.parametrize("ratio", [0.3, 0.8, 0.97, 1.0, 1.03, 1.5, 3.0])
def test_dynamic_amplitude_matches_ode_integration(ratio):
    """Reference: ``scipy.integrate.solve_ivp`` of the lumped ODE to steady state.

    ``bend_angle_dynamic`` must equal the integrated steady amplitude at
    ``s = w / w_n`` below, near and above resonance.
    """
    stiffness, inertia, _ = _lumped_parameters()
    omega_n = math.sqrt(stiffness / inertia)
    assert float(
        r1.natural_frequency(LENGTH, INCLINATION, BENDING_STIFFNESS, BRUSH_MASS)
    ) == pytest.approx(omega_n, rel=1e-12)
    omega = ratio * omega_n
    model = float(
        r1.bend_angle_dynamic(
            UNBALANCE, omega, LENGTH, INCLINATION, BENDING_STIFFNESS, BRUSH_MASS, DAMPING
        )
    )
    assert model == pytest.approx(_integrated_amplitude(omega), rel=2e-4)


def test_resonant_amplitude_is_static_over_two_zeta():
    """Reference: the integrated amplitude at ``s = 1`` is ``1 / (2 zeta)`` times the
    static angle ``F l cos(a) / k_theta``; the paper's undamped formula diverges there."""
    stiffness, inertia, _ = _lumped_parameters()
    omega_n = math.sqrt(stiffness / inertia)
    static = UNBALANCE * omega_n**2 * LENGTH * math.cos(INCLINATION) / stiffness
    assert _integrated_amplitude(omega_n) == pytest.approx(static / (2 * DAMPING), rel=2e-4)
    assert float(r1.amplification(omega_n, omega_n, DAMPING)) == pytest.approx(1 / (2 * DAMPING))


@pytest.mark.parametrize("alpha_deg", [10.0, 45.0, 80.0])
def test_static_limit_is_vertdisp_and_quasi_static_speed(alpha_deg):
    """Reference: ``eq:vertdisp`` ``|v(l)| = F l^3 cos a / (3 E I)`` and
    ``eq:motorrobotspeeds``, reached by the dynamic model for ``w << w_n``."""
    alpha = math.radians(alpha_deg)
    omega_n = float(r1.natural_frequency(LENGTH, alpha, BENDING_STIFFNESS, BRUSH_MASS))
    omega = 1e-4 * omega_n
    force = UNBALANCE * omega**2
    vertdisp = force * LENGTH**3 * math.cos(alpha) / (3 * BENDING_STIFFNESS)
    dynamic = float(
        r1.bend_angle_dynamic(
            UNBALANCE, omega, LENGTH, alpha, BENDING_STIFFNESS, BRUSH_MASS, DAMPING
        )
    )
    assert dynamic * LENGTH == pytest.approx(vertdisp, rel=1e-7)
    resonant = float(
        r1.velocity_resonant(
            UNBALANCE, omega, LENGTH, alpha, BENDING_STIFFNESS, BRUSH_MASS, DAMPING
        )
    )
    quasi_static = float(
        r1.velocity_quasi_static(UNBALANCE, omega, LENGTH, alpha, BENDING_STIFFNESS)
    )
    assert resonant == pytest.approx(quasi_static, rel=1e-7)
    # away from the limit the two models differ (the test can tell them apart)
    near = 0.9 * omega_n
    assert float(
        r1.bend_angle_dynamic(
            UNBALANCE, near, LENGTH, alpha, BENDING_STIFFNESS, BRUSH_MASS, DAMPING
        )
    ) > 4 * float(r1.bend_angle_static(UNBALANCE, near, LENGTH, alpha, BENDING_STIFFNESS))
