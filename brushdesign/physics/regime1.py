"""Regime I: the flexible brush (Euler-Bernoulli beam and its lumped model).

Every formula is written once against a tiny math namespace (:mod:`numpy` or
:mod:`casadi`), so the optimizer differentiates the very code the simulator
evaluates.  Arguments are SI floats, numpy arrays or CasADi expressions.

Convention for ``cos(alpha)`` (NOTES.md item 3): the force ``F`` of the motor
acts vertically; its component normal to a brush inclined at ``alpha`` from the
ground is ``F cos(alpha)``.  This factor appears once, in the lumped stiffness
``k_theta = 3 E I / (l^2 cos(alpha))``, and the lumped model is forced with
``F`` itself, so its static angle ``F / k_theta`` equals ``eq:vertdisp``
divided by ``l``.  ``E I`` is the bending stiffness of the whole brush set
(``bristles`` bristles in parallel).
"""

from __future__ import annotations

import math

from brushdesign.physics.mathns import namespace

GRAVITY = 9.80665  # [m/s^2]


def excitation_force(unbalance, omega):
    """Amplitude of the ERM motor force ``F0 = m r omega^2`` [N].

    Parameters
    ----------
    unbalance : float  [kg m]   ``m r``
    omega : float  [rad/s]
    """
    return unbalance * omega**2


def bend_angle_static(unbalance, omega, length, inclination, bending_stiffness):
    """Static brush angle ``theta = F l^2 cos(a) / (3 E I)`` [rad] (``eq:vertdisp`` / l).

    Parameters
    ----------
    unbalance : float  [kg m]
    omega : float  [rad/s]
    length : float  [m]
    inclination : float  [rad]
    bending_stiffness : float  [N m^2]   ``E I`` of the brush set

    Examples
    --------
    The paper's rod (``E I = 2.1e11 * pi/4 * 1.2e-3**4``) at 1000 rad/s, 45 deg:

    >>> EI = 2.1e11 * math.pi / 4 * 1.2e-3**4
    >>> round(float(bend_angle_static(1e-4, 1000.0, 0.01, math.pi / 4, EI)), 6)
    0.006892
    """
    ns = namespace(unbalance, omega, length, inclination, bending_stiffness)
    force = excitation_force(unbalance, omega)
    return force * length**2 * ns.cos(inclination) / (3.0 * bending_stiffness)


def tip_deflection(unbalance, omega, length, inclination, bending_stiffness):
    """Tip deflection ``|v(l)| = F l^3 cos(a) / (3 E I)`` [m] (``eq:vertdisp``)."""
    return length * bend_angle_static(unbalance, omega, length, inclination, bending_stiffness)


def step_length(angle, length, inclination):
    """Net step ``delta = l cos(a - theta) - l cos(a)`` [m] for a brush angle ``theta``."""
    ns = namespace(angle, length, inclination)
    return length * (ns.cos(inclination - angle) - ns.cos(inclination))


def velocity_quasi_static(unbalance, omega, length, inclination, bending_stiffness):
    """Body speed of ``eq:motorrobotspeeds`` exactly as published [m/s].

    ``v = omega / (2 pi) * (l cos(a - theta) - l cos(a))``, one step per motor
    revolution, ``theta`` the static angle of :func:`bend_angle_static`.

    Examples
    --------
    >>> EI = 2.1e11 * math.pi / 4 * 1.2e-3**4
    >>> round(float(velocity_quasi_static(1e-4, 2000.0, 0.01, math.pi / 4, EI)), 4)
    0.0612
    """
    theta = bend_angle_static(unbalance, omega, length, inclination, bending_stiffness)
    return omega / (2.0 * math.pi) * step_length(theta, length, inclination)


def lumped_stiffness(length, inclination, bending_stiffness):
    """``k_theta = 3 E I / (l^2 cos a)`` [N/rad] (``eq:lumpedk``)."""
    ns = namespace(length, inclination, bending_stiffness)
    return 3.0 * bending_stiffness / (length**2 * ns.cos(inclination))


def lumped_inertia(brush_mass, length):
    """``I_theta = M_b l / 2`` [kg m], the dimensionally consistent ``eq:lumpedm``.

    The paper's ``M_b l^2 / 2`` does not match a stiffness in N/rad
    (NOTES.md item 1); ``M_b`` is the mass of the brush set.
    """
    return brush_mass * length / 2.0


def natural_frequency(length, inclination, bending_stiffness, brush_mass):
    """``omega_n = sqrt(6 E I / (M_b l^3 cos a))`` [rad/s].

    The consistent form of ``eq:natfrebrush``.  For ``a -> 0`` it is within
    1 % of the exact first guided-pinned Euler-Bernoulli mode
    ``(pi/2)^2 sqrt(E I / (rho A l^4))``.

    Examples
    --------
    >>> EI, rhoA, l = 1.0, 1.0, 1.0
    >>> round(float(natural_frequency(l, 0.0, EI, rhoA * l)) / (math.pi / 2) ** 2, 4)
    0.9927
    """
    ns = namespace(length, inclination, bending_stiffness, brush_mass)
    k = lumped_stiffness(length, inclination, bending_stiffness)
    return ns.sqrt(k / lumped_inertia(brush_mass, length))


def return_time(length, inclination, bending_stiffness, brush_mass):
    """``t_bar = pi / (2 omega_n)`` [s]: quarter period back to the rest shape."""
    return math.pi / (2.0 * natural_frequency(length, inclination, bending_stiffness, brush_mass))


def amplification(omega, omega_n, damping_ratio):
    """Steady amplitude over static amplitude of a damped oscillator [-].

    ``1 / sqrt((1 - s^2)^2 + (2 zeta s)^2)``, ``s = omega / omega_n``.  At
    resonance it is ``1 / (2 zeta)`` (NOTES.md item 2).
    """
    ns = namespace(omega, omega_n, damping_ratio)
    s = omega / omega_n
    return 1.0 / ns.sqrt((1.0 - s**2) ** 2 + (2.0 * damping_ratio * s) ** 2)


def bend_angle_dynamic(unbalance, omega, length, inclination, bending_stiffness, brush_mass,
                       damping_ratio):
    """Steady amplitude of ``I_th th'' + c th' + k_th th = F0 sin(w t)`` [rad]."""
    static = bend_angle_static(unbalance, omega, length, inclination, bending_stiffness)
    omega_n = natural_frequency(length, inclination, bending_stiffness, brush_mass)
    return static * amplification(omega, omega_n, damping_ratio)


def velocity_resonant(unbalance, omega, length, inclination, bending_stiffness, brush_mass,
                      damping_ratio):
    """Body speed with the dynamic bend amplitude in place of the static angle [m/s].

    Its static limit (``omega << omega_n``) is :func:`velocity_quasi_static`.
    """
    theta = bend_angle_dynamic(unbalance, omega, length, inclination, bending_stiffness,
                               brush_mass, damping_ratio)
    return omega / (2.0 * math.pi) * step_length(theta, length, inclination)


def root_stress(angle, length, youngs_modulus, fiber_distance):
    """Bending stress at the brush root for a brush angle ``theta`` [Pa].

    The cantilever of ``eq:eb`` under a tip load carries ``M = F cos(a) l`` at
    the root; with ``theta = F l^2 cos(a) / (3 E I)`` that is
    ``sigma = M c / I = 3 E c theta / l``.

    Parameters
    ----------
    angle : float  [rad]
    length : float  [m]
    youngs_modulus : float  [Pa]
    fiber_distance : float  [m]  distance of the outer fibre from the neutral axis
    """
    return 3.0 * youngs_modulus * fiber_distance * angle / length


def liftoff_ratio(unbalance, omega, mass):
    """``m r omega^2 / (M g)`` [-]: above 1 the body leaves the ground (regime I fails)."""
    return excitation_force(unbalance, omega) / (mass * GRAVITY)


def liftoff_speed(unbalance, mass):
    """Motor speed at which the body starts to lift, ``sqrt(M g / (m r))`` [rad/s]."""
    return math.sqrt(mass * GRAVITY / unbalance)
