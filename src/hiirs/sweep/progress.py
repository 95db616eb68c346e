"""Progress of a sweep: a one-line bar on a terminal, plain periodic lines otherwise.

On a terminal the bar is redrawn in place (carriage returns); on anything else (a log
file, a pipe) one plain line is written at most every ``log_interval`` seconds and at
the end, with no carriage return.
"""

from __future__ import annotations

import math
import sys
import time

__all__ = ["Progress"]


class Progress:
    """Progress on a stream (stderr): designs done, rate and ETA.

    Parameters
    ----------
    total, done : int
        Designs in all, and already done (resumed).
    stream : file, optional
        Default ``sys.stderr``.
    enabled : bool
    width : int
        Characters of the bar.
    min_interval : float
        Seconds between redraws on a terminal.
    tty : bool, optional
        Whether the stream is a terminal (default: ``stream.isatty()``).
    log_interval : float
        Seconds between plain lines when it is not.
    """

    def __init__(self, total: int, done: int = 0, *, stream=None, enabled: bool = True,
                 width: int = 28, min_interval: float = 0.2, tty: bool | None = None,
                 log_interval: float = 10.0) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.min_interval = min_interval
        self.t0 = time.perf_counter()
        self._last = -math.inf
        self._shown = False
        self._written = -1
        self._closed = False
        if tty is None:
            isatty = getattr(self.stream, "isatty", None)
            tty = bool(isatty()) if callable(isatty) else False
        self.tty = tty
        self.log_interval = log_interval

    @property
    def rate(self) -> float:
        """Designs per second computed in this run."""
        dt = time.perf_counter() - self.t0
        return (self.done - self.start_done) / dt if dt > 0 else 0.0

    def line(self) -> str:
        """The bar as text (no carriage return).

        Returns
        -------
        str
        """
        frac = self.done / self.total if self.total else 1.0
        fill = int(round(frac * self.width))
        rate = self.rate
        left = self.total - self.done
        eta = left / rate if rate > 0 else math.inf
        eta_s = "--:--" if not math.isfinite(eta) else _clock(eta)
        return (f"sweep [{'#' * fill}{'.' * (self.width - fill)}] {self.done}/{self.total} designs "
                f"{100 * frac:5.1f}%  {rate:,.1f} designs/s  ETA {eta_s}")

    def update(self, n: int) -> None:
        """Count ``n`` more designs done and redraw (at most every ``min_interval`` s).

        Parameters
        ----------
        n : int
        """
        self.done += n
        now = time.perf_counter()
        if not self.enabled:
            return
        if self.tty and (now - self._last >= self.min_interval or self.done >= self.total):
            self.stream.write("\r" + self.line())
        elif not self.tty and (now - self._last >= self.log_interval or self.done >= self.total):
            self.stream.write(self.line() + "\n")
        else:
            return
        self.stream.flush()
        self._last = now
        self._shown = True
        self._written = self.done

    def close(self) -> None:
        """End the bar with a newline (drawing it once if it never was); idempotent."""
        if self.enabled and not self._closed:
            if self.tty:
                self.stream.write(("" if self._shown else "\r" + self.line()) + "\n")
            elif self._written != self.done:
                self.stream.write(self.line() + "\n")
            self.stream.flush()
        self._closed = True


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"
