"""Ctrl-C that native solvers cannot swallow.

IPOPT (through CasADi) and OSQP catch SIGINT inside a solve and return early
with a status, so a loop over many solves would go on after the user pressed
Ctrl-C.  The command line installs :func:`install`: its handler records the
interrupt before raising :class:`KeyboardInterrupt` as Python's default does,
and the solver loops call :func:`check` after each native call, which raises it
again if the native code swallowed it.
"""

from __future__ import annotations

import contextlib
import io
import signal
import sys
from collections.abc import Iterator

_pending = False


def _handler(signum: int, frame: object) -> None:
    global _pending
    _pending = True
    raise KeyboardInterrupt


def install() -> None:
    """Use the recording SIGINT handler (unless SIGINT is ignored, e.g. in a background job)."""
    global _pending
    _pending = False
    if signal.getsignal(signal.SIGINT) is signal.SIG_IGN:
        return
    with contextlib.suppress(ValueError):  # not the main thread: leave the handler alone
        signal.signal(signal.SIGINT, _handler)


def check() -> None:
    """Raise :class:`KeyboardInterrupt` if a Ctrl-C arrived and was swallowed since install."""
    if _pending:
        raise KeyboardInterrupt


def pending() -> bool:
    """Whether a Ctrl-C arrived since :func:`install`."""
    return _pending


@contextlib.contextmanager
def native_call() -> Iterator[None]:
    """Hold what a native solver prints to ``sys.stderr`` (CasADi writes its warnings
    there) until it returns: printed then, dropped if the call was interrupted (CasADi's
    own 'KeyboardInterruptException' warning would make the one-line message two)."""
    saved, held = sys.stderr, io.StringIO()
    sys.stderr = held
    interrupted = True
    try:
        yield
        interrupted = _pending
    finally:
        sys.stderr = saved
        text = held.getvalue()
        if text and not interrupted:
            saved.write(text)
