"""Readers for the tracking and swarm results, exactly as their commands write them.

``tracking.json`` is :func:`brushdesign.cli.track.tracking_json` (format 2) and
``swarm.json`` is :meth:`brushdesign.control.swarm.SwarmResult.to_json`.  The
readers take the keys those functions write and no others: a missing or
malformed key raises :class:`~brushdesign.errors.DesignFileError` naming it,
so a change of either writer that the report does not follow fails loudly
(and its test) instead of leaving a section quietly empty.
"""

from __future__ import annotations

import math

from brushdesign.errors import DesignFileError

#: Most points drawn per figure (longer series are thinned evenly).
MAX_POINTS = 60_000
#: The tracking.json layout these readers take.
TRACKING_FORMAT = 2
#: Controller figures every saved run carries.
CONTROLLER_STATS = ("rms_error_m", "max_error_m", "final_error_m", "steps", "infeasible_steps",
                    "saturated_steps", "outside_validity_substeps")
#: Wall-clock figures saved only by ``track --save-timings``.
TIMING_STATS = ("solve_time_median_s", "solve_time_p95_s")
#: Scalars of swarm.json shown as the section's table.
SWARM_STATS = ("robots", "steps", "stopped", "simulated_time_s", "step_s",
               "max_centroid_distance_m", "centroid_tolerance_m", "collisions", "contacts",
               "seed")


class _Reader:
    """Strict access to one JSON file; errors name the file and the key path."""

    def __init__(self, file: str) -> None:
        self.file = file

    def fail(self, where: str, message: str) -> DesignFileError:
        return DesignFileError(message, path=where, file=self.file)

    def get(self, obj: dict, key: str, where: str, kind: type | tuple = object) -> object:
        if not isinstance(obj, dict) or key not in obj:
            raise self.fail(where, "is missing")
        value = obj[key]
        if not isinstance(value, kind):
            raise self.fail(where, f"has the wrong type ({type(value).__name__})")
        return value

    def number(self, obj: dict, key: str, where: str) -> float:
        value = self.get(obj, key, where)
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
                value):
            raise self.fail(where, f"is not a finite number ({value!r})")
        return value

    def numbers(self, obj: dict, key: str, where: str, length: int | None = None) -> list:
        values = self.get(obj, key, where, list)
        if not values or (length is not None and len(values) != length):
            raise self.fail(where, f"has {len(values)} values, expected "
                            f"{length if length is not None else 'at least one'}")
        for value in values:
            if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
                    value):
                raise self.fail(where, f"holds {value!r}, not a finite number")
        return [float(v) for v in values]

    def polygons(self, value: object, where: str) -> list[tuple[list[float], list[float]]]:
        """``[[[x, y], ...], ...]`` as a list of ``(xs, ys)``."""
        if not isinstance(value, list):
            raise self.fail(where, "is not a list of polygons")
        out = []
        for index, polygon in enumerate(value):
            out.append(self.pairs(polygon, f"{where}[{index}]"))
        return out

    def pairs(self, value: object, where: str) -> tuple[list[float], list[float]]:
        """``[[x, y], ...]`` as ``(xs, ys)``."""
        if not isinstance(value, list) or not all(
                isinstance(p, list) and len(p) == 2 for p in value):
            raise self.fail(where, "is not a list of [x, y] pairs")
        xs = self.numbers({"x": [p[0] for p in value]}, "x", where) if value else []
        ys = self.numbers({"y": [p[1] for p in value]}, "y", where) if value else []
        return xs, ys


def number(value: object) -> float | None:
    """A finite float, or None."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def thin(values: list, limit: int) -> list:
    """Every k-th element so that at most ``limit`` remain (last element kept)."""
    if len(values) <= limit:
        return values
    stride = math.ceil(len(values) / limit)
    kept = values[::stride]
    return kept if kept[-1] is values[-1] else [*kept, values[-1]]


def tracking_runs(data: dict) -> list[dict]:
    """tracking.json as a list of runs, one per reference speed.

    Returns
    -------
    list of dict
        ``{"speed_m_s", "trajectory", "limits", "t", "reference": (xs, ys),
        "controllers": {name: {"xy": (xs, ys), "error", "iterations",
        "solve_times", "stats"}}}``; ``iterations`` (OSQP iterations per step)
        and ``solve_times`` [s] are None where the file has none; ``stats``
        holds :data:`CONTROLLER_STATS` and any of :data:`TIMING_STATS` saved.

    Raises
    ------
    DesignFileError
        Another format, or a key missing or malformed (named by its path).
    """
    read = _Reader("tracking.json")
    version = data.get("format") if isinstance(data, dict) else None
    if version != TRACKING_FORMAT:
        raise read.fail("format", f"is {version!r}, this report reads format "
                        f"{TRACKING_FORMAT}: re-run 'brushdesign track'")
    trajectory = read.get(data, "trajectory", "trajectory", str)
    runs = []
    for index, item in enumerate(read.get(data, "runs", "runs", list)):
        runs.append(_tracking_run(read, item, f"runs[{index}]", trajectory))
    if not runs:
        raise read.fail("runs", "is empty")
    return runs


def _tracking_run(read: _Reader, item: dict, where: str, trajectory: str) -> dict:
    t = read.numbers(item, "t_s", f"{where}.t_s")
    n = len(t)
    reference = (read.numbers(item, "reference_x_m", f"{where}.reference_x_m", n),
                 read.numbers(item, "reference_y_m", f"{where}.reference_y_m", n))
    controllers = {}
    for name, ctrl in read.get(item, "controllers", f"{where}.controllers", dict).items():
        at = f"{where}.controllers.{name}"
        stats = {key: read.number(ctrl, key, f"{at}.{key}") for key in CONTROLLER_STATS}
        steps = int(stats["steps"])
        stats.update({key: read.number(ctrl, key, f"{at}.{key}") for key in TIMING_STATS
                      if key in ctrl})
        controllers[str(name)] = {
            "xy": (read.numbers(ctrl, "x_m", f"{at}.x_m", n),
                   read.numbers(ctrl, "y_m", f"{at}.y_m", n)),
            "error": read.numbers(ctrl, "error_m", f"{at}.error_m", n),
            "iterations": (read.numbers(ctrl, "solver_iterations", f"{at}.solver_iterations",
                                        steps) if "solver_iterations" in ctrl else None),
            "solve_times": (read.numbers(ctrl, "solve_times_s", f"{at}.solve_times_s", steps)
                            if "solve_times_s" in ctrl else None),
            "stats": stats,
        }
    if not controllers:
        raise read.fail(f"{where}.controllers", "is empty")
    return {"speed_m_s": read.number(item, "speed_m_s", f"{where}.speed_m_s"),
            "trajectory": trajectory,
            "limits": read.get(item, "limits", f"{where}.limits", dict),
            "t": t, "reference": reference, "controllers": controllers}


def swarm_run(data: dict) -> dict:
    """swarm.json: final cells, robot paths, start and final positions, cost, domain.

    Returns
    -------
    dict
        ``{"cells": [(xs, ys)], "paths": [(xs, ys)] (one per robot, thinned),
        "start": (xs, ys), "final": (xs, ys), "cost": list, "domain": (width,
        height) [m], "stats": {key: value for SWARM_STATS}}``.

    Raises
    ------
    DesignFileError
        A key missing or malformed (named by its path).
    """
    read = _Reader("swarm.json")
    robots = int(read.number(data, "robots", "robots"))
    cells = read.polygons(read.get(data, "cells_m", "cells_m", list), "cells_m")
    frames = read.get(data, "frames", "frames", dict)
    history = read.get(frames, "positions_m", "frames.positions_m", list)
    steps = [read.pairs(frame, f"frames.positions_m[{k}]") for k, frame in enumerate(history)]
    if not steps or any(len(xs) != robots for xs, _ in steps):
        raise read.fail("frames.positions_m", f"needs frames of {robots} positions each")
    budget = max(MAX_POINTS // max(robots, 1), 2)
    paths = [(thin([s[0][r] for s in steps], budget), thin([s[1][r] for s in steps], budget))
             for r in range(robots)]
    width, height = read.numbers(data, "domain_m", "domain_m", 2)
    return {
        "cells": cells,
        "paths": paths,
        "start": (steps[0][0], steps[0][1]),
        "final": read.pairs(read.get(data, "positions_m", "positions_m"), "positions_m"),
        "cost": read.numbers(data, "coverage_cost", "coverage_cost"),
        "domain": (width, height),
        "stats": {key: read.get(data, key, key, (int, float, str)) for key in SWARM_STATS},
    }
