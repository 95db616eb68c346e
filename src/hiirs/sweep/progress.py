"""A one-line progress bar of a sweep: designs done, rate and ETA."""

from __future__ import annotations

import math
import sys
import time

__all__ = ["Progress"]


class Progress:
    """A one-line progress bar on a stream (stderr): designs done, rate and ETA."""

    def __init__(self, total: int, done: int = 0, *, stream=None, enabled: bool = True,
                 width: int = 28, min_interval: float = 0.2) -> None:
        self.total, self.done, self.start_done = total, done, done
        self.stream = stream if stream is not None else sys.stderr
        self.enabled = enabled
        self.width = width
        self.min_interval = min_interval
        self.t0 = time.perf_counter()
        self._last = -math.inf
        self._shown = False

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
        if self.enabled and (now - self._last >= self.min_interval or self.done >= self.total):
            self.stream.write("\r" + self.line())
            self.stream.flush()
            self._last = now
            self._shown = True

    def close(self) -> None:
        """End the bar with a newline (drawing it once if it never was)."""
        if self.enabled:
            if not self._shown:
                self.stream.write("\r" + self.line())
            self.stream.write("\n")
            self.stream.flush()


def _clock(seconds: float) -> str:
    s = int(round(seconds))
    h, rem = divmod(s, 3600)
    m, s = divmod(rem, 60)
    return f"{h}:{m:02d}:{s:02d}" if h else f"{m:02d}:{s:02d}"
