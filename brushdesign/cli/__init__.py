"""The ``brushdesign`` command line: a thin layer over the Python API.

Each sub-command lives in its own module with ``add_parser(subparsers)`` and
``run(args) -> int``.  :func:`main` maps the tool's errors to exit codes:
0 done, 2 bad input, 3 valid spec but targets out of reach, 1 anything else,
130 interrupted (Ctrl-C).  A reader that closes the pipe early (``| head``) ends
the run quietly with status 141, as a process stopped by SIGPIPE would.
"""

from __future__ import annotations

import argparse
import contextlib
import importlib
import os
import sys
import warnings
from collections.abc import Sequence

from brushdesign import __version__, interrupts
from brushdesign.errors import BrushDesignError, InfeasibleError, InputError, SpecError

COMMANDS: tuple[str, ...]
COMMANDS = ("analyze", "optimize", "sweep", "track", "cad", "report", "swarm", "spec", "completion")
COMMANDS += ("mjcf", "simulate", "calibrate", "tolerance", "components")

EXIT_OK, EXIT_FAILURE, EXIT_BAD_INPUT, EXIT_INFEASIBLE = 0, 1, 2, 3
EXIT_INTERRUPTED, EXIT_BROKEN_PIPE = 130, 141
_INTERRUPTED = "interrupted; outputs written so far are complete files"
_FP_WARNINGS = r"(overflow|invalid value|divide by zero|underflow) encountered"


class _UsageError(Exception):
    def __init__(self, message: str) -> None:
        super().__init__(message)


class _Parser(argparse.ArgumentParser):
    """An argument parser whose errors are one line and no exit."""

    def error(self, message: str) -> None:  # type: ignore[override]
        raise _UsageError(f"{self.prog}: {message}")


def build_parser(argv: Sequence[str] | None = None) -> argparse.ArgumentParser:
    """The argument parser with every available sub-command.

    With ``argv``, only the sub-command it names is imported (the others are listed
    by their help line, read by :func:`brushdesign.cli.lazy.summary`), so ``--help``
    and each command load only what they use.
    """
    from brushdesign.cli.lazy import command_in, summary

    parser = _Parser(prog="brushdesign", description=__doc__.splitlines()[0])
    parser.add_argument("--version", action="version", version=f"brushdesign {__version__}")
    subparsers = parser.add_subparsers(dest="command", metavar="COMMAND", parser_class=_Parser)
    subparsers.required = True
    wanted = None if argv is None else command_in(list(argv), COMMANDS)
    for name in COMMANDS:
        line = summary(name) if argv is not None and name != wanted else None
        if line is not None:
            subparsers.add_parser(name, help=line)
            continue
        try:
            module = importlib.import_module(f"brushdesign.cli.{name}")
        except ModuleNotFoundError as exc:
            if exc.name == f"brushdesign.cli.{name}":
                continue
            raise
        module.add_parser(subparsers)
    _add_verbosity(parser, subparsers)
    return parser


def _add_verbosity(parser: argparse.ArgumentParser, subparsers: argparse._SubParsersAction) -> None:
    """``-q/--quiet`` and ``-v/--verbose``, before or after the sub-command."""
    for target, default in [(parser, 0)] + [
        (sub, argparse.SUPPRESS) for sub in subparsers.choices.values()
    ]:
        group = target.add_mutually_exclusive_group()
        group.add_argument(
            "-q",
            "--quiet",
            dest="verbosity",
            action="store_const",
            const=-1,
            default=default,
            help="no progress or notes on stderr (results and errors stay)",
        )
        group.add_argument(
            "-v",
            "--verbose",
            dest="verbosity",
            action="store_const",
            const=1,
            default=default,
            help="also timings, solver details and tracebacks of internal errors",
        )


def _one_line(exc: BaseException) -> str:
    """The error message on one line (a user error is reported as exactly one line), with
    control characters and lone surrogates of file names shown as escapes."""
    from brushdesign.io import printable

    text = printable(" ".join(part.strip() for part in str(exc).splitlines() if part.strip()))
    return " ".join(_shorten(token) for token in text.split(" "))


def _shorten(token: str, limit: int = 300) -> str:
    """A very long word of a message (a number of thousands of digits) cut short."""
    if len(token) <= limit:
        return token
    return f"{token[: limit // 2]}...({len(token)} characters)"


def _os_error(exc: OSError) -> str:
    """An operating-system error as ``PATH: reason`` (the path shown escaped)."""
    from brushdesign.io import printable

    reason = exc.strerror or str(exc) or "operating-system error"
    names = [str(name) for name in (exc.filename, exc.filename2) if name is not None]
    where = " -> ".join(printable(name) for name in names)
    return f"{where}: {reason}" if where else printable(reason)


def _quiet_stdout() -> None:
    """Point stdout at /dev/null so the exit flush does not fail on a closed pipe again."""
    with contextlib.suppress(OSError, ValueError, AttributeError):
        devnull = os.open(os.devnull, os.O_WRONLY)
        os.dup2(devnull, sys.stdout.fileno())


def _located(exc: InputError, args: argparse.Namespace) -> InputError:
    """A spec-field error found past loading (in the physics) names the input file too."""
    source = getattr(args, "spec", None) or getattr(args, "design", None)
    if (
        isinstance(exc, SpecError)
        and not exc.file
        and source
        and not (exc.path or "").startswith("-")
    ):
        return exc.located(str(source))
    return exc


def _mujoco_without_rendering() -> None:
    """Have MuJoCo, if a command imports it, load without its OpenGL context.

    No command renders; with ``MUJOCO_GL=disable`` the import skips GLFW (through cffi
    and pycparser), about 0.2 s of CPU.  Only the command line does this, and only when
    the user has not chosen ``MUJOCO_GL``: a program using the package as a library
    keeps MuJoCo's rendering.
    """
    if "mujoco" not in sys.modules:
        os.environ.setdefault("MUJOCO_GL", "disable")


def main(argv: Sequence[str] | None = None) -> int:
    """Run the command line; returns the exit status (never raises for user errors)."""
    args_list = list(sys.argv[1:] if argv is None else argv)
    interrupts.install()
    _mujoco_without_rendering()
    try:
        return _main(args_list)
    except KeyboardInterrupt:  # while parsing or printing an error
        print(_INTERRUPTED, file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_BROKEN_PIPE


def _main(args_list: list[str]) -> int:
    parser = build_parser(args_list)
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
        with warnings.catch_warnings():
            if not os.environ.get("BRUSHDESIGN_DEBUG"):
                # numpy's floating-point warnings are not for the user: the options are
                # bounded to where the models hold, and no NaN or infinity is ever written
                # (the JSON writer refuses them, naming the field)
                warnings.filterwarnings("ignore", category=RuntimeWarning, message=_FP_WARNINGS)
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
        print(_INTERRUPTED, file=sys.stderr)
        return EXIT_INTERRUPTED
    except BrokenPipeError:
        _quiet_stdout()
        return EXIT_BROKEN_PIPE
    except OSError as exc:  # a path the user gave (bad input), else the system's fault
        print(f"error: {_os_error(exc)}", file=sys.stderr)
        return EXIT_BAD_INPUT if exc.filename is not None else EXIT_FAILURE
    except RecursionError:
        print("error: input nested too deeply to process", file=sys.stderr)
        return EXIT_BAD_INPUT
    except Exception as exc:  # a bug of the tool, not the user's input
        if _caused_by_interrupt(exc):  # Ctrl-C inside a native call, re-raised as its error
            print(_INTERRUPTED, file=sys.stderr)
            return EXIT_INTERRUPTED
        if os.environ.get("BRUSHDESIGN_DEBUG") or int(getattr(args, "verbosity", 0) or 0) > 0:
            raise
        print(
            f"internal error: {type(exc).__name__}: {_one_line(exc)} (a bug in brushdesign; "
            "set BRUSHDESIGN_DEBUG=1 for the traceback)",
            file=sys.stderr,
        )
        return EXIT_FAILURE
    finally:
        restore_columns()
        set_verbosity(0)


def _wide_when_piped():
    """Tables are not cut at 80 columns when stdout is a pipe or file: rich reads COLUMNS.

    Returns the function that puts COLUMNS back.
    """
    if os.environ.get("COLUMNS") or getattr(sys.stdout, "isatty", lambda: False)():
        return lambda: None
    os.environ["COLUMNS"] = "160"

    def restore() -> None:
        os.environ.pop("COLUMNS", None)

    return restore


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())


def _caused_by_interrupt(exc: BaseException) -> bool:
    """Whether a KeyboardInterrupt is in ``exc``'s chain (``SystemError: ... returned a
    result with an exception set`` when Ctrl-C lands inside an extension's call)."""
    seen: set[int] = set()
    current: BaseException | None = exc
    while current is not None and id(current) not in seen:
        if isinstance(current, KeyboardInterrupt):
            return True
        seen.add(id(current))
        current = current.__cause__ or current.__context__
    return False
