"""design.json: round trip through the spec loader, and refusals of bad files."""

from __future__ import annotations

import json

import pytest

from brushdesign.errors import DesignFileError
from brushdesign.io import OutputDir
from brushdesign.optimize import load_design_file, optimize_spec, write_design_file
from brushdesign.physics.evaluate import evaluate
from brushdesign.spec import Design, parse_spec


@pytest.fixture(scope="module")
def design_path(tmp_path_factory, diffdrive_spec):
    folder = tmp_path_factory.mktemp("design")
    result = optimize_spec(diffdrive_spec)
    return write_design_file(result, OutputDir(folder))


def _edited(tmp_path, design_path, edit):
    data = json.loads(design_path.read_text())
    edit(data)
    path = tmp_path / "design.json"
    path.write_text(json.dumps(data))
    return path


def test_round_trip_reproduces_predictions(design_path):
    """Reference: the stored predictions against a fresh evaluate() of the re-loaded spec."""
    data = json.loads(design_path.read_text())
    spec = load_design_file(design_path)
    assert evaluate(Design.from_spec(spec)).to_json() == data["predicted"]
    assert data["format"] == 1 and data["status"] == "optimal"
    assert spec.is_fixed
    original = parse_spec(data["spec"]["text"])
    assert set(data["values"]) == set(original.free_variables())


def test_overrides_win_over_stored_values(design_path):
    """Reference: --set semantics of the spec loader (a value written with units)."""
    spec = load_design_file(design_path, overrides={"brush.length": "7 mm"})
    assert spec.brush.length == pytest.approx(0.007)


@pytest.mark.parametrize(
    ("edit", "field"),
    [
        (lambda d: d.update(format=2), "format"),
        (lambda d: d.update(version="99.0.0"), "version"),
        (lambda d: d["predicted"].update(velocity_m_s=0.05), "predicted.velocity_m_s"),
        (lambda d: d["values"].update({"brush.length": 1.0}), "values.brush.length"),
        (lambda d: d["values"].update({"robot.mass": 1.0}), "values.robot.mass"),
        (lambda d: d["spec"].update(text=d["spec"]["text"] + "\n# edited\n"), "spec.sha256"),
        (lambda d: d.update(tool="other"), "tool"),
    ],
)
def test_bad_design_files_name_the_field(tmp_path, design_path, edit, field):
    """Reference: the design.json (format 1) contract in CONTRIBUTING.md."""
    path = _edited(tmp_path, design_path, edit)
    with pytest.raises(DesignFileError) as info:
        load_design_file(path)
    assert info.value.path == field


def test_not_json_is_a_design_file_error(tmp_path):
    """Reference: JSON syntax (the decoder's own error position)."""
    path = tmp_path / "design.json"
    path.write_text("{not json")
    with pytest.raises(DesignFileError, match="not valid JSON"):
        load_design_file(path)
