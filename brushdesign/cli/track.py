"""``brushdesign track SPEC_OR_DESIGN [--trajectory ...] [--speed ...] [--controller ...]``.

One run per reference speed (the paper's pair 3.5 and 7 cm/s by default).
``tracking.json`` (format 2) holds every run and is byte-identical from run to
run: per-step OSQP iteration counts are saved, wall-clock solve times are
printed and saved only with ``--save-timings``.
"""

from __future__ import annotations

import argparse

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from brushdesign.cli.common import load_input, output_folder, parse_sets, print_json
from brushdesign.control.export import (
    diffdrive_controller_json,
    holonomic_controller_json,
    write_c_code,
)
from brushdesign.control.mpc_holonomic import holonomic_setup
from brushdesign.control.simulate import (
    ControllerRun,
    TrackingResult,
    simulate_tracking,
    tracking_design,
)
from brushdesign.control.trajectories import SHAPES, Trajectory, resolve_trajectory
from brushdesign.errors import SpecError
from brushdesign.io import OutputDir
from brushdesign.spec import Spec
from brushdesign.spec.units import UnitParseError, parse_quantity

#: Largest built-in trajectory size [m].
MAX_SIZE_M = 100.0
#: Smallest built-in trajectory size [m] (a robot is a few centimetres across).
MIN_SIZE_M = 0.01
#: Most controller steps one reference speed simulates.
MAX_STEPS = 20000
#: Most reference speeds one ``track`` run takes.
MAX_SPEEDS = 8
#: The paper's reference speeds.
DEFAULT_SPEEDS = "3.5cm/s,7cm/s"
#: Version of the tracking.json layout.
TRACKING_FORMAT = 2


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "track", help="closed-loop trajectory tracking with the design's controllers",
        description="Simulate trajectory tracking (MPC on OSQP and the paper's point tracking) "
        "on the physics plant at one or more reference speeds; save tracking.json and "
        "controller.json.",
    )
    parser.add_argument("spec", help="spec YAML or design.json")
    parser.add_argument("--trajectory", default="circle",
                        help=f"{' | '.join(SHAPES)} or a CSV file with columns t,x,y [s, m] "
                        "(a CSV carries its own timing: one run, no --speed)")
    parser.add_argument("--speed", help="reference speed with units, or a comma-separated list "
                        f"(one run each), e.g. 3.5cm/s (default: the paper's {DEFAULT_SPEEDS})")
    parser.add_argument("--size", default="25 cm", help="radius / half-width of a built-in "
                        "trajectory, from 1 cm to 100 m (default 25 cm)")
    parser.add_argument("--controller", choices=("mpc", "point", "both"), default="both")
    parser.add_argument("--set", action="append", metavar="KEY=VALUE", dest="sets",
                        help="fix a field, e.g. --set brush.length=12mm (repeatable)")
    parser.add_argument("--codegen", action="store_true",
                        help="also write OSQP's generated C code of the MPC (holonomic)")
    parser.add_argument("--save-timings", action="store_true",
                        help="also save the wall-clock solve time of every step in "
                        "tracking.json (the file then differs from run to run)")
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


def parse_speeds(text: str) -> list[float]:
    """``"3.5cm/s,7cm/s"`` -> ``[0.035, 0.07]`` [m/s].

    Raises
    ------
    SpecError
        Naming ``--speed``: an empty item, a value that is not a positive speed,
        a repeated speed or more than :data:`MAX_SPEEDS` of them.

    Examples
    --------
    >>> parse_speeds("3.5cm/s, 7 cm/s")
    [0.035, 0.07]
    """
    items = [item.strip() for item in text.split(",")]
    if not all(items):
        raise SpecError(f"expected speeds with units separated by commas, got {text!r}",
                        path="--speed")
    if len(items) > MAX_SPEEDS:
        raise SpecError(f"at most {MAX_SPEEDS} speeds, got {len(items)}", path="--speed")
    speeds = []
    for item in items:
        speed = _quantity(item, "velocity", "--speed")
        if not speed > 0.0:
            raise SpecError(f"{item!r}: must be a positive speed", path="--speed")
        if speed in speeds:
            raise SpecError(f"{item!r} is given twice", path="--speed")
        speeds.append(speed)
    return speeds


def _trajectories(args: argparse.Namespace, spec: Spec) -> list[Trajectory]:
    """The reference of each run, checked against the step limit."""
    size = _quantity(args.size, "length", "--size")
    if not MIN_SIZE_M <= size <= MAX_SIZE_M:
        raise SpecError(f"{args.size!r} is out of range: must be from {MIN_SIZE_M * 100:g} cm "
                        f"to {MAX_SIZE_M:g} m", path="--size")
    if args.trajectory in SHAPES:
        speeds = parse_speeds(args.speed or DEFAULT_SPEEDS)
        trajectories = [resolve_trajectory(args.trajectory, speed, size) for speed in speeds]
    elif args.speed:
        raise SpecError(f"a CSV trajectory carries its own timing; --speed applies to "
                        f"{', '.join(SHAPES)}", path="--speed")
    else:
        trajectories = [resolve_trajectory(args.trajectory, 0.0, size)]
    for trajectory in trajectories:
        steps = trajectory.duration / spec.control.step
        if steps > MAX_STEPS:
            raise SpecError(f"{trajectory.name!r} lasts {trajectory.duration:.4g} s, "
                            f"{steps:.3g} controller steps of {spec.control.step:g} s (limit "
                            f"{MAX_STEPS}); use a shorter trajectory, a higher --speed or a "
                            "smaller --size", path="--trajectory")
    return trajectories


def run(args: argparse.Namespace) -> int:
    spec = load_input(args.spec, overrides=parse_sets(args.sets))
    if args.codegen and spec.robot.layout != "holonomic":  # refuse before the first write
        raise SpecError("C code is generated for the holonomic MPC only (the differential "
                        "drive re-linearizes its matrices every step)", path="--codegen")
    design = tracking_design(spec)
    trajectories = _trajectories(args, spec)
    controllers = ("mpc", "point") if args.controller == "both" else (args.controller,)
    results = [simulate_tracking(design, trajectory, controllers) for trajectory in trajectories]
    output = OutputDir(output_folder(args, spec.name), force=args.force)
    output.write_json("tracking.json", tracking_json(results, timings=args.save_timings))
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
        print_json(summary_json(results))
    else:
        console = Console()
        for result in results:
            print_summary(result, console)
        console.print(f"saved tracking.json and controller.json in {output.path}", markup=False)
    return 0


def _run_summary(result: TrackingResult) -> dict:
    controllers = {}
    for name, run in result.runs.items():
        controllers[name] = {**run.metrics(), **run.timing(), "controller": run.description}
    return {"speed_m_s": result.speed, "trajectory": result.trajectory.name,
            "limits": result.limits, "controllers": controllers}


def summary_json(results: list[TrackingResult]) -> dict:
    """The ``--json`` object (includes wall-clock timings).

    The top-level ``speed_m_s``, ``trajectory``, ``limits`` and ``controllers``
    describe the first speed; ``runs`` holds one such object per speed.
    """
    runs = [_run_summary(result) for result in results]
    first = results[0]
    return {"name": first.name, "layout": first.layout, "step_s": first.step, **runs[0],
            "runs": runs}


def _round(values) -> list:
    return [float(f"{v:.9g}") for v in values]


def _controller_json(run: ControllerRun, timings: bool) -> dict:
    out = {"controller": run.description, **run.metrics(),
           "x_m": _round(run.positions[:, 0]), "y_m": _round(run.positions[:, 1]),
           "error_m": _round(run.errors), "motor_speed_rad_s": _round(run.motor_speeds)}
    if run.iterations is not None:
        out["solver_iterations"] = [int(v) for v in run.iterations]
    if timings:
        out.update(run.timing())
        out["solve_times_s"] = _round(run.solve_times)
    return out


def tracking_json(results: list[TrackingResult], timings: bool = False) -> dict:
    """tracking.json (format 2): the shared fields and one entry per reference speed.

    ``{"tool", "format", "name", "layout", "trajectory", "step_s", "timings",
    "runs": [{"speed_m_s", "limits", "t_s", "reference_x_m", "reference_y_m",
    "controllers": {name: {"controller", <metrics>, "x_m", "y_m", "error_m",
    "motor_speed_rad_s", ["solver_iterations"], [<timing>, "solve_times_s"]}}}]}``;
    ``solver_iterations`` (OSQP iterations per step) for a controller that
    solves a QP; the wall-clock fields only with ``timings`` (then the file
    differs from run to run).
    """
    runs = []
    for result in results:
        first = result.runs[next(iter(result.runs))]
        runs.append({"speed_m_s": result.speed, "limits": result.limits, "t_s": _round(first.t),
                     "reference_x_m": _round(result.reference[:, 0]),
                     "reference_y_m": _round(result.reference[:, 1]),
                     "controllers": {name: _controller_json(run, timings)
                                     for name, run in result.runs.items()}})
    top = results[0]
    return {"tool": "brushdesign", "format": TRACKING_FORMAT, "name": top.name,
            "layout": top.layout, "trajectory": top.trajectory.name, "step_s": top.step,
            "timings": bool(timings), "runs": runs}


def print_summary(result: TrackingResult, console: Console | None = None) -> None:
    """A readable summary of one reference speed."""
    console = console or Console()
    table = Table(title=f"{escape(result.name)}: {escape(result.trajectory.name)} at "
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
                      f"{escape(str(limits.get('limit')))}); the steps above ran saturated")
