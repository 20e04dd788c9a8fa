"""Helpers shared by the sub-commands: loading inputs, parsing --set, printing."""

from __future__ import annotations

import argparse
import json
import sys
from pathlib import Path

from brushdesign.errors import SpecError
from brushdesign.spec import Spec, load_spec


def parse_sets(items: list[str] | None) -> dict[str, str]:
    """``["brush.length=12mm"]`` -> ``{"brush.length": "12mm"}``."""
    out: dict[str, str] = {}
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise SpecError(f"--set expects KEY=VALUE, got {item!r}", file="--set")
        out[key.strip()] = _yaml_value(value.strip())
    return out


def _yaml_value(text: str) -> object:
    """A ``--set`` value: a bool, an integer, a ``{min: ..., max: ...}`` range or text."""
    if text.lower() in ("true", "false"):
        return text.lower() == "true"
    if text.startswith("{"):
        from brushdesign.spec.loader import parse_yaml

        value, _ = parse_yaml(text, source="--set")
        return value
    try:
        number = float(text)
    except ValueError:
        return text
    whole = number.is_integer() and "." not in text and "e" not in text.lower()
    return int(number) if whole else text


def load_input(path: str, overrides: dict[str, str] | None = None) -> Spec:
    """Load a spec (YAML) or a ``design.json`` written by ``optimize``."""
    if Path(path).suffix.lower() == ".json":
        from brushdesign.optimize.designfile import load_design_file

        return load_design_file(path, overrides=overrides)
    return load_spec(path, overrides=overrides)


def output_folder(args: argparse.Namespace, name: str) -> Path:
    """Where ``track`` and ``swarm`` write: ``-o DIR``, else the folder of a given
    ``design.json``, else ``reports/<safe name>``.

    Parameters
    ----------
    args : argparse.Namespace   with ``output`` (str or None) and ``spec`` (the input path)
    name : str                  the spec's name
    """
    from brushdesign.io import safe_name

    if args.output:
        return Path(args.output)
    if Path(args.spec).suffix.lower() == ".json":
        return Path(args.spec).resolve().parent
    return Path("reports") / safe_name(name)


def print_json(obj: object) -> None:
    """One JSON object on stdout (no NaN)."""
    from brushdesign.io import dumps_json

    sys.stdout.write(dumps_json(obj))


def dumps(obj: object) -> str:
    """Compact JSON for messages."""
    return json.dumps(obj, allow_nan=False)


#: How chatty the command line is: -1 with --quiet, 0 by default, 1 with --verbose.
VERBOSITY = {"level": 0}


def set_verbosity(level: int) -> None:
    """Set by :func:`brushdesign.cli.main` from ``--quiet`` / ``--verbose``."""
    VERBOSITY["level"] = level


def quiet() -> bool:
    """Whether ``--quiet`` was given: no progress, no notes on stderr (results and errors stay)."""
    return VERBOSITY["level"] < 0


def verbose() -> bool:
    """Whether ``--verbose`` was given: timings, solver details, tracebacks of internal errors."""
    return VERBOSITY["level"] > 0


def status_console():  # -> rich.console.Console
    """The stderr console for progress and notes; silent under ``--quiet``."""
    from rich.console import Console

    return Console(stderr=True, quiet=quiet())
