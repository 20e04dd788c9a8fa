"""The one angle wrap of the controllers.

Examples
--------
>>> wrap_angle(3.5 * 3.141592653589793)
-1.5707963267948966
>>> import numpy as np
>>> wrap_angle(np.array([0.0, 7.0]))
array([0.        , 0.71681469])
"""

from __future__ import annotations

import math


def wrap_angle(angle):
    """``angle`` [rad] moved by whole turns into ``[-pi, pi)``: a float, numpy scalar or array.

    One expression for every kind (a floored modulo), so a float, a numpy
    scalar and an array element give the same bits.
    """
    return (angle + math.pi) % (2.0 * math.pi) - math.pi
