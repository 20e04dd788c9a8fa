"""Sweeps: re-solve a spec over a grid of spec values with the already built solver.

A sweep axis is ``PATH=START:STOP:COUNT`` (``target.velocity=1cm/s:8cm/s:15``);
the end points are read with the spec's own units and checks (through
:func:`brushdesign.spec.parse_spec`), the values are spaced linearly in SI.
Every point is an :func:`~brushdesign.optimize.optimize_spec`; points of one
structure share one CasADi solver (:func:`~brushdesign.optimize.get_problem`).
"""

from __future__ import annotations

import csv
import io
import itertools
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

from brushdesign.errors import InputError, SpecError, TipOverError
from brushdesign.optimize.optimizer import optimize_spec
from brushdesign.optimize.solve import DEFAULT_STARTS
from brushdesign.spec import Spec, parse_spec
from brushdesign.spec.loader import check_value

#: Largest number of grid points in one sweep.
MAX_POINTS = 2000


@dataclass(frozen=True)
class Axis:
    """One sweep axis: a dotted spec path and its values (SI)."""

    path: str
    values: tuple[float, ...]


def parse_axis(spec: Spec, text: str) -> Axis:
    """Read ``PATH=START:STOP:COUNT`` against a spec.

    Raises
    ------
    InputError
        Naming ``--vary`` and what is wrong (format, count, units, range).
    """
    path, sep, rest = text.partition("=")
    parts = rest.split(":")
    if not sep or not path.strip() or len(parts) != 3:
        raise InputError(f"--vary: expected PATH=START:STOP:COUNT, got {text!r}")
    path = path.strip()
    try:
        if len(parts[2].strip()) > 30:  # int() of thousands of digits is refused or slow
            raise ValueError
        count = int(parts[2])
    except ValueError:
        raise InputError(f"--vary {path}: COUNT must be a whole number, "
                         f"got {parts[2][:40]!r}") from None
    if not 1 <= count <= MAX_POINTS:
        raise InputError(f"--vary {path}: COUNT must be between 1 and {MAX_POINTS}")
    ends = []
    for raw in parts[:2]:
        try:
            value = parse_spec(spec.text, source=f"--vary {path}", overrides={path: raw.strip()})
            ends.append(float(value.get(path)))  # type: ignore[arg-type]
        except SpecError as exc:
            raise InputError(f"--vary {path}: {exc.message}") from None
        except (AttributeError, TypeError, ValueError):
            raise InputError(f"--vary {path}: not a single number of the spec") from None
    values = [float(v) for v in np.linspace(ends[0], ends[1], count)]
    for i, value in enumerate(values):  # the same checks as the spec: whole numbers, range
        try:
            values[i] = float(check_value(path, value, source=f"--vary {path}"))
        except SpecError as exc:
            raise InputError(f"--vary {path}: grid value {i + 1} of {count}: {exc.message}"
                             ) from None
    return Axis(path, tuple(values))


@dataclass(frozen=True)
class SweepPoint:
    """One optimized grid point."""

    settings: dict
    status: str
    design: dict
    velocity_m_s: float | None
    min_margin: float | None
    min_margin_name: str
    binding: tuple[str, ...]

    def row(self) -> dict:
        """A flat dict for CSV and JSON."""
        return {**self.settings, "status": self.status, **self.design,
                "velocity_m_s": self.velocity_m_s, "min_margin": self.min_margin,
                "min_margin_name": self.min_margin_name,
                "binding": ";".join(self.binding)}


def run_sweep(spec: Spec, axes: list[Axis], starts: int = DEFAULT_STARTS,
              progress: Callable[[int, int], None] | None = None) -> list[SweepPoint]:
    """Optimize the spec at every point of the grid (infeasible points are marked).

    Parameters
    ----------
    spec : Spec
    axes : list of Axis
    starts : int                   multi-start points per grid point
    progress : callable, optional  ``progress(done, total)``
    """
    total = int(np.prod([len(a.values) for a in axes]))
    if total > MAX_POINTS:
        raise InputError(f"--vary: {total} grid points, more than {MAX_POINTS}")
    points = []
    for done, combo in enumerate(itertools.product(*(a.values for a in axes)), start=1):
        settings = {a.path: value for a, value in zip(axes, combo, strict=True)}
        try:
            point_spec = spec.with_values(settings)
        except SpecError as exc:
            raise InputError(f"--vary: {exc}") from None
        try:
            result = optimize_spec(point_spec, starts=starts, explain_infeasible=False)
        except TipOverError as exc:
            # the closest design of this point would throw the body over: no design here
            points.append(SweepPoint(
                settings=settings, status="infeasible", design={}, velocity_m_s=None,
                min_margin=None, min_margin_name="tip_over", binding=(exc.path or "motor.speed",)))
            if progress is not None:
                progress(done, total)
            continue
        smallest = min(result.margins, key=result.margins.get)
        points.append(SweepPoint(
            settings=settings, status=result.status,
            design={k: v for k, v in result.predicted["design"].items()},
            velocity_m_s=result.velocity, min_margin=result.margins[smallest],
            min_margin_name=smallest, binding=result.binding_names))
        if progress is not None:
            progress(done, total)
    return points


def sweep_csv(points: list[SweepPoint]) -> str:
    """The sweep as CSV text (one row per point)."""
    rows = [p.row() for p in points]
    columns: list[str] = []
    for row in rows:
        columns += [k for k in row if k not in columns]
    buffer = io.StringIO()
    writer = csv.DictWriter(buffer, fieldnames=columns, lineterminator="\n")
    writer.writeheader()
    for row in rows:
        writer.writerow({k: repr(v) if isinstance(v, float) else v for k, v in row.items()})
    return buffer.getvalue()


def sweep_json(spec: Spec, axes: list[Axis], points: list[SweepPoint]) -> dict:
    """The sweep as one JSON object."""
    return {
        "tool": "brushdesign",
        "name": spec.name,
        "axes": [{"path": a.path, "values": list(a.values)} for a in axes],
        "points": [p.row() for p in points],
        "infeasible_points": sum(p.status != "optimal" for p in points),
    }
