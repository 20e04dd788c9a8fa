"""Assumed unit prices of what a brushbot is built from (USD).

Small-quantity online prices (2024), without shipping, tools or labour; the bill of
materials of the parts (:mod:`brushdesign.cad.bom`) and of the report
(:mod:`brushdesign.report.bom`) both read them from here, and the report shows them
beside the estimate.
"""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class UnitPrice:
    """One assumed price.

    Attributes
    ----------
    key : str
    item : str       what is bought
    unit : str       the unit the price is for
    price_usd : float
    """

    key: str
    item: str
    unit: str
    price_usd: float


#: Every price the estimate uses (USD).
UNIT_PRICES: tuple[UnitPrice, ...] = (
    UnitPrice("pla", "PLA filament", "kg", 20.0),
    UnitPrice("motor_cylinder", "cylindrical ERM vibration motor (pager)", "piece", 0.80),
    UnitPrice("motor_coin", "coin ERM vibration motor", "piece", 0.60),
    UnitPrice("bristle_polymer", "polymer bristle monofilament (nylon, PBT)", "kg", 40.0),
    UnitPrice("bristle_metal", "steel rod or wire", "kg", 10.0),
    UnitPrice("servo", "micro servo (9 g class)", "piece", 2.50),
    UnitPrice("battery_lipo", "1S LiPo cell, about 150 mAh", "piece", 3.00),
    UnitPrice("battery_coin", "CR2032 coin cell", "piece", 0.30),
    UnitPrice("controller", "microcontroller board with radio", "piece", 4.00),
    UnitPrice("driver", "motor driver transistor and diode", "motor", 0.20),
)
