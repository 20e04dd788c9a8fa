"""Coverage control of a swarm of forward-only differential-drive brushbots.

Each step (sample time ``dt``, the spec's ``control.step``):

1. the Voronoi cells of all robots inside the rectangle and their centroids
   with the density (:mod:`brushdesign.swarm.coverage`, one triangulation
   for the whole swarm, kept from step to step and repaired by edge flips by
   :class:`brushdesign.swarm.cell_tracking.CellTracker`: the same cells as
   a fresh triangulation up to rounding);
2. the coverage point of each robot is the point ``p_i`` a distance
   ``lookahead`` ahead of its axle (near-identity diffeomorphism, Olfati-Saber
   2002); it is the Voronoi generator and is steered as a single integrator
   with the coverage law ``u = k (C_i - p_i)`` (Cortes et al. 2004),
   saturated at the design's side speed, turned into forward-only side
   speeds ``0 <= v_L, v_R <= v_max`` by the exact box projection of
   :func:`brushdesign.control.diffdrive.sides_for_point_velocity` (solved in
   closed form by :func:`box_projection`).  A target
   behind the robot makes that projection stop both sides (a forward-only
   robot cannot back up), so while the target is farther than the centroidal
   tolerance such a ``u`` is replaced by one of the same size pointing
   sideways toward it: the robot pivots forward to face it.  Within the
   tolerance a robot with its target behind simply waits (turning around
   would swing it by about a track width);
3. each side's speed follows its command through the motor's first-order lag
   (exact for a command held over the step);
4. the robots move as unicycles along an arc with the step's mean side speeds;
5. the safety filter (:mod:`brushdesign.swarm.filters`; it may also change the
   commands before the move).  The default, ``contacts``: bodies are discs of
   ``robot.body_radius``; overlapping pairs are pushed apart along the line of
   centres and robots are kept inside the walls (a projection contact model:
   brushbots bump and slide).  Pairs that still overlap by more than
   ``contact_tolerance`` afterwards are counted as collisions.  Near pairs come
   from a Verlet list (:class:`NeighbourList`), rebuilt with a KD-tree only
   after a robot has moved a body radius (:mod:`brushdesign.swarm.contacts`).

The run stops after ``steps`` steps when given, else when every robot is
within ``tolerance`` of its cell's centroid ("centroidal") or after
``max_steps`` ("step_limit").
"""

from __future__ import annotations

import math
import time
from dataclasses import dataclass, field

import numpy as np

from brushdesign.control.diffdrive import DiffDriveLimits
from brushdesign.errors import SpecError
from brushdesign.physics.brush_sets import unicycle_from_sides
from brushdesign.spec.model import Design
from brushdesign.swarm.cell_tracking import CellTracker
from brushdesign.swarm.contacts import (
    NeighbourList,
    contact_neighbours,
    count_overlaps,
    resolve_contacts,
)
from brushdesign.swarm.coverage import (
    CellMoments,
    Cells,
    Density,
    UniformDensity,
    cell_moments,
    polygons_json,
    rounded_polygons,
    split_polygons,
)
from brushdesign.swarm.filters import DEFAULT_FILTER, FilterContext, filter_entry

__all__ = [
    "MAX_PACKING",
    "NeighbourList",
    "SwarmConfig",
    "SwarmResult",
    "SwarmStepper",
    "advance",
    "box_projection",
    "check_config",
    "contact_neighbours",
    "count_overlaps",
    "coverage_commands",
    "initial_state",
    "points_ahead",
    "resolve_contacts",
    "run_swarm",
]

#: No ``(cos, sin)`` of the headings at hand (the commands kernel computes them).
_NO_TURN = np.empty((0, 2))

#: Largest share of the domain the robots' discs may cover at the start.
MAX_PACKING = 0.5


@dataclass(frozen=True)
class SwarmConfig:
    """Settings of a coverage run (SI).

    Attributes
    ----------
    robots : int                    number of robots, >= 1
    width, height : float  [m]      the domain ``[0, width] x [0, height]``
    density : UniformDensity or GaussianDensity
    steps : int or None             fixed number of steps; ``None``: stopping rule
    seed : int                      seed of ``numpy.random.default_rng`` for the start
    gain : float  [1/s]             ``k`` of ``u = k (C - p)``
    lookahead : float or None [m]   point-ahead distance, below the body radius; default
                                    ``min(track_width / 2, 0.75 body_radius)``
    tolerance : float or None [m]   centroidal tolerance; default
                                    ``min(1 cm, 5 % of sqrt(area / robots))``
    max_steps : int                 step limit of the stopping rule
    step : float or None  [s]       sample time; default the spec's ``control.step``
    contact_tolerance : float [m]   overlap counted as a collision
    frame_budget : int              largest number of saved frames of the paths
    speed_gains : tuple of float or None
        per-robot speed over the nominal design's (built robots differ, see
        :mod:`brushdesign.tolerance`): robot ``i`` moves at ``speed_gains[i]`` times
        the side speeds it is commanded, while the controller plans with the
        nominal limits; None: identical robots
    safety_filter : str             key of :data:`brushdesign.swarm.filters.FILTERS`: what
                                    keeps the robots apart (default the contact model)
    """

    robots: int = 26
    width: float = 1.2
    height: float = 0.8
    density: Density = field(default_factory=UniformDensity)
    steps: int | None = None
    seed: int = 0
    gain: float = 1.0
    lookahead: float | None = None
    tolerance: float | None = None
    max_steps: int = 20000
    step: float | None = None
    contact_tolerance: float = 1e-3
    frame_budget: int = 100
    speed_gains: tuple[float, ...] | None = None
    safety_filter: str = DEFAULT_FILTER

    @property
    def centroid_tolerance(self) -> float:
        """The tolerance of the stopping rule [m]."""
        if self.tolerance is not None:
            return self.tolerance
        return min(0.01, 0.05 * math.sqrt(self.width * self.height / self.robots))


@dataclass(frozen=True)
class SwarmResult:
    """A finished coverage run.

    Attributes
    ----------
    positions : ndarray (n, 2) [m]       final coverage points (points ahead, the generators)
    axles : ndarray (n, 2) [m]           final axle centres (``positions - lookahead * heading``)
    headings : ndarray (n,) [rad]
    costs : ndarray (steps + 1,) [m^4]    locational cost before each step and at the end
    max_centroid_distances : ndarray (steps + 1,) [m]
    moments : CellMoments                 of the final configuration
    cells : Cells                         of the final configuration
    steps : int
    stopped : {"centroidal", "step_limit", "steps"}
    collisions : int                      (step, pair) overlaps beyond the tolerance
    contacts : int                        (step, pair) contacts the model resolved
    frames : dict                         subsampled paths (see :meth:`to_json`)
    config : SwarmConfig
    limits : DiffDriveLimits
    body_radius : float [m]
    lookahead : float [m]
    dt : float [s]                        sample time
    wall_time : float [s]                 time of the simulation loop (not saved)
    """

    positions: np.ndarray
    axles: np.ndarray
    headings: np.ndarray
    costs: np.ndarray
    max_centroid_distances: np.ndarray
    moments: CellMoments
    cells: Cells
    steps: int
    stopped: str
    collisions: int
    contacts: int
    frames: dict
    config: SwarmConfig
    limits: DiffDriveLimits
    body_radius: float
    lookahead: float
    dt: float
    wall_time: float

    def summary_json(self) -> dict:
        """The ``swarm --json`` object (SI, no timing)."""
        config = self.config
        return {
            "robots": config.robots,
            "steps": self.steps,
            "stopped": self.stopped,
            "positions_m": np.round(self.positions, 6).tolist(),
            "axle_positions_m": np.round(self.axles, 6).tolist(),
            "coverage_cost": [float(c) for c in self.costs],
            "max_centroid_distance_m": float(self.max_centroid_distances[-1]),
            "collisions": self.collisions,
            "contacts": self.contacts,
            "centroid_tolerance_m": config.centroid_tolerance,
            "domain_m": [config.width, config.height],
            "density": config.density.to_json(),
            "seed": config.seed,
            "step_s": self.dt,
            "simulated_time_s": self.steps * self.dt,
        }

    def to_json(self) -> dict:
        """Everything the report needs: the summary, robot limits, cells and paths.

        ``frames`` holds ``step``, ``time_s``, ``positions_m`` (coverage points,
        per frame per robot), ``headings_rad`` and, for up to 200 robots,
        ``cells_m`` (the Voronoi polygons of each frame); a robot's body is the
        disc of ``robot.body_radius_m`` about ``position - lookahead_m * (cos, sin)(heading)``.
        """
        out = self.summary_json()
        out["headings_rad"] = np.round(self.headings, 6).tolist()
        out["centroids_m"] = np.round(self.moments.centroids, 6).tolist()
        out["max_centroid_distance_per_step_m"] = [float(d) for d in self.max_centroid_distances]
        out["robot"] = {
            "body_radius_m": self.body_radius,
            "track_width_m": self.limits.track_width,
            "side_speed_max_m_s": self.limits.side_speed_max,
            "time_constant_s": self.limits.time_constant,
            "lookahead_m": self.lookahead,
            "gain_1_s": self.config.gain,
        }
        if self.config.speed_gains is not None:
            out["robot"]["speed_gains"] = [float(g) for g in self.config.speed_gains]
        out["stop_rule"] = {
            "tolerance_m": self.config.centroid_tolerance,
            "max_steps": self.config.max_steps,
            "fixed_steps": self.config.steps,
        }
        out["cells_m"] = polygons_json(self.cells)
        out["frames"] = self.frames
        return out


def _lookahead(config: SwarmConfig, limits: DiffDriveLimits, body_radius: float) -> float:
    if config.lookahead is None:
        return min(0.5 * limits.track_width, 0.75 * body_radius)
    if not 0 < config.lookahead < body_radius:
        raise ValueError(
            f"lookahead must be in (0, body radius {body_radius:g} m), got {config.lookahead!r}"
        )
    return config.lookahead


def points_ahead(axles: np.ndarray, headings: np.ndarray, lookahead: float) -> np.ndarray:
    """Coverage points ``axle + lookahead (cos, sin)(heading)``, shape (n, 2) [m]."""
    return axles + lookahead * np.column_stack([np.cos(headings), np.sin(headings)])


def check_config(config: SwarmConfig, body_radius: float) -> None:
    """Reject settings a run cannot honour.

    Raises
    ------
    SpecError
        Naming ``--robots``, ``--domain`` or ``--steps``.
    """
    if config.robots < 1:
        raise SpecError(f"needs at least 1 robot, got {config.robots}", file="--robots")
    if not (config.width > 2 * body_radius and config.height > 2 * body_radius):
        raise SpecError(
            f"{config.width:g} m x {config.height:g} m is too small for a robot of "
            f"radius {body_radius:g} m",
            file="--domain",
        )
    packing = config.robots * math.pi * body_radius**2 / (config.width * config.height)
    if packing > MAX_PACKING:
        raise SpecError(
            f"{config.robots} robots of radius {body_radius:g} m would cover "
            f"{packing:.0%} of the domain (at most {MAX_PACKING:.0%}); use fewer "
            "robots or a larger --domain",
            file="--robots",
        )
    filter_entry(config.safety_filter)  # an unknown key names --filter
    if config.steps is not None and config.steps < 0:
        raise SpecError(f"must be >= 0, got {config.steps}", file="--steps")
    gains = config.speed_gains
    if gains is not None and (
        len(gains) != config.robots or not all(math.isfinite(g) and g >= 0 for g in gains)
    ):
        raise SpecError(
            f"needs one finite speed gain >= 0 per robot ({config.robots})", file="--heterogeneous"
        )


def initial_state(config: SwarmConfig, body_radius: float) -> tuple[np.ndarray, np.ndarray]:
    """Seeded random start: non-overlapping positions (n, 2) [m] and headings (n,) [rad].

    Positions are drawn uniformly inside the walls (``body_radius`` from
    them) and kept when they clear the robots already placed.
    """
    rng = np.random.default_rng(config.seed)
    low = np.array([body_radius, body_radius])
    high = np.array([config.width, config.height]) - body_radius
    placed = np.empty((0, 2))
    for _ in range(200):
        candidates = rng.uniform(low, high, size=(max(4 * config.robots, 64), 2))
        for candidate in candidates:
            if len(placed) == config.robots:
                break
            if (
                not len(placed)
                or np.min(np.sum((placed - candidate) ** 2, axis=1)) >= (2 * body_radius) ** 2
            ):
                placed = np.vstack([placed, candidate])
        if len(placed) == config.robots:
            return placed, rng.uniform(-math.pi, math.pi, size=config.robots)
    raise SpecError(
        f"could not place {config.robots} robots without overlap; use fewer robots "
        "or a larger --domain",
        file="--robots",
    )


def coverage_commands(
    points,
    headings,
    centroids,
    limits: DiffDriveLimits,
    gain: float,
    lookahead: float,
    turn_distance: float,
) -> np.ndarray:
    """Forward-only side speed commands (n, 2) [m/s] driving coverage points to centroids.

    Parameters
    ----------
    points : array (n, 2) [m]      coverage points (``lookahead`` ahead of the axles)
    headings : array (n,) [rad]
    centroids : array (n, 2) [m]
    limits : DiffDriveLimits
    gain : float [1/s]
    lookahead : float [m]
    turn_distance : float [m]
        A robot whose target is behind it pivots to face it only when the
        target is farther than this; nearer, it waits.
    """
    error = np.asarray(centroids) - points
    ex, ey = error[:, 0], error[:, 1]
    distance = np.hypot(ex, ey)
    speed = np.minimum(gain * distance, limits.side_speed_max)
    scale = speed / np.maximum(distance, 1e-300)
    cos, sin = np.cos(headings), np.sin(headings)
    behind = (ex * cos + ey * sin < 0.0) & (distance > turn_distance)
    side = np.where(ex * -sin + ey * cos >= 0.0, speed, -speed)  # along the left normal
    wanted_x = np.where(behind, -sin * side, ex * scale)
    wanted_y = np.where(behind, cos * side, ey * scale)
    return box_projection(cos, sin, wanted_x, wanted_y, lookahead, limits)


def box_projection(
    cos, sin, wanted_x, wanted_y, lookahead: float, limits: DiffDriveLimits
) -> np.ndarray:
    """Side speeds in ``[0, v_max]^2`` moving the point ahead closest to ``wanted`` (n, 2).

    The exact box QP of :func:`brushdesign.control.diffdrive.project_sides`
    for ``J = point_ahead_jacobian(heading, lookahead, W)``, in closed form:
    ``det J = lookahead / W``, both columns have squared length
    ``1/4 + (lookahead / W)^2`` and their dot product is ``1/4 - (lookahead / W)^2``.
    The unconstrained solution when it is in the box, else the best of the
    four edges (the first of equal costs, in the order of ``project_sides``).

    Parameters
    ----------
    cos, sin : array (n,)              of the headings
    wanted_x, wanted_y : array (n,)    point velocity [m/s]
    lookahead : float [m]
    limits : DiffDriveLimits

    Returns
    -------
    ndarray (n, 2) [m/s]   ``(v_L, v_R)``
    """
    cap = limits.side_speed_max
    k = lookahead / limits.track_width
    left_x, left_y = 0.5 * cos + k * sin, 0.5 * sin - k * cos  # column of v_L
    right_x, right_y = 0.5 * cos - k * sin, 0.5 * sin + k * cos  # column of v_R
    free = np.empty((len(cos), 2))
    free[:, 0] = (right_y * wanted_x - right_x * wanted_y) / k
    free[:, 1] = (left_x * wanted_y - left_y * wanted_x) / k
    inside = ((free >= 0.0) & (free <= cap)).all(axis=1)
    if inside.all():
        return free
    fixed = np.array([0.0, cap, 0.0, cap])[:, None]  # v_L = 0, v_L = cap, v_R = 0, v_R = cap
    fixed_x = np.stack([left_x, left_x, right_x, right_x])
    fixed_y = np.stack([left_y, left_y, right_y, right_y])
    other_x = np.stack([right_x, right_x, left_x, left_x])
    other_y = np.stack([right_y, right_y, left_y, left_y])
    residual_x, residual_y = wanted_x - fixed_x * fixed, wanted_y - fixed_y * fixed
    other = np.clip((other_x * residual_x + other_y * residual_y) / (0.25 + k * k), 0.0, cap)
    error_x, error_y = other_x * other - residual_x, other_y * other - residual_y
    best = np.argmin(error_x * error_x + error_y * error_y, axis=0)
    robots = np.arange(len(cos))
    fixed_value, other_value = fixed[best, 0], other[best, robots]
    edge = np.where(
        best[:, None] < 2,
        np.column_stack([fixed_value, other_value]),
        np.column_stack([other_value, fixed_value]),
    )
    return np.where(inside.reshape(-1, 1), free, edge)


def advance(positions, headings, sides, commands, limits: DiffDriveLimits, dt: float):
    """One step of the motor lag and the unicycle kinematics.

    Each side speed follows ``tau s' = command - s`` exactly over the step; the
    body moves along the arc of the step's mean side speeds.

    Returns
    -------
    positions (n, 2) [m], headings (n,) [rad], sides (n, 2) [m/s] at the end of the step
    """
    tau = limits.time_constant
    decay = math.exp(-dt / tau) if tau > 0 else 0.0
    mean_factor = tau / dt * (1.0 - decay) if tau > 0 else 0.0
    mean = commands + (sides - commands) * mean_factor
    new_sides = commands + (sides - commands) * decay
    v, omega = unicycle_from_sides(mean[:, 0], mean[:, 1], limits.track_width)
    turn = omega * dt
    chord = v * dt * np.sinc(turn / (2.0 * math.pi))  # sin(turn/2) / (turn/2)
    middle = headings + 0.5 * turn
    moved = positions + chord[:, None] * np.column_stack([np.cos(middle), np.sin(middle)])
    return moved, np.mod(headings + turn + math.pi, 2 * math.pi) - math.pi, new_sides


class _Frames:
    """Subsampled paths: every ``stride`` steps, halving the frames when over budget.

    Frames are kept as rounded arrays and turned into lists once, by :meth:`to_json`.
    """

    def __init__(self, budget: int, keep_cells: bool) -> None:
        self.budget = max(budget, 2)
        self.keep_cells = keep_cells
        self.stride = 1
        self.items: list[tuple] = []

    def offer(self, step: int, points, headings, cells: Cells, force: bool = False) -> None:
        """Keep this step's state when it falls on the stride (or ``force``)."""
        if step % self.stride and not force:
            return
        polygons = rounded_polygons(cells) if self.keep_cells else None
        self.items.append((step, np.round(points, 5), np.round(headings, 4), polygons))
        if len(self.items) > self.budget:
            self.stride *= 2
            self.items = [item for item in self.items if item[0] % self.stride == 0]

    def offer_last(self, step: int, points, headings, cells: Cells) -> None:
        """Make sure the final state is the last frame."""
        if not self.items or self.items[-1][0] != step:
            self.offer(step, points, headings, cells, force=True)

    def to_json(self, dt: float) -> dict:
        """Frames as parallel lists."""
        out = {
            "step": [item[0] for item in self.items],
            "time_s": [round(item[0] * dt, 9) for item in self.items],
            "positions_m": [item[1].tolist() for item in self.items],
            "headings_rad": [item[2].tolist() for item in self.items],
        }
        if self.keep_cells:
            out["cells_m"] = [split_polygons(*item[3]) for item in self.items]
        return out


class SwarmStepper:
    """The work of one step of :func:`run_swarm`, and what it keeps from step to step.

    Parameters
    ----------
    config : SwarmConfig
    limits : DiffDriveLimits
    radius : float [m]       body radius
    lookahead : float [m]
    dt : float [s]           sample time
    fused : bool             the per-robot passes (points ahead, coverage law, motor lag,
                             arc, contacts) in the compiled loops of
                             :mod:`brushdesign.swarm.kernels`; False: the numpy passes (the
                             reference the tests compare them with)
    """

    def __init__(
        self,
        config: SwarmConfig,
        limits: DiffDriveLimits,
        radius: float,
        lookahead: float,
        dt: float,
        fused: bool = True,
    ) -> None:
        from brushdesign.swarm.kernels import kernels

        self.kernels = kernels() if fused else None
        self.config = config
        self.limits = limits
        self.radius = radius
        self.lookahead = lookahead
        self.dt = dt
        context = FilterContext(
            radius,
            config.width,
            config.height,
            config.contact_tolerance,
            lookahead,
            limits.track_width,
            limits.side_speed_max,
            dt,
            fused=self.kernels is not None,
        )
        self.filter = filter_entry(config.safety_filter).factory(context)
        self.tracker = CellTracker(config.width, config.height, fused=fused)
        self._turn: tuple[np.ndarray, np.ndarray] | None = None
        #: the filter hands the coverage law's commands on unchanged (one compiled move call)
        self._passes_commands = bool(getattr(self.filter, "passes_commands", False))
        gains = config.speed_gains if config.speed_gains is not None else ()
        self._gains = np.asarray(gains, float)
        tau = limits.time_constant
        self._decay = math.exp(-dt / tau) if tau > 0 else 0.0
        self._mean_factor = tau / dt * (1.0 - self._decay) if tau > 0 else 0.0

    def points(self, axles: np.ndarray, headings: np.ndarray) -> np.ndarray:
        """The coverage points (n, 2) [m]: :func:`points_ahead`."""
        if self.kernels is None:
            return points_ahead(axles, headings, self.lookahead)
        out = np.empty((len(headings), 2))
        turn = np.empty((len(headings), 2))
        self.kernels[0](axles, headings, self.lookahead, out, turn)
        self._turn = (headings, turn)  # (cos, sin) of these headings, for the commands
        return out

    def partition(self, points: np.ndarray) -> tuple[Cells, CellMoments]:
        """Voronoi cells of the coverage points (n, 2) [m] and their moments.

        The cells come from :class:`~brushdesign.swarm.cell_tracking.CellTracker`,
        which keeps the triangulation from step to step.
        """
        cells = self.tracker.cells(points)
        density = self.config.density
        if self.tracker.moments is not None and isinstance(density, UniformDensity):
            return cells, CellMoments(*self.tracker.uniform_moments(cells))
        return cells, cell_moments(cells, density)

    def move(self, axles, headings, sides, points, centroids) -> tuple:
        """Coverage law, safety filter, motor lag, unicycle arc over one step.

        The filter (:attr:`filter`, from ``config.safety_filter``) may change the
        commands before the move and places the bodies after it.

        Returns
        -------
        axles (n, 2) [m], headings (n,) [rad], sides (n, 2) [m/s], contacts : int, collisions : int
        """
        config = self.config
        if self.kernels is not None:
            return self._move_fused(axles, headings, sides, points, centroids)
        commands = coverage_commands(
            points,
            headings,
            centroids,
            self.limits,
            config.gain,
            self.lookahead,
            config.centroid_tolerance,
        )
        commands = self.filter.commands(axles, headings, commands)
        if config.speed_gains is not None:  # each built robot answers its commands differently
            commands = commands * np.asarray(config.speed_gains)[:, None]
        axles, headings, sides = advance(axles, headings, sides, commands, self.limits, self.dt)
        axles, contacts, collisions = self.filter.positions(axles)
        return axles, headings, sides, contacts, collisions

    def _move_fused(self, axles, headings, sides, points, centroids) -> tuple:
        """:meth:`move` with the compiled passes (the same arithmetic, robot by robot)."""
        assert self.kernels is not None  # only called with the kernels
        commands_kernel, advance_kernel = self.kernels[1], self.kernels[2]
        config, limits = self.config, self.limits
        known = self._turn
        if self._passes_commands and known is not None and known[0] is headings:
            # commands and move in one compiled call: the filter leaves the commands as they are
            axles, headings, sides = self.kernels[4](
                points,
                headings,
                centroids,
                config.gain,
                limits.side_speed_max,
                self.lookahead,
                limits.track_width,
                config.centroid_tolerance,
                known[1],
                axles,
                sides,
                self._gains,
                self._decay,
                self._mean_factor,
                self.dt,
            )
            axles, contacts, collisions = self.filter.positions(axles)
            return axles, headings, sides, contacts, collisions
        commands = np.empty((len(headings), 2))
        known = self._turn
        turn = known[1] if known is not None and known[0] is headings else _NO_TURN
        commands_kernel(
            np.ascontiguousarray(points, dtype=float),
            headings,
            np.ascontiguousarray(centroids, dtype=float),
            config.gain,
            limits.side_speed_max,
            self.lookahead,
            limits.track_width,
            config.centroid_tolerance,
            commands,
            turn,
        )
        commands = self.filter.commands(axles, headings, commands)
        gains = np.asarray(config.speed_gains if config.speed_gains is not None else (), float)
        tau, dt = limits.time_constant, self.dt
        decay = math.exp(-dt / tau) if tau > 0 else 0.0
        mean_factor = tau / dt * (1.0 - decay) if tau > 0 else 0.0
        axles, headings, sides = axles.copy(), headings.copy(), sides.copy()
        advance_kernel(
            axles,
            headings,
            sides,
            np.ascontiguousarray(commands, dtype=float),
            gains,
            decay,
            mean_factor,
            limits.track_width,
            dt,
        )
        axles, contacts, collisions = self.filter.positions(axles)
        return axles, headings, sides, contacts, collisions


def run_swarm(design: Design, config: SwarmConfig | None = None) -> SwarmResult:
    """Run coverage control with a swarm of copies of a differential-drive design.

    Parameters
    ----------
    design : Design
        A fixed design whose layout is ``differential``.
    config : SwarmConfig, optional

    Returns
    -------
    SwarmResult

    Raises
    ------
    SpecError
        Layout not differential (``robot.layout``), or settings that cannot
        be honoured (see :func:`check_config`).
    """
    config = config or SwarmConfig()
    limits = DiffDriveLimits.from_design(design)
    radius = float(design.spec.robot.body_radius)
    check_config(config, radius)
    dt = config.step if config.step is not None else float(design.spec.control.step)
    lookahead = _lookahead(config, limits, radius)
    stepper = SwarmStepper(config, limits, radius, lookahead, dt)
    tolerance = config.centroid_tolerance
    axles, headings = initial_state(config, radius)
    sides = np.zeros((config.robots, 2))
    frames = _Frames(config.frame_budget, keep_cells=config.robots <= 200)
    costs, distances = [], []
    collisions = contacts = 0
    limit = config.steps if config.steps is not None else config.max_steps
    started = time.perf_counter()
    step = 0
    while True:
        points = stepper.points(axles, headings)
        cells, moments = stepper.partition(points)
        costs.append(moments.cost)
        distances.append(float(np.max(moments.centroid_distances(points))))
        frames.offer(step, points, headings, cells)
        if config.steps is None and distances[-1] < tolerance:
            stopped = "centroidal"
            break
        if step >= limit:
            stopped = "steps" if config.steps is not None else "step_limit"
            break
        axles, headings, sides, touching, overlapping = stepper.move(
            axles, headings, sides, points, moments.centroids
        )
        contacts += touching
        collisions += overlapping
        step += 1
    wall_time = time.perf_counter() - started
    frames.offer_last(step, points, headings, cells)
    return SwarmResult(
        points,
        axles,
        headings,
        np.array(costs),
        np.array(distances),
        moments,
        cells,
        step,
        stopped,
        collisions,
        contacts,
        frames.to_json(dt),
        config,
        limits,
        radius,
        lookahead,
        dt,
        wall_time,
    )
