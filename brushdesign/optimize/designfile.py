"""``design.json``: writing an optimized design and reading it back as a spec.

The file's layout, its writer from plain data and its strict reader are
:mod:`brushdesign.formats.design`; this module hands the writer the result's
JSON-ready pieces and turns a read file back into the fixed :class:`Spec`.
The file is a record, not an authority: every stored prediction (``predicted``,
``design``) and margin (``margins``, ``objective.min_margin``) is recomputed from
the spec text and the values through the same functions that wrote them, and a
file whose stored numbers disagree is refused, naming the first field that
differs.
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from brushdesign.errors import DesignFileError, SpecError
from brushdesign.formats.design import DESIGN_FILE, DesignFile, design_document, read_design
from brushdesign.io import OutputDir
from brushdesign.optimize.result import OptimizationResult
from brushdesign.physics.evaluate import evaluate
from brushdesign.spec import Design, Spec, parse_spec

#: Relative agreement required between the stored and recomputed velocity.
VELOCITY_RTOL = 1e-6


def design_json(result: OptimizationResult, files: dict[str, str]) -> dict:
    """The ``design.json`` object of a result (deterministic: no times, no dates)."""
    spec = result.spec
    return design_document(
        status=result.status,
        name=spec.name,
        design=Design.from_spec(result.fixed_spec).values(),
        values=dict(result.values),
        predicted=result.predicted.to_json(),
        margins=dict(result.margins),
        binding_constraints=[b.to_json() for b in result.binding],
        sensitivities=[s.to_json() for s in result.sensitivities],
        solver=result.solver.to_json(),
        objective=result.objective,
        explanation=list(result.explanation),
        reachable=result.reachable,
        spec_source=spec.source,
        spec_text=spec.text,
        files=files,
    )


def write_design_file(
    result: OptimizationResult,
    outdir: OutputDir,
    files: dict[str, str] | None = None,
    extra: dict[str, object] | None = None,
) -> Path:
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


def _check_values(spec: Spec, values: Mapping[str, float], source: str) -> dict[str, float]:
    free = spec.free_variables()
    out: dict[str, float] = {}
    for key, value in values.items():
        where = f"values.{key}"
        if key not in free:
            raise DesignFileError(
                "is not a design variable of the stored spec", path=where, file=source
            )
        if not free[key].contains(value):
            raise DesignFileError(
                f"{value!r} is outside the spec's range [{free[key].min:g}, {free[key].max:g}]",
                path=where,
                file=source,
            )
        out[key] = value
    return out


def load_design_file(path: str | os.PathLike[str], overrides: dict[str, str] | None = None) -> Spec:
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
    return design_spec(read_design(path), overrides)


def design_spec(document: DesignFile, overrides: dict[str, str] | None = None) -> Spec:
    """The fixed :class:`Spec` of a design file read by
    :func:`~brushdesign.formats.design.read_design`, its stored numbers recomputed
    (see :func:`load_design_file`)."""
    source = document.source
    text = document.spec_text
    try:
        spec = parse_spec(text, source=f"{source} (spec.text)", overrides=overrides)
    except SpecError as exc:
        raise DesignFileError(exc.message, path=exc.path, file=exc.file, line=exc.line) from None
    original = parse_spec(text, source=f"{source} (spec.text)")
    values = _check_values(original, document.values, source)
    built = document.built_mass
    recorded = original.with_values(values)
    if built is not None:  # the physics of the design used the mass of its built parts
        recorded = recorded.with_values({"robot.mass": built})
    if recorded.is_fixed:
        check_record(recorded, original, document.document, source)
    keep = {k: v for k, v in values.items() if k not in (overrides or {})}
    spec = spec.with_values(keep)
    if built is not None and "robot.mass" not in (overrides or {}):
        spec = spec.with_values({"robot.mass": built})
    return spec


#: Relative agreement required between a stored number and its recomputed value.
RECORD_RTOL = 1e-6


def recomputed_record(fixed: Spec, original: Spec) -> dict[str, Any]:
    """What ``optimize`` stores for a fixed design, recomputed by the functions it uses:
    ``predicted`` and ``design``, and the candidate ``margins`` (the exact mount rule,
    or the relaxation the first optimization stage used with the spec's ranges)."""
    from brushdesign.optimize.optimizer import fixed_margins

    performance = evaluate(Design.from_spec(fixed))
    ranges = {path: (r.min, r.max) for path, r in original.free_variables().items()}
    candidates = [fixed_margins(fixed, performance, ranges, exact=True)]
    relaxed = fixed_margins(fixed, performance, ranges, exact=False)
    if relaxed != candidates[0]:
        candidates.append(relaxed)
    return {
        "predicted": _plain(performance.to_json()),
        "design": _plain(Design.from_spec(fixed).values()),
        "margins": [_plain(c) for c in candidates],
    }


def _plain(obj: object) -> object:
    """A JSON round trip (tuples become lists, as in the file)."""
    return json.loads(json.dumps(obj, allow_nan=True))


def _difference(stored: object, fresh: object, path: str) -> tuple[str, str] | None:
    """The first ``(path, what differs)`` between a stored and a recomputed JSON value."""
    number = (int, float)
    if isinstance(fresh, dict):
        if not isinstance(stored, dict):
            return path, "expected an object"
        for key in fresh:
            if key not in stored:
                return f"{path}.{key}", "is missing"
        for key in stored:
            if key not in fresh:
                return f"{path}.{key}", "is not a recorded field"
        for key, value in fresh.items():
            found = _difference(stored[key], value, f"{path}.{key}")
            if found:
                return found
        return None
    if isinstance(fresh, list):
        if not isinstance(stored, list) or len(stored) != len(fresh):
            return path, f"expected a list of {len(fresh)}"
        for i, (a, b) in enumerate(zip(stored, fresh, strict=True)):
            found = _difference(a, b, f"{path}[{i}]")
            if found:
                return found
        return None
    if isinstance(fresh, number) and not isinstance(fresh, bool):
        if not isinstance(stored, number) or isinstance(stored, bool):
            return path, f"expected a number, recomputed {fresh!r}"
        if not (math.isfinite(stored) and math.isfinite(fresh)):
            return None if stored == fresh else (path, f"is {stored!r}, recomputed {fresh!r}")
        if abs(stored - fresh) > RECORD_RTOL * max(abs(fresh), abs(stored)) + 1e-300:
            return path, f"is {stored!r} but recomputing gives {fresh!r}"
        return None
    if stored != fresh:
        return path, f"is {stored!r} but recomputing gives {fresh!r}"
    return None


def check_record(fixed: Spec, original: Spec, data: Mapping, source: str) -> None:
    """Refuse a design file whose stored predictions or margins the spec text and the
    values do not reproduce (see :func:`recomputed_record`).

    Raises
    ------
    DesignFileError
        Naming the first field that differs.
    """
    predicted = data.get("predicted")
    if not isinstance(predicted, dict) or "velocity_m_s" not in predicted:
        raise DesignFileError("missing", path="predicted.velocity_m_s", file=source)
    stored = predicted["velocity_m_s"]
    if stored is not None and (not isinstance(stored, (int, float)) or isinstance(stored, bool)):
        raise DesignFileError("missing", path="predicted.velocity_m_s", file=source)
    fresh = recomputed_record(fixed, original)
    found = _difference(
        stored,
        fresh["predicted"]["velocity_m_s"],
        "predicted.velocity_m_s",
    )
    if found:
        _refuse(found, source)
    for key in ("predicted", "design"):
        found = _difference(data.get(key), fresh[key], key)
        if found:
            _refuse(found, source)
    margins = data.get("margins")
    found = None
    for candidate in fresh["margins"]:
        found = _difference(margins, candidate, "margins")
        if found is None:
            break
    if found:
        _refuse(found, source)
    objective = data.get("objective")
    if isinstance(objective, dict) and "min_margin" in objective and isinstance(margins, dict):
        name = min(margins, key=lambda name: margins[name]) if margins else None
        found = _difference(
            objective.get("min_margin"), margins.get(name), "objective.min_margin"
        ) or _difference(objective.get("min_margin_name"), name, "objective.min_margin_name")
        if found:
            _refuse(found, source)


def _refuse(found: tuple[str, str], source: str) -> None:
    path, what = found
    raise DesignFileError(
        f"{what}: the stored numbers are not what the spec text and the "
        "values give (the file was edited into inconsistency, or written by "
        "another model version; run 'brushdesign optimize' again)",
        path=path,
        file=source,
    )
