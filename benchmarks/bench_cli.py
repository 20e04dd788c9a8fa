"""Benchmark: command-line start-up against the bare imports it cannot avoid, and report size.

Run: ``python benchmarks/bench_cli.py``.  Fresh interpreters, interleaved with their
baseline (so both see the same machine load), median of 5 runs of CPU time of the
child (user + system) and of wall time:

* ``brushdesign --help`` against ``python -c "import numpy"`` (goal 1.3x);
* ``brushdesign optimize specs/toothbrush-diffdrive.yaml --no-cad --no-report`` against
  ``python -c "import casadi, numpy, pint"`` (goal 1.5x).  It writes ``robot.xml``
  (MuJoCo settles the design for its keyframe) and runs the short MuJoCo simulation
  (``simulation.json``); the same with ``--no-simulate`` (robot.xml only) and with
  ``--no-simulate --no-mjcf`` (no MuJoCo at all) is shown beside it (both ratios are
  in the ``RESULT`` line, neither counts for ``met``);
* the size of the self-contained report of that design with its parts (``cad
  --no-slice``, then ``report``; goal under 3.5 MB), and with ``--plotly shared``.

The children run as an installed tool does, with compiled bytecode: Python's bytecode
cache goes to a temporary folder (``PYTHONPYCACHEPREFIX``, ``PYTHONDONTWRITEBYTECODE``
dropped from the environment), and each command and its baseline run once untimed
first, so neither side pays for compiling its modules (the baseline's packages come
compiled with their installation, the tool's would too).

The ratios are CPU time (wall time is printed too).  The last line is ``RESULT ...``;
``met`` needs every goal, with the optimize run as it is by default (simulation on).
"""

from __future__ import annotations

import os
import resource
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
REPEATS = 5
SPEC = "specs/toothbrush-diffdrive.yaml"
ENV = {**os.environ, "PYTHONPATH": str(ROOT)}
ENV.pop("PYTHONDONTWRITEBYTECODE", None)


def child_cost(argv: list[str]) -> tuple[float, float]:
    """``(CPU seconds, wall seconds)`` of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(argv, check=True, capture_output=True, cwd=ROOT, env=ENV)
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime), wall


def compare(command: list[str], baseline: list[str]) -> dict[str, float]:
    """Medians of CPU and wall time, the command and its baseline run in turn (after one
    untimed run of each, which compiles their bytecode)."""
    child_cost(command)
    child_cost(baseline)
    ours, base = [], []
    for _ in range(REPEATS):
        ours.append(child_cost(command))
        base.append(child_cost(baseline))
    return {
        "cpu": statistics.median(c for c, _ in ours),
        "base_cpu": statistics.median(c for c, _ in base),
        "wall": statistics.median(w for _, w in ours),
        "base_wall": statistics.median(w for _, w in base),
    }


def show(label: str, base_label: str, m: dict[str, float], goal: float) -> float:
    ratio = m["cpu"] / m["base_cpu"]
    print(
        f"{label}: {m['cpu'] * 1e3:.0f} ms CPU ({m['wall'] * 1e3:.0f} ms wall) vs {base_label} "
        f"{m['base_cpu'] * 1e3:.0f} ms ({m['base_wall'] * 1e3:.0f} ms): {ratio:.2f}x CPU, "
        f"{m['wall'] / m['base_wall']:.2f}x wall (goal {goal:g}x)",
        flush=True,
    )
    return ratio


def report_sizes(cli: list[str], folder: Path) -> tuple[int, int, int]:
    """Bytes of the default report, of the shared one and of its plotly.min.js."""
    design = folder / "design.json"
    run = {"check": True, "capture_output": True, "cwd": ROOT, "env": ENV}
    subprocess.run([*cli, "cad", str(design), "--no-slice", "-o", str(folder / "cad")], **run)
    subprocess.run([*cli, "report", str(design), "--force"], **run)  # cad/ is not its own
    default = (folder / "report.html").stat().st_size
    shared = folder / "shared"
    subprocess.run(
        [*cli, "report", str(design), "-o", str(shared / "r.html"), "--plotly", "shared"], **run
    )
    return default, (shared / "r.html").stat().st_size, (shared / "plotly.min.js").stat().st_size


def main() -> None:
    with tempfile.TemporaryDirectory() as cache:
        ENV["PYTHONPYCACHEPREFIX"] = cache
        measure()


def measure() -> None:
    python = sys.executable
    cli = [python, "-c", "import sys; from brushdesign.cli import main; sys.exit(main())"]
    numpy_only = [python, "-c", "import numpy"]
    imports = [python, "-c", "import casadi, numpy, pint"]
    help_ratio = show("--help", "import numpy", compare([*cli, "--help"], numpy_only), 1.3)
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        optimize = [*cli, "optimize", SPEC, "--no-cad", "--no-report", "--force", "-o", tmp]
        opt_ratio = show(
            "optimize --no-cad --no-report",
            "import casadi, numpy, pint",
            compare(optimize, imports),
            1.5,
        )
        nosim_ratio = show(
            "optimize --no-cad --no-report --no-simulate",
            "import casadi, numpy, pint",
            compare([*optimize, "--no-simulate"], imports),
            1.5,
        )
        no_mujoco_ratio = show(  # what is left without MuJoCo (neither robot.xml nor settling)
            "optimize --no-cad --no-report --no-simulate --no-mjcf",
            "import casadi, numpy, pint",
            compare([*optimize, "--no-simulate", "--no-mjcf"], imports),
            1.5,
        )
        default, shared, library = report_sizes(cli, folder)
    print(
        f"report of {SPEC} with its parts: {default / 1e6:.2f} MB self-contained (goal 3.5 MB); "
        f"--plotly shared: {shared / 1e6:.2f} MB + plotly.min.js {library / 1e6:.2f} MB"
    )
    met = help_ratio <= 1.3 and opt_ratio <= 1.5 and default < 3.5e6
    print(
        f"RESULT help_over_numpy={help_ratio:.3g} optimize_over_imports={opt_ratio:.3g} "
        f"optimize_no_simulate_over_imports={nosim_ratio:.3g} "
        f"optimize_no_mujoco_over_imports={no_mujoco_ratio:.3g} report_mb={default / 1e6:.3g} "
        f"goal_help=1.3 goal_optimize=1.5 goal_report_mb=3.5 met={'yes' if met else 'no'}"
    )


if __name__ == "__main__":
    main()
