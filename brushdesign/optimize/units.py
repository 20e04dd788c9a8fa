"""Display units for the optimizer's messages (SI inside, readable units in words)."""

from __future__ import annotations

import math

from brushdesign.spec import display

#: Dimension of each spec parameter the optimizer names (the rest are plain numbers).
DIMENSION_OF = {
    "robot.mass": "mass",
    "motor.unbalance": "unbalance",
    "motor.speed": "angular_velocity",
    "brush.length": "length",
    "brush.inclination": "angle",
    "brush.section.diameter": "length",
    "brush.section.width": "length",
    "brush.section.thickness": "length",
    "robot.track_width": "length",
    "robot.body.length": "length",
    "robot.body.width": "length",
    "limits.max_bend_angle": "angle",
    "target.velocity": "velocity",
    "brush.material.youngs_modulus": "pressure",
    "brush.material.yield_strength": "pressure",
    "brush.material.density": "density",
}

_SHOW = {
    "mass": (1e-3, "g"),
    "length": (1e-3, "mm"),
    "angle": (math.pi / 180.0, "deg"),
    "angular_velocity": (2.0 * math.pi / 60.0, "rpm"),
    "velocity": (1e-2, "cm/s"),
    "unbalance": (1.0, "kg*m"),
    "pressure": (1e6, "MPa"),
    "density": (1.0, "kg/m^3"),
}


def base_path(parameter: str) -> str:
    """``motor.speed.max`` -> ``motor.speed``."""
    head, _, end = parameter.rpartition(".")
    return head if end in ("min", "max") else parameter


def show(parameter: str, value: float, digits: int = 4) -> str:
    """An SI value of a named parameter in a readable unit (see :mod:`brushdesign.spec.display`).

    Examples
    --------
    >>> show("motor.speed.max", 2 * math.pi * 14000 / 60)
    '14000 rpm'
    >>> show("brush.length", 0.012)
    '12 mm'
    """
    return display.show(base_path(parameter), value, digits)


def number(value: float, digits: int = 4) -> str:
    """A number with ``digits`` significant digits (:func:`brushdesign.spec.display.number`).

    Examples
    --------
    >>> number(14000.4), number(0.0123456), number(2.5e-9)
    ('14000', '0.01235', '2.5e-09')
    """
    return display.number(value, digits)
