"""Brush-set properties from a section, a material and a bristle count."""

from __future__ import annotations

import math
from dataclasses import dataclass

from brushdesign.spec.model import Design


def section_area(shape: str, diameter=None, width=None, thickness=None):
    """Cross-section area of one bristle [m^2]."""
    if shape == "circle":
        return math.pi * diameter**2 / 4.0
    return width * thickness


def section_second_moment(shape: str, diameter=None, width=None, thickness=None):
    """Second moment of area about the bending axis [m^4].

    Circle ``pi D^4 / 64``; rectangle bending through its thickness
    ``w t^3 / 12`` (the plate-like brush of Assumption ``ass:planar``).
    """
    if shape == "circle":
        return math.pi * diameter**4 / 64.0
    return width * thickness**3 / 12.0


def section_fiber_distance(shape: str, diameter=None, width=None, thickness=None):
    """Distance of the outer fibre from the neutral axis [m]."""
    if shape == "circle":
        return diameter / 2.0
    return thickness / 2.0


@dataclass(frozen=True)
class BrushSet:
    """Lumped properties of one brush set of a design.

    Attributes
    ----------
    bending_stiffness : float  [N m^2]  ``E I`` of all bristles together
    brush_mass : float  [kg]            mass of the free length of all bristles
    fiber_distance : float  [m]
    youngs_modulus : float  [Pa]
    yield_strength : float  [Pa]
    damping_ratio : float  [-]
    """

    bending_stiffness: float
    brush_mass: float
    fiber_distance: float
    youngs_modulus: float
    yield_strength: float
    damping_ratio: float


def brush_set(design: Design) -> BrushSet:
    """The :class:`BrushSet` of a design."""
    brush = design.spec.brush
    section = brush.section
    kwargs = dict(
        diameter=design.bristle_diameter, width=section.width, thickness=section.thickness
    )
    material = brush.material
    n = design.bristle_count
    return BrushSet(
        bending_stiffness=n * material.youngs_modulus * section_second_moment(section.shape,
                                                                              **kwargs),
        brush_mass=n * material.density * section_area(section.shape, **kwargs)
        * design.brush_length,
        fiber_distance=section_fiber_distance(section.shape, **kwargs),
        youngs_modulus=material.youngs_modulus,
        yield_strength=material.yield_strength,
        damping_ratio=material.damping_ratio,
    )
