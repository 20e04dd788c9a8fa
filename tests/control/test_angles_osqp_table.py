"""The one angle wrap and the one OSQP settings table.

Reference for the wrap: the floored-modulo expressions it replaced, compared
bit for bit on floats, numpy scalars and arrays.
"""

from __future__ import annotations

import math

import numpy as np

from brushdesign.control.angles import wrap_angle
from brushdesign.control.osqp_settings import OSQP_SETTINGS, osqp_settings


def test_wrap_matches_the_replaced_expressions_bit_for_bit():
    values = np.random.default_rng(1).uniform(-40.0, 40.0, 500)
    values = np.concatenate([values, [0.0, math.pi, -math.pi, 3 * math.pi, -1e-300]])
    old_array = (values + np.pi) % (2.0 * np.pi) - np.pi
    assert np.array_equal(wrap_angle(values), old_array)
    for value in values:
        old = (float(value) + math.pi) % (2.0 * math.pi) - math.pi
        assert wrap_angle(float(value)) == old and isinstance(wrap_angle(float(value)), float)
        assert wrap_angle(np.float64(value)) == old
    wrapped = wrap_angle(values)
    assert np.all((wrapped >= -math.pi) & (wrapped < math.pi))
    assert np.allclose(np.cos(wrapped), np.cos(values)) and np.allclose(
        np.sin(wrapped), np.sin(values)
    )


def test_the_controllers_take_their_settings_from_the_table():
    from brushdesign.control.codegen import CHECK_SETTINGS, HOLONOMIC_CHECK_SETTINGS
    from brushdesign.control.mpc_diffdrive import DiffDriveMPC
    from brushdesign.control.mpc_holonomic import HolonomicMPC

    assert (
        DiffDriveMPC.DEFAULT_SETTINGS
        == HolonomicMPC.DEFAULT_SETTINGS
        == dict(OSQP_SETTINGS["loop"])
    )
    assert CHECK_SETTINGS == dict(OSQP_SETTINGS["check"])
    assert HOLONOMIC_CHECK_SETTINGS == {**CHECK_SETTINGS, "adaptive_rho": False, "rho": 10.0}
    copy = osqp_settings("loop")
    copy["eps_abs"] = 1.0  # a copy: the table is unchanged
    assert OSQP_SETTINGS["loop"]["eps_abs"] == 1e-5
