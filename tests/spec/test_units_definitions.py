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


def _root(registry: pint.UnitRegistry, units: object) -> tuple[float, str]:
    factor, root = registry.get_root_units(units)
    return factor, str(root)


def _single_names(ours: pint.UnitRegistry, full: pint.UnitRegistry) -> list[str]:
    """Every name the bundled registry can read as one word (pint reads a word as at most
    one prefix, a unit and an optional plural 's'), and every name pint's full list has."""
    names = [name for name in ours._units if not name.startswith("[")]
    prefixes = [""] + [p for p in ours._prefixes if p]
    words = {p + n + s for p in prefixes for n in names for s in ("", "s")}
    return sorted(words | {name for name in full._units if not name.startswith("[")})


@pytest.mark.slow
def test_no_name_reads_otherwise_than_in_the_full_registry(full):
    """Reference: pint's full default registry.  Every one-word unit the spec layer
    reads gives the same root units and bit for bit the same factor as there; any other
    is refused.  The names refused because they would read otherwise ('kt' as kilotonne,
    'dpi' as a tenth of pi) are exactly those that do."""
    ours = units.registry()
    names = _single_names(ours, full)
    assert len(names) > 10000
    read = differ = 0
    for name in names:
        try:
            parsed = units._parse_units(name)
        except UnitParseError:
            try:
                raw = _root(ours, name)  # what the bundled registry alone would say
            except Exception:  # noqa: BLE001 - pint itself refuses the name
                continue
            try:
                differ += raw != _root(full, name)
            except Exception:  # noqa: BLE001
                differ += 1
            continue
        read += 1
        assert _root(ours, parsed) == _root(full, name), name
    assert read > 10000 and differ > 20
    for name in units._READ_OTHERWISE:  # none is refused for nothing
        assert _root(ours, name) != _root(full, name), name


def test_nautical_mile_is_not_nano_mile():
    """Reference: 1 nmi = 1852 m exactly (pint's definition, the international one)."""
    assert parse_quantity("2 nmi", "length") == 3704.0


@pytest.mark.parametrize(
    ("text", "dimension", "ascii_text"),
    [
        ("5 \u00b5m", "length", "5 um"),
        ("5 \u03bcm", "length", "5 um"),
        ("3 \u00b5s", "time", "3 us"),
        ("40 \u03bcg*mm", "unbalance", "40 ug*mm"),
        ("5 %", "dimensionless", "5 percent"),
        ("5%", "dimensionless", "5 percent"),
    ],
)
def test_micro_sign_and_percent_read_as_their_ascii_names(text, dimension, ascii_text):
    """Reference: the same quantity written in ASCII; both read to the same double."""
    assert parse_quantity(text, dimension) == parse_quantity(ascii_text, dimension)


@pytest.mark.parametrize("text", ["3 \u00c5", "30 \u00b0", "5 \u2030", "3 \u00b5\u00c5"])
def test_other_non_ascii_units_are_refused_in_one_line(text):
    """Reference: the ASCII check; no other non-ASCII sign is mapped."""
    with pytest.raises(UnitParseError, match="^cannot read unit") as caught:
        parse_quantity(text, "length")
    assert "\n" not in str(caught.value)


@pytest.mark.parametrize("text", ["8 mil", "8 mils"])
def test_mil_as_a_length_points_to_thou(text):
    """Reference: pint's 'mil' is the angular mil; the message names 'thou' instead."""
    with pytest.raises(UnitParseError, match="expected length.*write 'thou'"):
        parse_quantity(text, "length")
    assert parse_quantity("8 thou", "length") == pytest.approx(8 * 25.4e-6, rel=1e-15)


def test_the_refusal_lists_only_units_that_read():
    """Reference: the message itself; each unit it names reads (rev, missing from the
    bundled file, is not named)."""
    with pytest.raises(UnitParseError) as caught:
        parse_quantity("100 rev/min", "angular_velocity")
    listed = str(caught.value).split("units read: ")[1]
    words = set(re.findall(r"[^\W\d]+", listed)) - {"with", "SI", "prefixes", "or"}
    assert "rev" not in words and len(words) > 20
    for word in words:
        units._parse_units(word)
