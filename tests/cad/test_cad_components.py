"""The components catalogue, the spec's ``components`` group and the defaults."""

from __future__ import annotations

import json
import re

import pytest
import yaml

from brushdesign.cli import main
from brushdesign.components import SECTIONS, catalogue, components_mass, resolve
from brushdesign.errors import SpecError
from brushdesign.spec import load_spec, parse_spec

HEAD_FIXED = [
    "--set",
    "motor.speed=9000rpm",
    "--set",
    "brush.inclination=40deg",
    "--set",
    "brush.length=10mm",
    "--set",
    "brush.section.diameter=0.2mm",
    "--set",
    "brush.bristles=600",
]


def test_every_catalogue_number_has_a_source():
    """Reference: the catalogue file itself: each entry names its datasheet, and its mass
    appears in that source line unless the entry marks it as estimated."""
    from importlib import resources

    raw = yaml.safe_load(
        resources.files("brushdesign").joinpath("components.yaml").read_text("utf-8")
    )
    for section in SECTIONS.values():
        assert raw[section], section
        for name, entry in raw[section].items():
            source = entry["source"]
            assert len(source) > 20, name
            mass = str(entry["mass"]).split()[0]
            if "mass" in str(entry.get("estimated", "")):
                continue  # not published: the entry says how it is estimated
            assert re.search(rf"\b{re.escape(mass)} ?g\b", source), (name, mass, source)
    parts = catalogue()
    shapes = {m.shape for m in parts["motors"].values()}
    assert shapes == {"coin", "cylinder"}
    coin = [m.size[1] for m in parts["motors"].values() if m.shape == "coin"]
    cyl = [m.size[1] for m in parts["motors"].values() if m.shape == "cylinder"]
    assert min(coin) <= 0.008 and max(coin) >= 0.010 and min(cyl) <= 0.004
    assert "cr2032" in parts["batteries"]
    assert any("Wi-Fi" in str(b.get("radio")) for b in parts["boards"].values())


def test_spec_names_components_or_gives_them_inline(specs_dir):
    """Reference: the catalogue entries by name, and the inline figures as written."""
    text = (specs_dir / "toothbrush-head.yaml").read_text()
    named = parse_spec(text + "components:\n  motor: coin-10x2.7\n  battery: cr1220\n")
    assert named.components.motor == catalogue()["motors"]["coin-10x2.7"]
    inline = parse_spec(
        text + "components:\n  battery: {mass: 2 g, diameter: 12 mm, length: 2 mm, shape: coin}\n"
    )
    assert inline.components.battery.mass == pytest.approx(0.002)
    assert inline.components.battery.size == pytest.approx((0.002, 0.012, 0.012))
    with pytest.raises(SpecError, match="unknown motor 'coin-10x3'.*did you mean"):
        parse_spec(text + "components:\n  motor: coin-10x3\n")
    with pytest.raises(SpecError, match="components.board.mass"):
        parse_spec(text + "components:\n  board: {size: [20 mm, 10 mm, 3 mm]}\n")


def test_defaults_fit_the_size_and_layout(specs_dir):
    """Reference: the catalogue sizes against the body: a single-brush robot gets a coin
    cell that fits beside its motor and no board; a differential robot a LiPo cell and a
    Wi-Fi board that fit its bay; the holonomic robot three servos."""
    head = resolve(load_spec(specs_dir / "toothbrush-head.yaml"))
    assert head.battery.shape == "coin" and head.board is None and head.servo is None
    drive = resolve(load_spec(specs_dir / "toothbrush-diffdrive.yaml"))
    assert drive.battery.shape == "box" and drive.board is not None
    paper = load_spec(specs_dir / "paper-fully-actuated.yaml")
    assert resolve(paper).servo is not None
    assert components_mass(paper) >= 3 * resolve(paper).servo.mass


def test_components_command_lists_the_catalogue(capsys):
    """Reference: the catalogue file: every entry of every kind is listed with its source."""
    assert main(["components", "--json"]) == 0
    listed = json.loads(capsys.readouterr().out)
    for section, entries in catalogue().items():
        assert [e["name"] for e in listed[section]] == list(entries)
        assert all(e["source"] for e in listed[section])
    assert main(["components", "servo"]) == 0
    assert "sg90" in capsys.readouterr().out


def test_defaults_are_listed_in_the_output(tmp_path, specs_dir, capsys):
    """Reference: the defaults chosen for the spec (resolve) named in parts.json and on
    stdout, marked as defaults."""
    out = tmp_path / "parts"
    code = main(
        ["cad", str(specs_dir / "toothbrush-head.yaml"), "-o", str(out), "--no-slice", *HEAD_FIXED]
    )
    assert code == 0
    text = capsys.readouterr().out
    chosen = json.loads((out / "parts.json").read_text())["assembly"]["chosen_components"]
    assert chosen["motor"]["given"] is False
    assert chosen["motor"]["name"] in text and "(default)" in text
