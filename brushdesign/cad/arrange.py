"""Parts arranged on the printer bed: rows of footprints, several plates when needed.

Every copy of every part is a rectangle (its footprint, turned a quarter turn
when that is the only way it fits).  Copies are placed largest first in rows
across the bed (first fit on the plates already open, ``GAP`` apart and
``MARGIN`` from the bed edges); a copy that fits no open plate opens a new one.
A part larger than the bed is a :class:`~brushdesign.errors.GeometryError`
naming ``cad.bed``.

>>> plates = arrange([("a", 0.1, 0.1, 3)], 0.25, 0.21)
>>> len(plates), [len(p) for p in plates]
(2, [2, 1])
"""

from __future__ import annotations

from dataclasses import dataclass

from brushdesign.errors import GeometryError

#: Gap between parts and margin to the bed edges [m].
GAP = 0.005
MARGIN = 0.005


@dataclass(frozen=True)
class Slot:
    """One copy of a part on a plate: its footprint centre on the bed [m] and turn."""

    name: str
    copy: int
    x: float
    y: float
    turned: bool


def arrange(
    parts: list[tuple[str, float, float, int]], bed_length: float, bed_width: float
) -> list[list[Slot]]:
    """Plates of slots for ``(name, length, width, quantity)`` footprints [m].

    Bed coordinates: origin at the bed's corner, ``x`` along ``bed_length``.
    """
    usable_l, usable_w = bed_length - 2 * MARGIN, bed_width - 2 * MARGIN
    copies = []
    for name, length, width, quantity in parts:
        if length <= usable_l and width <= usable_w:
            turned = False
        elif width <= usable_l and length <= usable_w:
            turned, (length, width) = True, (width, length)
        else:
            raise GeometryError(
                name,
                "cad.bed",
                f"a {length:.3g} x {width:.3g} m part does not fit on the "
                f"{bed_length:.3g} x {bed_width:.3g} m bed",
            )
        copies += [(name, k + 1, length, width, turned) for k in range(quantity)]
    copies.sort(key=lambda c: (-c[3], -c[2], c[0], c[1]))
    # each plate: list of rows [y0, height, x_used]
    plates: list[list[Slot]] = []
    rows: list[list[list[float]]] = []
    for name, copy, length, width, turned in copies:
        placed = False
        for plate, plate_rows in zip(plates, rows, strict=True):
            for row in plate_rows:
                if width <= row[1] + 1e-12 and row[2] + length <= usable_l + 1e-12:
                    plate.append(
                        Slot(
                            name,
                            copy,
                            MARGIN + row[2] + 0.5 * length,
                            MARGIN + row[0] + 0.5 * width,
                            turned,
                        )
                    )
                    row[2] += length + GAP
                    placed = True
                    break
            if placed:
                break
            top = plate_rows[-1][0] + plate_rows[-1][1] + GAP if plate_rows else 0.0
            if top + width <= usable_w + 1e-12:
                plate_rows.append([top, width, length + GAP])
                plate.append(
                    Slot(name, copy, MARGIN + 0.5 * length, MARGIN + top + 0.5 * width, turned)
                )
                placed = True
                break
        if not placed:
            plates.append([Slot(name, copy, MARGIN + 0.5 * length, MARGIN + 0.5 * width, turned)])
            rows.append([[0.0, width, length + GAP]])
    return plates
