"""The spec reference, built from the schema table: field list, Markdown and JSON Schema.

Everything here walks :data:`brushdesign.spec.schema.SCHEMA` generically, so a
field added to the schema appears in ``brushdesign spec --fields``, in
``docs/spec.md`` and in the JSON Schema without touching this module.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from importlib import resources

from brushdesign.spec import display
from brushdesign.spec.schema import MATERIAL_FIELDS, SCHEMA, SECTION_FIELDS, Field
from brushdesign.spec.units import SI_UNITS

#: The JSON Schema dialect written by :func:`json_schema`.
DIALECT = "https://json-schema.org/draft/2020-12/schema"


@dataclass(frozen=True)
class FieldRow:
    """One line of the reference: a dotted path and what may be written there."""

    path: str
    kind: str
    unit: str
    default: str
    allowed: str
    required: bool
    doc: str


def _bound(value: float, dimension: str) -> str:
    if dimension == "angle":
        return f"{math.degrees(value):g} deg"
    si = SI_UNITS.get(dimension, "")
    if value == 0:
        return "0"
    if dimension in display.UNITS and dimension not in ("dimensionless", "angle"):
        return display.show_dimension(dimension, value) or si
    return f"{value:g}"


def _allowed(f: Field) -> str:
    if f.kind == "choice":
        return " | ".join(f.choices)
    if f.kind == "bool":
        return "true | false"
    if f.kind == "material":
        names = ", ".join(sorted(_material_names()))
        return f"bundled name ({names}) or a group of the material fields"
    if f.kind == "section":
        return " | ".join(f"{{shape: {shape}, ...}}" for shape in SECTION_FIELDS)
    dimension = f.dimension if f.kind == "quantity" else "dimensionless"
    parts = []
    if f.lower is not None:
        parts.append(f"{'>' if f.lower_open else '>='} {_bound(f.lower, dimension)}")
    if f.upper is not None:
        parts.append(f"{'<' if f.upper_open else '<='} {_bound(f.upper, dimension)}")
    text = ", ".join(parts)
    if f.variable:
        text = (text + "; " if text else "") + "or {min, max}: a design variable"
    return text


def _material_names() -> list[str]:
    from brushdesign.spec.loader import material_library

    return list(material_library())


def _default(f: Field) -> str:
    if f.default is None:
        return ""
    if isinstance(f.default, bool):
        return "true" if f.default else "false"
    return str(f.default)


def _unit(path: str, f: Field) -> str:
    if f.kind != "quantity":
        return ""
    return display.UNITS.get(f.dimension, (SI_UNITS.get(f.dimension, ""), 1.0))[0]


def field_rows() -> list[FieldRow]:
    """Every spec field (groups first, then their members), materials and sections last."""
    rows: list[FieldRow] = []

    def walk(table: dict[str, Field], prefix: str) -> None:
        for name, f in table.items():
            path = f"{prefix}{name}"
            rows.append(
                FieldRow(path, f.kind, _unit(path, f), _default(f), _allowed(f), f.required, f.doc)
            )
            if f.kind == "group":
                walk(f.children, path + ".")
            if f.kind == "material":
                walk(MATERIAL_FIELDS, path + ".")
            if f.kind == "section":
                for shape, fields in SECTION_FIELDS.items():
                    rows.append(
                        FieldRow(
                            f"{path}.shape",
                            "choice",
                            "",
                            "",
                            shape,
                            True,
                            f"cross-section shape '{shape}' with:",
                        )
                    )
                    walk(fields, path + ".")

    walk(SCHEMA, "")
    return rows


def fields_text(width: int = 100) -> str:
    """The field list as plain text, one field per block."""
    lines = []
    for row in field_rows():
        head = row.path + (" (required)" if row.required else "")
        facts = [f"kind {row.kind}"]
        if row.unit:
            facts.append(f"unit {row.unit}")
        if row.default:
            facts.append(f"default {row.default}")
        if row.allowed:
            facts.append(f"allowed {row.allowed}")
        lines.append(head)
        if row.doc:
            lines.append(f"    {row.doc}")
        lines.append("    " + "; ".join(facts))
    return "\n".join(lines) + "\n"


def _cell(text: str) -> str:
    return text.replace("|", "\\|").replace("\n", " ")


def markdown() -> str:
    """``docs/spec.md``: the spec reference as Markdown (generated; do not edit by hand)."""
    out = [
        "# The spec reference",
        "",
        "Generated from `brushdesign/spec/schema.py` by `brushdesign spec --markdown > "
        "docs/spec.md`; do not edit by hand.",
        "",
        "A spec is a YAML file. Quantities carry a unit (`12 mm`, `15000 rpm`, `60 g`) and "
        "are stored in SI; a bare number is accepted only for plain numbers. A field marked "
        "*or {min, max}* may be given as a range: it is then a design variable that "
        "`brushdesign optimize` chooses. Unknown fields are refused.",
        "",
        "| field | required | unit | default | allowed | meaning |",
        "|---|---|---|---|---|---|",
    ]
    for row in field_rows():
        out.append(
            f"| `{row.path}` | {'yes' if row.required else ''} | {_cell(row.unit)} | "
            f"{_cell(row.default)} | {_cell(row.allowed)} | {_cell(row.doc)} |"
        )
    out += [
        "",
        "Bundled specs (`brushdesign spec --example NAME` copies one into the current "
        "folder): " + ", ".join(f"`{name}`" for name in bundled_specs()) + ".",
        "",
    ]
    return "\n".join(out)


_QUANTITY_PATTERN = r"^\s*[-+]?(\d+\.?\d*|\.\d+)([eE][-+]?\d+)?\s*[A-Za-z_*/^()0-9. -]*$"


def _value_schema(f: Field) -> dict:
    doc: dict[str, object] = {"description": f.doc} if f.doc else {}
    if f.default is not None:
        doc["default"] = f.default
    if f.kind == "group":
        return {**doc, **_object(f.children)}
    if f.kind == "choice":
        return {**doc, "enum": list(f.choices)}
    if f.kind == "bool":
        return {**doc, "type": "boolean"}
    if f.kind == "string":
        return {**doc, "type": "string", "minLength": 1}
    if f.kind == "material":
        return {
            **doc,
            "anyOf": [
                {"type": "string", "enum": sorted(_material_names())},
                _object(MATERIAL_FIELDS),
            ],
        }
    if f.kind == "section":
        options = []
        for shape, fields in SECTION_FIELDS.items():
            shaped = _object(fields)
            shaped["properties"] = {"shape": {"const": shape}, **shaped["properties"]}
            shaped["required"] = ["shape", *shaped.get("required", [])]
            options.append(shaped)
        return {**doc, "oneOf": options}
    if f.kind == "quantity":
        one: dict[str, object] = {
            "type": "string",
            "pattern": _QUANTITY_PATTERN,
            "examples": [display.example_for(f)],
        }
    elif f.kind == "integer":
        one = {"type": "integer"}
        if f.lower is not None:
            one["minimum"] = f.lower
        if f.upper is not None:
            one["maximum"] = f.upper
    elif f.kind == "number":  # a plain number (a numeric string is also read)
        one = {"type": ["number", "string"]}
    else:  # a kind this module does not know yet: documented, checked by the loader only
        return doc
    if f.variable:
        ranged = {
            "type": "object",
            "properties": {"min": one, "max": one},
            "required": ["min", "max"],
            "additionalProperties": False,
        }
        return {**doc, "anyOf": [one, ranged]}
    return {**doc, **one}


def _object(table: dict[str, Field]) -> dict:
    schema: dict = {
        "type": "object",
        "additionalProperties": False,
        "properties": {name: _value_schema(f) for name, f in table.items()},
    }
    required = [name for name, f in table.items() if f.required]
    if required:
        schema["required"] = required
    return schema


def json_schema() -> dict:
    """A JSON Schema (draft 2020-12) of spec files, for editors and YAML language servers.

    It checks the structure (field names, kinds, choices, required fields, ranges
    of integers); units and ranges of quantities are checked by the loader.
    """
    return {
        "$schema": DIALECT,
        "$id": "https://brushdesign.invalid/spec.schema.json",
        "title": "brushdesign spec",
        **_object(SCHEMA),
    }


def bundled_specs() -> list[str]:
    """Names of the specs installed with the package (without ``.yaml``)."""
    folder = resources.files("brushdesign").joinpath("specs")
    if not folder.is_dir():
        return []
    return sorted(p.name[:-5] for p in folder.iterdir() if p.name.endswith(".yaml"))


def bundled_spec_text(name: str) -> str:
    """The text of a bundled spec; KeyError when there is none of that name."""
    if name not in bundled_specs():
        raise KeyError(name)
    folder = resources.files("brushdesign").joinpath("specs")
    return folder.joinpath(f"{name}.yaml").read_text("utf-8")


def defaults_filled(spec: object) -> list[tuple[str, str]]:
    """The fields a spec left out whose value was filled in, as ``(path, value shown)``.

    Compares the spec's own YAML text with the schema, so a field added to the
    schema is covered.  Groups left out entirely (``robot.body``) are listed by
    their members.
    """
    import yaml

    try:
        raw = yaml.safe_load(getattr(spec, "text", "") or "") or {}
    except yaml.YAMLError:
        return []
    out: list[tuple[str, str]] = []

    def walk(table: dict[str, Field], given: object, prefix: str) -> None:
        given = given if isinstance(given, dict) else {}
        for name, f in table.items():
            path = f"{prefix}{name}"
            if f.kind == "group":
                walk(f.children, given.get(name), path + ".")
                continue
            if name in given or f.kind in ("material", "section"):
                continue
            try:
                value = spec.get(path)  # type: ignore[attr-defined]
            except (AttributeError, TypeError):
                continue
            if not isinstance(value, (bool, int, float, str)):  # ranges, groups, lists
                continue
            if isinstance(value, bool):
                shown = "true" if value else "false"
            elif isinstance(value, (int, float)) and f.kind == "quantity":
                shown = display.show_dimension(f.dimension, float(value))
            else:
                shown = str(value)
            out.append((path, shown))

    walk(SCHEMA, raw, "")
    return out
