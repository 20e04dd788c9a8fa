"""``simulation.json``: the MuJoCo run of ``brushdesign simulate`` (and of ``optimize``)
beside the fast model's prediction (format 1).

Layout (SI)::

    {"engine": "mujoco", "engine_version", "name", "duration_s", "settle_s",
     "timestep_s", "friction", "motor_speed_rad_s", "velocity_m_s",
     "timestep_study": [{"timestep_s", "velocity_m_s", ...}],
     "velocity_extrapolated_m_s", "extrapolation", "velocity_range_m_s", "spread_m_s",
     "contact_time_constant_study": [{"time_constant_s", "velocity_m_s", ...}],
     "lateral_velocity_m_s", "yaw_rate_rad_s", "contact_fraction", "stick_fraction",
     "airborne_fraction", "bounce_m", "loaded_inclination_rad", "tips",
     "fast_model": {"velocity_m_s", "model", "regime", ...}, "ratio", "agreement", "mjcf"}

A converged run (``optimize``) adds to each ``timestep_study`` point
``standard_error_m_s``, ``margin_m_s``, ``periods``, ``duration_s`` and
``converged`` (a boolean: False when the time cap stopped the run before its
stopping rule was met); a fixed-window run (``simulate``) has none of them.

Format 1 carries no ``format`` key (the layout from before files were
numbered); a later layout adds ``"format": 2``, which this reader refuses.
The simulation result writes the object; :func:`read_simulation` reads it back
strictly, keeping each number as the file holds it.
"""

from __future__ import annotations

from dataclasses import dataclass

from brushdesign.formats.jsonfile import MAX_RESULT_BYTES
from brushdesign.formats.strict import StrictReader

#: Version of the simulation.json layout (not written while it is 1).
SIMULATION_FORMAT = 1
#: The file's name beside the design.json.
SIMULATION_FILE = "simulation.json"
#: Largest simulation.json read [bytes].
MAX_SIMULATION_BYTES = MAX_RESULT_BYTES


@dataclass(frozen=True)
class SimulationFile:
    """simulation.json as read by :func:`read_simulation` (SI).

    ``timestep_study`` holds ``(timestep, velocity)`` pairs and
    ``contact_study`` ``(time_constant, velocity)`` pairs (a velocity None
    where the run gave none); ``fast_velocity`` is None for a design outside
    the fast model.  ``converged`` is None when no study point carries the key
    (a fixed-window run), else whether every point that does met its stopping rule.
    """

    engine_version: str
    velocity: float
    velocity_range: tuple[float, float]
    velocity_extrapolated: float | None
    extrapolation: str
    timestep: float
    timestep_study: tuple[tuple[float, float | None], ...]
    contact_study: tuple[tuple[float, float | None], ...]
    contact_fraction: float
    stick_fraction: float
    airborne_fraction: float
    friction: float
    duration: float
    settle: float
    fast_velocity: float | None
    fast_model: str
    fast_regime: object
    converged: bool | None = None


def _optional(read: StrictReader, obj: dict, key: str, where: str) -> float | None:
    if read.get(obj, key, where) is None:
        return None
    return float(read.number(obj, key, where))


def _study(read: StrictReader, data: dict, key: str, step: str) -> tuple:
    out = []
    for index, point in enumerate(read.get(data, key, key, list)):
        where = f"{key}[{index}]"
        if not isinstance(point, dict):
            raise read.fail(where, "is not an object")
        out.append(
            (
                read.number(point, step, f"{where}.{step}"),
                _optional(read, point, "velocity_m_s", f"{where}.velocity_m_s"),
            )
        )
    return tuple(out)


def _converged(read: StrictReader, data: dict) -> bool | None:
    flags = []
    for index, point in enumerate(read.get(data, "timestep_study", "timestep_study", list)):
        if isinstance(point, dict) and "converged" in point:
            where = f"timestep_study[{index}].converged"
            flags.append(read.get(point, "converged", where, bool))
    return all(flags) if flags else None


def read_simulation(data: object) -> SimulationFile:
    """The parsed simulation.json object ``data``, checked key by key.

    Raises
    ------
    DesignFileError
        Another format, or a key missing or malformed (named by its path).
    """
    read = StrictReader(SIMULATION_FILE)
    if not isinstance(data, dict):
        raise read.fail("(top level)", "is not a JSON object")
    read.check_format(data, SIMULATION_FORMAT, "simulate", unnumbered=True)
    low, high = read.numbers(data, "velocity_range_m_s", "velocity_range_m_s", 2)
    fast = read.get(data, "fast_model", "fast_model", dict)
    return SimulationFile(
        engine_version=read.get(data, "engine_version", "engine_version", str),
        velocity=float(read.number(data, "velocity_m_s", "velocity_m_s")),
        velocity_range=(low, high),
        velocity_extrapolated=_optional(
            read, data, "velocity_extrapolated_m_s", "velocity_extrapolated_m_s"
        ),
        extrapolation=read.get(data, "extrapolation", "extrapolation", str),
        timestep=read.number(data, "timestep_s", "timestep_s"),
        timestep_study=_study(read, data, "timestep_study", "timestep_s"),
        contact_study=_study(read, data, "contact_time_constant_study", "time_constant_s"),
        contact_fraction=read.number(data, "contact_fraction", "contact_fraction"),
        stick_fraction=read.number(data, "stick_fraction", "stick_fraction"),
        airborne_fraction=read.number(data, "airborne_fraction", "airborne_fraction"),
        friction=read.number(data, "friction", "friction"),
        duration=read.number(data, "duration_s", "duration_s"),
        settle=read.number(data, "settle_s", "settle_s"),
        fast_velocity=_optional(read, fast, "velocity_m_s", "fast_model.velocity_m_s"),
        fast_model=read.get(fast, "model", "fast_model.model", str),
        fast_regime=read.get(fast, "regime", "fast_model.regime", (int, str, type(None))),
        converged=_converged(read, data),
    )
