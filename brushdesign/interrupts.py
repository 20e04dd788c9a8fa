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


def _borrow_handler():
    """Install the recording handler for one native call when Python's default one is in
    place (library use, no :func:`install`); returns the handler to put back, or None."""
    if signal.getsignal(signal.SIGINT) is not signal.default_int_handler:
        return None
    try:
        signal.signal(signal.SIGINT, _handler)
    except ValueError:  # not the main thread
        return None
    return signal.default_int_handler


@contextlib.contextmanager
def native_call() -> Iterator[None]:
    """Run one native solver call so that a Ctrl-C during it always ends in
    :class:`KeyboardInterrupt`, whatever the solver made of it.

    CasADi runs the Python handler from inside its solvers; IPOPT then returns
    'User_Requested_Stop' or 'NonIpopt_Exception_Thrown', ``sqpmethod`` some ordinary
    failure status, and a solver or function evaluation may instead raise a
    ``RuntimeError`` naming 'KeyboardInterrupt'.  None of those is a Ctrl-C to the
    caller, so the call is judged by the handler's record: interrupted, it raises
    :class:`KeyboardInterrupt` on the way out.  Without :func:`install` (library use)
    the recording handler stands in for Python's default one during the call.

    What the solver prints to ``sys.stderr`` (CasADi writes its warnings there) is held
    until it returns: printed then, dropped if the call was interrupted (CasADi's own
    'KeyboardInterruptException' warning would make the one-line message two).
    """
    global _pending
    restore = _borrow_handler()
    if restore is not None:
        _pending = False  # a Ctrl-C caught by the caller earlier is not this call's
    saved, held = sys.stderr, io.StringIO()
    sys.stderr = held
    interrupted = True
    try:
        try:
            yield
        except KeyboardInterrupt:
            raise
        except Exception as exc:
            if _pending or (isinstance(exc, RuntimeError) and "KeyboardInterrupt" in str(exc)):
                raise KeyboardInterrupt from None
            interrupted = False
            raise
        interrupted = _pending
        if interrupted:
            raise KeyboardInterrupt
    finally:
        sys.stderr = saved
        if restore is not None:
            signal.signal(signal.SIGINT, restore)
            _pending = False
        text = held.getvalue()
        if text and not interrupted:
            saved.write(text)
