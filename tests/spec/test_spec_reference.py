"""The spec reference built from the schema: JSON Schema, docs/spec.md, field list.

Reference: the ``jsonschema`` package (an independent validator) on the bundled specs and
on a spec with an unknown key; the loader itself for what the schema documents.
"""

from __future__ import annotations

import copy
from pathlib import Path

import jsonschema
import pytest
import yaml

from brushdesign.spec import load_spec, parse_spec, reference
from brushdesign.spec.schema import SCHEMA

ROOT = Path(__file__).resolve().parents[2]
BUNDLED = sorted((ROOT / "specs").glob("*.yaml"))


@pytest.fixture(scope="module")
def validator() -> jsonschema.Draft202012Validator:
    schema = reference.json_schema()
    jsonschema.Draft202012Validator.check_schema(schema)
    return jsonschema.Draft202012Validator(schema)


@pytest.mark.parametrize("path", BUNDLED, ids=lambda p: p.name)
def test_schema_accepts_every_bundled_spec(validator, path):
    errors = [e.message for e in validator.iter_errors(yaml.safe_load(path.read_text()))]
    assert errors == []


def test_schema_rejects_an_unknown_key_and_a_wrong_choice(validator):
    assert BUNDLED, "no bundled specs found"
    good = yaml.safe_load(BUNDLED[0].read_text())
    unknown = copy.deepcopy(good)
    unknown["brush"]["lenght"] = "10 mm"
    assert not validator.is_valid(unknown)
    top = copy.deepcopy(good)
    top["colour"] = "red"
    assert not validator.is_valid(top)
    wrong = copy.deepcopy(good)
    wrong["robot"]["layout"] = "tripod"
    assert not validator.is_valid(wrong)
    missing = copy.deepcopy(good)
    del missing["motor"]
    assert not validator.is_valid(missing)


def test_docs_spec_md_is_current():
    written = (ROOT / "docs" / "spec.md").read_text("utf-8")
    assert written == reference.markdown(), (
        "docs/spec.md is out of date: regenerate it with "
        "'brushdesign spec --markdown > docs/spec.md'"
    )


def test_every_schema_field_is_listed_with_its_meaning():
    rows = {row.path: row for row in reference.field_rows()}

    def walk(table, prefix):
        for name, field in table.items():
            path = prefix + name
            assert path in rows, path
            assert rows[path].doc, f"{path} has no doc= in spec/schema.py"
            if field.kind == "group":
                walk(field.children, path + ".")

    walk(SCHEMA, "")
    assert rows["robot.mass"].unit == "g" and rows["brush.length"].unit == "mm"
    assert rows["cad.nozzle"].default == "0.4 mm"
    text = reference.fields_text()
    assert "robot.body.length" in text and "motor.shape" in text and "stewart" in text


def test_the_schema_defaults_are_what_the_loader_fills_in():
    """Reference: the loader (a spec without the defaulted fields gets these values)."""
    spec = load_spec(BUNDLED[0])
    filled = dict(reference.defaults_filled(spec))
    raw = yaml.safe_load(BUNDLED[0].read_text())
    for path, shown in filled.items():
        node = raw
        for part in path.split(".")[:-1]:
            node = node.get(part) or {}
        assert path.split(".")[-1] not in node, path  # only fields the spec left out
        assert shown
    minimal = parse_spec(
        yaml.safe_dump(
            {
                "name": "minimal",
                "robot": {"layout": "single", "mass": "40 g"},
                "motor": {"unbalance": "1e-7 kg*m", "speed": "10000 rpm"},
                "brush": {
                    "material": "nylon-6",
                    "section": {"shape": "circle", "diameter": "0.2 mm"},
                    "bristles": 40,
                    "length": "8 mm",
                    "inclination": "45 deg",
                },
                "target": {"velocity": "2 cm/s"},
            }
        ),
        source="minimal.yaml",
    )
    filled = dict(reference.defaults_filled(minimal))
    assert filled["cad.nozzle"] == "0.4 mm"
    assert filled["limits.max_bend_angle"] == "8 deg"
    assert "robot.body.length" in filled  # derived, not silent


@pytest.mark.parametrize("name", reference.bundled_specs())
def test_bundled_specs_are_installed_with_the_package(name):
    assert reference.bundled_spec_text(name) == (ROOT / "specs" / f"{name}.yaml").read_text()
