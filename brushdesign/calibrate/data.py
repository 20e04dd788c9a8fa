"""Reading measurements: a table of runs, or a folder of raw position tracks.

A table (CSV) holds one measured run per row.  Each column is named by a spec
path or a measured quantity, with its unit in brackets::

    motor.speed [rpm], brush.inclination [deg], velocity [cm/s], velocity_std [cm/s]
    6000, 45, 0.412, 0.01

Spec paths are any numeric field of the spec that changed between runs
(``brush.length [mm]``, ``robot.mass [g]``, ``brush.bristles``); ``velocity`` (any
speed unit) is required and ``velocity_std`` optional.  Lines starting with ``#``
are comments.

A folder holds one raw track per run: ``<run>.csv`` with columns ``t [s], x [m],
y [m]`` (any time and length units) and ``<run>.yaml`` beside it with the run's
settings (``motor.speed: 6000 rpm``, ...; optionally ``steady_after: 0.5 s``, the time
after which the robot moves steadily; without it the first fifth of the track is left
out).  The speed of each run is the slope of a straight-line fit of the position over
the steady part, and its uncertainty comes from the scatter about that line.
"""

from __future__ import annotations

import csv
import hashlib
import io
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from brushdesign.errors import InputError
from brushdesign.spec.schema import MATERIAL_FIELDS, SCHEMA, SECTION_FIELDS, Field
from brushdesign.spec.units import UnitParseError, parse_quantity

#: Largest data file read [bytes].
MAX_DATA_BYTES = 16 * 1024 * 1024
#: Largest number of runs (rows, or track files) in one data set.
MAX_RUNS = 10_000
#: Share of a track left out at its start when its YAML gives no ``steady_after``.
DEFAULT_SETTLING_SHARE = 0.2

_HEADER = re.compile(r"^\s*([A-Za-z_][A-Za-z0-9_.]*)\s*(?:\[\s*([^\]]*?)\s*\])?\s*$")
MEASURED = {"velocity": "velocity", "velocity_std": "velocity"}


@dataclass(frozen=True)
class Run:
    """One measured run.

    Attributes
    ----------
    row : int
        1-based data row of the table (or position of the track in the folder).
    source : str
        ``FILE:LINE`` of the row, or the track's file.
    settings : dict
        Spec path -> SI value set for this run.
    velocity : float  [m/s]
        Measured body speed.
    velocity_std : float or None  [m/s]
        Its standard deviation, when known.
    """

    row: int
    source: str
    settings: dict
    velocity: float
    velocity_std: float | None


@dataclass(frozen=True)
class Measurements:
    """A data set: its runs, where it came from and a fingerprint of its bytes."""

    runs: tuple[Run, ...]
    source: str
    sha256: str
    kind: str  # "table" or "tracks"

    @property
    def varied(self) -> tuple[str, ...]:
        """Spec paths set by the runs, in order of first appearance."""
        out: list[str] = []
        for run in self.runs:
            out += [p for p in run.settings if p not in out]
        return tuple(out)


def spec_field(path: str) -> Field | None:
    """The schema field of a numeric spec path (None if the path is not one)."""
    parts = path.split(".")
    if parts[:2] == ["brush", "material"] and len(parts) == 3:
        found = MATERIAL_FIELDS.get(parts[2])
    elif parts[:2] == ["brush", "section"] and len(parts) == 3:
        found = next(
            (group[parts[2]] for group in SECTION_FIELDS.values() if parts[2] in group), None
        )
    else:
        table, found = SCHEMA, None
        for i, part in enumerate(parts):
            entry = table.get(part)
            if entry is None:
                return None
            if i == len(parts) - 1:
                found = entry
            elif entry.kind == "group":
                table = entry.children
            else:
                return None
    if found is None or found.kind not in ("quantity", "number", "integer"):
        return None
    return found


def _dimension(entry: Field) -> str:
    return entry.dimension if entry.kind == "quantity" else "dimensionless"


def _si(value: float, unit: str, dimension: str, where: str) -> float:
    """A number in the column's unit, in SI."""
    if not math.isfinite(value):
        raise InputError(f"{where}: {value!r} is not a finite number")
    if dimension == "dimensionless":
        if unit not in ("", "-", "1"):
            raise InputError(f"{where}: has unit [{unit}] but the quantity has no unit")
        return float(value)
    try:
        return parse_quantity(f"{value!r} {unit}", dimension)
    except UnitParseError as exc:
        raise InputError(f"{where}: {exc}") from None


def _check_unit(name: str, unit: str | None, dimension: str, where: str) -> str:
    if dimension == "dimensionless":
        return unit or ""
    if not unit:
        raise InputError(
            f"{where}: column {name!r} needs its unit in brackets, "
            f"e.g. '{name} [{_example_unit(dimension)}]'"
        )
    try:
        parse_quantity(f"1 {unit}", dimension)
    except UnitParseError as exc:
        raise InputError(
            f"{where}: column {name!r}: [{unit}] is not a unit of {dimension} ({exc})"
        ) from None
    return unit


def _example_unit(dimension: str) -> str:
    return {
        "velocity": "cm/s",
        "angular_velocity": "rpm",
        "angle": "deg",
        "length": "mm",
        "mass": "g",
        "pressure": "GPa",
        "unbalance": "g*mm",
        "time": "s",
    }.get(dimension, "SI")


def _check_bounds(path: str, value: float, entry: Field, where: str) -> None:
    low, high = entry.lower, entry.upper
    if low is not None and (value < low or (entry.lower_open and value == low)):
        raise InputError(f"{where}: {path} = {value:g} (SI) is below its admissible range")
    if high is not None and (value > high or (entry.upper_open and value == high)):
        raise InputError(f"{where}: {path} = {value:g} (SI) is above its admissible range")
    if entry.kind == "integer" and not float(value).is_integer():
        raise InputError(f"{where}: {path} must be a whole number, got {value:g}")


def _read_bytes(path: Path) -> bytes:
    if not path.is_file():
        raise InputError(f"{path}: no such file" if not path.exists() else f"{path}: not a file")
    if path.stat().st_size > MAX_DATA_BYTES:
        raise InputError(f"{path}: file is too large (limit {MAX_DATA_BYTES} bytes)")
    try:
        return path.read_bytes()
    except OSError as exc:
        raise InputError(f"{path}: cannot read: {exc.strerror or exc}") from None


def _rows(data: bytes, source: str) -> list[tuple[int, list[str]]]:
    """(line number, cells) of the non-empty, non-comment lines."""
    try:
        text = data.decode("utf-8-sig")
    except UnicodeDecodeError as exc:
        raise InputError(f"{source}: is not UTF-8 text (byte {exc.start})") from None
    out = []
    for number, cells in enumerate(csv.reader(io.StringIO(text)), start=1):
        cells = [cell.strip() for cell in cells]
        if not any(cells) or cells[0].startswith("#"):
            continue
        out.append((number, cells))
    return out


def _number(cell: str, where: str) -> float:
    try:
        value = float(cell)
    except ValueError:
        raise InputError(f"{where}: {cell!r} is not a number") from None
    if not math.isfinite(value):
        raise InputError(f"{where}: {cell!r} is not a finite number")
    return value


def _columns(header: list[str], source: str) -> list[tuple[str, str, str, Field | None]]:
    """(name, unit, dimension, schema field or None for a measured quantity) per column."""
    out = []
    seen: set[str] = set()
    for cell in header:
        match = _HEADER.match(cell)
        where = f"{source}:header"
        if not match:
            raise InputError(f"{where}: cannot read column {cell!r}; write NAME [UNIT]")
        name, unit = match.group(1), match.group(2)
        if name in seen:
            raise InputError(f"{where}: column {name!r} appears twice")
        seen.add(name)
        entry = None
        if name in MEASURED:
            dimension = MEASURED[name]
        else:
            entry = spec_field(name)
            if entry is None:
                raise InputError(
                    f"{where}: unknown column {name!r}: expected velocity, "
                    "velocity_std or a numeric spec path such as motor.speed"
                )
            dimension = _dimension(entry)
        out.append((name, _check_unit(name, unit, dimension, where), dimension, entry))
    if "velocity" not in seen:
        raise InputError(f"{source}:header: no 'velocity [UNIT]' column (the measured speed)")
    return out


def read_table(path: str | Path) -> Measurements:
    """Read a CSV table of runs (see the module docstring).

    Raises
    ------
    InputError
        Unknown columns, a unit that does not fit the column, non-finite or
        non-numeric cells, values outside a field's admissible range, or a row
        that repeats another one exactly.
    """
    path = Path(path)
    data = _read_bytes(path)
    rows = _rows(data, str(path))
    if not rows:
        raise InputError(f"{path}: holds no header and no runs")
    columns = _columns(rows[0][1], str(path))
    runs: list[Run] = []
    seen: dict[tuple, int] = {}
    for index, (line, cells) in enumerate(rows[1:], start=1):
        where = f"{path}:{line}"
        if len(cells) != len(columns):
            raise InputError(f"{where}: has {len(cells)} cells, the header {len(columns)}")
        settings, measured = {}, {}
        for cell, (name, unit, dimension, entry) in zip(cells, columns, strict=True):
            value = _si(_number(cell, f"{where}: {name}"), unit, dimension, f"{where}: {name}")
            if entry is None:
                measured[name] = value
            else:
                _check_bounds(name, value, entry, where)
                settings[name] = value
        key = tuple(sorted(settings.items())) + tuple(sorted(measured.items()))
        if key in seen:
            raise InputError(f"{where}: duplicates run {seen[key]} (every value the same)")
        seen[key] = index
        std = measured.get("velocity_std")
        if std is not None and std <= 0:
            raise InputError(f"{where}: velocity_std must be positive")
        runs.append(Run(index, where, settings, measured["velocity"], std))
        if len(runs) > MAX_RUNS:
            raise InputError(f"{path}: more than {MAX_RUNS} runs")
    if not runs:
        raise InputError(f"{path}: holds a header but no runs")
    return Measurements(tuple(runs), str(path), hashlib.sha256(data).hexdigest(), "table")


def track_speed(t, x, y, steady_after: float | None = None) -> tuple[float, float, int]:
    """Speed of a straight track and its standard deviation.

    Least squares ``x = x0 + vx t``, ``y = y0 + vy t`` over the samples at
    ``t >= steady_after``; the speed is ``hypot(vx, vy)`` and its standard deviation
    ``s / sqrt(sum (t - mean t)^2)`` with ``s`` the scatter of the positions about the
    line (both coordinates pooled, ``2 n - 4`` degrees of freedom).

    Parameters
    ----------
    t : array  [s]
    x, y : array  [m]
    steady_after : float, optional  [s]
        Default: leave out the first fifth of the track's duration.

    Returns
    -------
    (speed [m/s], std [m/s], samples used)

    Examples
    --------
    >>> import numpy as np
    >>> t = np.linspace(0.0, 2.0, 41)
    >>> v, s, n = track_speed(t, 0.03 * t, 0.04 * t, steady_after=0.0)
    >>> round(v, 12), n
    (0.05, 41)
    """
    t, x, y = (np.asarray(a, dtype=float) for a in (t, x, y))
    start = t[0] + DEFAULT_SETTLING_SHARE * (t[-1] - t[0]) if steady_after is None else steady_after
    keep = t >= start
    ts, xs, ys = t[keep], x[keep], y[keep]
    if ts.size < 4:
        raise InputError(f"fewer than 4 samples after t = {start:g} s (the steady part)")
    tc = ts - ts.mean()
    sxx = float(tc @ tc)
    if sxx <= 0:
        raise InputError("the steady part spans no time")
    vx, vy = float(tc @ (xs - xs.mean())) / sxx, float(tc @ (ys - ys.mean())) / sxx
    rx = xs - xs.mean() - vx * tc
    ry = ys - ys.mean() - vy * tc
    s2 = float(rx @ rx + ry @ ry) / (2 * ts.size - 4)
    return math.hypot(vx, vy), math.sqrt(s2 / sxx), int(ts.size)


def _track_columns(header: list[str], source: str) -> dict[str, tuple[int, str]]:
    wanted = {"t": "time", "x": "length", "y": "length"}
    out = {}
    for i, cell in enumerate(header):
        match = _HEADER.match(cell)
        if not match or match.group(1) not in wanted:
            raise InputError(
                f"{source}:header: unknown column {cell!r}: a track has t [s], x [m], y [m]"
            )
        name = match.group(1)
        out[name] = (i, _check_unit(name, match.group(2), wanted[name], f"{source}:header"))
    missing = [name for name in wanted if name not in out]
    if missing:
        raise InputError(f"{source}:header: missing column {missing[0]!r}")
    return out


def _read_track(csv_path: Path, digest) -> tuple[np.ndarray, ...]:
    data = _read_bytes(csv_path)
    digest.update(csv_path.name.encode() + b"\0" + data)
    rows = _rows(data, str(csv_path))
    if len(rows) < 2:
        raise InputError(f"{csv_path}: holds no samples")
    columns = _track_columns(rows[0][1], str(csv_path))
    out: dict[str, list[float]] = {name: [] for name in columns}
    for line, cells in rows[1:]:
        where = f"{csv_path}:{line}"
        if len(cells) != len(columns):
            raise InputError(f"{where}: has {len(cells)} cells, the header {len(columns)}")
        for name, (i, unit) in columns.items():
            dimension = "time" if name == "t" else "length"
            out[name].append(
                _si(_number(cells[i], f"{where}: {name}"), unit, dimension, f"{where}: {name}")
            )
    t = np.asarray(out["t"])
    if np.any(np.diff(t) <= 0):
        raise InputError(f"{csv_path}: t must increase from row to row")
    return t, np.asarray(out["x"]), np.asarray(out["y"])


def _read_settings(yaml_path: Path, digest) -> tuple[dict, float | None]:
    from brushdesign.spec.loader import parse_yaml

    data = _read_bytes(yaml_path)
    digest.update(yaml_path.name.encode() + b"\0" + data)
    try:
        raw, _ = parse_yaml(data.decode("utf-8"), source=str(yaml_path))
    except UnicodeDecodeError:
        raise InputError(f"{yaml_path}: is not UTF-8 text") from None
    if not isinstance(raw, dict) or not raw:
        raise InputError(f"{yaml_path}: expected a mapping of spec paths to values")
    settings, steady = {}, None
    for key, value in raw.items():
        where = f"{yaml_path}: {key}"
        if key == "steady_after":
            steady = _quantity(value, "time", where)
            continue
        entry = spec_field(str(key))
        if entry is None:
            raise InputError(
                f"{where}: unknown setting (expected a numeric spec path or steady_after)"
            )
        number = _quantity(value, _dimension(entry), where)
        _check_bounds(str(key), number, entry, str(yaml_path))
        settings[str(key)] = number
    return settings, steady


def _quantity(value: object, dimension: str, where: str) -> float:
    try:
        number = parse_quantity(value, dimension)
    except UnitParseError as exc:
        raise InputError(f"{where}: {exc}") from None
    if not math.isfinite(number):
        raise InputError(f"{where}: {value!r} is not finite")
    return number


def read_tracks(folder: str | Path) -> Measurements:
    """Read a folder of raw tracks (see the module docstring) into runs.

    Raises
    ------
    InputError
        A track without its settings YAML, bad columns or units, too few steady
        samples, or two tracks with identical settings and speed.
    """
    folder = Path(folder)
    tracks = sorted(p for p in folder.iterdir() if p.suffix.lower() == ".csv")
    if not tracks:
        raise InputError(f"{folder}: holds no track files (*.csv)")
    if len(tracks) > MAX_RUNS:
        raise InputError(f"{folder}: more than {MAX_RUNS} tracks")
    digest = hashlib.sha256()
    runs: list[Run] = []
    seen: dict[tuple, str] = {}
    for index, csv_path in enumerate(tracks, start=1):
        yaml_path = next(
            (
                csv_path.with_suffix(s)
                for s in (".yaml", ".yml")
                if csv_path.with_suffix(s).is_file()
            ),
            None,
        )
        if yaml_path is None:
            raise InputError(f"{csv_path}: no settings file {csv_path.stem}.yaml beside it")
        t, x, y = _read_track(csv_path, digest)
        settings, steady = _read_settings(yaml_path, digest)
        try:
            speed, std, _ = track_speed(t, x, y, steady)
        except InputError as exc:
            raise InputError(f"{csv_path}: {exc}") from None
        key = (tuple(sorted(settings.items())), speed)
        if key in seen:
            raise InputError(f"{csv_path}: duplicates the track {seen[key]}")
        seen[key] = csv_path.name
        runs.append(Run(index, str(csv_path), settings, speed, max(std, 1e-9 * speed, 1e-15)))
    return Measurements(tuple(runs), str(folder), digest.hexdigest(), "tracks")


def read_measurements(path: str | Path) -> Measurements:
    """A table (a file) or raw tracks (a folder)."""
    path = Path(path)
    return read_tracks(path) if path.is_dir() else read_table(path)
