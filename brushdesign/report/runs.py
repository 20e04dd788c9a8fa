"""Readers for the tracking and swarm results, tolerant of their exact shape.

``tracking.json`` and ``swarm.json`` are written by ``brushdesign track`` and
``brushdesign swarm``.  These readers accept the shapes those commands write
(and a few close variants), keep only finite numbers, and return None for a
part they cannot find, so a section can say what is missing.
"""

from __future__ import annotations

import math
from collections.abc import Sequence

#: Most points drawn per figure (longer series are thinned evenly).
MAX_POINTS = 60_000


def number(value: object) -> float | None:
    """A finite float, or None."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        return None
    value = float(value)
    return value if math.isfinite(value) else None


def numbers(value: object) -> list[float] | None:
    """A list of finite floats (non-finite entries become None), or None if not a list."""
    if not isinstance(value, list) or not value:
        return None
    out = [number(v) for v in value]
    return out if any(v is not None for v in out) else None


def first(obj: object, names: Sequence[str]) -> object:
    """The value of the first of ``names`` present in a dict (None otherwise)."""
    if not isinstance(obj, dict):
        return None
    for name in names:
        if name in obj:
            return obj[name]
    return None


def points(value: object) -> tuple[list[float], list[float]] | None:
    """``[[x, y, ...], ...]`` as ``(xs, ys)``, or None."""
    if not isinstance(value, list) or not value:
        return None
    xs, ys = [], []
    for item in value:
        if not isinstance(item, (list, tuple)) or len(item) < 2:
            return None
        xs.append(number(item[0]))
        ys.append(number(item[1]))
    return xs, ys


def xy(obj: object) -> tuple[list[float], list[float]] | None:
    """Planar positions of a trajectory dict: ``x``/``y`` lists or a list of pairs."""
    if isinstance(obj, list):
        return points(obj)
    xs = numbers(first(obj, ("x", "x_m")))
    ys = numbers(first(obj, ("y", "y_m")))
    if xs is not None and ys is not None and len(xs) == len(ys):
        return xs, ys
    return points(first(obj, ("positions_m", "position_m", "positions", "path", "xy", "pose",
                               "poses", "states")))


def times(obj: object) -> list[float] | None:
    """The time stamps of a trajectory dict [s]."""
    return numbers(first(obj, ("t", "t_s", "time_s", "time", "times")))


def thin(values: list, limit: int) -> list:
    """Every k-th element so that at most ``limit`` remain (last element kept)."""
    if len(values) <= limit:
        return values
    stride = math.ceil(len(values) / limit)
    kept = values[::stride]
    return kept if kept[-1] is values[-1] else [*kept, values[-1]]


def tracking_runs(data: dict) -> list[dict]:
    """Normalize tracking.json into a list of runs.

    Each run is ``{"speed_m_s", "trajectory", "reference": {"t","x","y"} or None,
    "controllers": {name: {"t","x","y","error","solve_times", "stats": {...}}}}``.
    """
    raw = first(data, ("runs", "experiments", "speeds"))
    if isinstance(raw, dict):
        raw = list(raw.values())
    if not isinstance(raw, list):
        raw = [data]
    runs = []
    for item in raw:
        if isinstance(item, dict) and isinstance(item.get("controllers"), dict):
            runs.append(_run(item, data))
    return runs


def _reference(item: dict, top: dict) -> dict | None:
    """The reference as ``{"t", "xy"}``: a nested dict or ``reference_x_m``/``_y_m`` lists."""
    for holder in (item, top):
        nested = first(holder, ("reference", "ref"))
        if nested is not None and xy(nested) is not None:
            return {"t": times(nested) or times(holder), "xy": xy(nested)}
        xs, ys = numbers(holder.get("reference_x_m")), numbers(holder.get("reference_y_m"))
        if xs is not None and ys is not None and len(xs) == len(ys):
            return {"t": times(holder), "xy": (xs, ys)}
    return None


def _run(item: dict, top: dict) -> dict:
    shared_t = times(item) or times(top)
    controllers = {}
    for name, ctrl in item["controllers"].items():
        if not isinstance(ctrl, dict):
            continue
        path = xy(first(ctrl, ("trajectory", "path", "states")) or ctrl)
        controllers[str(name)] = {
            "t": times(ctrl) or times(first(ctrl, ("trajectory",))) or shared_t,
            "xy": path,
            "error": numbers(first(ctrl, ("error", "error_m", "tracking_error_m", "errors"))),
            "solve_times": numbers(first(ctrl, ("solve_times", "solve_times_s", "solve_time_s",
                                                "step_times_s"))),
            "stats": {key: value for key, value in ctrl.items()
                      if number(value) is not None},
        }
    return {
        "speed_m_s": number(first(item, ("speed_m_s", "speed"))) or number(top.get("speed_m_s")),
        "trajectory": _text(first(item, ("trajectory", "shape"))) or _text(top.get("trajectory")),
        "reference": _reference(item, top),
        "controllers": controllers,
    }


def _text(value: object) -> str:
    return value if isinstance(value, str) else ""


def swarm_run(data: dict) -> dict:
    """Normalize swarm.json: cells, paths, start/final positions, cost, domain."""
    cells = []
    for cell in first(data, ("cells", "cells_m", "final_cells", "voronoi")) or []:
        polygon = points(first(cell, ("polygon", "vertices")) if isinstance(cell, dict) else cell)
        if polygon is not None:
            cells.append(polygon)
    paths = []
    raw_paths = first(data, ("paths", "paths_m", "trajectories"))
    if isinstance(raw_paths, list):
        for path in raw_paths:
            pair = points(path) if isinstance(path, list) else xy(path)
            if pair is not None:
                paths.append(pair)
    frames = data.get("frames") if isinstance(data.get("frames"), dict) else {}
    history = first(frames, ("positions_m",)) or first(
        data, ("positions_history_m", "history", "positions_over_time"))
    if not paths and isinstance(history, list) and history and isinstance(history[0], list):
        steps = [points(step) for step in history]
        steps = [s for s in steps if s is not None]
        if steps:
            robots = min(len(s[0]) for s in steps)
            paths = [([s[0][r] for s in steps], [s[1][r] for s in steps]) for r in range(robots)]
    budget = max(MAX_POINTS // max(len(paths), 1), 2)
    paths = [(thin(xs, budget), thin(ys, budget)) for xs, ys in paths]
    return {
        "robots": number(data.get("robots")),
        "steps": number(data.get("steps")),
        "cells": cells,
        "paths": paths,
        "final": points(first(data, ("positions_m", "final_positions_m"))),
        "start": points(first(data, ("start_positions_m", "initial_positions_m"))),
        "cost": numbers(first(data, ("coverage_cost", "locational_cost", "cost"))),
        "domain": _domain(first(data, ("domain_m", "domain"))),
        "stats": {k: v for k, v in data.items()
                  if number(v) is not None or isinstance(v, (bool, str))},
    }


def _domain(value: object) -> tuple[float, float] | None:
    """``(width, height)`` [m] of the rectangle (lower-left corner at the origin)."""
    if isinstance(value, dict):
        width, height = number(first(value, ("width", "width_m"))), number(
            first(value, ("height", "height_m")))
    elif isinstance(value, list) and len(value) == 2 and not isinstance(value[0], list):
        width, height = number(value[0]), number(value[1])
    else:
        pair = points(value)
        if pair is None:
            return None
        width = max((v for v in pair[0] if v is not None), default=None)
        height = max((v for v in pair[1] if v is not None), default=None)
    return (width, height) if width and height else None
