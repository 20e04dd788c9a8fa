"""Reference trajectories: built-in curves at a constant speed, or a CSV file.

A :class:`Trajectory` is a time-stamped sequence of points; positions between
samples are linear interpolations, and the reference holds its last point
after the end.  Built-in curves are re-parameterized by arc length, so the
reference moves at exactly the requested speed.
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from brushdesign.errors import SpecError

SHAPES = ("circle", "figure8", "lemniscate")
#: Most samples of a built-in trajectory.
MAX_SAMPLES = 1_000_000


@dataclass(frozen=True)
class Trajectory:
    """A reference path in the plane.

    Attributes
    ----------
    name : str
    t : ndarray, shape (n,)  [s]    strictly increasing
    xy : ndarray, shape (n, 2)  [m]
    """

    name: str
    t: np.ndarray
    xy: np.ndarray

    @property
    def duration(self) -> float:
        """Time span [s]."""
        return float(self.t[-1] - self.t[0])

    def position(self, times) -> np.ndarray:
        """Positions at ``times`` (array [s]); shape (..., 2) [m]."""
        times = np.asarray(times, dtype=float)
        return np.stack(
            [np.interp(times, self.t, self.xy[:, 0]), np.interp(times, self.t, self.xy[:, 1])], -1
        )

    def velocity(self, times) -> np.ndarray:
        """Piecewise-constant velocities at ``times``; zero after the end [m/s]."""
        times = np.asarray(times, dtype=float)
        rates = np.diff(self.xy, axis=0) / np.diff(self.t)[:, None]
        index = np.clip(np.searchsorted(self.t, times, side="right") - 1, 0, len(rates) - 1)
        out = rates[index]
        out[(times >= self.t[-1]) | (times < self.t[0])] = 0.0
        return out

    def mean_speed(self) -> float:
        """Path length over duration [m/s]."""
        length = float(np.sum(np.linalg.norm(np.diff(self.xy, axis=0), axis=1)))
        return length / self.duration if self.duration > 0 else 0.0


def _shape_points(shape: str, size: float, samples: int) -> np.ndarray:
    s = np.linspace(0.0, 2.0 * math.pi, samples)
    if shape == "circle":  # starts at the origin, centre (0, size)
        return np.stack([size * np.sin(s), size * (1.0 - np.cos(s))], 1)
    if shape == "figure8":  # Lissajous 1:2, through the origin
        return np.stack([size * np.sin(s), 0.5 * size * np.sin(2.0 * s)], 1)
    if shape == "lemniscate":  # Bernoulli, a = size, starting at the origin
        denominator = 1.0 + np.sin(s) ** 2
        x = size * np.cos(s) / denominator
        y = size * np.sin(s) * np.cos(s) / denominator
        return np.stack([x - size, y], 1)
    raise SpecError(
        f"unknown trajectory {shape!r}; choose one of {', '.join(SHAPES)} or a CSV file",
        path="--trajectory",
    )


def make_trajectory(
    shape: str, speed: float, size: float = 0.25, step: float = 0.01, laps: float = 1.0
) -> Trajectory:
    """A built-in closed curve traversed at a constant speed.

    Parameters
    ----------
    shape : {"circle", "figure8", "lemniscate"}
    speed : float  [m/s]   > 0
    size : float  [m]      radius (circle) or half-width (figure 8, lemniscate)
    step : float  [s]      sample spacing of the returned trajectory
    laps : float           how many times round

    Examples
    --------
    >>> tr = make_trajectory("circle", 0.035)
    >>> round(tr.mean_speed(), 4)
    0.035
    """
    if not speed > 0.0:
        raise SpecError("must be a positive speed", path="--speed")
    dense = _shape_points(shape, size, 4001)
    arc = np.concatenate([[0.0], np.cumsum(np.linalg.norm(np.diff(dense, axis=0), axis=1))])
    total = arc[-1] * laps
    if not total / speed / step <= MAX_SAMPLES:
        raise SpecError(
            f"at {speed:.3g} m/s the {shape} of {total:.3g} m takes "
            f"{total / speed:.3g} s, more than {MAX_SAMPLES} samples of {step:g} s; "
            "give a higher speed or a smaller size",
            path="--speed",
        )
    times = np.arange(0.0, total / speed + 0.5 * step, step)
    times[-1] = min(times[-1], total / speed)
    distance = np.mod(times * speed, arc[-1])  # closed curves: arc 0 and arc end coincide
    xy = np.stack([np.interp(distance, arc, dense[:, 0]), np.interp(distance, arc, dense[:, 1])], 1)
    return Trajectory(shape, times, xy)


#: Largest trajectory CSV read [bytes].
MAX_CSV_BYTES = 8 * 1024 * 1024
#: Largest time [s] or coordinate [m] accepted in a trajectory CSV.
MAX_CSV_MAGNITUDE = 1e4


def _read_csv_text(path: Path) -> str:
    """The UTF-8 text of a small trajectory file, with every failure as a SpecError."""
    from brushdesign.io import read_limited  # a regular file only, never past the limit

    def refused(reason: str) -> SpecError:
        if reason.startswith("is a directory"):
            reason = "is a folder, expected a trajectory CSV file"
        elif reason.startswith(("no such file", "cannot read file")):
            reason = "cannot read the trajectory file: " + reason.removeprefix("cannot read file: ")
        return SpecError(reason, file=str(path))

    data = read_limited(path, MAX_CSV_BYTES, refused)
    if b"\x00" in data:
        raise SpecError("is a binary file, expected CSV text with columns t,x,y", file=str(path))
    try:
        return data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        line = data[: exc.start].count(b"\n") + 1
        raise SpecError(
            f"is not valid UTF-8 (byte {exc.start})", file=str(path), line=line
        ) from None


def load_trajectory_csv(path: str | Path) -> Trajectory:
    """Read a trajectory CSV with a header naming ``t, x, y`` [s, m, m].

    Raises
    ------
    SpecError
        Naming the file and line: a missing, binary, non-UTF-8 or too large file,
        missing columns, a value that is not a finite number or beyond
        :data:`MAX_CSV_MAGNITUDE`, fewer than two rows, or times that do not increase.
    """
    path = Path(path)
    text = _read_csv_text(path)
    try:
        rows = list(csv.reader(text.splitlines()))
    except csv.Error as exc:
        raise SpecError(f"is not a readable CSV file: {exc}", file=str(path)) from None
    if not rows:
        raise SpecError("is empty; it needs a header 't,x,y' and rows", file=str(path), line=1)
    header = [name.strip().lower() for name in rows[0]]
    missing = [name for name in ("t", "x", "y") if name not in header]
    if missing:
        raise SpecError(
            f"header lacks column(s) {', '.join(missing)} (needs t,x,y in s and m)",
            file=str(path),
            line=1,
        )
    columns = [header.index(name) for name in ("t", "x", "y")]
    values = []
    for line, row in enumerate(rows[1:], start=2):
        if not row or all(not cell.strip() for cell in row):
            continue
        try:
            values.append([float(row[i]) for i in columns])
        except (IndexError, ValueError):
            raise SpecError(
                f"row {row!r} does not give numbers for t, x, y", file=str(path), line=line
            ) from None
        if not all(math.isfinite(v) for v in values[-1]):
            raise SpecError("holds a value that is not finite", file=str(path), line=line)
        if max(abs(v) for v in values[-1]) > MAX_CSV_MAGNITUDE:
            raise SpecError(
                f"holds a value beyond {MAX_CSV_MAGNITUDE:g} (s or m): not a "
                "trajectory a brushbot can follow",
                file=str(path),
                line=line,
            )
        if len(values) > 1 and values[-1][0] <= values[-2][0]:
            raise SpecError(
                f"time {values[-1][0]:g} s does not increase (previous {values[-2][0]:g} s)",
                file=str(path),
                line=line,
            )
    if len(values) < 2:
        raise SpecError("needs at least two rows of t, x, y", file=str(path), line=len(rows))
    data = np.array(values)
    return Trajectory(path.stem, data[:, 0] - data[0, 0], data[:, 1:])


def resolve_trajectory(choice: str, speed: float, size: float = 0.25) -> Trajectory:
    """A built-in shape by name, or a CSV file path."""
    if choice in SHAPES:
        return make_trajectory(choice, speed, size)
    if choice.lower().endswith(".csv") or Path(choice).is_file():
        return load_trajectory_csv(choice)
    return _shape_points(choice, size, 2)  # raises the SpecError naming the choices
