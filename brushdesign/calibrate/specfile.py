"""The calibrated spec: the user's YAML text with the fitted values put in.

Only the values of the fitted fields change (on their own lines, comments kept);
a material given by library name is written out as a mapping of its values.  A
comment block on top records the fit: the parameters with their intervals, the
identifiability statement and the data file's sha256.  The text is parsed back
and checked to give the fitted values before it is written.
"""

from __future__ import annotations

import math
import re

from brushdesign import __version__
from brushdesign.calibrate.result import CalibrationResult
from brushdesign.errors import BrushDesignError
from brushdesign.spec.loader import field_line, material_library, parse_spec, parse_yaml
from brushdesign.spec.model import Spec

#: SI unit written for each fittable path ('' for a plain number).
UNITS = {
    "motor.unbalance": "kg*m",
    "brush.material.youngs_modulus": "Pa",
    "brush.material.damping_ratio": "",
    "brush.material.density": "kg/m^3",
    "robot.mass": "kg",
}


def _written(path: str, value: float) -> str:
    unit = UNITS.get(path, "")
    return f"{value:.7g} {unit}".strip()


def _replace_on_line(text: str, line: int, key: str, new: str) -> str:
    lines = text.split("\n")
    pattern = re.compile(rf"(\b{re.escape(key)}\s*:\s*)([^,}}#\n]*[^,}}#\s])")
    lines[line - 1], count = pattern.subn(lambda m: m.group(1) + new, lines[line - 1], count=1)
    if count != 1:
        raise BrushDesignError(f"cannot find the value of {key} on line {line} of the spec")
    return "\n".join(lines)


def _material_mapping(name: str, values: dict[str, str]) -> str:
    raw = dict(material_library()[name])
    raw.update(values)
    body = ", ".join(
        f"{key}: {raw[key]}"
        for key in ("youngs_modulus", "density", "yield_strength", "damping_ratio")
    )
    return "{" + body + "}"


def substitute(text: str, values: dict[str, float]) -> str:
    """Spec text with the fields at ``values`` (path -> SI) replaced.

    Examples
    --------
    >>> print(substitute("motor:\\n  unbalance: 1e-7 kg*m   # datasheet\\n",
    ...                  {"motor.unbalance": 1.5e-7}))
    motor:
      unbalance: 1.5e-07 kg*m   # datasheet
    <BLANKLINE>
    """
    material_values = {}
    for path, value in values.items():
        line = field_line(text, path)
        if line is not None:
            text = _replace_on_line(text, line, path.rsplit(".", 1)[-1], _written(path, value))
        elif path.startswith("brush.material."):
            material_values[path.rsplit(".", 1)[-1]] = _written(path, value)
        else:
            raise BrushDesignError(f"{path} is not written in the spec text")
    if material_values:
        data, _ = parse_yaml(text)
        name = data["brush"]["material"]  # type: ignore[index]
        line = field_line(text, "brush.material")
        if not isinstance(name, str) or line is None:
            raise BrushDesignError("cannot find the brush material in the spec text")
        text = _replace_on_line(text, line, "material", _material_mapping(name, material_values))
    return text


def _header(result: CalibrationResult, data_name: str) -> str:
    lines = [
        f"# Calibrated by brushdesign {__version__} from {data_name}",
        f"#   data sha256 {result.data['sha256']}",
        f"#   {result.n_used} of {len(result.runs)} runs used; residual rms "
        f"{result.residual_rms:.3g} m/s; uncertainty {result.sigma_note}",
    ]
    for p in result.parameters:
        interval = (
            f"95 % interval [{p.ci95[0]:.4g}, {p.ci95[1]:.4g}]"
            if p.ci95 is not None
            else "not identifiable on its own"
        )
        lines.append(f"#   {p.path}: {p.value:.5g} (spec {p.initial:.5g}), {interval}")
    for c in result.combinations:
        lines.append(f"#   {c.expression} = {c.value:.5g} +- {c.std:.2g} (1 std)")
    statement = result.statement
    while statement:
        cut = statement.rfind(" ", 0, 86) if len(statement) > 86 else len(statement)
        cut = cut if cut > 0 else len(statement)
        lines.append(f"#   {statement[:cut].strip()}")
        statement = statement[cut:].strip()
    return "\n".join(lines) + "\n"


def calibrated_text(spec: Spec, result: CalibrationResult, data_name: str) -> str:
    """The calibrated spec's YAML text (the spec's own text, fitted values put in).

    Raises
    ------
    BrushDesignError
        When the written text does not read back to the fitted values (a tool fault).
    """
    values = result.values()
    text = _header(result, data_name) + substitute(spec.text, values)
    check = parse_spec(text, source="<calibrated spec>")
    for path, value in values.items():
        got = check.get(path)
        if not isinstance(got, float) or not math.isclose(got, value, rel_tol=1e-5):
            raise BrushDesignError(f"the calibrated spec reads {path} as {got!r}, not {value!r}")
    return text
