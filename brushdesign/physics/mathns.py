"""A tiny math namespace so one formula serves numpy and CasADi.

>>> import numpy as np
>>> float(namespace(1.0).cos(0.0))
1.0
>>> namespace(casadi.SX.sym('x')) is CASADI
True
"""

from __future__ import annotations

from types import SimpleNamespace

import casadi
import numpy as np

_CASADI_TYPES = (casadi.SX, casadi.MX, casadi.DM)

NUMPY = SimpleNamespace(
    sin=np.sin,
    cos=np.cos,
    sqrt=np.sqrt,
    abs=np.abs,
    exp=np.exp,
    log=np.log,
    maximum=np.maximum,
    minimum=np.minimum,
    atan2=np.arctan2,
    tanh=np.tanh,
)
CASADI = SimpleNamespace(
    sin=casadi.sin,
    cos=casadi.cos,
    sqrt=casadi.sqrt,
    abs=casadi.fabs,
    exp=casadi.exp,
    log=casadi.log,
    maximum=casadi.fmax,
    minimum=casadi.fmin,
    atan2=casadi.atan2,
    tanh=casadi.tanh,
)


def namespace(*args: object) -> SimpleNamespace:
    """CASADI if any argument is a CasADi type, else NUMPY."""
    for arg in args:
        if isinstance(arg, _CASADI_TYPES):
            return CASADI
    return NUMPY
