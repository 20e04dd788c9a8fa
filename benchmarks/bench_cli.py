"""Benchmark: command-line start-up against the bare imports it cannot avoid.

Run: ``python benchmarks/bench_cli.py``.  Fresh interpreters, interleaved, median of
5 (CPU time of the child: user + system):

* ``brushdesign --help`` against ``python -c "import numpy"`` (goal 1.3x);
* ``brushdesign optimize specs/toothbrush-diffdrive.yaml --no-cad --no-report`` against
  ``python -c "import casadi, numpy, pint"`` (goal 1.5x).

The last line is ``RESULT ...``.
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


def child_cost(argv: list[str]) -> tuple[float, float]:
    """``(CPU seconds, wall seconds)`` of one child process."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    start = time.perf_counter()
    subprocess.run(
        argv, check=True, capture_output=True, cwd=ROOT, env={**os.environ, "PYTHONPATH": str(ROOT)}
    )
    wall = time.perf_counter() - start
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    return (after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime), wall


def compare(command: list[str], baseline: list[str]) -> tuple[float, float, float, float]:
    ours, base = [], []
    for _ in range(REPEATS):
        ours.append(child_cost(command))
        base.append(child_cost(baseline))
    return (
        statistics.median(c for c, _ in ours),
        statistics.median(c for c, _ in base),
        statistics.median(w for _, w in ours),
        statistics.median(w for _, w in base),
    )


def main() -> None:
    python = sys.executable
    cli = [python, "-c", "import sys; from brushdesign.cli import main; sys.exit(main())"]
    help_cpu, numpy_cpu, help_wall, numpy_wall = compare(
        [*cli, "--help"], [python, "-c", "import numpy"]
    )
    with tempfile.TemporaryDirectory() as folder:
        optimize = [
            *cli,
            "optimize",
            "specs/toothbrush-diffdrive.yaml",
            "--no-cad",
            "--no-report",
            "--force",
            "-o",
            folder,
        ]
        opt_cpu, bare_cpu, opt_wall, bare_wall = compare(
            optimize, [python, "-c", "import casadi, numpy, pint"]
        )
    help_ratio, opt_ratio = help_cpu / numpy_cpu, opt_cpu / bare_cpu
    print(
        f"--help: {help_cpu * 1e3:.0f} ms CPU ({help_wall * 1e3:.0f} ms wall) vs import numpy "
        f"{numpy_cpu * 1e3:.0f} ms ({numpy_wall * 1e3:.0f} ms): {help_ratio:.2f}x (goal 1.3x)"
    )
    print(
        f"optimize --no-cad --no-report: {opt_cpu * 1e3:.0f} ms CPU ({opt_wall * 1e3:.0f} ms "
        f"wall) vs import casadi, numpy, pint {bare_cpu * 1e3:.0f} ms ({bare_wall * 1e3:.0f} "
        f"ms): {opt_ratio:.2f}x (goal 1.5x)"
    )
    met = help_ratio <= 1.3 and opt_ratio <= 1.5
    print(
        f"RESULT help_over_numpy={help_ratio:.3g} optimize_over_imports={opt_ratio:.3g} "
        f"goal_help=1.3 goal_optimize=1.5 met={'yes' if met else 'no'}"
    )


if __name__ == "__main__":
    main()
