"""``brushdesign mjcf SPEC_OR_DESIGN [-o FILE]``: the design as a MuJoCo model."""

from __future__ import annotations

import argparse
from pathlib import Path

from brushdesign.cli.common import load_input, output_folder, parse_sets


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "mjcf",
        help="write the design as a MuJoCo model (MJCF)",
        description="Write a self-contained MJCF file: body 'robot' (+x forward) on a free "
        "joint, lumped brush links, eccentric masses on velocity-driven hinges, the floor, "
        "and the settled keyframe 'run'. A spec with ranges is optimized first.",
    )
    parser.add_argument("spec", help="spec YAML or design.json")
    parser.add_argument(
        "--set", action="append", metavar="KEY=VALUE", dest="sets", help="fix a field (repeatable)"
    )
    parser.add_argument(
        "--friction",
        type=float,
        default=None,
        metavar="MU",
        help="floor friction coefficient (default: the spec's floor.friction)",
    )
    parser.add_argument(
        "-o",
        "--output",
        metavar="FILE",
        help="the file to write (default robot.xml beside a design.json, "
        "else reports/<name>/robot.xml)",
    )
    parser.add_argument(
        "--force",
        action="store_true",
        help="write into a folder holding files brushdesign did not write",
    )
    parser.set_defaults(run=run)


def run(args: argparse.Namespace) -> int:
    from brushdesign.cli.simulate import MJCF_NAME, design_of
    from brushdesign.errors import InputError
    from brushdesign.io import OutputDir

    if args.friction is not None and not 0.0 <= args.friction <= 5.0:
        raise InputError(f"--friction must be between 0 and 5, got {args.friction:g}")
    spec = load_input(args.spec, overrides=parse_sets(args.sets))
    design = design_of(spec)
    if args.output:
        target = Path(args.output)
        folder, name = target.parent, target.name
    else:
        folder = output_folder(argparse.Namespace(output=None, spec=args.spec), spec.name)
        name = MJCF_NAME
    outdir = OutputDir(folder, force=args.force)

    from brushdesign.sim.run import settled_mjcf

    _, _, xml = settled_mjcf(design, friction=args.friction)
    print(f"wrote {outdir.write_text(name, xml)}")
    return 0
