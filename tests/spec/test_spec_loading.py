"""Loading and validating specs: the bundled ones, SI values, overrides and errors."""

from __future__ import annotations

import math

import pytest

from brushdesign.errors import SpecError
from brushdesign.physics.brush import brush_set
from brushdesign.spec import Design, Range, load_spec, material_library, parse_spec

BUNDLED = ["paper-fully-actuated.yaml", "toothbrush-diffdrive.yaml", "toothbrush-head.yaml"]


@pytest.mark.parametrize("name", BUNDLED)
def test_bundled_specs_load(specs_dir, name):
    """Reference: the YAML text of each bundled spec; every variable is a Range inside
    the admissible bounds."""
    spec = load_spec(specs_dir / name)
    assert spec.name == name.removesuffix(".yaml")
    assert spec.free_variables(), "a bundled spec leaves something to design"
    for path, interval in spec.free_variables().items():
        assert isinstance(interval, Range) and interval.min <= interval.max, path
    assert 0 < spec.robot.mass < 1.0


def test_paper_spec_has_the_published_parameters(paper_spec):
    """Reference: the paper, Sec. "Design and control": ``l = 0.01 m``,
    ``m r = 1e-4 kg m``, ``E = 2.1e11 N/m^2``, ``I = (1/4) pi (1.2 mm)^4``."""
    spec = paper_spec.with_values({"motor.speed": 1000.0, "brush.inclination": 0.5})
    design = Design.from_spec(spec)
    assert design.brush_length == pytest.approx(0.01, rel=1e-15)
    assert spec.motor.unbalance == pytest.approx(1e-4, rel=1e-15)
    assert spec.brush.material.youngs_modulus == pytest.approx(2.1e11, rel=1e-15)
    published = 2.1e11 * 0.25 * math.pi * (1.2e-3) ** 4
    assert brush_set(design).bending_stiffness == pytest.approx(published, rel=1e-12)


def test_materials_library_is_complete_and_valid(specs_dir):
    """Reference: the bundled materials list (steel, spring steel, nylon 6 and 6/6, PBT, PLA,
    PETG); each entry validates through a spec."""
    library = material_library()
    for name in ["steel", "spring-steel", "nylon-6", "nylon-6-6", "pbt", "pla", "petg"]:
        assert name in library
    text = (specs_dir / "toothbrush-diffdrive.yaml").read_text()
    for name in library:
        spec = parse_spec(text.replace("material: nylon-6", f"material: {name}"))
        material = spec.brush.material
        assert 1e8 < material.youngs_modulus < 1e12 and 500 < material.density < 2e4
        assert 0 < material.damping_ratio < 0.2 and material.yield_strength > 1e6


def test_overrides_fix_variables_in_si(specs_dir):
    """Reference: unit factors by hand (12 mm = 0.012 m, 30 deg = pi / 6)."""
    spec = load_spec(
        specs_dir / "toothbrush-diffdrive.yaml",
        overrides={
            "brush.length": "12mm",
            "brush.inclination": "30 deg",
            "motor.speed": "6000 rpm",
            "brush.bristles": 80,
        },
    )
    design = Design.from_spec(spec)
    assert design.brush_length == pytest.approx(0.012)
    assert design.inclination == pytest.approx(math.pi / 6)
    assert design.motor_speed == pytest.approx(200 * math.pi)
    assert design.bristle_count == 80 and design.track_width == pytest.approx(0.040)


def test_override_errors_name_the_override_not_the_file_line(specs_dir):
    """Reference: the value came from --set, so the YAML line of the field is not named."""
    with pytest.raises(SpecError) as info:
        load_spec(specs_dir / "toothbrush-diffdrive.yaml", overrides={"brush.length": 12})
    assert info.value.path == "brush.length" and info.value.line is None
    assert "(--set)" in str(info.value) and "has no unit" in str(info.value)


def test_range_left_names_path_and_line(specs_dir):
    """Reference: the line of ``length:`` in the bundled YAML text."""
    path = specs_dir / "toothbrush-diffdrive.yaml"
    text = path.read_text().splitlines()
    line = next(i for i, row in enumerate(text, 1) if row.startswith("  length: {min"))
    spec = load_spec(path, overrides={"motor.speed": "5000 rpm", "brush.inclination": "45 deg"})
    with pytest.raises(SpecError) as info:
        Design.from_spec(spec)
    assert info.value.path == "brush.length" and info.value.line == line


@pytest.mark.parametrize(
    ("replace", "by", "path", "words"),
    [
        ("mass: 40 g", "mass: 40 g\n  mass: 70 g", "robot.mass", "given twice"),
        ("name: toothbrush-diffdrive", "name: ''", "name", "empty"),
        ("layout: differential", "layout: diferential", "robot.layout", "did you mean"),
        ("  track_width: 40 mm\n", "", "robot.track_width", "layout .differential."),
        ("mass: 40 g", "mass: {min: 30 g, max: 70 g}", "robot.mass", "cannot be a range"),
        ("bristles: 100", "bristles: 0", "brush.bristles", "out of range"),
        ("shape: circle", "shape: hexagon", "brush.section.shape", "not one of"),
        ("resonance: true", "resonance: 3", "target.resonance", "true or false"),
        (
            "max_bend_angle: 8 deg",
            "max_bend_angle: 60 deg",
            "limits.max_bend_angle",
            "out of range",
        ),
    ],
)
def test_validation_errors_carry_the_field_path(specs_dir, replace, by, path, words):
    """Reference: the documented spec schema (field names, ranges, layouts)."""
    text = (specs_dir / "toothbrush-diffdrive.yaml").read_text()
    assert replace in text
    with pytest.raises(SpecError, match=words) as info:
        parse_spec(text.replace(replace, by, 1), source="x.yaml")
    assert info.value.path == path and info.value.file == "x.yaml"


def test_deep_nesting_is_refused_without_recursion_error():
    """Reference: a 5000-level flow list would exhaust Python's recursion limit."""
    with pytest.raises(SpecError, match="nested deeper"):
        parse_spec("name: " + "[" * 5000 + "]" * 5000, source="deep.yaml")


def test_resonance_target_needs_the_resonant_model(tmp_path, specs_dir):
    """Reference: the quasi-static model has no brush dynamics, so a resonance target with it
    would promise a speed the model cannot predict; the loader refuses the pair."""
    text = (
        (specs_dir / "toothbrush-head.yaml")
        .read_text()
        .replace("model: resonant", "model: quasi-static")
    )
    with pytest.raises(SpecError, match="model: resonant") as info:
        parse_spec(text, source="head.yaml")
    assert info.value.path == "model"
