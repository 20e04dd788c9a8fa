"""``brushdesign cad DESIGN_OR_SPEC [-o DIR] [--force] [--set KEY=VALUE ...] [--no-slice]
[--robots N]``."""

from __future__ import annotations

import argparse
from pathlib import Path

from rich.console import Console
from rich.markup import escape
from rich.table import Table

from brushdesign.cad import write_parts
from brushdesign.cad.units import to_millimetres
from brushdesign.cli.common import load_input, parse_sets
from brushdesign.io import OutputDir, safe_name


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "cad",
        help="write printable parts (STL, 3MF, parts.json) of a fixed design",
        description="Build, check and write the printable parts of a design (a design.json "
        "or a spec with every variable fixed): binary STL per part and one 3MF in "
        "millimetres, and parts.json (SI) with volume, mass, bounding box, thinnest wall and "
        "the PrusaSlicer printing time when the slicer is installed.",
    )
    parser.add_argument("spec", help="design.json or spec YAML")
    parser.add_argument(
        "-o",
        "--output",
        metavar="DIR",
        help="output folder (default cad/<name>/; optimize -o DIR puts the parts in DIR/cad/)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="write into a folder holding other files (they are kept)",
    )
    parser.add_argument(
        "--set",
        action="append",
        metavar="KEY=VALUE",
        dest="sets",
        help="fix a field, e.g. --set brush.inclination=40deg (repeatable)",
    )
    parser.add_argument(
        "--no-slice",
        action="store_true",
        help="skip the PrusaSlicer check and printing-time estimate",
    )
    parser.add_argument(
        "--json", action="store_true", help="print the parts summary (parts.json content) on stdout"
    )
    parser.add_argument(
        "--robots",
        type=int,
        default=1,
        metavar="N",
        help="swarm size for the bill of materials (default 1)",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from brushdesign.errors import GeometryError, InfeasibleError, InputError

    if args.robots < 1:
        raise InputError(f"--robots must be at least 1, got {args.robots}")
    spec = load_input(args.spec, overrides=parse_sets(args.sets))
    folder = Path(args.output) if args.output else Path("cad") / safe_name(spec.name)
    outdir = OutputDir(folder, force=args.force)
    from brushdesign.cli.common import print_json, status_console

    try:
        if getattr(args, "json", False):
            summary = write_parts(
                spec, outdir, slice_with_slicer=False if args.no_slice else None, robots=args.robots
            )
            print_json({**summary, "folder": str(folder)})
            return 0
        with status_console().status(f"building and checking the parts of {spec.name} ..."):
            summary = write_parts(
                spec, outdir, slice_with_slicer=False if args.no_slice else None, robots=args.robots
            )
    except GeometryError as exc:  # a valid design whose parts do not build: out of reach
        raise InfeasibleError(f"the parts cannot be built: {exc}", (exc.parameter,)) from None
    print_summary(summary, folder)
    return 0


def print_summary(summary: dict, folder: Path, console: Console | None = None) -> None:
    """A table of the parts written."""
    console = console or Console()
    table = Table(title=f"parts of {escape(str(summary['name']))} in {escape(str(folder))}")
    for column in ("part", "qty", "file", "mass", "size", "thinnest wall", "print time"):
        table.add_column(column, justify="left" if column in ("part", "file") else "right")
    for part in summary["parts"]:
        size = " x ".join(f"{to_millimetres(v):.1f}" for v in part["bounding_box_m"]["size"])
        size += " mm"
        time = part["print_time_s"]
        table.add_row(
            escape(str(part["name"])),
            str(part["quantity"]),
            escape(str(part["file"])),
            f"{part['mass_kg'] * 1e3:.2f} g",
            size,
            f"{to_millimetres(part['thinnest_wall_m']):.2f} mm",
            "-" if time is None else f"{time / 60:.0f} min",
        )
    console.print(table)
    console.print(
        f"total printed mass {summary['total_mass_kg'] * 1e3:.3g} g (at "
        f"{100 * summary['print']['infill']:.0f} % infill); plates: "
        + ", ".join(str(folder / p["file"]) for p in summary["plates"]),
        markup=False,
    )
    assembly = summary.get("assembly")
    if assembly:
        chosen = [
            f"{kind} {c['name']}{'' if c['given'] else ' (default)'}"
            for kind, c in assembly["chosen_components"].items()
            if c
        ]
        mass = assembly["mass_kg"]
        console.print(f"components: {', '.join(chosen)}", markup=False)
        console.print(
            f"robot as built: {mass['total'] * 1e3:.3g} g (printed "
            f"{mass['printed'] * 1e3:.3g} g + components and bristles "
            f"{mass['components'] * 1e3:.3g} g); stands on "
            f"{len(assembly['contacts_m'])} tufts, centre of mass "
            f"{assembly['stance_margin_m'] * 1e3:.3g} mm inside the support polygon"
        )
    bom = summary.get("bom")
    if bom:
        time = bom["build_time_s"]
        console.print(
            f"cost {bom['cost_usd']:.2f} USD per robot, {bom['swarm_cost_usd']:.2f} "
            f"USD for {bom['robots']}; build time "
            + (
                "not estimated (not sliced)"
                if time is None
                else f"{time / 3600:.2g} h (print {bom['print_time_s'] / 3600:.2g} h + "
                f"assembly {bom['assembly_time_s'] / 3600:.2g} h)"
            )
            + "; the paper: under 30 USD and 3 h"
        )
