"""Quantities with units: parsing spec strings into SI floats (pint).

This module is the only place where units are parsed.  Everything past the
spec layer works in SI floats.
"""

from __future__ import annotations

import math
import re
import sys
from functools import lru_cache
from pathlib import Path
from typing import cast

# pint loads its dask facet whenever dask is installed (it imports dask.base): a tenth
# of a second for nothing, units here only ever become floats.  While pint is first
# imported, "dask" is marked absent (a None entry in sys.modules is what Python's own
# find_spec reads as "not importable"), then the mark is taken away, so importing dask
# later works as usual.
if "pint" not in sys.modules and "dask" not in sys.modules:
    sys.modules["dask"] = None  # type: ignore[assignment]
    try:
        import pint
    finally:
        if "dask" in sys.modules and sys.modules["dask"] is None:
            del sys.modules["dask"]
else:
    import pint

#: The dimensions the spec knows, by name, as pint dimensionality strings.
DIMENSIONS: dict[str, str] = {
    "length": "[length]",
    "mass": "[mass]",
    "time": "[time]",
    "angle": "",
    "angular_velocity": "1 / [time]",
    "velocity": "[length] / [time]",
    "pressure": "[mass] / [length] / [time] ** 2",
    "density": "[mass] / [length] ** 3",
    "inertia": "[mass] * [length] ** 2",
    "unbalance": "[mass] * [length]",
    "dimensionless": "",
}

#: SI unit of each dimension, used to convert and to print.
SI_UNITS: dict[str, str] = {
    "length": "m",
    "mass": "kg",
    "time": "s",
    "angle": "rad",
    "angular_velocity": "rad/s",
    "velocity": "m/s",
    "pressure": "Pa",
    "density": "kg/m^3",
    "inertia": "kg*m^2",
    "unbalance": "kg*m",
    "dimensionless": "",
}

_NUMBER = re.compile(
    r"^\s*([-+]?(?:\d+\.?\d*|\.\d+)(?:[eE][-+]?\d+)?|[-+]?inf|nan)\s*(.*?)\s*$", re.I
)
_UNIT_CHARS = re.compile(r"^[A-Za-z_ */^0-9.()-]*$")
_EXPONENT = re.compile(r"(?:\^|\*\*)\s*\(?\s*-?(\d+)")


class UnitParseError(ValueError):
    """A quantity string that could not be read or has the wrong dimension."""


#: pint definitions of every unit the package reads (the file beside this module).
DEFINITIONS = Path(__file__).with_name("units.txt")
#: What :data:`DEFINITIONS` offers, for the message that refuses any other unit.
KNOWN_UNITS = (
    "m, g, s, N, Pa, Hz with SI prefixes (mm, um or µm, kg, mg, ms, GPa, ...), in, ft, yd, "
    "thou, lb, oz, rad, deg, arcmin, turn, revolution, rpm, rps, min, h, bar, psi, kgf, L, "
    "cc, percent or %, ppm"
)
#: Written forms of the micro prefix (micro sign, Greek mu, at the start of a name) and
#: of percent, replaced before the unit text is checked to be plain ASCII ('%' as pint's
#: own preprocessor replaces it, so '%s' stays percent times second).
_SPELLINGS = ((re.compile("(?<![A-Za-z_])[\u00b5\u03bc]"), "u"), (re.compile("%"), " percent "))
#: Names that :data:`DEFINITIONS` would read otherwise than pint's full list: units it
#: lacks that split into a prefix and a unit it has ('kt', the knot, would read as a
#: kilotonne; 'dpi', the dry pint, as a tenth of pi) or plurals of a unit's other
#: spelling ('rads', the dose unit, against 'rad').  Each, and each with a prefix, is
#: refused; a test recomputes the list against pint's full registry.
_READ_OTHERWISE = frozenset(
    "Eh Rd Td Tt at cd cmil cmils dat dpi dpis hbar hbars kt mcc ppi ppis pt qt rads rd".split()
)
_NAME = re.compile(r"[A-Za-z_]+")


@lru_cache(maxsize=1)
def registry() -> pint.UnitRegistry:
    """The one pint registry of the package, built on first use, once per process.

    It reads :data:`DEFINITIONS`, a selection of pint's own default definitions copied
    word for word (the same factors, so every unit reads to the same double as with
    pint's full registry) covering the lengths, masses, times, angles, speeds,
    pressures and densities a spec is written in.  Parsing pint's full list of some
    thousand definitions would cost a few tenths of a second at every start.
    """
    return pint.UnitRegistry(str(DEFINITIONS), autoconvert_offset_to_baseunit=False)


def _read_otherwise(name: str) -> bool:
    if name in _READ_OTHERWISE:
        return True
    prefixes = registry()._prefixes  # pint has no public accessor for this
    return any(name[len(p) :] in _READ_OTHERWISE for p in prefixes if p and name.startswith(p))


def _parse_units(text: str) -> pint.Unit:
    original = text
    for spelling, ascii_text in _SPELLINGS:
        text = spelling.sub(ascii_text, text)
    if len(text) > 60 or not _UNIT_CHARS.match(text):
        raise UnitParseError(f"cannot read unit {original!r}")
    for exponent in _EXPONENT.findall(text):
        if len(exponent) > 2:
            raise UnitParseError(f"unit exponent too large in {original!r}")
    for name in _NAME.findall(text):
        if _read_otherwise(name):
            where = "" if name == original.strip() else f" in {original!r}"
            raise UnitParseError(f"unknown unit {name!r}{where} (units read: {KNOWN_UNITS})")
    try:
        return registry().parse_units(text.replace("^", "**"))
    except Exception as exc:  # noqa: BLE001 - pint fails in many ways (ZeroDivisionError,
        # KeyError, ...) on text it cannot take; every one is a unit the field cannot use
        raise UnitParseError(f"unknown unit {original!r} (units read: {KNOWN_UNITS})") from exc


def parse_quantity(value: object, dimension: str) -> float:
    """Read a spec value into an SI float of the given dimension.

    Parameters
    ----------
    value : str or float or int
        A string such as ``"12 mm"`` or ``"15000 rpm"``; a bare number is
        accepted only for dimensionless quantities.
    dimension : str
        One of :data:`DIMENSIONS`.

    Returns
    -------
    float
        The value in SI units (radians for angles).

    Raises
    ------
    UnitParseError
        If the value cannot be read, has no unit where one is needed, has the
        wrong dimension, or is not finite.

    Examples
    --------
    >>> parse_quantity("12 mm", "length")
    0.012
    >>> round(parse_quantity("15000 rpm", "angular_velocity"), 3)
    1570.796
    >>> round(parse_quantity("30 deg", "angle"), 6)
    0.523599
    """
    if isinstance(value, bool):
        raise UnitParseError(f"expected a quantity, got {str(value).lower()}")
    if isinstance(value, (int, float)):
        if dimension != "dimensionless":
            raise UnitParseError(
                f"{value!r} has no unit; write it with a unit of {dimension}, "
                f"e.g. {display_hint(str(value), dimension)}"
            )
        number = float(value)
    elif isinstance(value, str):
        match = _NUMBER.match(value)
        if not match:
            raise UnitParseError(f"cannot read quantity {value!r}")
        number = float(match.group(1))
        unit_text = match.group(2)
        if unit_text:
            units = _parse_units(unit_text)
            try:
                number = _convert(number, units, dimension, value)
            except UnitParseError:
                raise
            except Exception as exc:  # noqa: BLE001 - any pint failure is a field error
                raise UnitParseError(f"cannot convert {value!r} to {dimension}") from exc
        elif dimension != "dimensionless":
            raise UnitParseError(
                f"{value!r} has no unit; write it with a unit of {dimension}, "
                f"e.g. {display_hint(value.strip(), dimension)}"
            )
    else:
        raise UnitParseError(f"expected a quantity such as '12 mm', got {value!s}")
    if not math.isfinite(number):
        raise UnitParseError(f"{value!r} is not a finite number")
    return number


#: Power of the radian each dimension's unit must carry.  pint counts the radian as
#: dimensionless, so without this check '30 percent' would read as an angle, '1 turn'
#: as a plain number and '200 Hz' as 200 rad/s (a factor 2 pi off).
_RADIAN_POWER: dict[str, int] = {"angle": 1, "angular_velocity": 1}


def _radian_power(units: pint.Unit) -> float:
    _, root = registry().get_root_units(units)
    return cast(float, dict(root._units).get("radian", 0))  # pint has no public accessor for this


def _convert(number: float, units: pint.Unit, dimension: str, original: str) -> float:
    ureg = registry()
    quantity = ureg.Quantity(number, units)
    radians = _radian_power(units)
    if dimension == "dimensionless":
        if not quantity.dimensionless or radians:
            raise UnitParseError(f"{original!r} should be a plain number")
        return float(quantity.to("dimensionless").magnitude)
    if dimension == "angle":
        if not quantity.dimensionless or radians != 1:
            raise UnitParseError(f"{original!r} is not an angle; write e.g. '30 deg'")
        return float(quantity.to("radian").magnitude)
    wanted_power = _RADIAN_POWER.get(dimension, 0)
    if quantity.dimensionality != ureg.get_dimensionality(DIMENSIONS[dimension]):
        # pint's 'mil' is the angular mil (pi/32000 rad); the thousandth of an inch is 'thou'
        mil = "; 'mil' is an angle, for 0.001 in write 'thou'" if str(units) == "mil" else ""
        raise UnitParseError(
            f"{original!r} has dimension {quantity.dimensionality}, expected {dimension} "
            f"(e.g. {SI_UNITS[dimension]}){mil}"
        )
    if dimension == "angular_velocity" and radians != 1:
        raise UnitParseError(
            f"{original!r} does not say what turns (Hz and 1/s are ambiguous for a motor "
            "speed); write e.g. '12000 rpm', '200 rps' or '1257 rad/s'"
        )
    if radians != wanted_power:
        raise UnitParseError(f"{original!r} should not contain an angle unit")
    wanted = ureg.parse_units(SI_UNITS[dimension].replace("^", "**"))
    return float(quantity.to(wanted).magnitude)


def format_quantity(value: float, unit: str, digits: int = 4) -> str:
    """Format an SI float in a display unit, e.g. ``format_quantity(0.012, "mm")``.

    Examples
    --------
    >>> format_quantity(0.012, "mm")
    '12 mm'
    """
    ureg = registry()
    base = ureg.Quantity(1.0, ureg.parse_units(unit.replace("^", "**"))).to_base_units()
    shown = value / float(base.magnitude) if unit not in ("rad",) else value
    return f"{shown:.{digits}g} {unit}"


def display_hint(number_text: str, dimension: str) -> str:
    """The user's number written in the usual unit of ``dimension`` (see
    :func:`brushdesign.spec.display.hint`)."""
    from brushdesign.spec.display import hint

    return hint(number_text, dimension)
