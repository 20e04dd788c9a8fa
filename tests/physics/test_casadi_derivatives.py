"""CasADi derivatives of design_terms against finite differences of the numpy evaluation."""

from __future__ import annotations

import math

import casadi
import numpy as np
import pytest

from brushdesign.physics.brush import section_fiber_distance, section_second_moment
from brushdesign.physics.evaluate import MARGIN_NAMES, design_terms

OUTPUTS = ("velocity", "velocity_quasi_static", "velocity_resonant", "omega_n", "theta_static",
           "theta_dynamic", "liftoff_ratio", "stress")


def _terms(spec, x):
    """design_terms at ``x = (length, inclination, omega, bristle diameter)``, numeric or
    symbolic; the bristle properties are formed from the diameter here."""
    length, inclination, omega, diameter = x[0], x[1], x[2], x[3]
    brush = spec.brush
    count = 40
    stiffness = count * brush.material.youngs_modulus * section_second_moment(
        "circle", diameter=diameter)
    mass = count * brush.material.density * math.pi * diameter**2 / 4 * length
    return design_terms(spec, length, inclination, omega, stiffness, mass,
                        section_fiber_distance("circle", diameter=diameter))


def _flatten(terms) -> list:
    return [terms[k] for k in OUTPUTS] + [terms["margins"][k] for k in MARGIN_NAMES]


@pytest.mark.parametrize("model", ["quasi-static", "resonant"])
@pytest.mark.parametrize(
    "point",
    [
        (0.006, math.radians(45), 1047.0, 0.2e-3),   # w / w_n ~ 0.17
        (0.012, math.radians(30), 1400.0, 0.15e-3),  # w / w_n ~ 1.4, above resonance
        (0.020, math.radians(70), 900.0, 0.25e-3),   # w / w_n ~ 0.93, near resonance
    ],
)
def test_casadi_jacobian_matches_central_differences(diffdrive_spec, model, point):
    """Reference: central finite differences of the same function evaluated with numpy
    floats (relative step 1e-6); the CasADi values equal the numpy values."""
    spec = diffdrive_spec.with_values({"model": model}) if model != diffdrive_spec.model \
        else diffdrive_spec
    symbols = casadi.SX.sym("x", 4)
    expressions = casadi.vertcat(*_flatten(_terms(spec, [symbols[i] for i in range(4)])))
    function = casadi.Function("terms", [symbols], [expressions,
                                                    casadi.jacobian(expressions, symbols)])
    x0 = np.array(point)
    value, jacobian = (np.array(v) for v in function(x0))
    numeric = np.array([float(v) for v in _flatten(_terms(spec, x0))])
    assert np.allclose(value.ravel(), numeric, rtol=1e-12, atol=0)
    for j in range(4):
        step = 1e-6 * x0[j]
        up, down = x0.copy(), x0.copy()
        up[j] += step
        down[j] -= step
        difference = (np.array([float(v) for v in _flatten(_terms(spec, up))])
                      - np.array([float(v) for v in _flatten(_terms(spec, down))])) / (2 * step)
        scale = np.maximum(np.abs(difference), 1e-12 * np.abs(numeric) / x0[j])
        assert np.all(np.abs(jacobian[:, j] - difference) <= 1e-5 * scale + 1e-300), (
            f"column {j}: {jacobian[:, j]} vs {difference}")
