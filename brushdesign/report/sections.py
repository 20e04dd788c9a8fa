"""Data assembly: the tables of the report, as plain rows of display strings.

Everything here is text for the template (which escapes it); numbers are SI
inside and converted for display only here.
"""

from __future__ import annotations

import dataclasses
import math

from brushdesign.optimize.explain import margin_words
from brushdesign.physics.evaluate import model_speeds
from brushdesign.physics.sections import shape_class
from brushdesign.spec import Range, Spec, display

#: Display unit of each design variable: (label, unit, factor from SI).
VARIABLE_DISPLAY: dict[str, tuple[str, str, float]] = {
    "brush.length": ("brush length", "mm", 1e3),
    "brush.inclination": ("inclination", "deg", 180.0 / math.pi),
    "motor.speed": ("motor speed", "rpm", 60.0 / (2.0 * math.pi)),
    "brush.section.diameter": ("bristle diameter", "mm", 1e3),
    "brush.bristles": ("bristles per set", "", 1.0),
    "robot.track_width": ("track width", "mm", 1e3),
}

_BINDING_TOLERANCE = 1e-3


def fmt(value: object, digits: int = 4) -> str:
    """A number with ``digits`` significant digits; text unchanged; '' for None."""
    if value is None:
        return ""
    if isinstance(value, bool):
        return "yes" if value else "no"
    if isinstance(value, int):
        return f"{value:d}"
    if isinstance(value, float):
        magnitude = abs(value)
        if not math.isfinite(value) or magnitude == 0.0:
            return f"{value:g}"
        if 1e-3 <= magnitude < 1e9:
            decimals = max(digits - 1 - math.floor(math.log10(magnitude)), 0)
            text = f"{value:,.{decimals}f}"
            return text.rstrip("0").rstrip(".") if "." in text else text
        return f"{value:.{digits}g}"
    return str(value)


def variable_label(path: str, spec: Spec) -> str:
    """The label of a design variable: a section size by what it is for the spec's shape
    (its field's doc in the shape registry: a circle's "bristle diameter", a tube's
    "outer diameter of the tube"), any other variable from :data:`VARIABLE_DISPLAY`."""
    group, _, name = path.rpartition(".")
    if group == "brush.section":
        for f in dataclasses.fields(shape_class(spec.brush.section.shape)):
            if f.name == name:
                return str(f.metadata["doc"])
    return VARIABLE_DISPLAY.get(path, (path,))[0]


def variable_value(path: str, value: float) -> str:
    """A variable in its display unit, e.g. '12 mm'."""
    _, unit, factor = VARIABLE_DISPLAY.get(path, (path, "", 1.0))
    return f"{fmt(value * factor)} {unit}".strip()


def variable_rows(original: Spec | None, spec: Spec) -> list[dict]:
    """Each design variable against its bounds, with the position inside the box."""
    if original is None:
        return []
    rows = []
    for path, bounds in original.free_variables().items():
        value = float(spec.get(path))  # type: ignore[arg-type]
        width = bounds.max - bounds.min
        position = 0.5 if width <= 0 else min(max((value - bounds.min) / width, 0.0), 1.0)
        tolerance = 1e-6 * max(abs(bounds.max), abs(bounds.min), 1e-300)
        at = (
            "lower"
            if value - bounds.min <= tolerance
            else "upper"
            if bounds.max - value <= tolerance
            else ""
        )
        rows.append(
            {
                "path": path,
                "label": variable_label(path, spec),
                "min": variable_value(path, bounds.min),
                "value": variable_value(path, value),
                "max": variable_value(path, bounds.max),
                "position_percent": f"{position * 100:.1f}",
                "at_bound": at,
            }
        )
    return rows


def binding_names(document: dict) -> set[str]:
    """Names in ``binding_constraints`` (strings, or dicts with a ``name``)."""
    names = set()
    raw = document.get("binding_constraints")
    for item in raw if isinstance(raw, list) else []:
        if isinstance(item, str):
            names.add(item)
        elif isinstance(item, dict) and isinstance(item.get("name"), str):
            names.add(item["name"])
    return names


def binding_messages(document: dict) -> list[str]:
    """The optimizer's plain-words message of each binding constraint (or its name)."""
    out = []
    raw = document.get("binding_constraints")
    for item in raw if isinstance(raw, list) else []:
        if isinstance(item, dict) and isinstance(item.get("message"), str):
            out.append(item["message"])
        elif isinstance(item, dict) and isinstance(item.get("name"), str):
            out.append(item["name"])
        elif isinstance(item, str):
            out.append(item)
    return out


def _margin_value(value: object) -> float | None:
    if isinstance(value, dict):
        value = value.get("margin", value.get("value"))
    if isinstance(value, (int, float)) and not isinstance(value, bool) and math.isfinite(value):
        return float(value)
    return None


def _actual_allowed(name: str, spec: Spec, predicted: dict) -> tuple[str, str]:
    """The constrained quantity of a known margin and its limit, as text."""
    limits = spec.limits
    regime1 = predicted.get("regime1") if isinstance(predicted.get("regime1"), dict) else {}
    degrees = 180.0 / math.pi
    if name == "liftoff":
        return (
            f"m r w^2 / (M g) = {fmt(predicted.get('liftoff_ratio'), 3)}",
            f"<= 1 / {fmt(limits.liftoff_margin, 3)} = {fmt(1 / limits.liftoff_margin, 3)}",
        )
    if name in ("bend_static", "bend_dynamic"):
        key = "bend_angle_rad" if name == "bend_static" else "bend_amplitude_rad"
        angle = regime1.get(key)
        shown = fmt(angle * degrees, 3) if isinstance(angle, (int, float)) else "?"
        return f"{shown} deg", f"<= {fmt(limits.max_bend_angle * degrees, 3)} deg"
    if name == "stress":
        return (
            f"safety factor {fmt(predicted.get('stress_safety_factor'), 3)}",
            f">= {fmt(limits.stress_safety_factor, 3)}",
        )
    if name == "brush_length":
        allowed = limits.max_length_to_body * spec.robot.body.length
        return (
            f"{fmt(float(spec.brush.length) * 1e3, 3)} mm",  # type: ignore[arg-type]
            f"<= {fmt(allowed * 1e3, 3)} mm",
        )
    return "", ""


def constraint_rows(document: dict, spec: Spec, predicted: dict) -> list[dict]:
    """Every margin (allowed over actual, >= 1 when met), binding ones flagged."""
    margins = document.get("margins")
    if not isinstance(margins, dict) or not margins:
        margins = predicted.get("margins") if isinstance(predicted.get("margins"), dict) else {}
    binding = binding_names(document)
    rows = []
    for name, raw in margins.items():
        value = _margin_value(raw)
        actual, allowed = _actual_allowed(name, spec, predicted)
        if value is not None and value < 1.0 - _BINDING_TOLERANCE:
            state = "violated"
        elif name in binding or (value is not None and abs(value - 1.0) <= _BINDING_TOLERANCE):
            state = "binding"
        else:
            state = "met"
        rows.append(
            {
                "name": name,
                "label": margin_words(name),
                "actual": actual,
                "allowed": allowed,
                "margin": fmt(value, 4),
                "margin_value": value,
                "state": state,
                "bar_percent": f"{min(max(value or 0.0, 0.0) / 3.0, 1.0) * 100:.1f}",
            }
        )
    return rows


def generic_table(value: object) -> tuple[list[str], list[list[str]]]:
    """A list of dicts (or a dict of values) as ``(columns, rows)`` of text."""
    if isinstance(value, dict):
        value = [
            {"name": key, **(item if isinstance(item, dict) else {"value": item})}
            for key, item in value.items()
        ]
    if not isinstance(value, list):
        return [], []
    columns: list[str] = []
    for item in value:
        for key in item if isinstance(item, dict) else ["value"]:
            if key not in columns:
                columns.append(str(key))
    rows = []
    for item in value:
        item = item if isinstance(item, dict) else {"value": item}
        rows.append([_cell(item.get(column)) for column in columns])
    return columns, rows


def _cell(value: object) -> str:
    if isinstance(value, (list, tuple)):
        return ", ".join(_cell(v) for v in value[:8]) + (" ..." if len(value) > 8 else "")
    if isinstance(value, dict):
        return "; ".join(f"{k}: {_cell(v)}" for k, v in list(value.items())[:8])
    return fmt(value)


def flat_rows(value: object, prefix: str = "") -> list[tuple[str, str]]:
    """A nested dict as ``(dotted key, text)`` rows."""
    if not isinstance(value, dict):
        return [] if value is None else [(prefix or "value", _cell(value))]
    rows = []
    for key, item in value.items():
        name = f"{prefix}.{key}" if prefix else str(key)
        if isinstance(item, dict) and item:
            rows.extend(flat_rows(item, name))
        else:
            rows.append((name, _cell(item)))
    return rows


def design_rows(spec: Spec) -> list[tuple[str, str]]:
    """The chosen values of every design quantity (fixed or optimized)."""
    rows = []
    for path in VARIABLE_DISPLAY:
        try:
            value = spec.get(path)
        except AttributeError:
            continue
        if value is None or isinstance(value, Range):
            continue
        rows.append((variable_label(path, spec), variable_value(path, float(value))))  # type: ignore[arg-type]
    return rows


def performance_rows(predicted: dict) -> list[tuple[str, str]]:
    """The predicted performance in display units."""
    r1 = predicted.get("regime1") if isinstance(predicted.get("regime1"), dict) else {}
    rpm = 60.0 / (2.0 * math.pi)
    degrees = 180.0 / math.pi

    def scaled(value: object, factor: float, unit: str, digits: int = 4) -> str:
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            return "not given"
        return f"{fmt(value * factor, digits)} {unit}".strip()

    speeds = model_speeds(predicted)
    rows = [
        (
            f"body speed ({predicted.get('model', '?')} model)",
            scaled(predicted.get("velocity_m_s"), 100.0, "cm/s"),
        ),
        ("  quasi-static model", scaled(speeds["quasi-static"], 100.0, "cm/s")),
        ("  resonant model", scaled(speeds["resonant"], 100.0, "cm/s")),
        (
            "first mode (body on brushes)",
            scaled(predicted.get("natural_frequency_rad_s"), 1.0 / (2.0 * math.pi), "Hz"),
        ),
        (
            "brush's own mode",
            scaled((predicted.get("modes") or {}).get("brush_rad_s"), 1.0 / (2.0 * math.pi), "Hz"),
        ),
        ("motor speed / first mode", scaled(predicted.get("resonance_ratio"), 1.0, "")),
        ("sag under the weight", scaled(r1.get("sag_angle_rad"), degrees, "deg", 3)),
        ("outside the model", predicted.get("outside_model_reason") or "no"),
        ("tips slip", {True: "yes", False: "no"}.get(predicted.get("slips"), "not given")),
        ("static bend angle", scaled(r1.get("bend_angle_rad"), degrees, "deg", 3)),
        ("dynamic bend amplitude", scaled(r1.get("bend_amplitude_rad"), degrees, "deg", 3)),
        ("lift-off ratio (per set)", scaled(predicted.get("liftoff_ratio"), 1.0, "", 3)),
        ("lift-off motor speed", scaled(predicted.get("liftoff_speed_rad_s"), rpm, "rpm")),
        ("stress safety factor", scaled(predicted.get("stress_safety_factor"), 1.0, "", 3)),
    ]
    rows += regime2_rows(predicted)
    layout = predicted.get("layout") if isinstance(predicted.get("layout"), dict) else {}
    if "max_turn_rate_rad_s" in layout:
        rows.append(
            ("largest turn rate", scaled(layout["max_turn_rate_rad_s"], degrees, "deg/s", 3))
        )
    return rows


def _show(path: str, value: object) -> str:
    """A spec value in its display unit ('not given' when absent or not a number)."""
    if not isinstance(value, (int, float)) or isinstance(value, bool):
        return "not given"
    return display.show(path, float(value))


def reachable_view(document: dict, spec: Spec) -> dict:
    """'What would make the targets reachable' as sentences and a table, in user units.

    Returns ``{"lines": [str], "changes": [{"targets", "label", "path", "current",
    "needed"}]}``; both empty when the design file holds no such search.
    """
    raw = document.get("reachable")
    if not isinstance(raw, dict) or not raw:
        return {"lines": [], "changes": []}
    lines = []
    best = raw.get("max_velocity_m_s")
    if isinstance(best, (int, float)) and not isinstance(best, bool):
        lines.append(
            f"The largest body speed reachable under the limits is "
            f"{display.show('target.velocity', best)}, against the target of "
            f"{display.show('target.velocity', spec.target.velocity)}."
        )
    ratio = raw.get("closest_resonance_ratio")
    natural = raw.get("natural_frequency_rad_s")
    if isinstance(ratio, (int, float)) and isinstance(natural, (int, float)):
        lines.append(
            f"Closest to resonance under the limits, the motor runs at "
            f"{fmt(float(ratio), 3)} times the brush natural frequency of "
            f"{display.show('natural_frequency', natural / (2 * math.pi))}; the "
            f"target band is 1 ± {fmt(spec.target.resonance_tolerance, 3)}."
        )
    changes = []
    for item in raw.get("single_changes") or []:
        if not isinstance(item, dict) or not isinstance(item.get("parameter"), str):
            continue
        path = item["parameter"]
        base = path[:-4] if path.endswith((".min", ".max")) else path
        needed = item.get("needed")
        changes.append(
            {
                "targets": str(item.get("targets", "the targets")),
                "label": display.label(base)
                + (
                    " (upper bound)"
                    if path.endswith(".max")
                    else " (lower bound)"
                    if path.endswith(".min")
                    else ""
                ),
                "path": path,
                "current": _show(base, item.get("current")),
                "needed": (
                    _show(base, needed)
                    if isinstance(needed, (int, float))
                    else "not reachable by this change alone within its admissible "
                    "values (searched up to 1000 times the present value)"
                ),
            }
        )
    return {"lines": lines, "changes": changes}


def sensitivity_view(document: dict) -> tuple[list[str], list[list[str]]]:
    """The sensitivities as ``(columns, rows)`` with units and plain words."""
    raw = document.get("sensitivities")
    if not isinstance(raw, list) or not raw:
        return [], []
    feasible = document.get("status") != "infeasible"
    effect_column = "smallest margin changes by" if feasible else "target miss changes by"
    columns = ["parameter", "present value", "better", f"a 1 % change: {effect_column}"]
    rows = []
    for item in raw:
        if not isinstance(item, dict) or not isinstance(item.get("parameter"), str):
            continue
        path = item["parameter"]
        base = path[:-4] if path.endswith((".min", ".max")) else path
        elasticity = item.get("elasticity")
        if isinstance(elasticity, (int, float)) and not isinstance(elasticity, bool):
            effect = (
                f"+{fmt(abs(elasticity), 3)} %"
                if feasible
                else f"-{fmt(abs(elasticity), 3)} percentage points"
            )
        else:
            effect = "not given"
        bound = (
            " (upper bound)"
            if path.endswith(".max")
            else (" (lower bound)" if path.endswith(".min") else "")
        )
        rows.append(
            [
                f"{display.label(base)}{bound} ({path})",
                _show(base, item.get("value")),
                str(item.get("better", "")),
                effect,
            ]
        )
    return columns, rows


#: Plain words of the optimizer's statistics in design.json ``solver``.
SOLVER_LABELS: dict[str, str] = {
    "solver": "nonlinear solver",
    "starts": "multi-start points",
    "successful_starts": "starts that met the targets",
    "solves": "solves (all stages)",
    "iterations": "solver iterations (all solves)",
    "final_stage": "stage that gave the design",
    "return_status": "solver status of that stage",
    "integer_candidates": "integer candidates tried",
}

#: Plain words of the design.json ``objective`` entries.
OBJECTIVE_LABELS: dict[str, str] = {
    "kind": "what was optimized",
    "statement": "in words",
    "min_margin": "smallest margin (allowed over actual)",
    "min_margin_name": "smallest margin is",
    "target_miss": "target miss (sum of relative misses)",
}

_STAGE_WORDS = {
    "max_min_margin": "largest smallest margin",
    "closest_to_target": "closest to the targets",
}


def labelled_rows(value: object, labels: dict[str, str]) -> list[tuple[str, str]]:
    """A flat dict as ``(plain-words label, text)`` rows; unknown keys keep their name
    with underscores as spaces, empty lists read 'none'."""
    if not isinstance(value, dict):
        return []
    rows = []
    for key, item in value.items():
        if isinstance(item, (list, tuple)) and not item:
            text = "none"
        elif isinstance(item, str):
            text = _STAGE_WORDS.get(item, item)  # the solver's own status names stay
        else:
            text = _cell(item)
        rows.append((labels.get(str(key), str(key).replace("_", " ")), text))
    return rows


def regime2_rows(predicted: dict) -> list[tuple[str, str]]:
    """Regime II speed and steps, or 'not in regime II' when the body stays down."""
    r2 = predicted.get("regime2")
    if not isinstance(r2, dict):
        return []
    lifts = r2.get("lifts_off")
    steps = r2.get("steps_per_second")
    if lifts is False or not isinstance(steps, (int, float)) or steps <= 0:
        return [
            ("regime II body speed", "not in regime II (the body does not lift off)"),
            ("regime II steps per second", "not in regime II"),
        ]
    return [
        ("regime II body speed", _show("target.velocity", r2.get("velocity_m_s"))),
        ("regime II steps per second", f"{fmt(float(steps), 4)} steps/s"),
    ]


#: Plain words and display units of the swarm statistics: key -> (label, unit, factor).
SWARM_LABELS: dict[str, tuple[str, str, float]] = {
    "robots": ("robots", "", 1.0),
    "steps": ("coverage steps run", "", 1.0),
    "stopped": ("why the run stopped", "", 1.0),
    "simulated_time_s": ("simulated time", "s", 1.0),
    "step_s": ("time step", "ms", 1e3),
    "max_centroid_distance_m": ("largest distance of a robot to its cell centroid", "mm", 1e3),
    "centroid_tolerance_m": ("converged when every robot is this close to its centroid", "mm", 1e3),
    "collisions": ("collisions (bodies overlapping)", "", 1.0),
    "contacts": ("contacts (bodies touching)", "", 1.0),
    "seed": ("random seed of the start positions", "", 1.0),
}


def swarm_rows(stats: dict) -> list[tuple[str, str]]:
    """The swarm statistics in plain words with units (unknown keys keep their name)."""
    rows = []
    for key, value in stats.items():
        label, unit, factor = SWARM_LABELS.get(key, (key.replace("_", " "), "", 1.0))
        if isinstance(value, (int, float)) and not isinstance(value, bool) and unit:
            text = f"{fmt(float(value) * factor, 4)} {unit}"
        elif isinstance(value, str):
            text = value.replace("_", " ")
        else:
            text = _cell(value)
        rows.append((label, text))
    return rows


def binding_label(name: str) -> str:
    """Short plain words for a binding constraint name (``brush.inclination.min`` ->
    'brush inclination (lower bound)', ``liftoff`` -> 'liftoff margin')."""
    if name == "target.resonance":
        return "the resonance target"
    if name == "target.velocity":
        return "the speed target"
    if "." not in name:
        return f"{name.replace('_', ' ')} margin"
    bound = (
        " (lower bound)"
        if name.endswith(".min")
        else " (upper bound)"
        if name.endswith(".max")
        else ""
    )
    return display.label(name) + bound
