"""``brushdesign components [KIND] [--json]``: the bought-parts catalogue."""

from __future__ import annotations

import argparse

SHOWN = {
    "rated_speed": "rpm",
    "rated_voltage": "",
    "voltage": "",
    "capacity": "",
    "radio": "",
    "speed": "deg/s",
    "torque": "",
}


def add_parser(subparsers: argparse._SubParsersAction) -> None:
    parser = subparsers.add_parser(
        "components",
        help="list the components catalogue (motors, batteries, boards, servos)",
        description="List the bought parts a spec can name under 'components:' (motor, "
        "battery, board, servo), with size, mass, the published figures and their source.",
    )
    parser.add_argument(
        "kind",
        nargs="?",
        choices=("motor", "battery", "board", "servo"),
        help="list only this kind",
    )
    parser.add_argument("--json", action="store_true", help="print one JSON object on stdout")
    parser.set_defaults(run=run)


def _figures(part) -> str:  # noqa: ANN001
    import math

    shown = []
    for key, value in part.data:
        if value is None or key not in SHOWN:
            continue
        if SHOWN[key] == "rpm":
            shown.append(f"{float(value) * 60 / (2 * math.pi):.0f} rpm")
        elif SHOWN[key] == "deg/s":
            shown.append(f"{math.degrees(float(value)):.0f} deg/s")
        else:
            shown.append(str(value))
    return ", ".join(shown)


def entry_json(part) -> dict:  # noqa: ANN001
    """One catalogue entry as JSON (SI)."""
    return {
        "name": part.name,
        "kind": part.kind,
        "shape": part.shape,
        "mass_kg": part.mass,
        "size_m": list(part.size),
        "price_usd": part.price_usd,
        "source": part.source,
        **{key: value for key, value in part.data},
    }


def run(args: argparse.Namespace) -> int:
    from rich.console import Console
    from rich.table import Table

    from brushdesign.cli.common import print_json
    from brushdesign.components import SECTIONS, catalogue

    kinds = [args.kind] if args.kind else list(SECTIONS)
    if args.json:
        print_json(
            {SECTIONS[k]: [entry_json(p) for p in catalogue()[SECTIONS[k]].values()] for k in kinds}
        )
        return 0
    console = Console()
    for kind in kinds:
        table = Table(title=f"{SECTIONS[kind]} (name them under components: {{{kind}: NAME}})")
        for column in ("name", "size", "mass", "figures", "USD", "source"):
            table.add_column(
                column, overflow="fold", justify="right" if column in ("mass", "USD") else "left"
            )
        for part in catalogue()[SECTIONS[kind]].values():
            if part.shape == "box":
                size = " x ".join(f"{v * 1e3:.3g}" for v in part.size) + " mm"
            else:
                size = f"{part.size[1] * 1e3:.3g} x {part.size[0] * 1e3:.3g} mm ({part.shape})"
            table.add_row(
                part.name,
                size,
                f"{part.mass * 1e3:.3g} g",
                _figures(part),
                "-" if part.price_usd is None else f"{part.price_usd:.2f}",
                part.source,
            )
        console.print(table)
    return 0
