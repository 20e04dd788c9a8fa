"""The ``brushdesign`` command line: a thin layer over the Python API.

Each sub-command lives in its own module with ``add_parser(subparsers)`` and
``run(args) -> int``.  :func:`main` maps the tool's errors to exit codes:
0 done, 2 bad input, 3 valid spec but targets out of reach, 1 anything else.
"""

from __future__ import annotations

import argparse
import importlib
import os
import sys
from collections.abc import Sequence

from brushdesign import __version__
from brushdesign.errors import BrushDesignError, InfeasibleError, InputError, SpecError

COMMANDS = ("analyze", "optimize", "sweep", "track", "cad", "report", "swarm", "components")

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT, EXIT_INFEASIBLE = 0, 1, 2, 3


class _UsageError(Exception):
    def __init__(self, message: str) -> None:
        super().__init__(message)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and no exit."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(f"{self.prog}: {message}")


def build_parser() -> argparse.ArgumentParser:
    """The full argument parser with every available sub-command."""
    parser = _Parser(prog="brushdesign", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"brushdesign {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    for name in COMMANDS:
        try:
            module = importlib.import_module(f"brushdesign.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"brushdesign.cli.{name}":
                continue
            raise
        module.add_parser(subparsers)
    return parser


def _one_line(exc: BaseException) -> str:
    """The error message on one line (a user error is reported as exactly one line)."""
    return " ".join(part.strip() for part in str(exc).splitlines() if part.strip())


def _located(exc: InputError, args: argparse.Namespace) -> InputError:
    """A spec-field error found past loading (in the physics) names the input file too."""
    source = getattr(args, "spec", None) or getattr(args, "design", None)
    if (isinstance(exc, SpecError) and not exc.file and source
            and not (exc.path or "").startswith("-")):
        return exc.located(str(source))
    return exc


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (never raises for user errors)."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    parser = build_parser()
    try:
        args = parser.parse_args(args_list)
    except _UsageError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except SystemExit as exc:  # --help and --version
        return int(exc.code or 0)
    try:
        return int(args.run(args))
    except InfeasibleError as exc:
        print(f"infeasible: {_one_line(exc)}", file=sys.stderr)
        return EXIT_INFEASIBLE
    except InputError as exc:
        print(f"error: {_one_line(_located(exc, args))}", file=sys.stderr)
        return EXIT_BAD_INPUT
    except BrushDesignError as exc:
        print(f"error: {_one_line(exc)}", file=sys.stderr)
        return EXIT_FAILURE
    except KeyboardInterrupt:
        print("interrupted; outputs written so far are complete files", file=sys.stderr)
        return 130
    except Exception as exc:  # a bug of the tool, not the user's input
        if os.environ.get("BRUSHDESIGN_DEBUG"):
            raise
        print(f"internal error: {type(exc).__name__}: {_one_line(exc)} (a bug in brushdesign; "
              "set BRUSHDESIGN_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_FAILURE


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
