"""Bristle cross-sections: one frozen dataclass per shape, found by its spec name.

:data:`SHAPES` maps each ``brush.section.shape`` name to its class (see
:class:`~brushdesign.physics.sections.base.SectionShape`); the spec schema reads
its allowed shapes and their size fields from here, and everything that needs
an area, a second moment, a fibre distance, a mass or a hole footprint asks
the shape.  A new shape is one module here plus its line in :data:`SHAPES`.
This package imports nothing of brushdesign but its errors, so the spec layer
can read it.

>>> shape = section_shape("tube", diameter=0.002, thickness=0.0002, width=None)
>>> shape
Tube(diameter=0.002, thickness=0.0002)
>>> shape_class("oval")
Traceback (most recent call last):
...
brushdesign.errors.SpecError: shape: 'oval' is not one of circle, rectangle, tube
"""

from __future__ import annotations

import dataclasses
from typing import Any

from brushdesign.errors import SpecError
from brushdesign.physics.sections.base import SectionShape, size_names
from brushdesign.physics.sections.circle import Circle
from brushdesign.physics.sections.rectangle import Rectangle
from brushdesign.physics.sections.tube import Tube

#: The section shapes by their spec name.
SHAPES: dict[str, type[SectionShape]] = {
    "circle": Circle,
    "rectangle": Rectangle,
    "tube": Tube,
}


def shape_class(name: object) -> type[SectionShape]:
    """The class of the shape called ``name``.

    Raises
    ------
    SpecError
        For a name not in :data:`SHAPES` (path ``shape``).
    """
    if not isinstance(name, str) or name not in SHAPES:
        raise SpecError(f"{name!r} is not one of {', '.join(SHAPES)}", path="shape")
    return SHAPES[name]


def section_shape(name: str, **sizes: Any) -> SectionShape:
    """The shape ``name`` with its sizes taken from ``sizes`` (the others are ignored).

    The sizes may be floats, numpy arrays or CasADi symbols.
    """
    cls = shape_class(name)
    return cls(**{key: sizes.get(key) for key in size_names(cls)})


def of(section: Any, **overrides: Any) -> SectionShape:
    """The shape of a spec ``Section`` (its ``shape`` name and size attributes);
    ``overrides`` replace sizes (a design's bristle diameter, arrays of a batch)."""
    cls = shape_class(section.shape)
    sizes = {key: overrides.get(key, getattr(section, key, None)) for key in size_names(cls)}
    return cls(**sizes)


def variable_sizes(name: str) -> tuple[str, ...]:
    """The sizes of shape ``name`` the optimizer may choose (``("diameter",)``)."""
    return tuple(f.name for f in dataclasses.fields(shape_class(name)) if f.metadata["variable"])


__all__ = [
    "SHAPES",
    "Circle",
    "Rectangle",
    "SectionShape",
    "Tube",
    "of",
    "section_shape",
    "shape_class",
    "size_names",
    "variable_sizes",
]
