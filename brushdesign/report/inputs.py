"""Reading what a report is built from: ``design.json`` and the files beside it.

``design.json`` is required and read strictly (a missing or malformed required
field is a :class:`~brushdesign.errors.DesignFileError`).  ``tracking.json``,
``swarm.json`` and ``parts.json`` are optional: each reader returns the data or
a plain-words reason why the section is absent, never raises on their content.
"""

from __future__ import annotations

import hashlib
import json
import math
from dataclasses import dataclass, field
from pathlib import Path

from brushdesign.errors import DesignFileError, SpecError
from brushdesign.spec import Spec, parse_spec
from brushdesign.spec.loader import MAX_SPEC_BYTES

#: Largest design.json read [bytes].
MAX_DESIGN_BYTES = 4 * 1024 * 1024
#: Largest tracking.json / swarm.json / parts.json read [bytes].
MAX_COMPANION_BYTES = 64 * 1024 * 1024
#: Largest STL file previewed [bytes].
MAX_STL_BYTES = 64 * 1024 * 1024

_STATUSES = ("optimal", "infeasible")


@dataclass(frozen=True)
class Companion:
    """An optional input: its data, or why it is absent.

    Attributes
    ----------
    data : object or None
        The parsed content, None when absent or unreadable.
    reason : str
        Plain-words reason when ``data`` is None ('' otherwise).
    path : Path or None
        Where the file was looked for.
    """

    data: object = None
    reason: str = ""
    path: Path | None = None


@dataclass(frozen=True)
class ReportInputs:
    """Everything a report is built from.

    Attributes
    ----------
    design_path : Path
    document : dict        the design.json object
    spec : Spec            the fixed spec (values applied)
    original : Spec or None  the spec as written (with its ranges), None if it cannot be parsed
    tracking, swarm, parts : Companion
    cad_dir : Path or None   the folder of the parts
    """

    design_path: Path
    document: dict
    spec: Spec
    original: Spec | None
    tracking: Companion = field(default_factory=Companion)
    swarm: Companion = field(default_factory=Companion)
    parts: Companion = field(default_factory=Companion)
    cad_dir: Path | None = None


def _read_json(path: Path, limit: int) -> object:
    """Parse a JSON file with a size limit; errors are :class:`DesignFileError`.

    Only a regular file is read, without blocking and never past ``limit + 1`` bytes;
    numbers longer than any stored value are refused before Python builds them.
    """
    from brushdesign.io import read_limited
    from brushdesign.optimize.designfile import parse_float, parse_int

    source = str(path)
    data = read_limited(path, limit, lambda reason: DesignFileError(reason, file=source))
    try:
        text = data.decode("utf-8")
    except UnicodeDecodeError as exc:
        raise DesignFileError(f"is not valid UTF-8 (byte {exc.start})", file=source) from exc

    def refuse_constant(name: str) -> float:
        raise ValueError(f"{name} is not allowed")

    try:
        return json.loads(
            text, parse_constant=refuse_constant, parse_int=parse_int, parse_float=parse_float
        )
    except json.JSONDecodeError as exc:
        raise DesignFileError(
            f"is not valid JSON: {exc.msg}", file=source, line=exc.lineno
        ) from None
    except ValueError as exc:
        raise DesignFileError(f"is not valid JSON: {exc}", file=source) from None
    except RecursionError:
        raise DesignFileError("is not valid JSON: nested too deeply", file=source) from None


#: Fields of design.json the report reads beyond the required ones, and their JSON kinds.
_OPTIONAL_KINDS: dict[str, tuple[type, ...]] = {
    "version": (str,),
    "margins": (dict,),
    "binding_constraints": (list,),
    "sensitivities": (list,),
    "solver": (dict,),
    "objective": (dict,),
    "explanation": (list,),
    "reachable": (dict,),
    "files": (dict,),
}


def _json_kind(value: object) -> str:
    """A JSON value's kind in the words of JSON, not of Python."""
    if isinstance(value, bool):
        return "true/false"
    kinds = {dict: "an object", list: "a list", str: "text", type(None): "null"}
    return kinds.get(type(value), "a number")


def _require(document: dict, key: str, kind: type | tuple, source: str) -> object:
    if key not in document:
        raise DesignFileError("is missing", path=key, file=source)
    value = document[key]
    if not isinstance(value, kind) or isinstance(value, bool) and kind is not bool:
        raise DesignFileError(f"has the wrong type ({_json_kind(value)})", path=key, file=source)
    return value


def read_design_document(path: Path) -> dict:
    """The design.json object, with its required fields checked.

    Raises
    ------
    DesignFileError
        Naming the file and the field that is missing or wrong.
    """
    source = str(path)
    document = _read_json(path, MAX_DESIGN_BYTES)
    if not isinstance(document, dict):
        raise DesignFileError("expected a JSON object", file=source)
    if document.get("tool") != "brushdesign":
        raise DesignFileError("is not a brushdesign design file", path="tool", file=source)
    fmt = document.get("format")
    if isinstance(fmt, int) and not isinstance(fmt, bool) and fmt > 1:
        raise DesignFileError(
            f"format {fmt} is newer than this tool reads (1); update brushdesign",
            path="format",
            file=source,
        )
    if fmt != 1:
        raise DesignFileError(
            f"format {document.get('format')!r} is not supported (expected 1)",
            path="format",
            file=source,
        )
    if _require(document, "status", str, source) not in _STATUSES:
        raise DesignFileError(f"must be one of {', '.join(_STATUSES)}", path="status", file=source)
    _require(document, "name", str, source)
    for key in ("design", "values", "predicted", "spec"):
        _require(document, key, dict, source)
    for key in ("text", "sha256"):
        if not isinstance(document["spec"].get(key), str):
            raise DesignFileError("is missing or not text", path=f"spec.{key}", file=source)
    for key, kinds in _OPTIONAL_KINDS.items():
        if key in document and not isinstance(document[key], kinds):
            raise DesignFileError(
                f"has the wrong type ({_json_kind(document[key])})", path=key, file=source
            )
    _check_items(document, source)
    if not isinstance(document["spec"].get("source", ""), str):
        raise DesignFileError("is not text", path="spec.source", file=source)
    size = len(document["spec"]["text"].encode("utf-8", errors="surrogatepass"))
    if size > MAX_SPEC_BYTES:  # before it is hashed or parsed
        raise DesignFileError(
            f"the stored spec is too large ({size} bytes, limit {MAX_SPEC_BYTES})",
            path="spec.text",
            file=source,
        )
    for name, value in document["values"].items():
        if (
            not isinstance(value, (int, float))
            or isinstance(value, bool)
            or not math.isfinite(value)
        ):
            raise DesignFileError("must be a finite number", path=f"values.{name}", file=source)
    return document


def _check_items(document: dict, source: str) -> None:
    """The entries of the lists and mappings the report shows have the kinds it expects."""
    for i, line in enumerate(document.get("explanation") or []):
        if not isinstance(line, str):
            raise DesignFileError(
                f"has the wrong type ({_json_kind(line)}), expected text",
                path=f"explanation[{i}]",
                file=source,
            )
    for key in ("binding_constraints", "sensitivities"):
        for i, item in enumerate(document.get(key) or []):
            if not isinstance(item, (dict, str)):
                raise DesignFileError(
                    f"has the wrong type ({_json_kind(item)})", path=f"{key}[{i}]", file=source
                )
            if isinstance(item, dict):
                for name in ("name", "message", "parameter", "kind"):
                    if name in item and not isinstance(item[name], str):
                        raise DesignFileError("is not text", path=f"{key}[{i}].{name}", file=source)
    for name, value in (document.get("margins") or {}).items():
        if not isinstance(value, (int, float)) or isinstance(value, bool):
            raise DesignFileError(
                f"has the wrong type ({_json_kind(value)}), expected a number",
                path=f"margins.{name}",
                file=source,
            )


def load_spec_from_document(path: Path, document: dict) -> tuple[Spec, Spec | None]:
    """The fixed spec of a design file and the spec as written (with ranges).

    Uses :func:`brushdesign.optimize.designfile.load_design_file` when it is
    available; otherwise re-parses the stored text, checks its hash and applies
    ``values``.
    """
    source = str(path)
    text = document["spec"]["text"]
    digest = hashlib.sha256(text.encode("utf-8", errors="surrogatepass")).hexdigest()
    if digest != document["spec"]["sha256"]:
        raise DesignFileError(
            "does not match the stored spec text (edited by hand?)", path="spec.sha256", file=source
        )
    spec_source = str(document["spec"].get("source") or source)
    try:
        original = parse_spec(text, source=spec_source)
    except SpecError as exc:
        raise DesignFileError(
            f"the stored spec does not parse: {exc}", path="spec.text", file=source
        ) from exc
    try:
        from brushdesign.optimize.designfile import load_design_file
    except ModuleNotFoundError as exc:
        if exc.name not in ("brushdesign.optimize", "brushdesign.optimize.designfile"):
            raise
        try:
            fixed = original.with_values({k: float(v) for k, v in document["values"].items()})
        except SpecError as exc2:
            raise DesignFileError(str(exc2), path="values", file=source) from exc2
    else:
        fixed = load_design_file(path)
    if not fixed.is_fixed:
        missing = ", ".join(fixed.free_variables())
        raise DesignFileError(
            f"does not fix every design variable (open: {missing})", path="values", file=source
        )
    return fixed, original


def read_optional_json(path: Path, what: str, command: str) -> Companion:
    """An optional companion file: its data, or why it is absent or unusable."""
    if not path.exists():
        return Companion(
            None,
            f"no {what} yet: {path.name} was not found beside the design (run '{command}')",
            path,
        )
    try:
        data = _read_json(path, MAX_COMPANION_BYTES)
    except DesignFileError as exc:
        return Companion(None, f"{path.name} cannot be used: {exc.message}", path)
    if not isinstance(data, dict):
        return Companion(None, f"{path.name} cannot be used: expected a JSON object", path)
    return Companion(data, "", path)


def same_design(companion: Companion, design_sha256: str) -> Companion:
    """``companion`` if it was run on the design.json of ``design_sha256``, else why not.

    ``track`` and ``swarm`` write the sha256 of the design.json they ran on as
    ``design_sha256``; a run of another design (or of a spec, or of an earlier
    version of this one) is stale and not shown.
    """
    data = companion.data
    if not isinstance(data, dict):
        return companion
    name = companion.path.name if companion.path else "the file"
    recorded = data.get("design_sha256")
    if recorded == design_sha256:
        return companion
    command = "brushdesign track" if name == "tracking.json" else "brushdesign swarm"
    if not isinstance(recorded, str):
        why = "it records no design.json it was run on (a run of a spec or an older version)"
    else:
        why = (
            f"it was run on another design (sha256 {recorded[:12]}..., this design.json is "
            f"{design_sha256[:12]}...)"
        )
    return Companion(
        None, f"{name} is stale: {why}; re-run '{command}' on this design.json", companion.path
    )


def cad_folder(design_path: Path, document: dict) -> tuple[Path | None, str]:
    """The folder named by ``files.cad`` (relative to the design file), or why there is none."""
    files = document.get("files")
    name = files.get("cad") if isinstance(files, dict) else None
    if not isinstance(name, str) or not name:
        return None, "the design file names no parts folder (files.cad)"
    folder = Path(name)
    if not folder.is_absolute():
        folder = design_path.parent / folder
    if not folder.is_dir():
        return None, f"no parts yet: the folder {name} was not found (run 'brushdesign cad')"
    return folder, ""


def default_cad_folders(design_path: Path, name: str) -> list[Path]:
    """Where the parts of a design are by default: ``DIR/cad/`` beside a design in ``DIR``
    (``-o DIR``) and ``cad/<name>/`` beside ``reports/<name>/design.json``."""
    from brushdesign.io import safe_name

    folder = design_path.resolve().parent
    found = [folder / "cad"]
    if folder.parent.name == "reports":
        found.append(folder.parent.parent / "cad" / safe_name(name))
    return found


def find_cad_folder(
    design_path: Path, document: dict, parts_dir: str | Path | None = None
) -> tuple[Path | None, str]:
    """The parts folder: ``parts_dir`` when given, else ``files.cad``, else a default
    ``brushdesign cad`` folder that holds a ``parts.json``; or why there is none."""
    if parts_dir is not None:
        folder = Path(parts_dir)
        if not folder.is_dir():
            return None, f"the parts folder {folder} given with --parts was not found"
        return folder, ""
    folder, reason = cad_folder(design_path, document)
    if folder is not None:
        return folder, ""
    name = str(document.get("name", ""))
    for candidate in default_cad_folders(design_path, name):
        if (candidate / "parts.json").is_file():
            return candidate, ""
    files = document.get("files")
    if isinstance(files, dict) and files.get("cad"):
        return None, reason
    return None, (
        "no parts found: the design file names no parts folder, and neither cad/ "
        "beside the design nor cad/<name>/ beside its reports/ folder holds a "
        "parts.json (run 'brushdesign cad DESIGN.json', or pass "
        "'brushdesign report --parts DIR')"
    )


def gather(design_path: str | Path, *, parts_dir: str | Path | None = None) -> ReportInputs:
    """Read a design file and every optional input beside it.

    ``parts_dir`` names the parts folder; without it the folder named in the design
    file is used, else the default folder ``brushdesign cad`` writes to.
    """
    path = Path(design_path)
    document = read_design_document(path)
    spec, original = load_spec_from_document(path, document)
    folder = path.parent
    tracking = read_optional_json(
        folder / "tracking.json", "tracking experiment", "brushdesign track"
    )
    if spec.robot.layout == "single" and tracking.data is None:
        tracking = Companion(
            None,
            "no tracking experiment: a single brush set cannot steer, "
            "so 'brushdesign track' needs a differential or holonomic layout",
            tracking.path,
        )
    swarm = read_optional_json(folder / "swarm.json", "swarm run", "brushdesign swarm")
    digest = hashlib.sha256(path.read_bytes()).hexdigest()
    tracking, swarm = same_design(tracking, digest), same_design(swarm, digest)
    cad_dir, reason = find_cad_folder(path, document, parts_dir)
    if cad_dir is None:
        parts = Companion(None, reason, None)
    else:
        parts = read_optional_json(cad_dir / "parts.json", "parts", "brushdesign cad")
    return ReportInputs(path, document, spec, original, tracking, swarm, parts, cad_dir)


def safe_member(folder: Path, name: object) -> Path | None:
    """``folder / name`` when ``name`` is a plain file name of an existing file, else None."""
    if not isinstance(name, str) or not name or Path(name).name != name or name in (".", ".."):
        return None
    candidate = folder / name
    if not candidate.is_file() or candidate.stat().st_size > MAX_STL_BYTES:
        return None
    return candidate
