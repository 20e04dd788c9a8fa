"""``brushdesign analyze`` through ``main(argv)``: the bad-input catalogue and --json."""

from __future__ import annotations

import json
import math

import pytest

from brushdesign.cli import main
from brushdesign.physics.regime1 import GRAVITY

FIXED = [
    "--set",
    "motor.speed=2100rpm",
    "--set",
    "brush.inclination=75deg",
    "--set",
    "brush.length=6.8mm",
]


def _line_of(text: str, needle: str) -> int:
    """1-based line of the first line containing ``needle``."""
    return next(i for i, row in enumerate(text.splitlines(), 1) if needle in row)


def _run(capsys, argv):
    status = main(argv)
    out, err = capsys.readouterr()
    return status, out, err


def _assert_one_line_error(status, err, *words):
    assert status == 2
    lines = err.strip().splitlines()
    assert len(lines) == 1, err
    assert "Traceback" not in err
    for word in words:
        assert word in lines[0], (word, lines[0])
    return lines[0]


# (name, text replaced, replacement, field path, words in the message, line marker or None)
CATALOGUE = [
    ("unknown-key", "  mass: 40 g", "  mas: 40 g", "robot.mas", "did you mean 'mass'", "mas:"),
    ("wrong-dimension", "mass: 40 g", "mass: 40 mm", "robot.mass", "expected mass", "mass:"),
    ("negative-mass", "mass: 40 g", "mass: -40 g", "robot.mass", "out of range", "mass:"),
    ("bare-number", "mass: 40 g", "mass: 40", "robot.mass", "has no unit", "mass:"),
    (
        "inclination-0",
        "inclination: {min: 15 deg, max: 75 deg}",
        "inclination: 0 deg",
        "brush.inclination",
        "out of range",
        "inclination:",
    ),
    (
        "inclination-90",
        "inclination: {min: 15 deg, max: 75 deg}",
        "inclination: 90 deg",
        "brush.inclination",
        "out of range",
        "inclination:",
    ),
    (
        "min-above-max",
        "length: {min: 4 mm, max: 25 mm}",
        "length: {min: 25 mm, max: 4 mm}",
        "brush.length",
        "greater than max",
        "length: {min",
    ),
    (
        "missing-field",
        "  layout: differential\n",
        "",
        "robot",
        "missing field 'robot.layout'",
        "robot:",
    ),
    (
        "ambiguous-hz",
        "speed: {min: 600 rpm, max: 6000 rpm}",
        "speed: 200 Hz",
        "motor.speed",
        "ambiguous",
        "speed:",
    ),
    (
        "duplicate-key",
        "  mass: 40 g",
        "  mass: 40 g\n  mass: 70 g",
        "robot.mass",
        "twice",
        "mass: 70 g",
    ),
    (
        "unknown-material",
        "material: nylon-6",
        "material: nylon6",
        "brush.material",
        "did you mean 'nylon-6'",
        "material:",
    ),
]


@pytest.mark.parametrize(
    ("name", "old", "new", "path", "words", "marker"),
    CATALOGUE,
    ids=[case[0] for case in CATALOGUE],
)
def test_bad_field_catalogue(capsys, tmp_path, specs_dir, name, old, new, path, words, marker):
    """Reference: the documented bad-input list; file, line, field path, what is wrong."""
    text = (specs_dir / "toothbrush-diffdrive.yaml").read_text()
    assert old in text
    bad = text.replace(old, new, 1)
    spec = tmp_path / f"{name}.yaml"
    spec.write_text(bad)
    argv = ["analyze", str(spec), "--json"]
    for item in FIXED[1::2]:  # fix the other variables; the one under test stays as written
        if not path.startswith(item.partition("=")[0]):
            argv += ["--set", item]
    status, out, err = _run(capsys, argv)
    line = _line_of(bad, marker)
    _assert_one_line_error(status, err, f"{spec}:{line}:", f" {path}:", words)
    assert out == ""


@pytest.mark.parametrize(
    ("name", "content", "words", "line"),
    [
        ("malformed", b"name: x\nrobot: [1, 2\n", "malformed YAML", 3),
        (
            "python-tag",
            b"name: !!python/object/apply:os.system ['echo hi']\n",
            "tags that build objects",
            1,
        ),
        ("alias", b"name: &a x\nrobot: *a\n", "anchors and aliases", 1),
        ("empty", b"", "empty", None),
        ("comments-only", b"# nothing here\n", "empty", None),
        ("binary", b"name: x\x00\x01\x02\n", "binary", None),
        ("invalid-utf8", b"name: caf\xe9\n", "UTF-8", None),
        ("control-char", b"name: x\nrobot: \x07\n", "control character", 2),
        ("not-a-mapping", b"- a\n- b\n", "mapping", 1),
        ("deep", b"name: " + b"[" * 3000 + b"]" * 3000 + b"\n", "nested deeper", 1),
    ],
)
def test_bad_file_catalogue(capsys, tmp_path, name, content, words, line):
    """Reference: the documented bad-file list (and YAML's own hazards); never a traceback."""
    spec = tmp_path / f"{name}.yaml"
    spec.write_bytes(content)
    status, _, err = _run(capsys, ["analyze", str(spec)])
    where = f"{spec}:{line}:" if line else f"{spec}:"
    message = _assert_one_line_error(status, err, where, words)
    if line is None:
        assert not message.startswith(f"error: {spec}:1")


def test_directory_and_missing_path(capsys, tmp_path):
    """Reference: a folder and a path that does not exist are not spec files."""
    status, _, err = _run(capsys, ["analyze", str(tmp_path)])
    _assert_one_line_error(status, err, str(tmp_path), "directory")
    missing = tmp_path / "nope.yaml"
    status, _, err = _run(capsys, ["analyze", str(missing)])
    _assert_one_line_error(status, err, str(missing), "no such file")


@pytest.mark.parametrize(
    ("sets", "words"),
    [
        (["brush.length=12"], ["(--set)", "brush.length:", "has no unit"]),
        (["brush.length=12kg"], ["(--set)", "brush.length:", "expected length"]),
        (["brush.lenght=12mm"], ["(--set)", "brush.lenght:", "did you mean 'length'"]),
        (["brush.inclination=90deg"], ["(--set)", "brush.inclination:", "out of range"]),
        (["brush.material.density=3 g/cm^3"], ["(--set)", "brush.material:", "below a value"]),
        (["brush.length"], ["--set expects KEY=VALUE"]),
    ],
)
def test_bad_set_values(capsys, specs_dir, sets, words):
    """Reference: the CLI contract -- a bad --set value is bad input, reported on one line."""
    argv = ["analyze", str(specs_dir / "toothbrush-diffdrive.yaml"), *FIXED]
    for item in sets:
        argv += ["--set", item]
    status, _, err = _run(capsys, argv)
    message = _assert_one_line_error(status, err, *words)
    if "(--set)" in message:
        assert "toothbrush-diffdrive.yaml (--set): " in message  # no YAML line for it


def test_range_left_is_named(capsys, specs_dir):
    """Reference: the CLI contract -- analyze needs every variable fixed; the one left is named
    with its line in the spec."""
    spec = specs_dir / "toothbrush-diffdrive.yaml"
    line = _line_of(spec.read_text(), "  length: {min")
    status, _, err = _run(
        capsys,
        ["analyze", str(spec), "--set", "motor.speed=9000rpm", "--set", "brush.inclination=30deg"],
    )
    _assert_one_line_error(
        status, err, f"{spec}:{line}:", "brush.length:", "is a range", "--set brush.length="
    )


def test_usage_errors_are_one_line(capsys):
    """Reference: argparse errors go through main without SystemExit or usage dump."""
    for argv in (["analyze"], ["frobnicate"], ["analyze", "x.yaml", "--bogus"]):
        status, _, err = _run(capsys, argv)
        _assert_one_line_error(status, err, "brushdesign")


def _analyze_json(capsys, spec, *sets):
    argv = ["analyze", str(spec), "--json"]
    for item in sets:
        argv += ["--set", item]
    status, out, err = _run(capsys, argv)
    assert status == 0, err
    return json.loads(out)


REQUIRED = [
    "velocity_m_s",
    "natural_frequency_rad_s",
    "liftoff_ratio",
    "stress_safety_factor",
    "regime",
]


def test_json_fields_and_consistency(capsys, specs_dir):
    """Reference: the --json contract, and hand formulas for the differential robot
    (M = 40 g on two sets, m r = 1e-6 kg m, 100 nylon-6 bristles of 0.3 mm, l = 6.8 mm,
    75 deg, 2100 rpm): ``m r w^2 / (M_s g)``, ``sqrt(6 E I / (M_b l^3))``,
    ``sqrt(K / (M_s + 17/35 M_b))``, ``F l^2 cos a / (3 E I)``, the sag under ``M_s g`` and
    the step at the loaded inclination."""
    data = _analyze_json(capsys, specs_dir / "toothbrush-diffdrive.yaml", *FIXED[1::2])
    for key in (
        *REQUIRED,
        "modes",
        "frequency_ratio",
        "above_first_mode",
        "within_model",
        "outside_model_reason",
        "slips",
    ):
        assert key in data
    regime1 = data["regime1"]
    for key in (
        "velocity_quasi_static_m_s",
        "velocity_resonant_m_s",
        "bend_angle_rad",
        "bend_angle_dynamic_rad",
        "sag_angle_rad",
    ):
        assert key in regime1
    for key in ("peak_angle_rad", "steps_per_second", "velocity_m_s"):
        assert key in data["regime2"]
    assert {"sag", "slip", "contact"} <= set(data["margins"])
    assert data["model"] == "resonant" and data["within_model"] and data["slips"]
    assert data["outside_model_reason"] is None
    assert data["velocity_m_s"] == regime1["velocity_resonant_m_s"]
    assert data["regime"] in ("I", "II", "transition")
    omega = 2100 * 2 * math.pi / 60
    alpha, length = math.radians(75), 0.0068
    EI = 100 * 2.5e9 * math.pi * 0.3e-3**4 / 64
    brush_mass = 100 * 1140 * math.pi * 0.15e-3**2 * length
    share = 0.020
    assert data["liftoff_ratio"] == pytest.approx(1e-6 * omega**2 / (share * GRAVITY))
    assert data["modes"]["brush_rad_s"] == pytest.approx(
        math.sqrt(6 * EI / (brush_mass * length**3))
    )
    body = math.sqrt(3 * EI / length**3 / (share + 17 / 35 * brush_mass))
    assert data["natural_frequency_rad_s"] == pytest.approx(body, rel=1e-3)
    assert data["modes"]["body_rad_s"] == data["natural_frequency_rad_s"]
    assert data["frequency_ratio"] == pytest.approx(omega / data["natural_frequency_rad_s"])
    theta = 1e-6 * omega**2 * length**2 * math.cos(alpha) / (3 * EI)
    sag = share * GRAVITY * length**2 * math.cos(alpha) / (3 * EI)
    assert regime1["bend_angle_rad"] == pytest.approx(theta)
    assert regime1["sag_angle_rad"] == pytest.approx(sag)
    assert data["margins"]["sag"] == pytest.approx(math.radians(8) / sag)
    loaded = alpha - sag
    assert regime1["velocity_quasi_static_m_s"] == pytest.approx(
        omega / (2 * math.pi) * length * (math.cos(loaded - theta) - math.cos(loaded))
    )
    assert data["stress_safety_factor"] == pytest.approx(
        70e6 / (3 * 2.5e9 * 1.5e-4 * (max(theta, regime1["bend_angle_dynamic_rad"]) + sag) / length)
    )


def test_json_model_switch(capsys, specs_dir):
    """Reference: the quasi-static model's validity ``w <= w_b / 3``: switched to it, the
    design at its first mode is outside the model, with no speed and the reason."""
    spec = specs_dir / "toothbrush-diffdrive.yaml"
    data = _analyze_json(capsys, spec, *FIXED[1::2], "model=quasi-static", "target.resonance=false")
    assert data["model"] == "quasi-static"
    assert data["velocity_m_s"] is None and data["within_model"] is False
    assert "quasi_static_ratio" in data["outside_model_reason"]
    assert data["margins"]["quasi_static"] < 1
    assert data["regime1"]["velocity_quasi_static_m_s"] != data["regime1"]["velocity_resonant_m_s"]
    status, out, _ = _run(
        capsys,
        [
            "analyze",
            str(spec),
            *FIXED,
            "--set",
            "model=quasi-static",
            "--set",
            "target.resonance=false",
        ],
    )
    assert status == 0 and "outside the model:" in out


def test_json_regime2_only_with_its_geometry(capsys, tmp_path, specs_dir):
    """Reference: the CLI contract -- regime2 is present when the spec has its geometry."""
    text = (specs_dir / "toothbrush-diffdrive.yaml").read_text()
    for field in ("pivot_height: 12 mm", "motor_arm: 15 mm", "gravity_arm: 15 mm"):
        assert field in text
        text = text.replace(f"  {field}\n", "")
    spec = tmp_path / "no-pivot.yaml"
    spec.write_text(text)
    data = _analyze_json(capsys, spec, *FIXED[1::2])
    assert "regime2" not in data
    assert data["regime_detail"]["step_ratio"] is None


@pytest.mark.parametrize(
    ("name", "sets"),
    [
        ("paper-fully-actuated.yaml", ["motor.speed=8000rpm", "brush.inclination=75deg"]),
        ("toothbrush-diffdrive.yaml", FIXED[1::2]),
        (
            "toothbrush-head.yaml",
            [
                "motor.speed=2950rpm",
                "brush.inclination=74deg",
                "brush.length=6.2mm",
                "brush.section.diameter=0.17mm",
                "brush.bristles=750",
            ],
        ),
    ],
)
def test_bundled_specs_give_sane_numbers(capsys, specs_dir, name, sets):
    """Reference: physical plausibility -- speeds of mm/s to dm/s (or no speed with a
    reason: the paper's robot hops), first modes above the motor band's order, finite
    margins; and the table prints."""
    data = _analyze_json(capsys, specs_dir / name, *sets)
    if data["velocity_m_s"] is None:
        assert data["outside_model_reason"] and data["regime2"]["velocity_m_s"] > 0
    else:
        assert 1e-4 < data["velocity_m_s"] < 0.5
    assert data["natural_frequency_rad_s"] > 100
    assert data["liftoff_ratio"] > 0 and data["stress_safety_factor"] > 0
    assert all(math.isfinite(v) and v > 0 for v in data["margins"].values())
    if "regime2" in data and data["liftoff_ratio"] < 0.9:
        assert data["regime2"]["velocity_m_s"] == 0.0
    argv = ["analyze", str(specs_dir / name)]
    for item in sets:
        argv += ["--set", item]
    status, out, _ = _run(capsys, argv)
    assert status == 0 and "velocity" in out and "regime" in out
