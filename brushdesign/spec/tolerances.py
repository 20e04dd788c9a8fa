"""The ``tolerances:`` group: how far built robots spread around the spec's numbers.

Each entry maps a numeric spec path to one spread::

    tolerances:
      brush.length: {std: 0.2 mm}              # normal, standard deviation in the field's unit
      motor.unbalance: {relative_std: 0.1}     # normal, std as a fraction of the value
      brush.inclination: {half_width: 2 deg}   # uniform on value +- half_width

The quantity is read with the unit dimension of the field it belongs to.
"""

from __future__ import annotations

import dataclasses

from brushdesign.spec.model import Tolerance
from brushdesign.spec.schema import MATERIAL_FIELDS, SCHEMA, SECTION_FIELDS, Field

#: The kinds of spread, and whether the value carries the field's unit.
KINDS = {"std": True, "relative_std": False, "half_width": True}

_NUMERIC = ("quantity", "number", "integer")


def field_for(path: str) -> Field | None:
    """The schema field of a dotted spec path (None when there is none)."""
    parts = path.split(".")
    if parts[:2] == ["brush", "material"] and len(parts) == 3:
        return MATERIAL_FIELDS.get(parts[2])
    if parts[:2] == ["brush", "section"] and len(parts) == 3:
        for fields in SECTION_FIELDS.values():
            if parts[2] in fields:
                return fields[parts[2]]
        return None
    fields = SCHEMA
    found = None
    for part in parts:
        found = fields.get(part)
        if found is None:
            return None
        fields = found.children
    return found


def read_tolerances(reader, raw: object, path: str) -> tuple[Tolerance, ...]:
    """Validate the raw ``tolerances`` mapping with the loader's ``reader``."""
    if not isinstance(raw, dict):
        raise reader.error(
            path, "expected a mapping of spec paths to {std | relative_std | half_width}"
        )
    out = []
    for key, spread in raw.items():
        where = f"{path}.{key}"
        target = field_for(str(key))
        if target is None or target.kind not in _NUMERIC:
            raise reader.error(where, f"{key!r} is not a numeric spec field")
        if not isinstance(spread, dict) or len(spread) != 1 or next(iter(spread)) not in KINDS:
            raise reader.error(
                where, "expected one of {std: VALUE}, {relative_std: NUMBER}, {half_width: VALUE}"
            )
        kind, value = next(iter(spread.items()))
        with_unit = KINDS[kind] and target.kind == "quantity"
        spread_field = dataclasses.replace(
            target,
            kind="quantity" if with_unit else "number",
            dimension=target.dimension if with_unit else "dimensionless",
            lower=0.0,
            lower_open=False,
            upper=None,
            variable=False,
            required=False,
            default=None,
        )
        number = reader.scalar(value, spread_field, f"{where}.{kind}")
        out.append(Tolerance(path=str(key), kind=kind, value=float(number)))
    return tuple(out)
