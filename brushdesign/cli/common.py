"""Helpers shared by the sub-commands: loading inputs, parsing --set, printing."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any

from brushdesign.errors import SpecError
from brushdesign.spec import Spec, load_spec

#: Most multi-start points of ``optimize`` and ``sweep`` (per grid point).
MAX_STARTS = 200
#: Largest seed accepted (seeds are non-negative integers below 2**32).
MAX_SEED = 2**32 - 1


def bounded_int(low: int, high: int) -> Callable[[str], int]:
    """An argparse ``type`` for a whole number in ``[low, high]`` (refused with one line).

    Examples
    --------
    >>> bounded_int(1, 10)("7")
    7
    """

    def parse(text: str) -> int:
        stripped = text.strip()
        digits = stripped.lstrip("+-")
        if not digits.isdigit() or not digits.isascii() or len(digits) > 30:
            raise argparse.ArgumentTypeError(
                f"invalid int value: {_shown(text)} (expected a whole number from {low} to {high})"
            )
        value = int(stripped)
        if not low <= value <= high:
            raise argparse.ArgumentTypeError(
                f"{value} is out of range: must be at least {low} and at most {high}"
            )
        return value

    parse.__name__ = "whole number"  # argparse names the type in its messages
    return parse


def seed(text: str) -> int:
    """An argparse ``type`` for a seed: a non-negative integer up to :data:`MAX_SEED`."""
    stripped = text.strip()
    if (
        not stripped.isdigit()
        or not stripped.isascii()
        or len(stripped) > 10
        or int(stripped) > MAX_SEED
    ):
        raise argparse.ArgumentTypeError(
            f"a seed is a non-negative integer up to {MAX_SEED}, got {_shown(text)}"
        )
    return int(stripped)


def _shown(text: str) -> str:
    """A user value for a message: escaped, and cut short when long."""
    from brushdesign.io import printable

    shown = text if len(text) <= 40 else f"{text[:20]}...({len(text)} characters)"
    return printable(repr(shown))


def parse_sets(items: list[str] | None) -> dict[str, Any]:
    """``["brush.length=12mm"]`` -> ``{"brush.length": "12mm"}``.

    Raises
    ------
    SpecError
        For an item that is not ``KEY=VALUE`` (a key given twice: the last one wins).
    """
    out: dict[str, Any] = {}  # YAML scalars, read by the loader as it reads the file
    for item in items or []:
        key, sep, value = item.partition("=")
        if not sep or not key.strip() or not value.strip():
            raise SpecError(f"--set expects KEY=VALUE, got {_shown(item)}", file="--set")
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
    if len(text) > 200:
        return text  # the loader refuses it as a value too long for its field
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
    """One JSON object on stdout (no NaN; ASCII escapes when stdout cannot take the text)."""
    from brushdesign.io import dumps_json

    text = dumps_json(obj)
    try:
        text.encode(sys.stdout.encoding or "utf-8")
    except (UnicodeEncodeError, LookupError):
        text = json.dumps(json.loads(text), indent=2, ensure_ascii=True) + "\n"
    sys.stdout.write(text)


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
