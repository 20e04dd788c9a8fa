"""Run the benchmarks and print the README's table from their ``RESULT`` lines.

Run: ``python benchmarks/table.py [bench_x.py ...]`` from the repository root
(default: every ``benchmarks/bench_*.py``, one after the other).  Each benchmark's
last line ``RESULT key=value ... met=yes|no`` becomes one row.
"""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

HERE = Path(__file__).resolve().parent


def result_line(script: Path) -> str | None:
    """The last ``RESULT`` line a benchmark prints (None if it prints none or fails)."""
    env = {**os.environ, "PYTHONPATH": str(HERE.parent)}
    run = subprocess.run(
        [sys.executable, str(script)], capture_output=True, text=True, cwd=HERE.parent, env=env
    )
    lines = [line for line in run.stdout.splitlines() if line.startswith("RESULT ")]
    return lines[-1] if run.returncode == 0 and lines else None


def row(name: str, line: str | None) -> str:
    if line is None:
        return f"| `{name}` | (no RESULT line) | |"
    pairs = dict(item.split("=", 1) for item in line.split()[1:] if "=" in item)
    met = pairs.pop("met", "?")
    shown = ", ".join(f"{key} = {value}" for key, value in pairs.items())
    return f"| `{name}` | {shown} | {met} |"


def main(argv: list[str]) -> None:
    scripts = [HERE / name for name in argv] if argv else sorted(HERE.glob("bench_*.py"))
    print("| benchmark | measured | goal met |")
    print("|---|---|---|")
    for script in scripts:
        print(row(script.name, result_line(script)), flush=True)


if __name__ == "__main__":
    main(sys.argv[1:])
