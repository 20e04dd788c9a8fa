"""Evaluate a fixed design: every model, every margin, and the regime.

:func:`design_terms` is the single place where the design quantities and the
margins are formed; the optimizer calls it with CasADi symbols, the analysis
with floats, so the two cannot disagree.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

from brushdesign.errors import SpecError
from brushdesign.physics import regime1 as r1
from brushdesign.physics.brush import BrushSet, brush_set
from brushdesign.physics.mathns import namespace
from brushdesign.physics.regime2 import TIP_ANGLE, HoppingResult, simulate_hopping
from brushdesign.physics.regimes import RegimeClassification, classify
from brushdesign.spec.model import Design, Spec

#: Names of the margins; each is "allowed over actual", >= 1 when satisfied.
MARGIN_NAMES = ("liftoff", "bend_static", "bend_dynamic", "stress", "brush_length")


def design_terms(spec: Spec, length, inclination, omega, bending_stiffness, brush_mass,
                 fiber_distance):
    """Design quantities and margins, numeric or symbolic.

    Parameters
    ----------
    spec : Spec
        Supplies the fixed parameters (motor, material, mass, limits).
    length : [m], inclination : [rad], omega : [rad/s]
    bending_stiffness : [N m^2], brush_mass : [kg], fiber_distance : [m]
        Brush-set properties (they depend on the bristle variables).

    Returns
    -------
    dict
        ``theta_static``, ``theta_dynamic``, ``omega_n``, ``velocity_quasi_static``,
        ``velocity_resonant``, ``velocity`` (the spec's model), ``liftoff_ratio``,
        ``resonance_error`` (``omega / omega_n - 1``) and ``margins`` (a dict over
        :data:`MARGIN_NAMES`, each ``allowed / actual``).
    """
    ns = namespace(length, inclination, omega, bending_stiffness, brush_mass, fiber_distance)
    material = spec.brush.material
    unbalance = spec.motor.unbalance
    theta_s = r1.bend_angle_static(unbalance, omega, length, inclination, bending_stiffness)
    omega_n = r1.natural_frequency(length, inclination, bending_stiffness, brush_mass)
    gain = r1.amplification(omega, omega_n, material.damping_ratio)
    theta_d = theta_s * gain
    v_qs = omega / (2 * math.pi) * r1.step_length(theta_s, length, inclination)
    v_res = omega / (2 * math.pi) * r1.step_length(theta_d, length, inclination)
    liftoff = r1.liftoff_ratio(unbalance, omega, spec.robot.mass)
    limits = spec.limits
    stress_d = r1.root_stress(ns.maximum(theta_s, theta_d), length, material.youngs_modulus,
                              fiber_distance)
    margins = {
        "liftoff": 1.0 / (liftoff * limits.liftoff_margin),
        "bend_static": limits.max_bend_angle / theta_s,
        "bend_dynamic": limits.max_bend_angle / theta_d,
        "stress": material.yield_strength / (stress_d * limits.stress_safety_factor),
        "brush_length": limits.max_length_to_body * spec.robot.body.length / length,
    }
    return {
        "theta_static": theta_s,
        "theta_dynamic": theta_d,
        "amplification": gain,
        "omega_n": omega_n,
        "velocity_quasi_static": v_qs,
        "velocity_resonant": v_res,
        "velocity": v_res if spec.model == "resonant" else v_qs,
        "liftoff_ratio": liftoff,
        "resonance_error": omega / omega_n - 1.0,
        "stress": stress_d,
        "margins": margins,
    }


@dataclass(frozen=True)
class Performance:
    """Predicted performance of a design (SI).

    ``velocity_m_s`` is the regime I speed of the spec's ``model``; both regime I
    models are in ``regime1``; ``regime2`` is present when the spec has the
    pivot geometry.
    """

    def __repr__(self) -> str:
        from brushdesign.notebook import short_repr

        return short_repr(self)

    def _repr_html_(self) -> str:
        from brushdesign.notebook import html_table

        return html_table(self)

    def summary(self) -> str:
        """The main numbers in display units, one per line."""
        from brushdesign.notebook import summary_text

        return summary_text(self)

    name: str
    model: str
    regime: str
    velocity_m_s: float
    natural_frequency_rad_s: float
    liftoff_ratio: float
    stress_safety_factor: float
    resonance_ratio: float
    liftoff_speed_rad_s: float
    regime1: dict
    regime2: dict | None
    regime_detail: dict
    margins: dict
    design: dict
    layout: dict

    def to_json(self) -> dict:
        """A JSON-ready dict with the public field names."""
        out = asdict(self)
        if out["regime2"] is None:
            del out["regime2"]
        return out


def evaluate(design: Design, hopping: bool = True) -> Performance:
    """Evaluate every model of a fixed design.

    Parameters
    ----------
    design : Design
    hopping : bool
        Run the regime II simulation when the spec has its geometry.

    Examples
    --------
    >>> from brushdesign.spec import load_spec, Design
    >>> spec = load_spec("specs/paper-fully-actuated.yaml").with_values(
    ...     {"motor.speed": 1000.0, "brush.inclination": 0.7})
    >>> evaluate(Design.from_spec(spec)).regime
    'II'
    """
    spec = design.spec
    try:
        with np.errstate(all="ignore"):
            brush = brush_set(design)
            terms = design_terms(spec, design.brush_length, design.inclination,
                                 design.motor_speed, brush.bending_stiffness, brush.brush_mass,
                                 brush.fiber_distance)
        _check_finite_terms(design, terms)
        omega = design.motor_speed
        hop = _hopping(design) if hopping and spec.robot.has_regime2_geometry else None
    except (OverflowError, ZeroDivisionError):
        raise _out_of_model(design, "a number too large to compute") from None
    step1 = float(r1.step_length(terms["theta_static"], design.brush_length, design.inclination))
    step2 = None
    if hop is not None:
        step2 = (hop.velocity_m_s / hop.steps_per_second) if hop.steps_per_second > 0 else 0.0
    regime = classify(float(terms["liftoff_ratio"]), spec.limits.liftoff_margin, step1, step2)
    material = spec.brush.material
    return Performance(
        name=spec.name,
        model=spec.model,
        regime=regime.regime,
        velocity_m_s=float(terms["velocity"]),
        natural_frequency_rad_s=float(terms["omega_n"]),
        liftoff_ratio=float(terms["liftoff_ratio"]),
        stress_safety_factor=float(material.yield_strength / terms["stress"]),
        resonance_ratio=float(omega / terms["omega_n"]),
        liftoff_speed_rad_s=r1.liftoff_speed(spec.motor.unbalance, spec.robot.mass),
        regime1=_regime1_json(design, brush, terms),
        regime2=_regime2_json(hop) if hop is not None else None,
        regime_detail=_regime_json(regime),
        margins={k: float(v) for k, v in terms["margins"].items()},
        design=design.values(),
        layout=_layout_json(design, float(terms["velocity"])),
    )


def _check_finite_terms(design: Design, terms: dict) -> None:
    """Refuse a design whose numbers overflow the models (never a NaN in an output).

    Raises
    ------
    SpecError
        Naming the first non-finite quantity and the design values that gave it.
    """
    named = {key: terms[key] for key in ("theta_static", "theta_dynamic", "omega_n",
                                         "velocity", "liftoff_ratio", "stress")}
    named.update({f"{key} margin": value for key, value in terms["margins"].items()})
    for name, value in named.items():
        with np.errstate(all="ignore"):
            finite = bool(np.isfinite(float(value)))
        if not finite:
            raise _out_of_model(design, f"a non-finite {name}")


def _out_of_model(design: Design, what: str) -> SpecError:
    shown = ", ".join(f"{key}={value:.4g}" for key, value in design.values().items()
                      if isinstance(value, (int, float)))
    return SpecError(f"the design's values ({shown}) give {what}: they are far outside "
                     "what the models cover")


def _hopping(design: Design) -> HoppingResult:
    robot = design.spec.robot
    return simulate_hopping(
        unbalance=design.spec.motor.unbalance,
        omega=design.motor_speed,
        mass=robot.mass,
        motor_arm=robot.motor_arm,  # type: ignore[arg-type]
        gravity_arm=robot.gravity_arm,  # type: ignore[arg-type]
        pivot_inertia=robot.pivot_inertia,
        pivot_height=robot.pivot_height,  # type: ignore[arg-type]
        tip_angle=TIP_ANGLE,
    )


def _regime1_json(design: Design, brush: BrushSet, terms: dict) -> dict:
    return {
        "velocity_quasi_static_m_s": float(terms["velocity_quasi_static"]),
        "velocity_resonant_m_s": float(terms["velocity_resonant"]),
        "bend_angle_rad": float(terms["theta_static"]),
        "bend_amplitude_rad": float(terms["theta_dynamic"]),
        "amplification": float(terms["amplification"]),
        "tip_deflection_m": float(terms["theta_static"] * design.brush_length),
        "return_time_s": float(math.pi / (2 * terms["omega_n"])),
        "lumped_stiffness_n_per_rad": float(
            r1.lumped_stiffness(design.brush_length, design.inclination, brush.bending_stiffness)),
        "lumped_inertia_kg_m": float(r1.lumped_inertia(brush.brush_mass, design.brush_length)),
        "bending_stiffness_n_m2": brush.bending_stiffness,
        "brush_mass_kg": brush.brush_mass,
        "root_stress_pa": float(terms["stress"]),
        **_model_validity(design, terms),
    }


def _model_validity(design: Design, terms: dict) -> dict:
    """Whether the regime I step formula is inside its geometric validity.

    ``delta = l cos(a - theta) - l cos(a)`` grows with ``theta`` only up to
    ``theta = a`` (the bent brush vertical); past it the formula gives shrinking and
    then negative steps that mean nothing.  The bend-angle limit of the spec keeps a
    valid design far from this; the flag tells when a fixed design is beyond it.
    """
    model_angle = terms["theta_dynamic"] if design.spec.model == "resonant" else terms[
        "theta_static"]
    angle = max(float(terms["theta_static"]), float(model_angle))
    if angle >= design.inclination:
        return {"within_model": False,
                "model_note": "the bend angle passes the brush inclination: the step formula "
                              "is outside its validity and the speed is meaningless"}
    if min(float(terms["margins"]["bend_static"]), float(terms["margins"]["bend_dynamic"])) < 1:
        return {"within_model": False,
                "model_note": "the bend angle exceeds the spec's small-angle limit"}
    return {"within_model": True, "model_note": ""}


def _regime2_json(hop: HoppingResult) -> dict:
    out = asdict(hop)
    if math.isinf(out["revolutions_per_step"]):
        out["revolutions_per_step"] = None
    return out


def _finite_or_none(value: float | None) -> float | None:
    """JSON holds no infinity: an unbounded ratio (a zero denominator) is written as null."""
    return value if value is not None and math.isfinite(value) else None


def _regime_json(regime: RegimeClassification) -> dict:
    return {
        "liftoff_ratio": regime.liftoff_ratio,
        "regime1_margin": _finite_or_none(regime.regime1_margin),
        "step_ratio": _finite_or_none(regime.step_ratio),
        "reason": regime.reason,
    }


def _layout_json(design: Design, velocity: float) -> dict:
    robot = design.spec.robot
    out: dict = {"layout": robot.layout, "brush_sets": robot.brush_sets}
    if robot.layout == "differential" and design.track_width:
        out["forward_speed_m_s"] = velocity
        out["max_turn_rate_rad_s"] = velocity / design.track_width
    return out


def speed_curve(design: Design, omegas, inclination: float | None = None, model: str | None = None):
    """Regime I body speed over motor speeds at an inclination [m/s] (vectorized).

    Parameters
    ----------
    design : Design
    omegas : array  [rad/s]
    inclination : float, optional  [rad]  defaults to the design's
    model : {"quasi-static", "resonant"}, optional  defaults to the spec's
    """
    brush = brush_set(design)
    alpha = design.inclination if inclination is None else inclination
    omegas = np.asarray(omegas, dtype=float)
    args = (design.spec.motor.unbalance, omegas, design.brush_length, alpha,
            brush.bending_stiffness)
    if (model or design.spec.model) == "resonant":
        return r1.velocity_resonant(*args, brush.brush_mass, brush.damping_ratio)
    return r1.velocity_quasi_static(*args)
