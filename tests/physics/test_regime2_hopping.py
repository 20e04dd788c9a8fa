"""Regime II hopping: the flight-by-flight hybrid simulation against brute force."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.integrate import solve_ivp

from brushdesign.physics import regime2
from brushdesign.physics.regime1 import GRAVITY
from brushdesign.physics.regime2 import simulate_hopping, simulate_hopping_fine_step

OMEGA = 1000.0  # [rad/s]
INERTIA = 1e-5  # I_P [kg m^2]
ARM = 0.01  # w = w_G [m]
HEIGHT = 0.01  # h [m]
MASS = 0.05  # M [kg]
SETTLE = 20  # revolutions discarded by both simulations


def _unbalance(push_over_gravity: float) -> float:
    """``m r`` such that ``m r w^2 w / (M g w_G)`` is the given ratio."""
    return push_over_gravity * MASS * GRAVITY / OMEGA**2


def _fine_step_statistics(unbalance: float, revolutions: float, steps_per_revolution: int):
    """Peak angle, steps per second and speed of the brute-force run, measured like
    the hybrid one: lift-offs after the settling time, speed ``sum h sin(peak) / window``."""
    period = 2 * math.pi / OMEGA
    run = simulate_hopping_fine_step(
        unbalance,
        OMEGA,
        MASS,
        ARM,
        ARM,
        INERTIA,
        (SETTLE + revolutions) * period,
        steps_per_revolution,
    )
    liftoffs, peaks = run["liftoffs"], run["peaks"]
    measured = np.nonzero(liftoffs >= SETTLE * period)[0]
    assert measured.size >= 6, "brute-force run too short"
    first, last = measured[0], measured[-1]
    window = liftoffs[last] - liftoffs[first]
    flights = peaks[first:last]
    return (
        float(np.mean(flights)),
        (last - first) / window,
        float(HEIGHT * np.sum(np.sin(flights)) / window),
    )


@pytest.mark.parametrize(
    ("push_over_gravity", "revolutions_per_step", "steps_per_revolution"),
    [
        (3.0, 1, 4000),  # one hop per revolution
        (6.0, 2, 4000),  # flights of two revolutions
        (30.0, 10, 4000),  # weak gravity: flights of ten revolutions
        (100.0, 32, 2000),  # very weak gravity: flights of 32 revolutions
    ],
)
def test_hybrid_matches_fine_step_integration(
    push_over_gravity, revolutions_per_step, steps_per_revolution
):
    """Reference: brute-force semi-implicit Euler with ``th >= 0`` projection
    (``simulate_hopping_fine_step``, thousands of steps per motor revolution).

    Peak angle, steps per second and speed agree; the flights last the expected
    number of revolutions, and the paper's one-step-per-revolution speed overstates
    the real one by about that factor.  (At 100 times gravity the
    peak is 2.5 rad: far outside the small-angle model, kept as a numerical case.)
    """
    unbalance = _unbalance(push_over_gravity)
    hybrid = simulate_hopping(
        unbalance, OMEGA, MASS, ARM, ARM, INERTIA, HEIGHT, settle_revolutions=SETTLE
    )
    assert hybrid.lifts_off and hybrid.flights >= 10
    revolutions = 12 * revolutions_per_step + 4
    peak, steps, speed = _fine_step_statistics(unbalance, revolutions, steps_per_revolution)
    assert hybrid.peak_angle_rad == pytest.approx(peak, rel=2e-3)
    assert hybrid.steps_per_second == pytest.approx(steps, rel=2e-3)
    assert hybrid.velocity_m_s == pytest.approx(speed, rel=3e-3)
    assert hybrid.revolutions_per_step == pytest.approx(revolutions_per_step, rel=1e-3)
    # the paper's formula counts one step of h |th_hat| per revolution
    peak = hybrid.peak_angle_rad
    overstatement = hybrid.velocity_one_step_per_revolution_m_s / hybrid.velocity_m_s
    assert overstatement == pytest.approx(revolutions_per_step * peak / math.sin(peak), rel=0.02)


def test_no_liftoff_when_gravity_wins():
    """Reference: ``m r w^2 w <= M g w_G`` means ``th'' <= 0`` always; the brute-force
    run never leaves the ground either."""
    unbalance = _unbalance(0.9)
    hybrid = simulate_hopping(unbalance, OMEGA, MASS, ARM, ARM, INERTIA, HEIGHT)
    assert not hybrid.lifts_off
    assert hybrid.velocity_m_s == hybrid.steps_per_second == hybrid.peak_angle_rad == 0.0
    run = simulate_hopping_fine_step(
        unbalance, OMEGA, MASS, ARM, ARM, INERTIA, 30 * 2 * math.pi / OMEGA, 1000
    )
    assert run["liftoffs"].size == 0 and np.all(run["angle"] == 0.0)


def test_closed_form_flight_matches_direct_integration():
    """Reference: ``solve_ivp`` of ``th'' = a sin(w t) - b`` from a lift-off state."""
    a, b = 30.0 * 50.0, 50.0
    t0, th0, dth0 = 0.0123, 0.002, 0.4
    flight = regime2._Flight(a, b, OMEGA, t0, th0, dth0)
    times = np.linspace(t0, t0 + 12 * 2 * math.pi / OMEGA, 400)
    sol = solve_ivp(
        lambda t, y: [y[1], a * math.sin(OMEGA * t) - b],
        (t0, times[-1]),
        [th0, dth0],
        t_eval=times,
        method="DOP853",
        rtol=1e-12,
        atol=1e-14,
    )
    assert np.allclose(flight.angle(times), sol.y[0], rtol=0, atol=1e-10)
    assert np.allclose(flight.rate(times), sol.y[1], rtol=0, atol=1e-8)


def test_hybrid_matches_event_driven_integration():
    """Reference: an independent hybrid integrator -- ``solve_ivp`` with a touch-down
    event, rest on the ground until ``a sin(w t) = b`` -- over the first flights."""
    unbalance = _unbalance(6.0)
    a = unbalance * OMEGA**2 * ARM / INERTIA
    b = MASS * GRAVITY * ARM / INERTIA
    period = 2 * math.pi / OMEGA
    phase = math.asin(b / a) / OMEGA
    t, liftoffs, peaks = phase, [], []
    while len(liftoffs) < 12:

        def touch(s, y):
            return y[0]

        touch.terminal, touch.direction = True, -1
        sol = solve_ivp(
            lambda s, y: [y[1], a * math.sin(OMEGA * s) - b],
            (t + 1e-7 * period, t + 20 * period),
            [0.0, 0.0],
            events=touch,
            method="DOP853",
            rtol=1e-11,
            atol=1e-15,
            dense_output=True,
        )
        land = float(sol.t_events[0][0])
        grid = np.linspace(t + 1e-7 * period, land, 4000)
        liftoffs.append(t)
        peaks.append(float(np.max(sol.sol(grid)[0])))
        k = math.ceil((land - phase) / period)  # landed in the falling phase: wait
        t = phase + k * period
    hybrid = simulate_hopping(
        unbalance, OMEGA, MASS, ARM, ARM, INERTIA, HEIGHT, settle_revolutions=0, revolutions=20
    )
    assert hybrid.steps_per_second == pytest.approx(
        (len(liftoffs) - 1) / (liftoffs[-1] - liftoffs[0]), rel=1e-9
    )
    assert hybrid.peak_angle_rad == pytest.approx(np.mean(peaks), rel=1e-6)
