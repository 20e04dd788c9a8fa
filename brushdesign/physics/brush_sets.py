"""Several brush sets on one body: differential drive and the holonomic layout."""

from __future__ import annotations

import math

import numpy as np


def unicycle_from_sides(v_left, v_right, track_width):
    """``v = (v_L + v_R) / 2``, ``w_r = (v_R - v_L) / W`` (``eq:unicycle``).

    Parameters
    ----------
    v_left, v_right : float or array  [m/s]   forward-only side speeds
    track_width : float  [m]

    Returns
    -------
    (v, omega) : [m/s], [rad/s]

    Examples
    --------
    >>> unicycle_from_sides(0.02, 0.04, 0.04)
    (0.03, 0.5)
    """
    return (v_left + v_right) / 2.0, (v_right - v_left) / track_width


def sides_from_unicycle(v, omega, track_width):
    """Inverse of :func:`unicycle_from_sides`: ``v_L = v - w W / 2``, ``v_R = v + w W / 2``."""
    return v - omega * track_width / 2.0, v + omega * track_width / 2.0


def holonomic_velocity(speed, tilt_direction, heading=0.0):
    """World-frame velocity of the holonomic robot [m/s].

    With the three rods tilted the same way by the Stewart platform, the body
    moves in the tilt direction (in the body frame) at the brush speed.

    Parameters
    ----------
    speed : float  [m/s]           speed from the regime I model at the rods' inclination
    tilt_direction : float  [rad]  direction of the tilt in the body frame
    heading : float  [rad]         body heading ``psi``

    Returns
    -------
    ndarray, shape (2,)
    """
    angle = tilt_direction + heading
    return np.array([speed * math.cos(angle), speed * math.sin(angle)])


def radial_sets_net_velocity(set_velocities, set_angles):
    """Vector sum of radial brush-set pushes (three radial sets, regime I).

    Three equal radial sets at 120 deg cancel: in regime I such a robot does not
    move (paper, Sec. "Range of applicability").

    Examples
    --------
    >>> v = radial_sets_net_velocity([0.01] * 3, [0, 2 * math.pi / 3, 4 * math.pi / 3])
    >>> bool(np.allclose(v, 0.0))
    True
    """
    speeds = np.asarray(set_velocities, dtype=float)
    angles = np.asarray(set_angles, dtype=float)
    return np.array([np.sum(speeds * np.cos(angles)), np.sum(speeds * np.sin(angles))]) / len(
        speeds
    )
