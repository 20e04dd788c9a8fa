"""The PrusaSlicer command line: mesh information and a test slice.

PrusaSlicer repairs broken meshes silently and still exits 0, so
:func:`mesh_info` reads what ``--info`` prints (``manifold = yes``,
``number_of_parts``) rather than trusting the exit status.  :func:`slice_part`
runs ``--export-gcode`` into a temporary folder (no display needed) and reads
the estimated printing time from the G-code comments.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import tempfile
from dataclasses import dataclass
from pathlib import Path

from brushdesign.cad import units
from brushdesign.errors import BrushDesignError
from brushdesign.spec.model import Cad

#: Names of the PrusaSlicer executable, tried in order.
EXECUTABLES = ("prusa-slicer", "PrusaSlicer", "prusa-slicer-console")
#: Seconds one slicer run may take before it is abandoned.
TIMEOUT = 300.0
_TIME = re.compile(r";\s*estimated printing time \(normal mode\)\s*=\s*(.+)")
_UNIT_SECONDS = {"d": 86400.0, "h": 3600.0, "m": 60.0, "s": 1.0}


class SlicerError(BrushDesignError, RuntimeError):
    """PrusaSlicer failed or rejected a part."""


@dataclass(frozen=True)
class MeshInfo:
    """What ``prusa-slicer --info`` reports for one file."""

    manifold: bool
    parts: int
    facets: int
    volume_mm3: float
    text: str


def find_slicer() -> str | None:
    """Path of the PrusaSlicer executable, or None (``BRUSHDESIGN_SLICER`` overrides)."""
    override = os.environ.get("BRUSHDESIGN_SLICER")
    if override:
        return shutil.which(override)
    for name in EXECUTABLES:
        found = shutil.which(name)
        if found:
            return found
    return None


def _run(arguments: list[str]) -> subprocess.CompletedProcess[str]:
    executable = find_slicer()
    if executable is None:
        raise SlicerError("prusa-slicer is not installed")
    environment = {**os.environ, "LC_ALL": "C"}
    environment.pop("DISPLAY", None)
    try:
        return subprocess.run(
            [executable, "--loglevel=1", *arguments],
            capture_output=True,
            text=True,
            timeout=TIMEOUT,
            env=environment,
            check=False,
        )
    except (OSError, subprocess.TimeoutExpired) as exc:
        raise SlicerError(f"prusa-slicer could not run: {exc}") from exc


def mesh_info(path: str | os.PathLike[str]) -> MeshInfo:
    """Parse ``prusa-slicer --info FILE``."""
    result = _run(["--info", str(path)])
    fields = dict(re.findall(r"^\s*(\w+)\s*=\s*(.*?)\s*$", result.stdout, re.MULTILINE))
    if "manifold" not in fields:
        raise SlicerError(
            f"prusa-slicer --info gave no mesh information for {path}: "
            f"{(result.stderr or result.stdout).strip()[-300:]}"
        )
    return MeshInfo(
        manifold=fields["manifold"].startswith("yes"),
        parts=int(fields.get("number_of_parts", "0")),
        facets=int(fields.get("number_of_facets", "0")),
        volume_mm3=float(fields.get("volume", "nan")),
        text=result.stdout,
    )


def parse_print_time(text: str) -> float:
    """Seconds from a G-code comment such as ``1h 2m 3s``.

    Examples
    --------
    >>> parse_print_time("; estimated printing time (normal mode) = 1h 2m 3s")
    3723.0
    """
    match = _TIME.search(text)
    if match is None:
        raise SlicerError("the G-code has no estimated printing time")
    total = 0.0
    for value, unit in re.findall(r"(\d+)\s*([dhms])", match.group(1)):
        total += int(value) * _UNIT_SECONDS[unit]
    return total


#: Printing times are kept to whole minutes: the multi-threaded slicer's estimate varies
#: by a second or so from run to run, and parts.json must be byte-identical for the same
#: design (the estimate is not finer than that anyway).
PRINT_TIME_STEP_S = 60.0


def slice_part(path: str | os.PathLike[str], cad: Cad) -> float:
    """Slice one STL with the spec's nozzle (layer = nozzle / 2); printing time [s]."""
    nozzle_mm = units.to_millimetres(cad.nozzle)
    with tempfile.TemporaryDirectory(prefix="brushdesign-slice-") as folder:
        gcode = Path(folder) / "part.gcode"
        result = _run(
            [
                "--export-gcode",
                "--nozzle-diameter",
                f"{nozzle_mm:g}",
                "--layer-height",
                f"{0.5 * nozzle_mm:g}",
                "--first-layer-height",
                f"{0.5 * nozzle_mm:g}",
                "--output",
                str(gcode),
                str(path),
            ]
        )
        if result.returncode != 0 or not gcode.is_file():
            raise SlicerError(
                f"prusa-slicer could not slice {path}: "
                f"{(result.stderr or result.stdout).strip()[-300:]}"
            )
        return rounded_print_time(parse_print_time(gcode.read_text("utf-8", errors="replace")))


_GRAMS = re.compile(r";\s*(?:total )?filament used \[g\]\s*=\s*([0-9.]+)")


@dataclass(frozen=True)
class SliceResult:
    """What one slicer run gives: printing time [s] and filament [kg]."""

    print_time: float
    filament_mass: float


def profile_arguments(cad: Cad) -> list[str]:
    """The print profile of the spec as PrusaSlicer options (millimetres, percent)."""
    nozzle = units.to_millimetres(cad.nozzle)
    layer = units.to_millimetres(cad.layer_height)
    density = cad.density / 1000.0  # g/cm^3
    bed_x, bed_y = units.to_millimetres(cad.bed_length), units.to_millimetres(cad.bed_width)
    return [
        "--nozzle-diameter",
        f"{nozzle:g}",
        "--layer-height",
        f"{layer:g}",
        "--first-layer-height",
        f"{layer:g}",
        "--fill-density",
        f"{100 * cad.infill:g}%",
        "--perimeters",
        str(cad.perimeters),
        "--top-solid-layers",
        str(cad.top_layers),
        "--bottom-solid-layers",
        str(cad.bottom_layers),
        "--filament-density",
        f"{density:g}",
        "--bed-shape",
        f"0x0,{bed_x:g}x0,{bed_x:g}x{bed_y:g},0x{bed_y:g}",
    ]


def slice_file(path: str | os.PathLike[str], cad: Cad) -> SliceResult:
    """Slice an STL or a plate's 3MF at the spec's print profile.

    Raises
    ------
    SlicerError
        When PrusaSlicer exits non-zero (e.g. objects off the bed) or writes no G-code.
    """
    with tempfile.TemporaryDirectory(prefix="brushdesign-slice-") as folder:
        gcode = Path(folder) / "plate.gcode"
        result = _run(
            ["--export-gcode", *profile_arguments(cad), "--output", str(gcode), str(path)]
        )
        if result.returncode != 0 or not gcode.is_file():
            raise SlicerError(
                f"prusa-slicer could not slice {Path(path).name}: "
                f"{(result.stderr or result.stdout).strip()[-300:]}"
            )
        text = gcode.read_text("utf-8", errors="replace")
        grams = _GRAMS.search(text)
        return SliceResult(
            print_time=rounded_print_time(parse_print_time(text)),
            filament_mass=float(grams.group(1)) * 1e-3 if grams else float("nan"),
        )


def rounded_print_time(seconds: float) -> float:
    """The slicer's estimate rounded to whole steps (it varies by a second between runs)."""
    steps = max(round(seconds / PRINT_TIME_STEP_S), 1 if seconds > 0 else 0)
    return float(PRINT_TIME_STEP_S * steps)
