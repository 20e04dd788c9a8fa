"""What every bristle-section shape provides (:class:`SectionShape`) and how it declares
its spec fields (:func:`size`).

A shape is a frozen dataclass whose fields are its sizes in metres, named as in
the spec's ``brush.section`` group.  Each field carries its schema entry in its
metadata (a positive length, required, with a doc line; ``variable`` when the
optimizer may choose it), which :mod:`brushdesign.spec.schema` reads.  The
methods take no arguments beyond the density and work on floats, numpy arrays
and CasADi symbols alike: the optimizer differentiates through them.
"""

from __future__ import annotations

import dataclasses
from typing import Any, ClassVar, Protocol


def size(doc: str, *, variable: bool = False) -> Any:
    """A section size field: a positive length in the spec, required, documented by ``doc``.

    ``variable``: the spec may give it as ``{min, max}`` (a design variable; the
    path must be one of ``brush.section.*`` in the spec's variable paths).
    """
    return dataclasses.field(metadata={"dimension": "length", "doc": doc, "variable": variable})


class SectionShape(Protocol):
    """One bristle cross-section, its sizes in metres.

    Attributes
    ----------
    round : bool
        Whether one bristle of this section is a round rod (the holonomic robot's
        Stewart platform clamps one round rod per brush set).
    """

    round: ClassVar[bool]
    #: Every shape is a dataclass (its sizes are its fields).
    __dataclass_fields__: ClassVar[dict[str, Any]]

    def area(self) -> Any:
        """Cross-section area [m^2]."""

    def second_moment(self) -> Any:
        """Second moment of area about the bending axis [m^4]."""

    def fiber_distance(self) -> Any:
        """Distance of the outer fibre from the neutral axis [m]."""

    def mass_per_length(self, density: Any) -> Any:
        """Mass of one bristle per unit length [kg/m] for a material ``density`` [kg/m^3]."""

    def footprint_diameter(self) -> Any:
        """Diameter of the circle one bristle takes in a mount hole [m]."""

    def check(self) -> None:
        """Refuse sizes that do not make this shape (floats only).

        Raises :class:`~brushdesign.errors.SpecError` naming the field, its
        ``path`` relative to the section (``"thickness"``).
        """


def size_names(shape: type) -> tuple[str, ...]:
    """The size fields of a shape class, in order (``("width", "thickness")``)."""
    return tuple(f.name for f in dataclasses.fields(shape))


__all__ = ["SectionShape", "size", "size_names"]
