"""Bill of materials with a unit cost estimate.

The unit prices are assumptions, stated once in :data:`UNIT_PRICES` and shown
in the report beside the estimate: small-quantity online prices in USD
(2024), without shipping, tools or labour.
"""

from __future__ import annotations

from brushdesign.prices import UNIT_PRICES, UnitPrice  # noqa: F401  (re-exported)
from brushdesign.spec import Spec

_PRICES = {p.key: p for p in UNIT_PRICES}
_METALS = ("steel", "spring-steel")


def _line(key: str, quantity: float, shown_quantity: str, note: str = "") -> dict:
    price = _PRICES[key]
    return {
        "item": price.item,
        "quantity": shown_quantity,
        "unit_price": f"{price.price_usd:.2f} USD / {price.unit}",
        "cost_usd": quantity * price.price_usd,
        "note": note,
    }


def bill_of_materials(
    spec: Spec, brush_mass_kg: float, printed_mass_kg: float | None
) -> tuple[list[dict], float, list[str]]:
    """The bill of materials of one robot.

    Parameters
    ----------
    spec : Spec          the fixed spec (layout, motor shape, brush material)
    brush_mass_kg : float  [kg]  free-length mass of one brush set
    printed_mass_kg : float or None  [kg]  sum of the printed parts (None: no parts yet)

    Returns
    -------
    (lines, total_usd, notes) : each line has ``item``, ``quantity``, ``unit_price``,
    ``cost_usd``, ``note``; ``notes`` says what the estimate leaves out.
    """
    robot = spec.robot
    sets = robot.brush_sets
    lines, notes = [], []
    if printed_mass_kg is not None:
        lines.append(
            _line(
                "pla", printed_mass_kg, f"{printed_mass_kg * 1e3:.3g} g", "sum of the printed parts"
            )
        )
    else:
        notes.append("printed parts are not included: no parts.json yet")
    motor = "motor_coin" if spec.motor.shape == "coin" else "motor_cylinder"
    lines.append(_line(motor, sets, f"{sets}", "one per brush set"))
    metal = spec.brush.material.name in _METALS or spec.brush.material.density > 4000.0
    # the bristles are held in the mount over about their free length again
    bristle_mass = 2.0 * brush_mass_kg * sets
    lines.append(
        _line(
            "bristle_metal" if metal else "bristle_polymer",
            bristle_mass,
            f"{bristle_mass * 1e3:.3g} g",
            "free length, as much again in the mount",
        )
    )
    if robot.layout == "holonomic":
        lines.append(_line("servo", 3, "3", "Stewart platform"))
    if robot.layout == "single":
        lines.append(_line("battery_coin", 1, "1", "runs the motor directly"))
    else:
        lines.append(_line("battery_lipo", 1, "1"))
        lines.append(_line("controller", 1, "1"))
        lines.append(_line("driver", sets, f"{sets}"))
    total = sum(line["cost_usd"] for line in lines)
    notes.append("wires, glue and fasteners are not included")
    return lines, total, notes
