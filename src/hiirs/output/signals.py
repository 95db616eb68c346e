"""Interrupts: SIGINT and SIGTERM stop a command cleanly (exit 130 / 143, one line).

:func:`handle_termination` turns SIGTERM into :class:`Terminated` (a
:class:`KeyboardInterrupt`), so the same clean-up runs for both: the temporary files
are removed, the workers of a sweep are stopped, finished chunks are kept.
"""

from __future__ import annotations

import signal
from contextlib import contextmanager

__all__ = ["Terminated", "handle_termination", "exit_code"]


class Terminated(KeyboardInterrupt):
    """SIGTERM received (raised in the main thread by :func:`handle_termination`)."""


def _raise_terminated(signum, frame):
    raise Terminated()


@contextmanager
def handle_termination():
    """Within the block SIGTERM raises :class:`Terminated` and SIGINT :class:`KeyboardInterrupt`.

    SIGINT is handled even when the process was started with it ignored (a background
    job of a shell), so that ``kill -INT`` or an IDE's stop button always stops the
    command cleanly. The old handlers are restored after the block.

    Yields
    ------
    None
    """
    try:
        old_term = signal.signal(signal.SIGTERM, _raise_terminated)
        old_int = signal.signal(signal.SIGINT, signal.default_int_handler)
    except ValueError:  # not the main thread: leave signals alone
        yield
        return
    try:
        yield
    finally:
        signal.signal(signal.SIGTERM, old_term)
        signal.signal(signal.SIGINT, old_int)


def exit_code(exc: BaseException) -> int:
    """130 for SIGINT (Ctrl-C), 143 for SIGTERM.

    Parameters
    ----------
    exc : BaseException

    Returns
    -------
    int
    """
    return 143 if isinstance(exc, Terminated) else 130
