"""The error hierarchy of brushdesign.

Every error the tool raises on purpose derives from :class:`BrushDesignError`
and also from the builtin it refines, so callers may catch either.  The CLI
maps :class:`InputError` (bad input, exit 2) and :class:`InfeasibleError`
(valid input, targets out of reach, exit 3) to exit codes.
"""

from __future__ import annotations

from collections.abc import Sequence


def printable(text: str) -> str:
    r"""``text`` with control characters, lone surrogates and other unprintable code
    points shown as escapes, so a file name cannot drive the terminal.

    Examples
    --------
    >>> printable("a\x1b[2Jb")
    'a\\x1b[2Jb'
    """
    out = []
    for ch in str(text):
        code = ord(ch)
        if ch.isprintable() or ch == " ":
            out.append(ch)
        elif code < 0x100:
            out.append(f"\\x{code:02x}")
        elif code < 0x10000:
            out.append(f"\\u{code:04x}")
        else:
            out.append(f"\\U{code:08x}")
    return "".join(out)


class BrushDesignError(Exception):
    """Base class of every error brushdesign raises on purpose."""


class InputError(BrushDesignError, ValueError):
    """Bad input from the user: a file, an argument or a field (exit status 2)."""


class SpecError(InputError):
    """A spec (or design file) field is missing, malformed or out of range.

    Parameters
    ----------
    message : str
        What is wrong, in plain words.
    path : str, optional
        Dotted path of the field in the YAML document, e.g. ``brush.length``.
    file : str, optional
        The file the field came from.
    line : int, optional
        1-based line of the field in ``file``.
    """

    def __init__(
        self,
        message: str,
        path: str | None = None,
        file: str | None = None,
        line: int | None = None,
    ) -> None:
        self.message = message
        self.path = path
        self.file = file
        self.line = line
        super().__init__(str(self))

    def __str__(self) -> str:
        where = ""
        if self.file:
            where = printable(str(self.file))
            if self.line:
                where += f":{self.line}"
            where += ": "
        field = f"{self.path}: " if self.path else ""
        return f"{where}{field}{self.message}"

    def located(self, file: str | None = None, line: int | None = None) -> SpecError:
        """Return a copy that names ``file`` and ``line`` where they are not yet set."""
        return SpecError(self.message, self.path, self.file or file, self.line or line)


class TipOverError(SpecError):
    """The motor throws the body past 90 deg about its pivot (regime II): the robot tips over.

    A fixed design that does this is refused (exit status 2, field ``motor.speed``);
    ``optimize`` reports a spec whose closest design does it as out of reach (exit 3).
    """


class DesignFileError(SpecError):
    """A ``design.json`` that cannot be used (other tool version, edited, corrupt)."""


class OutputError(InputError):
    """An output location that must not be written (foreign files, bad name)."""


class BusyError(BrushDesignError, RuntimeError):
    """Another brushdesign run holds the output folder (exit status 1: retry later)."""


class NonFiniteOutputError(BrushDesignError, ValueError):
    """A NaN or infinity about to be written to an output (a tool fault, exit status 1).

    Raised by :func:`brushdesign.io.dumps_json` instead of writing a number that
    JSON cannot hold; the CLI reports it as one line naming the field.
    """


class InfeasibleError(BrushDesignError, RuntimeError):
    """A valid spec whose targets cannot be met (exit status 3).

    Parameters
    ----------
    message : str
        Plain-words explanation.
    binding : sequence of str
        Names of the constraints that limit the design.
    result : object, optional
        The closest achievable result, marked infeasible.
    """

    def __init__(self, message: str, binding: Sequence[str] = (), result: object = None) -> None:
        self.binding = tuple(binding)
        self.result = result
        super().__init__(message)


class GeometryError(InputError):
    """A part cannot be built as a printable solid (the design's numbers do not print; exit 2).

    Parameters
    ----------
    part : str
        Name of the part.
    parameter : str
        The parameter that broke it.
    message : str
        What is wrong.
    """

    def __init__(self, part: str, parameter: str, message: str) -> None:
        self.part = part
        self.parameter = parameter
        super().__init__(f"part {part!r}: {parameter}: {message}")


class SolverError(BrushDesignError, RuntimeError):
    """A numerical solver failed in a way the tool could not recover from."""
