"""The bundled unit definitions against pint's full default registry."""

from __future__ import annotations

import re
from pathlib import Path

import pint
import pytest

from brushdesign.spec import units
from brushdesign.spec.units import DEFINITIONS, SI_UNITS, UnitParseError, parse_quantity

#: Compound units of every spec dimension, as specs and options write them.
COMPOUND = {
    "length": ["mm", "um", "cm", "in", "ft", "thou", "km"],
    "mass": ["g", "mg", "kg", "lb", "oz", "grain"],
    "time": ["s", "ms", "us", "min", "h"],
    "angle": ["deg", "rad", "arcmin", "turn", "revolution"],
    "angular_velocity": ["rpm", "rps", "rad/s", "deg/s", "revolution/min", "krpm"],
    "velocity": ["m/s", "cm/s", "mm/s", "mm/min", "ft/s"],
    "pressure": ["Pa", "MPa", "GPa", "N/m^2", "N/mm^2", "psi", "bar", "kgf/cm^2"],
    "density": ["kg/m^3", "g/cm^3", "g/cc", "kg/L", "lb/in^3"],
    "inertia": ["kg*m^2", "g*mm^2", "g*cm^2"],
    "unbalance": ["kg*m", "g*mm", "g*cm", "mg*mm"],
    "dimensionless": ["percent", "ppm"],
}


@pytest.fixture(scope="module")
def full() -> pint.UnitRegistry:
    return pint.UnitRegistry(autoconvert_offset_to_baseunit=False)


def _definition_lines(text: str, indented: bool = True) -> list[str]:
    """Definition lines, comments and runs of blanks dropped (``indented``: also those
    inside ``@`` blocks, where pint's groups define units)."""
    lines = []
    for raw in text.splitlines():
        line = re.sub(r"\s+", " ", raw.split("#")[0]).strip()
        if line and not line.startswith("@") and (indented or not raw.startswith(" ")):
            lines.append(line)
    return lines


def test_every_definition_is_pints_own():
    """Reference: pint's default definition files; each line of the bundled file is one
    of theirs, word for word (so no factor is retyped)."""
    folder = Path(pint.__file__).parent
    theirs = set(
        _definition_lines((folder / "default_en.txt").read_text(encoding="utf-8"))
        + _definition_lines((folder / "constants_en.txt").read_text(encoding="utf-8"))
    )
    ours = _definition_lines(DEFINITIONS.read_text(encoding="utf-8"), indented=False)
    assert len(ours) > 60
    assert [line for line in ours if line not in theirs] == []


def test_every_unit_reads_as_in_the_full_registry(full):
    """Reference: pint's full default registry; every unit the bundled file defines has
    the same base units and bit for bit the same factor."""
    ours = units.registry()
    names = [name for name in ours._units if not name.startswith("[")]
    assert len(names) > 100
    for name in names:
        a = ours.Quantity(1.0, name).to_base_units()
        b = full.Quantity(1.0, name).to_base_units()
        assert (a.magnitude, str(a.units)) == (b.magnitude, str(b.units)), name


@pytest.mark.parametrize(("dimension", "unit"), [(d, u) for d, us in COMPOUND.items() for u in us])
def test_spec_quantities_read_as_in_the_full_registry(full, dimension, unit):
    """Reference: pint's full default registry converting the same quantity to the SI
    unit of the dimension; the values are equal to the last bit."""
    value = 12.345
    si = SI_UNITS[dimension] or "dimensionless"
    expected = full.Quantity(value, unit.replace("^", "**")).to(si.replace("^", "**"))
    assert parse_quantity(f"{value} {unit}", dimension) == float(expected.magnitude)


@pytest.mark.parametrize("unit", ["furlong", "parsec", "V", "mAh", "fortnight"])
def test_a_unit_outside_the_file_is_refused_in_one_line(unit):
    """Reference: the bundled file, which defines none of these; the message names the
    unit and lists what a spec may use."""
    with pytest.raises(UnitParseError) as caught:
        parse_quantity(f"3 {unit}", "length")
    message = str(caught.value)
    assert f"unknown unit {unit!r}" in message and "rpm" in message and "\n" not in message


def test_the_registry_is_built_once():
    """Reference: the cache's own count; parsing many quantities builds one registry."""
    units.registry.cache_clear()
    for text, dimension in [("12 mm", "length"), ("3 g", "mass"), ("30 deg", "angle")]:
        parse_quantity(text, dimension)
    info = units.registry.cache_info()
    assert info.misses == 1 and info.hits >= 4
