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


def brush_properties(
    shape: str, material, count, length, diameter=None, width=None, thickness=None
):
    """Bending stiffness, mass and fibre distance of a brush set (floats or CasADi).

    Parameters
    ----------
    shape : {"circle", "rectangle"}
    material : Material          ``youngs_modulus`` [Pa] and ``density`` [kg/m^3]
    count : float  [-]           bristles in parallel
    length : float  [m]          free length
    diameter, width, thickness : float  [m]  the section's size

    Returns
    -------
    (bending_stiffness [N m^2], brush_mass [kg], fiber_distance [m])

    Examples
    --------
    >>> from brushdesign.spec import Material
    >>> steel = Material("steel", 2.1e11, 7850.0, 2.5e8, 0.005)
    >>> EI, mass, c = brush_properties("circle", steel, 1, 0.01, diameter=2.4e-3)
    >>> round(EI, 4), round(mass * 1e3, 4), c
    (0.342, 0.3551, 0.0012)
    """
    size = dict(diameter=diameter, width=width, thickness=thickness)
    stiffness = count * material.youngs_modulus * section_second_moment(shape, **size)
    mass = count * material.density * section_area(shape, **size) * length
    return stiffness, mass, section_fiber_distance(shape, **size)


def brush_set(design: Design) -> BrushSet:
    """The :class:`BrushSet` of a design."""
    brush = design.spec.brush
    section = brush.section
    material = brush.material
    stiffness, mass, fiber = brush_properties(
        section.shape,
        material,
        design.bristle_count,
        design.brush_length,
        diameter=design.bristle_diameter,
        width=section.width,
        thickness=section.thickness,
    )
    return BrushSet(
        bending_stiffness=stiffness,
        brush_mass=mass,
        fiber_distance=fiber,
        youngs_modulus=material.youngs_modulus,
        yield_strength=material.yield_strength,
        damping_ratio=material.damping_ratio,
    )
