"""Swarm safety filters: what keeps the robots apart, behind one protocol and a registry.

A filter acts twice in every step of :class:`~brushdesign.swarm.stepper.SwarmStepper`:
:meth:`SafetyFilter.commands` may change the side-speed commands before the robots
move (collision avoidance), and :meth:`SafetyFilter.positions` takes the axle
centres after the move and returns where the bodies end up, with the number of
pairs in contact and of pairs still overlapping beyond ``contact_tolerance``
(counted as collisions).

:data:`FILTERS` maps each key (the choices of ``swarm --filter``) to its entry; a
new filter is one module with a factory ``factory(context) -> SafetyFilter`` and
one line here.  ``contacts`` (the default) is the projection contact model of
:mod:`brushdesign.swarm.contacts`: commands unchanged, overlapping bodies pushed
apart along their line of centres and kept inside the walls.

Examples
--------
>>> sorted(FILTERS)
['contacts']
>>> filter_entry("contacts").description
'projection contact model: overlapping bodies pushed apart, walls kept'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Protocol

import numpy as np

from brushdesign.errors import SpecError

__all__ = [
    "DEFAULT_FILTER",
    "FILTERS",
    "ContactFilter",
    "FilterContext",
    "FilterEntry",
    "SafetyFilter",
    "filter_entry",
]


@dataclass(frozen=True)
class FilterContext:
    """What a filter may know of the run (SI).

    Attributes
    ----------
    radius : float [m]              body radius (the bodies are discs)
    width, height : float [m]       the domain ``[0, width] x [0, height]``
    contact_tolerance : float [m]   overlap counted as a collision
    lookahead : float [m]           coverage point ahead of the axle
    track_width : float [m]
    side_speed_max : float [m/s]    largest side speed
    dt : float [s]                  sample time
    fused : bool                    use the compiled passes of :mod:`brushdesign.swarm.kernels`
                                    (same numbers; False: the numpy reference)
    """

    radius: float
    width: float
    height: float
    contact_tolerance: float
    lookahead: float
    track_width: float
    side_speed_max: float
    dt: float
    fused: bool = True


class SafetyFilter(Protocol):
    """One swarm safety filter (see the module docstring)."""

    def commands(self, axles: np.ndarray, headings: np.ndarray, sides: np.ndarray) -> np.ndarray:
        """Side-speed commands (n, 2) [m/s] the robots are given, from the coverage law's."""
        ...

    def positions(self, axles: np.ndarray) -> tuple[np.ndarray, int, int]:
        """Axle centres (n, 2) [m] after the move -> ``(axles, contacts, collisions)``."""
        ...


@dataclass(frozen=True)
class FilterEntry:
    """A registered filter: a one-line description and its factory."""

    description: str
    factory: Callable[[FilterContext], SafetyFilter]


class ContactFilter:
    """The projection contact model (:func:`~brushdesign.swarm.contacts.resolve_contacts`).

    Keeps one Verlet neighbour list from step to step; commands pass unchanged.
    """

    @property
    def passes_commands(self) -> bool:
        """Whether :meth:`commands` returns its input (the stepper may then skip the call);
        False in a subclass that overrides it."""
        return type(self).commands is ContactFilter.commands

    def __init__(self, context: FilterContext) -> None:
        from brushdesign.swarm.contacts import contact_neighbours

        self.context = context
        self.neighbours = contact_neighbours(context.radius)

    def commands(self, axles: np.ndarray, headings: np.ndarray, sides: np.ndarray) -> np.ndarray:
        return sides

    def positions(self, axles: np.ndarray) -> tuple[np.ndarray, int, int]:
        from brushdesign.swarm.contacts import count_overlaps, resolve_contacts
        from brushdesign.swarm.kernels import kernels

        c = self.context
        compiled = kernels() if c.fused else None
        if compiled is not None:
            return _fused_contacts(compiled, self.neighbours, axles, c)
        axles, contacts = resolve_contacts(
            axles, c.radius, c.width, c.height, neighbours=self.neighbours
        )
        collisions = count_overlaps(axles, c.radius, c.contact_tolerance, self.neighbours)
        return axles, contacts, collisions


def _fused_contacts(compiled, neighbours, axles, c: FilterContext) -> tuple[np.ndarray, int, int]:
    """:func:`resolve_contacts` then :func:`count_overlaps` with the compiled passes.

    The clip, the passes and the overlap count run in one compiled call until done
    or until some robot has moved half the neighbour list's skin; then the list is
    rebuilt here (KD-tree) and the passes go on from where they stopped, as the
    numpy loop does.
    """
    count_within, incidence, passes = compiled[3], compiled[5], compiled[6]
    low_x = low_y = float(c.radius)
    high_x, high_y = float(c.width) - c.radius, float(c.height) - c.radius
    positions = np.array(axles, dtype=float)
    anchor = neighbours.anchor
    if anchor is None or len(anchor) != len(positions):
        positions = np.clip(positions, [low_x, low_y], [high_x, high_y])
        neighbours.rebuild(positions)
    reach2 = (2 * c.radius * (1 - 1e-12)) ** 2
    overlap2 = (2 * c.radius - c.contact_tolerance) ** 2
    half_skin2 = (0.5 * neighbours.skin) ** 2
    start, contacts = 0, -1
    while True:
        kept = neighbours.derived  # each robot's pairs, built once per list
        if kept is None or len(kept[0]) != len(positions) + 1:
            kept = neighbours.derived = incidence(len(positions), neighbours.pairs)
        start, first, done, collisions = passes(
            positions,
            neighbours.pairs,
            kept[0],
            kept[1],
            neighbours.anchor,
            half_skin2,
            reach2,
            c.radius,
            low_x,
            low_y,
            high_x,
            high_y,
            start,
            50,
            overlap2,
        )
        contacts = first if contacts < 0 else contacts
        if done:
            break
        neighbours.rebuild(positions)
    if collisions < 0:  # some robot ended half the skin away: count over a new list
        collisions = count_within(positions, neighbours.rebuild(positions), overlap2)
    return positions, max(contacts, 0), int(collisions)


#: Every swarm safety filter, by the key ``swarm --filter`` takes.
FILTERS: dict[str, FilterEntry] = {
    "contacts": FilterEntry(
        "projection contact model: overlapping bodies pushed apart, walls kept", ContactFilter
    ),
}
#: The filter of a run that names none.
DEFAULT_FILTER = "contacts"


def filter_entry(name: str) -> FilterEntry:
    """The registered filter ``name``.

    Raises
    ------
    SpecError
        Naming ``--filter`` and the known keys.
    """
    try:
        return FILTERS[name]
    except KeyError:
        raise SpecError(
            f"unknown safety filter {name!r}; known: {', '.join(FILTERS)}", file="--filter"
        ) from None
