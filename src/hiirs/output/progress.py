"""Progress of long runs, on standard error: the one progress display of hiirs.

Every long command (reproduce, report, sweep, simulate, validate-linear, calibrate)
shows its progress through :class:`Progress`: on a terminal one line redrawn in place
(carriage returns) with a bar, the amount done, the rate and the time left; on anything
else (a log file, a pipe) one plain line at most every ``log_interval`` seconds and at
the end, with no carriage return. Lines written through :meth:`Progress.note` (a
finished step) stay above the bar. Progress never goes to standard output or a file the
command writes; a command shows it on a terminal, elsewhere with ``--progress``
(:func:`wanted`).

Written here rather than taken from a library (tqdm, rich): the plain periodic lines off
a terminal, the notes between redraws and amounts in simulated seconds are each a few
lines, the display imports nothing, and the lower layers only see a callable.
"""

from __future__ import annotations

import math
import os
import sys
import time

__all__ = ["Progress", "wanted"]


def wanted(flag: bool | None, stream=None) -> bool:
    """Whether to show progress: ``--progress``/``--no-progress``, else when ``stream`` is a terminal.

    Parameters
    ----------
    flag : bool or None
        The command's ``--progress`` (True), ``--no-progress`` (False) or neither (None).
    stream : file, optional
        Where progress would go (default ``sys.stderr``).

    Returns
    -------
    bool
        With neither option: False under pytest (``PYTEST_CURRENT_TEST``) or off a terminal.
    """
    if flag is not None:
        return bool(flag)
    return _isatty(sys.stderr if stream is None else stream) and "PYTEST_CURRENT_TEST" not in os.environ


def _isatty(stream) -> bool:
    isatty = getattr(stream, "isatty", None)
    try:
        return bool(isatty()) if callable(isatty) else False
    except ValueError:  # a closed stream
        return False


class Progress:
    """Progress of one run on a stream (stderr): amount done, rate and time left.

    Parameters
    ----------
    total : float
        The amount of work in all (designs, steps, simulated seconds).
    done : float
        Already done (a resumed run).
    label : str
        What runs, first on the line.
    unit : str
        The amount's unit, after the counts and in the rate.
    digits : int
        Decimals of the counts (0: whole numbers).
    stream : file, optional
        Default ``sys.stderr``.
    enabled : bool
        False: nothing is written.
    width : int
        Characters of the bar.
    min_interval : float
        Seconds between redraws on a terminal.
    tty : bool, optional
        Whether the stream is a terminal (default: ``stream.isatty()``).
    log_interval : float
        Seconds between plain lines when it is not.
    """

    def __init__(self, total: float, done: float = 0, *, label: str = "sweep", unit: str = "designs",
                 digits: int = 0, stream=None, enabled: bool = True, width: int = 28,
                 min_interval: float = 0.2, tty: bool | None = None, log_interval: float = 10.0) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.label, self.unit, self.digits = label, unit, digits
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.min_interval = min_interval
        self.tty = _isatty(self.stream) if tty is None else tty
        self.log_interval = log_interval
        self.step = ""
        self.t0 = time.perf_counter()
        self._last = -math.inf
        self._shown = False
        self._drawn = 0
        self._written = -1.0
        self._closed = False

    @property
    def rate(self) -> float:
        """Amount per second done in this run."""
        dt = time.perf_counter() - self.t0
        return (self.done - self.start_done) / dt if dt > 0 else 0.0

    @property
    def elapsed(self) -> float:
        """Seconds since the display was made."""
        return time.perf_counter() - self.t0

    def line(self) -> str:
        """The progress as one line of text (no carriage return).

        Returns
        -------
        str
        """
        frac = min(1.0, self.done / self.total) if self.total else 1.0
        fill = int(round(frac * self.width))
        rate = self.rate
        eta = (self.total - self.done) / rate if rate > 0 else math.inf
        eta_s = "--:--" if not math.isfinite(eta) else _clock(eta)
        d = self.digits
        step = f"  {self.step}" if self.step else ""
        return (f"{self.label} [{'#' * fill}{'.' * (self.width - fill)}] {self.done:,.{d}f}/{self.total:,.{d}f} "
                f"{self.unit} {100 * frac:5.1f}%  {rate:,.1f} {self.unit}/s  ETA {eta_s}{step}")

    def update(self, n: float = 1) -> None:
        """Count ``n`` more done and redraw (on a terminal at most every ``min_interval`` s).

        Parameters
        ----------
        n : float
        """
        self.advance_to(self.done + n)

    def advance_to(self, done: float) -> None:
        """Set the amount done (never backwards) and redraw as :meth:`update` does.

        Parameters
        ----------
        done : float
        """
        self.done = max(self.done, done)
        now = time.perf_counter()
        if not self.enabled:
            return
        end = self.done >= self.total
        if self.tty and (now - self._last >= self.min_interval or end):
            self._draw()
        elif not self.tty and (now - self._last >= self.log_interval or (end and self._written != self.done)):
            self.stream.write(self.line() + "\n")
            self._written = self.done
        else:
            return
        self.stream.flush()
        self._last = now
        self._shown = True

    def note(self, text: str) -> None:
        """Write ``text`` as a line of its own (above the bar on a terminal).

        Parameters
        ----------
        text : str
        """
        if not self.enabled:
            return
        if self.tty and self._shown:
            self.stream.write("\r" + text.ljust(self._drawn) + "\n")
            self._draw()
        else:
            self.stream.write(text + "\n")
        self.stream.flush()

    def _draw(self) -> None:
        text = self.line()
        self.stream.write("\r" + text.ljust(self._drawn))
        self._drawn = len(text)
        self._shown = True

    def close(self) -> float:
        """End the display (drawing it once if it never was); idempotent.

        Returns
        -------
        float
            Seconds since the display was made.
        """
        if self.enabled and not self._closed:
            if self.tty:
                if not self._shown:
                    self._draw()
                self.stream.write("\n")
            elif self._written != self.done:
                self.stream.write(self.line() + "\n")
            self.stream.flush()
        self._closed = True
        return self.elapsed


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"
