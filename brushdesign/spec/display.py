"""SI values shown in the units people read: one table for the report and the CLI.

The unit of a spec path is derived from the schema's dimension of that field
(:data:`brushdesign.spec.schema.SCHEMA`), so a field added to the schema is
shown in its unit without touching this module.  A few derived quantities that
are not spec fields (natural frequency, regime II steps, ...) have their own
entry in :data:`DERIVED`.
"""

from __future__ import annotations

import math

from brushdesign.spec.schema import MATERIAL_FIELDS, SCHEMA, SECTION_FIELDS, Field

#: Display unit of each dimension: (unit text, SI value of one display unit).
UNITS: dict[str, tuple[str, float]] = {
    "length": ("mm", 1e-3),
    "mass": ("g", 1e-3),
    "time": ("ms", 1e-3),
    "angle": ("deg", math.pi / 180.0),
    "angular_velocity": ("rpm", 2.0 * math.pi / 60.0),
    "velocity": ("cm/s", 1e-2),
    "pressure": ("MPa", 1e6),
    "density": ("kg/m^3", 1.0),
    "inertia": ("kg*m^2", 1.0),
    "unbalance": ("g*mm", 1e-6),
    "frequency": ("Hz", 1.0),
    "angular_rate": ("deg/s", math.pi / 180.0),
    "dimensionless": ("", 1.0),
}

#: Dimensions of quantities that are not spec fields, by name.
DERIVED: dict[str, str] = {
    "natural_frequency": "frequency",
    "turn_rate": "angular_rate",
    "tracking_error": "length",
}

_SUFFIXES = ("min", "max")


def field_of(path: str) -> Field | None:
    """The schema entry of a dotted spec path (``brush.section.diameter``), or None.

    ``.min``/``.max`` of a range and the fields of materials and sections are
    understood.

    Examples
    --------
    >>> field_of("brush.length").dimension
    'length'
    >>> field_of("motor.speed.max").dimension
    'angular_velocity'
    >>> field_of("no.such") is None
    True
    """
    parts = path.split(".")
    if parts and parts[-1] in _SUFFIXES:
        parts = parts[:-1]
    table: dict[str, Field] = SCHEMA
    found: Field | None = None
    for i, part in enumerate(parts):
        if found is not None and found.kind == "material":
            table = MATERIAL_FIELDS
        elif found is not None and found.kind == "section":
            table = {k: v for fields in SECTION_FIELDS.values() for k, v in fields.items()}
        found = table.get(part)
        if found is None:
            return None
        table = found.children
        if i == len(parts) - 1:
            return found
    return None


def dimension_of(path: str) -> str:
    """The dimension of a spec path or derived quantity (``dimensionless`` when unknown)."""
    if path in DERIVED:
        return DERIVED[path]
    found = field_of(path)
    if found is None or found.kind != "quantity":
        return "dimensionless"
    return found.dimension


def unit_of(path: str) -> str:
    """The display unit of a spec path ('' for a plain number)."""
    return UNITS.get(dimension_of(path), ("", 1.0))[0]


def number(value: float, digits: int = 4) -> str:
    """A number with ``digits`` significant digits, without an exponent when readable.

    Examples
    --------
    >>> number(14000.4), number(0.0123456), number(2.5e-9)
    ('14000', '0.01235', '2.5e-09')
    """
    if value == 0 or not math.isfinite(value):
        return f"{value:g}"
    magnitude = math.floor(math.log10(abs(value)))
    if not -3 <= magnitude < 7:
        return f"{value:.{digits}g}"
    decimals = max(0, digits - 1 - magnitude)
    text = f"{value:.{decimals}f}"
    return text.rstrip("0").rstrip(".") if "." in text else text


def in_unit(dimension: str, value: float) -> float:
    """An SI value converted to the display unit of ``dimension``."""
    return value / UNITS.get(dimension, ("", 1.0))[1]


def show_dimension(dimension: str, value: float, digits: int = 4) -> str:
    """An SI value of a dimension in its display unit, e.g. ``'12 mm'``."""
    unit, scale = UNITS.get(dimension, ("", 1.0))
    return f"{number(value / scale, digits)} {unit}".strip()


def show(path: str, value: float, digits: int = 4) -> str:
    """An SI value of a spec path (or derived quantity) in its display unit.

    Examples
    --------
    >>> show("motor.speed.max", 2 * math.pi * 14000 / 60)
    '14000 rpm'
    >>> show("brush.length", 0.012)
    '12 mm'
    >>> show("natural_frequency", 125.0)
    '125 Hz'
    """
    return show_dimension(dimension_of(path), value, digits)


def example(path: str) -> str:
    """A typical value of a field written with its unit, for hints (``'12 mm'``).

    The field's default when it has one, else one display unit scaled to a
    round typical size of that dimension.

    Examples
    --------
    >>> example("cad.nozzle")
    '0.4 mm'
    >>> example("brush.length")
    '10 mm'
    """
    found = field_of(path)
    if found is None:
        dimension = dimension_of(path)
        return f"{_TYPICAL.get(dimension, 1)} {UNITS.get(dimension, ('', 1.0))[0]}".strip()
    return example_for(found)


def example_for(found: Field) -> str:
    """A typical value of a schema field with its unit (its default when it has one)."""
    if isinstance(found.default, str):
        return found.default
    dimension = found.dimension if found.kind == "quantity" else "dimensionless"
    return f"{_TYPICAL.get(dimension, 1)} {UNITS.get(dimension, ('', 1.0))[0]}".strip()


def hint(number_text: str, dimension: str) -> str:
    """A unit hint for a bare number: the user's number in the usual unit of the dimension
    (``'6 mm'`` for a length, not ``'6 m'``).

    Examples
    --------
    >>> hint("6", "length"), hint("12000", "angular_velocity")
    ("'6 mm'", "'12000 rpm'")
    """
    unit = UNITS.get(dimension, ("", 1.0))[0]
    return f"'{number_text} {unit}'" if unit else f"'{number_text}'"


#: A round typical size of each dimension in its display unit (for hints).
_TYPICAL: dict[str, float | int] = {
    "length": 10,
    "mass": 50,
    "time": 30,
    "angle": 45,
    "angular_velocity": 10000,
    "velocity": 3,
    "pressure": 3000,
    "density": 1100,
    "inertia": 2e-5,
    "unbalance": 0.1,
}


#: Short names of the spec values a reader meets most (the rest read from the path).
LABELS: dict[str, str] = {
    "brush.length": "brush length",
    "brush.inclination": "brush inclination",
    "brush.bristles": "bristles per set",
    "brush.section.diameter": "bristle diameter",
    "brush.section.width": "bristle width",
    "brush.section.thickness": "bristle thickness",
    "brush.material.youngs_modulus": "Young's modulus of the brush",
    "brush.material.density": "density of the brush",
    "brush.material.yield_strength": "strength of the brush",
    "brush.material.damping_ratio": "damping ratio of the brush",
    "motor.speed": "motor speed",
    "motor.unbalance": "motor unbalance m r",
    "robot.mass": "robot mass",
    "target.velocity": "target speed",
}


def label(path: str) -> str:
    """A short name for a spec path, e.g. ``'brush length'`` or ``'liftoff margin'``.

    Examples
    --------
    >>> label("brush.length"), label("limits.liftoff_margin")
    ('brush length', 'liftoff margin')
    """
    base = ".".join(p for p in path.split(".") if p not in _SUFFIXES)
    if base in LABELS:
        return LABELS[base]
    parts = base.split(".")
    leaf = parts[-1].replace("_", " ")
    if len(parts) >= 2 and parts[-2] not in ("limits", "target", "robot", "motor", "brush"):
        return f"{parts[-2].replace('_', ' ')} {leaf}"
    return leaf
