"""Parsing quantities with units into SI floats."""

from __future__ import annotations

import math

import pytest
from hypothesis import given
from hypothesis import strategies as st

from brushdesign.spec.units import UnitParseError, format_quantity, parse_quantity

#: dimension -> (display unit, SI value of one display unit), the factors by hand.
UNITS = {
    "length": [("m", 1.0), ("mm", 1e-3), ("cm", 1e-2), ("um", 1e-6), ("inch", 0.0254)],
    "mass": [("kg", 1.0), ("g", 1e-3), ("mg", 1e-6)],
    "time": [("s", 1.0), ("ms", 1e-3)],
    "angle": [("rad", 1.0), ("deg", math.pi / 180)],
    "angular_velocity": [("rad/s", 1.0), ("rpm", 2 * math.pi / 60), ("deg/s", math.pi / 180)],
    "velocity": [("m/s", 1.0), ("cm/s", 1e-2), ("mm/s", 1e-3)],
    "pressure": [("Pa", 1.0), ("MPa", 1e6), ("GPa", 1e9), ("N/m^2", 1.0)],
    "density": [("kg/m^3", 1.0), ("g/cm^3", 1e3)],
    "inertia": [("kg*m^2", 1.0), ("g*mm^2", 1e-9)],
    "unbalance": [("kg*m", 1.0), ("g*mm", 1e-6)],
}
CASES = [(dimension, unit, factor) for dimension, units in UNITS.items() for unit, factor in units]


@given(
    case=st.sampled_from(CASES),
    value=st.floats(min_value=1e-9, max_value=1e9, allow_nan=False, allow_infinity=False),
    sign=st.sampled_from([1.0, -1.0]),
)
def test_format_then_parse_round_trip(case, value, sign):
    """Reference: the unit factors above, by hand; the SI value survives
    SI -> formatted in a display unit -> parsed."""
    dimension, unit, factor = case
    si = sign * value
    text = format_quantity(si, unit, digits=17)
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-12)
    assert parse_quantity(f"{si / factor!r} {unit}", dimension) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "dimension", "si"),
    [
        ("12 mm", "length", 0.012),
        ("12mm", "length", 0.012),
        ("1e-3 m", "length", 1e-3),
        ("60 g", "mass", 0.060),
        ("15000 rpm", "angular_velocity", 15000 * 2 * math.pi / 60),
        ("200 rps", "angular_velocity", 400 * math.pi),
        ("45 deg", "angle", math.pi / 4),
        ("0.5 rad", "angle", 0.5),
        ("2.1e11 N/m^2", "pressure", 2.1e11),
        ("3 cm/s", "velocity", 0.03),
        ("2e-5 kg*m^2", "inertia", 2e-5),
        ("1e-7 kg*m", "unbalance", 1e-7),
        ("1.5", "dimensionless", 1.5),
        (2, "dimensionless", 2.0),
    ],
)
def test_known_values(text, dimension, si):
    """Reference: unit factors by hand (1 rpm = 2 pi / 60 rad/s, 1 deg = pi / 180)."""
    assert parse_quantity(text, dimension) == pytest.approx(si, rel=1e-12)


@pytest.mark.parametrize(
    ("text", "dimension", "words"),
    [
        ("60 mm", "mass", "expected mass"),
        ("3 kg", "length", "expected length"),
        ("5 m/s", "angular_velocity", "expected angular_velocity"),
        ("12 mm", "angle", "not an angle"),
        ("30 percent", "angle", "not an angle"),
        ("200 Hz", "angular_velocity", "ambiguous"),
        ("1000 1/s", "angular_velocity", "ambiguous"),
        ("2 rad", "dimensionless", "plain number"),
        ("1 revolution", "dimensionless", "plain number"),
        ("3 rad*cm/s", "velocity", "angle unit"),
        ("12 flurbs", "velocity", "unknown unit"),
        ("twelve mm", "length", "cannot read"),
        ("1,5 mm", "length", "cannot read unit"),
        ("inf mm", "length", "not a finite"),
        ("1e999 mm", "length", "not a finite"),
        ("nan", "dimensionless", "not a finite"),
        ("1 m^999", "length", "too large"),
    ],
)
def test_bad_quantities(text, dimension, words):
    """Reference: dimensional analysis -- each of these is not a quantity of the
    dimension asked for (or not a finite number)."""
    with pytest.raises(UnitParseError, match=words):
        parse_quantity(text, dimension)


@pytest.mark.parametrize("dimension", ["length", "mass", "angle", "angular_velocity"])
@pytest.mark.parametrize("raw", [12, 12.5, "12", " 12 "])
def test_bare_numbers_need_a_unit(dimension, raw):
    """Reference: a dimensional field written without a unit is ambiguous; refused."""
    with pytest.raises(UnitParseError, match="has no unit"):
        parse_quantity(raw, dimension)


@pytest.mark.parametrize("raw", [True, None, [1], {"a": 1}])
def test_non_quantities(raw):
    """Reference: YAML booleans, nulls, lists and mappings are not quantities."""
    with pytest.raises(UnitParseError):
        parse_quantity(raw, "length")


@pytest.mark.parametrize(("degrees"), [0.0, 15.0, 45.0, 89.9, -30.0, 360.0])
def test_angles_in_degrees_and_radians(degrees):
    """Reference: ``rad = deg * pi / 180``; both spellings give the same SI value."""
    radians = degrees * math.pi / 180
    assert parse_quantity(f"{degrees} deg", "angle") == pytest.approx(radians, abs=1e-15)
    assert parse_quantity(f"{degrees} degree", "angle") == pytest.approx(radians, abs=1e-15)
    assert parse_quantity(f"{radians!r} rad", "angle") == pytest.approx(radians, abs=1e-15)
