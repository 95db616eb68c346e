"""Progress on the terminal: the step being run and a bar, on standard error."""

from __future__ import annotations

import sys
import time

__all__ = ["Progress"]


class Progress:
    """Report steps ``[k/n] name`` with a bar; silent when ``quiet``.

    Parameters
    ----------
    total : int
        Number of steps.
    quiet : bool
    stream : file-like, optional
        Defaults to ``sys.stderr``.
    """

    def __init__(self, total: int, *, quiet: bool, stream=None) -> None:
        self.total = total
        self.quiet = quiet
        self.stream = stream if stream is not None else sys.stderr
        self.done = 0
        self.t0 = time.perf_counter()

    def _bar(self) -> str:
        width = 24
        filled = int(round(width * self.done / max(self.total, 1)))
        return "[" + "#" * filled + "." * (width - filled) + "]"

    def start(self, name: str) -> None:
        """Announce a step (``[bar] k/n name ...``) unless quiet.

        Parameters
        ----------
        name : str
            Name of the step.
        """
        if not self.quiet:
            self.stream.write(f"{self._bar()} {self.done + 1}/{self.total} {name} ...\n")
            self.stream.flush()

    def finish(self, name: str, ok: bool, seconds: float) -> None:
        """Close a step: count it as done and report its outcome unless quiet.

        Parameters
        ----------
        name : str
            Name of the step.
        ok : bool
            Whether it succeeded (``ok`` or ``FAILED``).
        seconds : float
            Time it took, s.
        """
        self.done += 1
        if not self.quiet:
            status = "ok" if ok else "FAILED"
            self.stream.write(f"{self._bar()} {self.done}/{self.total} {name}: {status} ({seconds:.2f} s)\n")
            self.stream.flush()

    def close(self) -> float:
        """Total elapsed time in s (printed unless quiet)."""
        elapsed = time.perf_counter() - self.t0
        if not self.quiet:
            self.stream.write(f"done in {elapsed:.1f} s\n")
        return elapsed
