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

COMMANDS = ("analyze", "optimize", "sweep", "track", "cad", "report", "swarm", "spec",
            "completion")
COMMANDS += ("mjcf", "simulate", "calibrate")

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
    _add_verbosity(parser, subparsers)
    return parser


def _add_verbosity(parser: argparse.ArgumentParser,
                   subparsers: argparse._SubParsersAction) -> None:
    """``-q/--quiet`` and ``-v/--verbose``, before or after the sub-command."""
    for target, default in [(parser, 0)] + [(sub, argparse.SUPPRESS)
                                             for sub in subparsers.choices.values()]:
        group = target.add_mutually_exclusive_group()
        group.add_argument("-q", "--quiet", dest="verbosity", action="store_const", const=-1,
                           default=default,
                           help="no progress or notes on stderr (results and errors stay)")
        group.add_argument("-v", "--verbose", dest="verbosity", action="store_const", const=1,
                           default=default,
                           help="also timings, solver details and tracebacks of internal errors")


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
    from brushdesign.cli.common import set_verbosity

    set_verbosity(int(getattr(args, "verbosity", 0) or 0))
    restore_columns = _wide_when_piped()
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
        if os.environ.get("BRUSHDESIGN_DEBUG") or int(getattr(args, "verbosity", 0) or 0) > 0:
            raise
        print(f"internal error: {type(exc).__name__}: {_one_line(exc)} (a bug in brushdesign; "
              "set BRUSHDESIGN_DEBUG=1 for the traceback)", file=sys.stderr)
        return EXIT_FAILURE
    finally:
        restore_columns()
        set_verbosity(0)


def _wide_when_piped():
    """Tables are not cut at 80 columns when stdout is a pipe or file: rich reads COLUMNS.

    Returns the function that puts COLUMNS back.
    """
    if os.environ.get("COLUMNS") or sys.stdout.isatty():
        return lambda: None
    os.environ["COLUMNS"] = "160"

    def restore() -> None:
        os.environ.pop("COLUMNS", None)

    return restore


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
