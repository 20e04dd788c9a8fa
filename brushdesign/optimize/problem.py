"""The CasADi nonlinear program of a design problem, built once per structure.

Decision vector ``w = [u, t, s_v+, s_v-, s_r+, s_r-]``:

* ``u`` (one per free spec variable, in ``[0, 1]``) maps affinely onto the
  variable's range: ``x = min + u (max - min)``; ``min`` and ``max`` are
  parameters, so a new range needs no new solver;
* ``t`` is the log of the smallest margin (epigraph: every margin ``m_i``
  satisfies ``m_i exp(-t) >= 1``, a smooth product form that is defined even
  where a margin is negative); the printability limits (``mount_hole``) are
  plain constraints ``>= 1`` after the targets in ``g``;
* ``s_v+-`` relax the velocity target ``v / v_target - 1 = 0`` and ``s_r+-``
  the resonance band ``|omega / omega_n - 1| <= tolerance`` (elastic mode for
  "closest achievable" designs; fixed at 0 when the targets are hard).

Every fixed spec number the physics uses (mass, unbalance, material, limits,
body size, target velocity, fixed design variables) is a symbolic parameter, so
sweeps and what-if searches re-solve the same solver.  The physics is
:func:`brushdesign.physics.evaluate.design_terms` called with CasADi symbols; the
brush-set stiffness and mass come from the section's shape object
(:mod:`brushdesign.physics.sections`); the mount margins are the parts' hole/tuft
rule of :mod:`brushdesign.optimize.buildability`: exact when the bristle
diameter, count and track width are fixed, else its smooth conservative
relaxation (the variables' ranges, also parameters, choose its rods or tufts
bounds).
"""

from __future__ import annotations

from typing import Any

import casadi
import numpy as np

from brushdesign.errors import SpecError
from brushdesign.optimize.buildability import (
    BUILDABILITY_NAMES,
    PRINTABILITY_NAMES,
    MountInputs,
)
from brushdesign.physics import sections
from brushdesign.physics.brush import shape_properties
from brushdesign.physics.evaluate import design_terms, margin_names
from brushdesign.physics.sections import shape_class, size_names
from brushdesign.spec.model import VARIABLE_PATHS, Spec, replace_path

#: Fixed spec numbers that enter the physics, always parameters.
FIXED_PARAMETER_PATHS = (
    "robot.mass",
    "motor.unbalance",
    "brush.material.youngs_modulus",
    "brush.material.density",
    "brush.material.yield_strength",
    "brush.material.damping_ratio",
    "limits.liftoff_margin",
    "limits.max_bend_angle",
    "limits.stress_safety_factor",
    "limits.max_length_to_body",
    "robot.body.length",
    "robot.body.width",
    "target.velocity",
    "cad.clearance",
    "cad.min_wall",
    "cad.nozzle",
    "floor.friction",
    "limits.quasi_static_ratio",
)

#: Free variables that make the mount rule piecewise constant: while any is free the NLP
#: uses the rule's smooth conservative relaxation, otherwise the exact integer rule.
LAYOUT_VARIABLES = ("brush.section.diameter", "brush.bristles", "robot.track_width")

#: Objective weights, appended to the spec parameters.
WEIGHT_NAMES = ("margin", "velocity_slack", "resonance_slack", "velocity", "regularization")

#: Bound on ``t``, the log of the smallest margin (margins from e^-12 to e^12).
LOG_MARGIN_BOUND = 12.0

#: IPOPT settings: silent, exact Hessian, deterministic.
IPOPT_OPTIONS: dict[str, Any] = {
    "ipopt.print_level": 0,
    "ipopt.sb": "yes",
    "ipopt.max_iter": 200,
    "ipopt.tol": 1e-9,
    "ipopt.acceptable_tol": 1e-6,
    "ipopt.hessian_approximation": "exact",
    "print_time": False,
    "record_time": True,
    "error_on_fail": False,
}


def structure_key(spec: Spec) -> tuple:
    """What fixes the shape of the NLP: free variables, layout, model, section shape.

    Also the spec numbers the NLP holds as constants rather than parameters: the
    pivot arms of the regime II geometry, which decide the lift-off ratio (the
    moment ratio about the pivot with them, the force ratio without), so two
    specs that differ there never share a solver.
    """
    robot = spec.robot
    arms = (robot.motor_arm, robot.gravity_arm) if robot.has_regime2_geometry else None
    return (
        tuple(spec.free_variables()),
        robot.layout,
        spec.model,
        spec.brush.section.shape,
        robot.track_width is not None,
        arms,
    )


def _variable_paths(spec: Spec) -> list[str]:
    """The design-variable paths that exist in this spec."""
    out = []
    sizes = size_names(shape_class(spec.brush.section.shape))
    for path in VARIABLE_PATHS:
        if path.startswith("brush.section.") and path.rpartition(".")[2] not in sizes:
            continue
        if path == "robot.track_width" and spec.robot.track_width is None:
            continue
        out.append(path)
    return out


def parameter_names(spec: Spec) -> list[str]:
    """Names of the spec parameters of the NLP, in order (weights excluded)."""
    names = list(FIXED_PARAMETER_PATHS)
    sizes = size_names(shape_class(spec.brush.section.shape))
    names += [f"brush.section.{n}" for n in sizes if f"brush.section.{n}" not in VARIABLE_PATHS]
    free = spec.free_variables()
    for path in _variable_paths(spec):
        names += [f"{path}.min", f"{path}.max"] if path in free else [path]
    return names


class DesignProblem:
    """The NLP of every spec with one :func:`structure_key`.

    Parameters
    ----------
    spec : Spec
        Any spec of the structure; only its shape is used, values come with
        :meth:`parameter_values`.

    Attributes
    ----------
    key : tuple                    the structure key
    free_paths : tuple of str      decision variables, dotted spec paths
    parameter_names : list of str  spec parameters (see :func:`parameter_names`)
    margin_names : tuple of str    physics then buildability margins
    n_hard : int                   hard constraints after the targets in ``g``
                                   (printable holes, ``value - 1 >= 0``)
    exact_layout : bool            the mount margins are the exact integer rule (no
                                   diameter, count or track width free), else its
                                   conservative relaxation
    solver : casadi.Function       the IPOPT solver
    terms : casadi.Function        ``(u, p) -> (x, margins, velocity, omega_n, resonance_error)``
    """

    def __init__(self, spec: Spec) -> None:
        self.key = structure_key(spec)
        self.free_paths = tuple(spec.free_variables())
        if not self.free_paths:
            raise SpecError(
                "has no design variable to optimize: give at least one field as {min, max}",
                file=spec.source or None,
            )
        self.layout = spec.robot.layout
        self.parameter_names = parameter_names(spec)
        self.margin_names = margin_names(spec.model) + BUILDABILITY_NAMES[self.layout]
        self.n_free = len(self.free_paths)
        self.bristle_index = (
            self.free_paths.index("brush.bristles") if "brush.bristles" in self.free_paths else None
        )
        self.exact_layout = not set(LAYOUT_VARIABLES) & set(self.free_paths)
        self._build(spec)

    # -- construction --------------------------------------------------------------------
    def _ranges(self, p: casadi.SX) -> dict:
        """``(min, max)`` parameters of each free variable, by path."""
        index = {name: i for i, name in enumerate(self.parameter_names)}
        return {
            path: (p[index[f"{path}.min"]], p[index[f"{path}.max"]]) for path in self.free_paths
        }

    def _symbolic_spec(self, spec: Spec, u: casadi.SX, p: casadi.SX) -> tuple[Spec, casadi.SX]:
        index = {name: i for i, name in enumerate(self.parameter_names)}
        symbolic = spec
        x = []
        for name in self.parameter_names:
            if name.endswith(".min") or name.endswith(".max"):
                continue
            symbolic = replace_path(symbolic, name, p[index[name]])
        for i, path in enumerate(self.free_paths):
            low, high = p[index[f"{path}.min"]], p[index[f"{path}.max"]]
            value = low + u[i] * (high - low)
            x.append(value)
            symbolic = replace_path(symbolic, path, value)
        return symbolic, casadi.vertcat(*x)

    def _expressions(self, symbolic: Spec, ranges: dict) -> dict:
        brush = symbolic.brush
        section = sections.of(brush.section)
        n = brush.bristles
        stiffness, mass, fiber = shape_properties(section, brush.material, n, brush.length)
        terms = design_terms(
            symbolic, brush.length, brush.inclination, symbolic.motor.speed, stiffness, mass, fiber
        )
        build = MountInputs.of(symbolic, ranges, exact=self.exact_layout).margins()
        return {
            "velocity": terms.velocity,
            "omega_n": terms.omega_n,
            "resonance_error": terms.resonance_error,
            "margins": {
                **terms.margins.by_name(),
                **{name: build[name] for name in BUILDABILITY_NAMES[self.layout]},
            },
            "hard": [build[name] for name in PRINTABILITY_NAMES[self.layout]],
        }

    def _build(self, spec: Spec) -> None:
        u = casadi.SX.sym("u", self.n_free)
        t = casadi.SX.sym("t")
        slack = casadi.SX.sym("slack", 4)  # s_v+, s_v-, s_r+, s_r-
        p = casadi.SX.sym("p", len(self.parameter_names))
        weights = casadi.SX.sym("weights", len(WEIGHT_NAMES))
        symbolic, x = self._symbolic_spec(spec, u, p)
        terms = self._expressions(symbolic, self._ranges(p))
        margins = casadi.vertcat(*[terms["margins"][name] for name in self.margin_names])
        velocity_ratio = terms["velocity"] / symbolic.target.velocity
        g = casadi.vertcat(
            margins * casadi.exp(-t) - 1.0,
            velocity_ratio - 1.0 + slack[0] - slack[1],
            terms["resonance_error"] + slack[2] - slack[3],
            *[value - 1.0 for value in terms["hard"]],
        )
        w_margin, w_vs, w_rs, w_v, w_reg = (weights[i] for i in range(len(WEIGHT_NAMES)))
        objective = (
            -w_margin * t
            + w_vs * (slack[0] + slack[1])
            + w_rs * (slack[2] + slack[3])
            - w_v * velocity_ratio
            + w_reg * casadi.sumsqr(u - 0.5)
        )
        w = casadi.vertcat(u, t, slack)
        p_all = casadi.vertcat(p, weights)
        self.n_decision = w.numel()
        self.n_margins = len(self.margin_names)
        self.n_hard = len(terms["hard"])
        self.solver = casadi.nlpsol(
            "brushdesign", "ipopt", {"x": w, "p": p_all, "f": objective, "g": g}, IPOPT_OPTIONS
        )
        self.terms = casadi.Function(
            "terms",
            [u, p],
            [x, margins, terms["velocity"], terms["omega_n"], terms["resonance_error"]],
            ["u", "p"],
            ["x", "margins", "velocity", "omega_n", "resonance_error"],
        )
        self.objective = casadi.Function("objective", [w, p_all], [objective])
        self.objective_gradient = casadi.Function(
            "objective_gradient", [w, p_all], [casadi.gradient(objective, w)]
        )

    # -- numbers -------------------------------------------------------------------------
    def parameter_values(self, spec: Spec) -> np.ndarray:
        """The spec's parameter vector (SI), checked to match this structure."""
        if structure_key(spec) != self.key:
            raise ValueError("spec does not have this problem's structure")
        values = []
        for name in self.parameter_names:
            if name.endswith(".min") or name.endswith(".max"):
                path, _, end = name.rpartition(".")
                value = getattr(spec.get(path), end)
            else:
                value = spec.get(name)
            values.append(float(value))
        return np.array(values)

    def parameter(self, p: np.ndarray, name: str) -> float:
        """One named value of a parameter vector."""
        return float(p[self.parameter_names.index(name)])

    def evaluate(self, u: np.ndarray, p: np.ndarray) -> dict:
        """Physical values, margins, velocity, ``omega_n`` and resonance error at ``u``."""
        out = self.terms(u=np.asarray(u, dtype=float), p=p)
        margins = np.asarray(out["margins"]).ravel()
        return {
            "x": np.asarray(out["x"]).ravel(),
            "margins": dict(zip(self.margin_names, (float(m) for m in margins), strict=True)),
            "velocity": float(out["velocity"]),
            "omega_n": float(out["omega_n"]),
            "resonance_error": float(out["resonance_error"]),
        }

    def to_unit(self, path: str, value: float, p: np.ndarray) -> float:
        """The ``u`` of a physical value of a free variable (0 for a degenerate range)."""
        low = self.parameter(p, f"{path}.min")
        high = self.parameter(p, f"{path}.max")
        return 0.0 if high <= low else (value - low) / (high - low)

    def values(self, x: np.ndarray) -> dict[str, float]:
        """Free-variable values by dotted path (bristles as a float here)."""
        return {path: float(v) for path, v in zip(self.free_paths, x, strict=True)}


_CACHE: dict[tuple, DesignProblem] = {}
_CACHE_SIZE = 16


def get_problem(spec: Spec) -> DesignProblem:
    """The :class:`DesignProblem` of the spec's structure, built on first use."""
    key = structure_key(spec)
    problem = _CACHE.get(key)
    if problem is None:
        if len(_CACHE) >= _CACHE_SIZE:
            _CACHE.pop(next(iter(_CACHE)))
        problem = _CACHE[key] = DesignProblem(spec)
    return problem
