"""Differential-drive brushbot: forward-only sides, ``eq:unicycle``, motor speeds.

Each brush set pushes its side forward only, ``0 <= v_L, v_R <= v_max``.  The
body moves as a unicycle, ``v = (v_L + v_R)/2``, ``w = (v_R - v_L)/W``
(:func:`brushdesign.physics.brush_sets.unicycle_from_sides`).  A point at
distance ``ell`` ahead of the axle (the near-identity diffeomorphism of
Olfati-Saber 2002) moves with

``p_ell' = J(psi) [v_L, v_R]``,
``J(psi) = [[c, -ell s], [s, ell c]] [[1/2, 1/2], [-1/W, 1/W]]``,

which is invertible for ``ell > 0``, so the point can be steered like a
single integrator.  Every function here is vectorized over robots (leading
axis), for the swarm.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from brushdesign.control.speedmap import SpeedMap
from brushdesign.errors import SpecError
from brushdesign.physics.brush_sets import sides_from_unicycle, unicycle_from_sides
from brushdesign.spec.model import Design

__all__ = [
    "DiffDriveLimits",
    "point_ahead_jacobian",
    "project_sides",
    "sides_for_point_velocity",
    "sides_from_unicycle",
    "unicycle_from_sides",
    "unicycle_rates",
]


@dataclass(frozen=True)
class DiffDriveLimits:
    """Speed limits of a differential-drive design.

    Attributes
    ----------
    track_width : float  [m]     ``W``
    side_speed_max : float [m/s] largest valid forward speed of one side
    inclination : float  [rad]   the brushes' (fixed) inclination
    speed_map : SpeedMap         inverse map side speed -> motor speed
    time_constant : float  [s]   motor spin-up lag
    """

    track_width: float
    side_speed_max: float
    inclination: float
    speed_map: SpeedMap
    time_constant: float

    @classmethod
    def from_design(cls, design: Design) -> DiffDriveLimits:
        """Limits of a fixed differential-drive design.

        Raises
        ------
        SpecError
            When the layout is not differential or the track width is missing.
        """
        spec = design.spec
        if spec.robot.layout != "differential":
            raise SpecError(
                f"is {spec.robot.layout!r}; a differential-drive controller needs 'differential'",
                path="robot.layout",
                file=spec.source or None,
            )
        if not design.track_width:
            raise SpecError(
                "is needed for a differential drive",
                path="robot.track_width",
                file=spec.source or None,
            )
        speed_map = SpeedMap.build(design)
        return cls(
            float(design.track_width),
            float(speed_map.speed_max[0]),
            float(design.inclination),
            speed_map,
            float(spec.motor.time_constant),
        )

    @property
    def turn_rate_max(self) -> float:
        """Largest turn rate, one side at ``v_max`` and the other stopped [rad/s]."""
        return self.side_speed_max / self.track_width

    def motor_speeds(self, sides):
        """Motor speeds for side speeds ``(..., 2)`` [m/s] -> ``(omega (..., 2), saturated)``."""
        return self.speed_map.motor_speed(np.clip(sides, 0.0, None), self.inclination)

    def side_speeds(self, omegas):
        """Side speeds from motor speeds (the physics curve) [m/s]."""
        return self.speed_map.speed(omegas, self.inclination)


def unicycle_rates(heading, sides, track_width: float) -> np.ndarray:
    """``(x', y', psi')`` of the axle centre for side speeds ``(..., 2)``; shape (..., 3)."""
    sides = np.asarray(sides, dtype=float)
    v, omega = unicycle_from_sides(sides[..., 0], sides[..., 1], track_width)
    return np.stack([v * np.cos(heading), v * np.sin(heading), omega], -1)


def point_ahead_jacobian(heading, ell: float, track_width: float) -> np.ndarray:
    """``J(psi)``: side speeds -> velocity of the point ``ell`` ahead; shape (..., 2, 2)."""
    heading = np.asarray(heading, dtype=float)
    c, s = np.cos(heading), np.sin(heading)
    half, turn = 0.5, 1.0 / track_width
    row_x = np.stack([half * c + ell * s * turn, half * c - ell * s * turn], -1)
    row_y = np.stack([half * s - ell * c * turn, half * s + ell * c * turn], -1)
    return np.stack([row_x, row_y], -2)


def project_sides(jacobian, target, side_max: float) -> tuple[np.ndarray, np.ndarray]:
    """Side speeds in ``[0, side_max]^2`` whose point velocity is closest to ``target``.

    Solves ``min |J s - target|^2`` over the box exactly (a 2-variable QP): the
    unconstrained solution when it lies in the box, else the best of the four
    edges.  Vectorized over the leading axes.

    Parameters
    ----------
    jacobian : array (..., 2, 2)
    target : array (..., 2)  [m/s]
    side_max : float  [m/s]

    Returns
    -------
    sides : ndarray (..., 2)  [m/s]
    clipped : ndarray of bool (...)   where the box was active
    """
    J = np.asarray(jacobian, dtype=float)
    target = np.asarray(target, dtype=float)
    free = np.linalg.solve(J, target[..., None])[..., 0]
    inside = np.all((free >= 0.0) & (free <= side_max), -1)
    best, best_cost = free, np.full(free.shape[:-1], np.inf)
    best_cost = np.where(inside, 0.0, best_cost)
    for fixed_index in (0, 1):
        for fixed_value in (0.0, side_max):
            other = 1 - fixed_index
            column_fixed, column_other = J[..., :, fixed_index], J[..., :, other]
            residual = target - column_fixed * fixed_value
            denom = np.maximum(np.sum(column_other * column_other, -1), 1e-300)
            value = np.clip(np.sum(column_other * residual, -1) / denom, 0.0, side_max)
            candidate = np.empty_like(free)
            candidate[..., fixed_index] = fixed_value
            candidate[..., other] = value
            error = np.einsum("...ij,...j->...i", J, candidate) - target
            cost = np.sum(error * error, -1)
            better = (~inside) & (cost < best_cost)
            best = np.where(better[..., None], candidate, best)
            best_cost = np.where(better, cost, best_cost)
    return best, ~inside


def sides_for_point_velocity(heading, target, ell: float, limits: DiffDriveLimits):
    """Forward-only side speeds that move the point ahead at ``target`` (..., 2) [m/s].

    Returns ``(sides, clipped)`` as :func:`project_sides`.
    """
    J = point_ahead_jacobian(heading, ell, limits.track_width)
    return project_sides(J, target, limits.side_speed_max)
