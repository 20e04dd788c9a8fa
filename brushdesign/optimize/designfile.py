"""``design.json`` (format 1): writing an optimized design and reading it back as a spec.

The file holds the spec text it came from, so loading it re-parses that text
(:func:`brushdesign.spec.parse_spec`) and re-applies the chosen ``values``; the
stored predictions are checked against a fresh evaluation, so a file edited by
hand into inconsistency is refused rather than silently believed.
"""

from __future__ import annotations

import hashlib
import json
import math
import os
import re
from pathlib import Path

from brushdesign import __version__
from brushdesign.errors import DesignFileError, SpecError
from brushdesign.io import OutputDir
from brushdesign.optimize.result import OptimizationResult
from brushdesign.physics.evaluate import evaluate
from brushdesign.spec import Design, Spec, parse_spec, read_text

FORMAT = 1
DESIGN_FILE = "design.json"
#: Largest design file read [bytes].
MAX_DESIGN_BYTES = 4 * 1024 * 1024
#: Relative agreement required between the stored and recomputed velocity.
VELOCITY_RTOL = 1e-6


def sha256(text: str) -> str:
    """Hex SHA-256 of UTF-8 text."""
    return hashlib.sha256(text.encode("utf-8")).hexdigest()


def design_json(result: OptimizationResult, files: dict[str, str]) -> dict:
    """The ``design.json`` object of a result (deterministic: no times, no dates)."""
    spec = result.spec
    return {
        "tool": "brushdesign",
        "version": __version__,
        "format": FORMAT,
        "status": result.status,
        "name": spec.name,
        "design": Design.from_spec(result.fixed_spec).values(),
        "values": dict(result.values),
        "predicted": result.predicted,
        "margins": dict(result.margins),
        "binding_constraints": [b.to_json() for b in result.binding],
        "sensitivities": [s.to_json() for s in result.sensitivities],
        "solver": result.solver.to_json(),
        "objective": result.objective,
        "explanation": list(result.explanation),
        "reachable": result.reachable,
        "spec": {"source": spec.source, "sha256": sha256(spec.text), "text": spec.text},
        "files": dict(files),
    }


def write_design_file(result: OptimizationResult, outdir: OutputDir,
                      files: dict[str, str] | None = None,
                      extra: dict[str, object] | None = None) -> Path:
    """Write ``design.json`` into a guarded output folder (atomic).

    Parameters
    ----------
    result : OptimizationResult
    outdir : OutputDir
    files : dict, optional
        Other outputs, relative to the folder (``{"report": "report.html", "cad": "cad"}``).
    extra : dict, optional
        Further top-level keys (``mass``, ``build``) from the build stage.
    """
    listed = {"design": DESIGN_FILE, **(files or {})}
    return outdir.write_json(DESIGN_FILE, {**design_json(result, listed), **(extra or {})})


def _version_tuple(text: str) -> tuple[int, ...]:
    parts = []
    for piece in str(text).split("."):
        digits = "".join(ch for ch in piece if ch.isdigit())
        parts.append(int(digits) if digits else 0)
    return tuple(parts)


class _NonFiniteConstant(ValueError):
    """Internal: ``NaN``, ``Infinity`` or ``-Infinity`` met while parsing JSON."""


def _refuse_constant(name: str) -> float:
    raise _NonFiniteConstant(name)


def _constant_line(text: str, name: str) -> int | None:
    """The 1-based line of the first bare ``name`` (NaN, Infinity) outside strings."""
    for number, line in enumerate(text.splitlines(), start=1):
        if re.search(rf'(?<![A-Za-z"]){re.escape(name.lstrip("-"))}(?![A-Za-z"])', line):
            return number
    return None


def _read(path: str | os.PathLike[str]) -> dict:
    source = str(path)
    text = read_text(path, limit=MAX_DESIGN_BYTES)
    try:
        data = json.loads(text, parse_constant=_refuse_constant)
    except json.JSONDecodeError as exc:
        raise DesignFileError(f"is not valid JSON: {exc.msg}", file=source,
                              line=exc.lineno) from None
    except _NonFiniteConstant as exc:
        line = _constant_line(text, exc.args[0])
        raise DesignFileError(f"holds {exc.args[0]}, which is not a number JSON allows "
                              "(brushdesign never writes it: the file was edited or corrupted)",
                              file=source, line=line) from None
    except RecursionError:
        raise DesignFileError("is not valid JSON: nested too deeply", file=source) from None
    if not isinstance(data, dict) or data.get("tool") != "brushdesign":
        raise DesignFileError("is not a brushdesign design.json", path="tool", file=source)
    fmt = data.get("format")
    if not isinstance(fmt, int) or isinstance(fmt, bool):
        raise DesignFileError("missing or not a whole number", path="format", file=source)
    if fmt > FORMAT:
        raise DesignFileError(f"format {fmt} is newer than this tool reads ({FORMAT}); "
                              "update brushdesign", path="format", file=source)
    version = data.get("version")
    if not isinstance(version, str):
        raise DesignFileError("missing or not text", path="version", file=source)
    if _version_tuple(version) > _version_tuple(__version__):
        raise DesignFileError(f"written by brushdesign {version}, newer than this one "
                              f"({__version__}); update brushdesign", path="version",
                              file=source)
    return data


def _stored_spec(data: dict, source: str) -> str:
    stored = data.get("spec")
    if not isinstance(stored, dict) or not isinstance(stored.get("text"), str):
        raise DesignFileError("missing the spec text", path="spec.text", file=source)
    text = stored["text"]
    if stored.get("sha256") != sha256(text):
        raise DesignFileError("does not match spec.text: the file was edited into "
                              "inconsistency", path="spec.sha256", file=source)
    return text


def _check_values(spec: Spec, values: object, source: str) -> dict[str, float]:
    if not isinstance(values, dict):
        raise DesignFileError("expected a mapping of spec paths to values", path="values",
                              file=source)
    free = spec.free_variables()
    out: dict[str, float] = {}
    for key, value in values.items():
        where = f"values.{key}"
        if key not in free:
            raise DesignFileError("is not a design variable of the stored spec", path=where,
                                  file=source)
        if not isinstance(value, (int, float)) or isinstance(value, bool) or not math.isfinite(
                value):
            raise DesignFileError(f"expected a finite number, got {value!r}", path=where,
                                  file=source)
        if not free[key].contains(float(value)):
            raise DesignFileError(f"{value!r} is outside the spec's range "
                                  f"[{free[key].min:g}, {free[key].max:g}]", path=where,
                                  file=source)
        out[key] = float(value)
    return out


def load_design_file(path: str | os.PathLike[str],
                     overrides: dict[str, str] | None = None) -> Spec:
    """Read a ``design.json`` back into the fixed :class:`Spec` it describes.

    Parameters
    ----------
    path : path-like
    overrides : dict, optional
        ``--set`` values (``{"motor.speed": "9000 rpm"}``); they win over the stored values.

    Raises
    ------
    DesignFileError
        For a newer format or version (naming the field), a corrupt or edited file,
        values outside the spec's ranges, or stored predictions that the values do
        not reproduce.
    """
    source = str(path)
    data = _read(path)
    text = _stored_spec(data, source)
    try:
        spec = parse_spec(text, source=f"{source} (spec.text)", overrides=overrides)
    except SpecError as exc:
        raise DesignFileError(exc.message, path=exc.path, file=exc.file, line=exc.line) from None
    values = _check_values(parse_spec(text, source=f"{source} (spec.text)"),
                           data.get("values"), source)
    keep = {k: v for k, v in values.items() if k not in (overrides or {})}
    spec = spec.with_values(keep)
    mass = data.get("mass")
    if isinstance(mass, dict) and mass.get("source") == "built" and "robot.mass" not in (
            overrides or {}):
        used = mass.get("used_kg")
        if not isinstance(used, (int, float)) or isinstance(used, bool) or not used > 0:
            raise DesignFileError("expected a positive mass", path="mass.used_kg", file=source)
        spec = spec.with_values({"robot.mass": float(used)})
    if not overrides and spec.is_fixed:
        _check_predicted(spec, data, source)
    return spec


def _check_predicted(spec: Spec, data: dict, source: str) -> None:
    predicted = data.get("predicted")
    stored = predicted.get("velocity_m_s") if isinstance(predicted, dict) else None
    if not isinstance(stored, (int, float)) or isinstance(stored, bool):
        raise DesignFileError("missing", path="predicted.velocity_m_s", file=source)
    fresh = evaluate(Design.from_spec(spec), hopping=False).velocity_m_s
    if abs(fresh - stored) > VELOCITY_RTOL * max(abs(fresh), 1e-300):
        raise DesignFileError(
            f"is {stored!r} but the stored values give {fresh!r}: the file was edited into "
            "inconsistency", path="predicted.velocity_m_s", file=source)
