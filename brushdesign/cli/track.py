"""``brushdesign track SPEC_OR_DESIGN [--trajectory ...] [--speed ...] [--controller ...]``."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.console import Console
from rich.table import Table

from brushdesign.cli.common import load_input, parse_sets, print_json
from brushdesign.control.export import (
    diffdrive_controller_json,
    holonomic_controller_json,
    write_c_code,
)
from brushdesign.control.mpc_holonomic import holonomic_setup
from brushdesign.control.simulate import TrackingResult, simulate_tracking, tracking_design
from brushdesign.control.trajectories import SHAPES, resolve_trajectory
from brushdesign.errors import SpecError
from brushdesign.io import OutputDir, safe_name
from brushdesign.spec.units import UnitParseError, parse_quantity

#: Largest built-in trajectory size [m].
MAX_SIZE_M = 100.0
#: Most controller steps one ``track`` run simulates.
MAX_STEPS = 20000


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "track", help="closed-loop trajectory tracking with the design's controllers",
        description="Simulate trajectory tracking (MPC on OSQP and the paper's point tracking) "
        "on the physics plant; save tracking.json and controller.json.",
    )
    parser.add_argument("spec", help="spec YAML or design.json")
    parser.add_argument("--trajectory", default="circle",
                        help=f"{' | '.join(SHAPES)} or a CSV file with columns t,x,y [s, m]")
    parser.add_argument("--speed", help="reference speed with units, e.g. 3.5cm/s "
                        "(default: the spec's target velocity)")
    parser.add_argument("--size", default="25 cm", help="radius / half-width of a built-in "
                        "trajectory (default 25 cm)")
    parser.add_argument("--controller", choices=("mpc", "point", "both"), default="both")
    parser.add_argument("--set", action="append", metavar="KEY=VALUE", dest="sets",
                        help="fix a field, e.g. --set brush.length=12mm (repeatable)")
    parser.add_argument("--codegen", action="store_true",
                        help="also write OSQP's generated C code of the MPC (holonomic)")
    parser.add_argument("--json", action="store_true", help="print one JSON object in SI")
    parser.add_argument("-o", "--output", metavar="DIR", help="output folder")
    parser.add_argument("--force", action="store_true",
                        help="write into a folder that holds files brushdesign did not write")
    parser.set_defaults(run=run)


def _quantity(text: str, dimension: str, option: str) -> float:
    try:
        return float(parse_quantity(text, dimension))
    except UnitParseError as exc:
        raise SpecError(f"{exc}", path=option) from exc


def run(args: argparse.Namespace) -> int:
    spec = load_input(args.spec, overrides=parse_sets(args.sets))
    design = tracking_design(spec)
    speed = (_quantity(args.speed, "velocity", "--speed") if args.speed
             else spec.target.velocity)
    if not speed > 0.0:
        raise SpecError("must be a positive speed", path="--speed")
    size = _quantity(args.size, "length", "--size")
    if not 0.0 < size <= MAX_SIZE_M:
        raise SpecError(f"{args.size!r} is out of range: must be > 0 and <= {MAX_SIZE_M:g} m",
                        path="--size")
    trajectory = resolve_trajectory(args.trajectory, speed, size)
    steps = trajectory.duration / spec.control.step
    if steps > MAX_STEPS:
        raise SpecError(f"{trajectory.name!r} lasts {trajectory.duration:.4g} s, "
                        f"{steps:.3g} controller steps of {spec.control.step:g} s (limit "
                        f"{MAX_STEPS}); use a shorter trajectory, a higher --speed or a "
                        "smaller --size", path="--trajectory")
    controllers = ("mpc", "point") if args.controller == "both" else (args.controller,)
    result = simulate_tracking(design, trajectory, controllers)
    output = OutputDir(_output_folder(args, spec.name), force=args.force)
    output.write_json("tracking.json", tracking_json(result))
    if spec.robot.layout == "holonomic":
        setup = holonomic_setup(design)
        output.write_json("controller.json", holonomic_controller_json(setup))
        if args.codegen:
            write_c_code(setup, output)
    else:
        output.write_json("controller.json", diffdrive_controller_json(design))
        if args.codegen:
            raise SpecError("C code is generated for the holonomic MPC only (the differential "
                            "drive re-linearizes its matrices every step)", path="--codegen")
    if args.json:
        print_json(summary_json(result))
    else:
        print_summary(result, output.path)
    return 0


def _output_folder(args: argparse.Namespace, name: str) -> Path:
    if args.output:
        return Path(args.output)
    if Path(args.spec).suffix.lower() == ".json":
        return Path(args.spec).resolve().parent
    return Path("reports") / safe_name(name)


def summary_json(result: TrackingResult) -> dict:
    """The ``--json`` object (includes wall-clock timings)."""
    controllers = {}
    for name, run in result.runs.items():
        controllers[name] = {**run.metrics(), **run.timing(), "controller": run.description}
    return {"name": result.name, "layout": result.layout, "speed_m_s": result.speed,
            "trajectory": result.trajectory.name, "step_s": result.step,
            "limits": result.limits, "controllers": controllers}


def _round(values) -> list:
    return [float(f"{v:.9g}") for v in values]


def tracking_json(result: TrackingResult) -> dict:
    """The saved trajectories (deterministic: no timings)."""
    runs = {}
    for name, run in result.runs.items():
        runs[name] = {"controller": run.description, **run.metrics(),
                      "x_m": _round(run.positions[:, 0]), "y_m": _round(run.positions[:, 1]),
                      "error_m": _round(run.errors),
                      "motor_speed_rad_s": _round(run.motor_speeds),
                      "solver_iterations": [int(v) for v in run.iterations]}
    return {"tool": "brushdesign", "format": 1, "name": result.name, "layout": result.layout,
            "trajectory": result.trajectory.name, "speed_m_s": result.speed,
            "step_s": result.step, "limits": result.limits,
            "t_s": _round(result.runs[next(iter(result.runs))].t),
            "reference_x_m": _round(result.reference[:, 0]),
            "reference_y_m": _round(result.reference[:, 1]), "controllers": runs}


def print_summary(result: TrackingResult, folder: Path, console: Console | None = None) -> None:
    """A readable summary of the runs."""
    console = console or Console()
    table = Table(title=f"{result.name}: {result.trajectory.name} at "
                  f"{result.speed * 100:.3g} cm/s ({result.layout})")
    for column in ("controller", "RMS error", "max error", "saturated", "infeasible",
                   "solve median", "solve p95"):
        table.add_column(column, justify="right")
    for name, run in result.runs.items():
        m, t = run.metrics(), run.timing()
        table.add_row(name, f"{m['rms_error_m'] * 1e3:.4g} mm", f"{m['max_error_m'] * 1e3:.4g} mm",
                      f"{m['saturated_steps']}/{m['steps']}", f"{m['infeasible_steps']}",
                      f"{t['solve_time_median_s'] * 1e6:.0f} us",
                      f"{t['solve_time_p95_s'] * 1e6:.0f} us")
    console.print(table)
    limits = result.limits
    if limits.get("reference_exceeds_reachable"):
        reachable = limits.get("speed_max_m_s", limits.get("side_speed_max_m_s", 0.0))
        console.print(f"[yellow]the reference exceeds what the design reaches inside regime I[/]"
                      f": valid speed limit {reachable * 100:.3g} cm/s (set by "
                      f"{limits.get('limit')}); the steps above ran saturated")
    console.print(f"saved tracking.json and controller.json in {folder}")
