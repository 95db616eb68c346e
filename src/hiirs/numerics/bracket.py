"""Sign changes narrowed by vectorised multisection: every bracket at once, many points a round."""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["multisect"]


def multisect(values: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray, side: np.ndarray, *,
              points: int, rounds: int,
              narrow: Callable[[np.ndarray, np.ndarray], np.ndarray] | None = None
              ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Narrow brackets ``[lo, hi]`` of a sign change of ``f``, ``points`` interior points a round.

    Each round evaluates ``points`` equally spaced interior points of every bracket still to do
    in one call of ``values`` and keeps the part where the sign first leaves ``side`` (a part
    ``points + 1`` times narrower). A point where ``f`` is 0 is the sign change itself (the
    bracket becomes that point, ``exact``); a point where ``f`` is not finite ends the part, as
    a change of sign would.

    Parameters
    ----------
    values : callable
        ``f`` at an array of points, real (its sign is what counts).
    lo, hi : numpy.ndarray
        Brackets, ``lo < hi``; not changed (copies are narrowed).
    side : numpy.ndarray
        ``f`` at ``lo``, or anything of its sign; ``f(hi)`` has the other.
    points : int
        Interior points per bracket and round.
    rounds : int
        Most rounds.
    narrow : callable, optional
        ``narrow(lo, hi)``: the brackets narrow enough to stop. Default None: all ``rounds``.

    Returns
    -------
    lo, hi : numpy.ndarray
        The narrowed brackets.
    exact : numpy.ndarray of bool
        Where the sign change is a point at which ``f`` is 0 (``lo == hi`` there).
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    sign = np.sign(np.asarray(side, dtype=float))
    exact = np.zeros(lo.size, dtype=bool)
    frac = np.linspace(0.0, 1.0, int(points) + 2)[1:-1]
    for _ in range(int(rounds)):
        todo = ~exact if narrow is None else ~exact & ~narrow(lo, hi)
        if not todo.any():
            break
        a, b = lo[todo], hi[todo]
        x = np.concatenate([a[:, None], a[:, None] + (b - a)[:, None] * frac, b[:, None]], axis=1)
        f = np.asarray(values(x[:, 1:-1].ravel()), dtype=float).reshape(a.size, frac.size)
        same = np.concatenate([np.ones((a.size, 1), bool), np.sign(f) == sign[todo][:, None],
                               np.zeros((a.size, 1), bool)], axis=1)
        j = np.argmin(same, axis=1)               # the first point (of x) off lo's side
        rows = np.arange(a.size)
        zero = np.concatenate([np.zeros((a.size, 1), bool), f == 0, np.zeros((a.size, 1), bool)], axis=1)[rows, j]
        hi[todo] = x[rows, j]
        lo[todo] = np.where(zero, x[rows, j], x[rows, j - 1])
        exact[todo] = zero
    return lo, hi, exact
