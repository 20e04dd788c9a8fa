"""The tracking controllers: a protocol, and one registry entry per controller.

Each :class:`ControllerEntry` gives a controller's key (the name in
``tracking.json`` and ``brushdesign track --controller``), its human label, the
colour of its curves in the report and a factory.  The track CLI's choices,
the report's labels and colours and :func:`~brushdesign.control.simulate.simulate_tracking`
all read :data:`CONTROLLERS`; a new controller is one module (a class that
follows :class:`TrackingController`) plus one entry here.

:func:`~brushdesign.control.simulate.simulate_tracking` runs the loop: each
control period it measures the simulated robot (noise, latency), asks the
controller for a :class:`Command`, and applies it to the plant.  The
controller is built once per run by its factory from a :class:`LoopContext`.

This module imports nothing heavy: the factories import their controller
modules when called.

Examples
--------
>>> [entry.key for entry in CONTROLLERS.values()]
['mpc', 'offset-free', 'point']
>>> controller_entry("point").colour
'#d9480f'
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from typing import Any, Protocol

import numpy as np

from brushdesign.errors import SpecError


@dataclass(frozen=True)
class LoopContext:
    """What a controller of one closed-loop run is built from (SI).

    Attributes
    ----------
    layout : str            ``"differential"`` or ``"holonomic"``
    design : Design         from :func:`~brushdesign.control.simulate.tracking_design`
    trajectory : Trajectory the reference
    plant : PlantSettings   the simulated robot (its latency and noise, for estimators)
    step : float [s]        control period
    horizon : int           the spec's MPC horizon (steps)
    times : ndarray (n,)    the control instants of the run [s]
    setup : HolonomicSetup or None           holonomic: geometry, speed map, MPC config, laws
    limits : DiffDriveLimits or None         differential: side speeds, track width, speed map
    config : DiffDriveMPCConfig or None      differential: the MPC's problem size and limits
    reference_states : ndarray (n + N, 3) or None  differential: reference poses
    reference_sides : ndarray (n + N, 2) or None   differential: reference side speeds [m/s]
    heading_noise : float [rad]   differential: standard deviation of the heading measurement
    recorder : list or None       where the plain MPC records its inputs (codegen checks)
    """

    layout: str
    design: Any
    trajectory: Any
    plant: Any
    step: float
    horizon: int
    times: np.ndarray
    setup: Any = None
    limits: Any = None
    config: Any = None
    reference_states: Any = None
    reference_sides: Any = None
    heading_noise: float = 0.0
    recorder: list | None = None


@dataclass(frozen=True)
class Command:
    """One control period's output.

    Differential drive: ``sides`` (2,) [m/s].  Holonomic: ``omega`` [rad/s] and
    ``cranks`` (3,) [rad].  ``solver_time`` [s] and ``iterations`` are the QP
    solver's (0 without one); ``wall_time`` [s] the controller's own timing of the
    step, None to let the loop time the call; ``saturated`` whether a limit acted.
    """

    sides: Any = None
    omega: float = 0.0
    cranks: Any = None
    solver_time: float = 0.0
    iterations: int = 0
    wall_time: float | None = None
    saturated: bool = False


class TrackingController(Protocol):
    """A controller of the closed loop.

    ``description`` is one line saved in tracking.json; ``solves_qp`` whether
    its per-step solver iterations are saved; ``infeasible_steps`` and
    ``saturated_steps`` are counted over the run.
    """

    description: str
    solves_qp: bool

    @property
    def infeasible_steps(self) -> int: ...

    @property
    def saturated_steps(self) -> int: ...

    def command(self, k: int, t: float, measured: np.ndarray, heading: float) -> Command:
        """The command of step ``k`` at time ``t`` [s] from the measured position
        (holonomic, (2,)) or pose (differential, (3,)); ``heading`` [rad] is the
        robot's heading the actuation is resolved in (holonomic)."""
        ...


@dataclass(frozen=True)
class ControllerEntry:
    """One controller: key, human label, colour of its curves and factory."""

    key: str
    label: str
    colour: str
    factory: Callable[[LoopContext], TrackingController]


def _mpc(context: LoopContext) -> TrackingController:
    from brushdesign.control.tracking_controllers import ModelMPCController

    return ModelMPCController(context)


def _offset_free(context: LoopContext) -> TrackingController:
    from brushdesign.control.tracking_controllers import OffsetFreeController

    return OffsetFreeController(context)


def _point(context: LoopContext) -> TrackingController:
    from brushdesign.control.tracking_controllers import PointController

    return PointController(context)


#: key -> entry, in the order the controllers run and are listed.
CONTROLLERS: dict[str, ControllerEntry] = {
    entry.key: entry
    for entry in (
        ControllerEntry("mpc", "MPC (model only)", "#0b6bcb", _mpc),
        ControllerEntry(
            "offset-free",
            "offset-free MPC (estimates gain error and disturbance)",
            "#2f9e44",
            _offset_free,
        ),
        ControllerEntry("point", "point tracking (the paper's baseline)", "#d9480f", _point),
    )
}


def controller_entry(key: str) -> ControllerEntry:
    """The entry of ``key``.

    Raises
    ------
    SpecError
        Naming ``--controller`` for a key that is not registered.
    """
    if key not in CONTROLLERS:
        raise SpecError(
            f"unknown controller {key!r}; one of {', '.join(CONTROLLERS)}", path="--controller"
        )
    return CONTROLLERS[key]


def controller_choices() -> dict[str, tuple[str, ...]]:
    """``--controller`` choices: each controller, ``both`` (mpc and point) and ``all``."""
    return {
        **{key: (key,) for key in CONTROLLERS},
        "both": ("mpc", "point"),
        "all": tuple(CONTROLLERS),
    }
