"""``brushdesign simulate SPEC_OR_DESIGN [--duration 2s] [--friction 0.6] [--json] [-o DIR]
[--sweep motor.speed=A:B:N]``: a second opinion from MuJoCo."""

from __future__ import annotations

import argparse
import sys
import time

from brushdesign.cli.common import load_input, output_folder, parse_sets, print_json
from brushdesign.errors import InputError
from brushdesign.formats.simulation import SIMULATION_FILE

MJCF_NAME = "robot.xml"
RESULT_NAME = SIMULATION_FILE
MAP_NAME = "validity_map.json"


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "simulate",
        help="run the design in the MuJoCo physics engine",
        description="Write the design as a MuJoCo model (robot.xml), settle it on its "
        "brushes, run it with the motors on at three timesteps, and compare the measured "
        "speed with the fast model. A spec with ranges is optimized first.",
    )
    parser.add_argument("spec", help="spec YAML or design.json")
    parser.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        dest="sets",
        help="fix a field, e.g. --set motor.speed=9000rpm (repeatable)",
    )
    parser.add_argument(
        "--duration",
        default="2 s",
        metavar="TIME",
        help="simulated time from the settled keyframe, with unit; the "
        "first quarter is discarded as start-up (default 2 s)",
    )
    parser.add_argument(
        "--friction",
        type=float,
        default=None,
        metavar="MU",
        help="floor friction coefficient (default: the spec's floor.friction)",
    )
    parser.add_argument(
        "--no-study",
        action="store_true",
        help="run the file's timestep only (no timestep or contact study)",
    )
    parser.add_argument(
        "--sweep",
        metavar="motor.speed=A:B:N",
        default=None,
        help="validity map: fast model against the engine at N motor speeds "
        "from A to B (with units, e.g. 30rad/s:600rad/s:8)",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object in SI")
    parser.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        help="write here (default: beside a design.json, else reports/<name>/)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="write into a folder holding files brushdesign did not write",
    )
    parser.set_defaults(run=run)


def parse_sweep(text: str) -> list[float]:
    """``motor.speed=A:B:N`` -> N motor speeds [rad/s] from A to B."""
    from brushdesign.spec.units import UnitParseError, parse_quantity

    key, sep, rest = text.partition("=")
    parts = rest.split(":")
    if key.strip() != "motor.speed" or not sep or len(parts) != 3:
        raise InputError(f"--sweep expects motor.speed=A:B:N, got {text!r}")
    try:
        low = parse_quantity(parts[0].strip(), "angular_velocity")
        high = parse_quantity(parts[1].strip(), "angular_velocity")
        count = int(parts[2])
    except (UnitParseError, ValueError) as exc:
        raise InputError(f"--sweep: {exc}") from None
    if not 0 < low <= high or not 1 <= count <= 200:
        raise InputError(f"--sweep: need 0 < A <= B and 1 <= N <= 200, got {text!r}")
    if count == 1:
        return [low]
    return [low + (high - low) * i / (count - 1) for i in range(count)]


def parse_duration(text: str) -> float:
    """``--duration`` with its unit [s]."""
    from brushdesign.spec.units import UnitParseError, parse_quantity

    try:
        value = parse_quantity(text, "time")
    except UnitParseError as exc:
        raise InputError(f"--duration: {exc}") from None
    if not 0.0 < value <= 600.0:
        raise InputError(f"--duration must be between 0 and 600 s, got {text!r}")
    return value


def design_of(spec, stream=None):
    """The design to simulate: the spec itself when fixed, else the optimizer's choice."""
    from brushdesign.spec import Design

    if spec.is_fixed:
        return Design.from_spec(spec)
    from brushdesign.optimize import optimize_spec

    result = optimize_spec(spec)
    print(
        f"{spec.name}: the spec has ranges; simulating the design optimize chooses "
        f"({result.status})",
        file=stream or sys.stderr,
    )
    return Design.from_spec(result.fixed_spec)


def run(args: argparse.Namespace) -> int:
    from brushdesign.io import OutputDir

    duration = parse_duration(args.duration)
    if args.friction is not None and not 0.0 <= args.friction <= 5.0:
        raise InputError(f"--friction must be between 0 and 5, got {args.friction:g}")
    speeds = parse_sweep(args.sweep) if args.sweep else None
    spec = load_input(args.spec, overrides=parse_sets(args.sets))
    design = design_of(spec)
    outdir = OutputDir(output_folder(args, spec.name), force=args.force)

    from brushdesign.sim.run import settled_mjcf, simulate, validity_map

    started = time.perf_counter()
    if speeds is not None:
        points = validity_map(design, speeds, duration=duration, friction=args.friction)
        path = outdir.write_json(
            MAP_NAME,
            {"engine": "mujoco", "name": spec.name, "duration_s": duration, "points": list(points)},
        )
        if args.json:
            print_json({"name": spec.name, "duration_s": duration, "points": list(points)})
        else:
            print_map(points)
            print(f"wrote {path}")
        print(
            f"{len(points)} runs in {time.perf_counter() - started:.1f} s wall time",
            file=sys.stderr,
        )
        return 0
    model, keyframe, xml = settled_mjcf(design, friction=args.friction)
    mjcf_path = outdir.write_text(MJCF_NAME, xml)
    result = simulate(
        design,
        duration=duration,
        study=(1,) if args.no_study else (1, 2, 4),
        contact_study=not args.no_study,
        mjcf_path=str(mjcf_path),
        model=model,
        keyframe=keyframe,
    )
    path = outdir.write_json(RESULT_NAME, result.to_json())
    if args.json:
        print_json(result.to_json())
    else:
        print_result(result)
        print(f"wrote {mjcf_path}\nwrote {path}")
    print(f"simulated in {time.perf_counter() - started:.1f} s wall time", file=sys.stderr)
    return 0


def _mm_s(value: float | None) -> str:
    return "-" if value is None else f"{value * 1e3:.4g} mm/s"


def print_result(result) -> None:
    """A readable summary of a :class:`~brushdesign.sim.run.SimulationResult`."""
    from rich.console import Console
    from rich.table import Table

    table = Table(
        title=f"{result.name}: MuJoCo {result.engine_version}, mu {result.friction:g}, "
        f"{result.duration_s:g} s ({result.settle_s:g} s discarded)"
    )
    table.add_column("quantity")
    table.add_column("value", justify="right")
    for point in result.timestep_study:
        table.add_row(
            f"speed at step {point['timestep_s'] * 1e6:.3g} us", _mm_s(point["velocity_m_s"])
        )
    table.add_row(
        "extrapolated speed", f"{_mm_s(result.velocity_extrapolated_m_s)} ({result.extrapolation})"
    )
    table.add_row(
        "range (uncertainty)",
        f"{_mm_s(result.velocity_range_m_s[0])} to {_mm_s(result.velocity_range_m_s[1])}",
    )
    for point in result.contact_time_constant_study:
        table.add_row(
            f"speed, contact time constant {point['time_constant_s'] * 1e6:.3g} us",
            _mm_s(point["velocity_m_s"]),
        )
    table.add_row("lateral speed", _mm_s(result.lateral_velocity_m_s))
    table.add_row("yaw rate", f"{result.yaw_rate_rad_s:.3g} rad/s")
    table.add_row(
        "tips in contact / sticking",
        f"{result.contact_fraction:.1%} / {result.stick_fraction:.1%} of the time",
    )
    table.add_row("all tips off the floor", f"{result.airborne_fraction:.1%} of the time")
    table.add_row("body bounce (peak to peak)", f"{result.bounce_m * 1e6:.3g} um")
    table.add_row(
        "fast model",
        f"{_mm_s(result.fast_model.velocity_m_s)} "
        f"({result.fast_model.model}, regime {result.fast_model.regime})",
    )
    table.add_row("engine / fast model", "-" if result.ratio is None else f"{result.ratio:.3g}")
    table.add_row("verdict", result.agreement)
    Console().print(table)


def print_map(points) -> None:
    """The validity map as a table."""
    from rich.console import Console
    from rich.table import Table

    table = Table(title="fast model against MuJoCo over motor speed")
    for name in (
        "motor speed",
        "fast model",
        "regime",
        "MuJoCo",
        "contact",
        "stick",
        "airborne",
        "bounce",
    ):
        table.add_column(name, justify="right")
    for p in points:
        table.add_row(
            f"{p['motor_speed_rad_s']:.4g} rad/s",
            _mm_s(p["fast_velocity_m_s"]),
            p["fast_regime"],
            _mm_s(p["velocity_m_s"]),
            f"{p['contact_fraction']:.0%}",
            f"{p['stick_fraction']:.0%}",
            f"{p['airborne_fraction']:.0%}",
            f"{p['bounce_m'] * 1e6:.3g} um",
        )
    Console().print(table)


#: The short run ``optimize`` makes of its design: longest simulated time [s] (the run
#: stops once its mean speed has converged, see :func:`brushdesign.sim.run.run_periods`)
#: and study divisors.
OPTIMIZE_DURATION = 0.4
OPTIMIZE_STUDY = (1, 2)


def second_opinion_files(spec, mjcf: bool = True, run: bool = True) -> dict[str, tuple[str, str]]:
    """The MJCF and one short simulation of a fixed spec, as file texts by name.

    Used by ``optimize`` (whole motor revolutions until the mean speed has converged or
    0.4 simulated seconds have passed, longer when six revolutions take longer, at the
    file's step and its half, no contact study: about a second of wall time), which
    writes them after ``design.json``.  A run MuJoCo flags as unstable is reported on
    stderr and gives no ``simulation.json``.

    Returns
    -------
    dict
        ``{kind: (file name, text)}`` for ``mjcf`` (robot.xml) and ``simulation``
        (simulation.json, which names the MJCF relative to its folder).
    """
    from brushdesign.errors import SolverError
    from brushdesign.io import dumps_json
    from brushdesign.sim.run import settled_mjcf, simulate
    from brushdesign.spec import Design

    files: dict[str, tuple[str, str]] = {}
    design = Design.from_spec(spec)
    try:
        model, keyframe, xml = settled_mjcf(design)
        if mjcf:
            files["mjcf"] = (MJCF_NAME, xml)
        if run:
            result = simulate(
                design,
                duration=OPTIMIZE_DURATION,
                study=OPTIMIZE_STUDY,
                contact_study=False,
                mjcf_path=MJCF_NAME if mjcf else "",
                model=model,
                keyframe=keyframe,
                converge=True,
            )
            files["simulation"] = (RESULT_NAME, dumps_json(result.to_json()))
    except SolverError as exc:
        print(f"warning: no MuJoCo second opinion: {exc}", file=sys.stderr)
    return files
