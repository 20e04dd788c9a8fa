"""Spec layer: YAML with units -> frozen dataclasses in SI."""

from brushdesign.spec.loader import load_spec, material_library, parse_spec, read_text
from brushdesign.spec.model import (
    Body,
    Brush,
    Cad,
    Control,
    Design,
    Limits,
    Material,
    Motor,
    Range,
    Robot,
    Section,
    Spec,
    Stewart,
    Target,
)
from brushdesign.spec.units import format_quantity, parse_quantity

__all__ = [
    "Body",
    "Brush",
    "Cad",
    "Control",
    "Design",
    "Limits",
    "Material",
    "Motor",
    "Range",
    "Robot",
    "Section",
    "Spec",
    "Stewart",
    "Target",
    "format_quantity",
    "load_spec",
    "material_library",
    "parse_quantity",
    "parse_spec",
    "read_text",
]
