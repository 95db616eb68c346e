"""The phase of a determinant, and its increments along a path.

A determinant's phase is taken from ``slogdet`` (no overflow); along a path of points it
is followed by its increments brought to ``[-pi, pi)`` (:func:`phase_steps`), which sum
to the unwrapped change when the path is sampled finely enough.
"""

from __future__ import annotations

import numpy as np

__all__ = ["wrap_phase", "phase_steps", "log_det", "det_phase"]


def wrap_phase(a: np.ndarray) -> np.ndarray:
    """Phases (or phase differences) brought to ``[-pi, pi)``.

    Parameters
    ----------
    a : array_like of float

    Returns
    -------
    numpy.ndarray of float
    """
    return (np.asarray(a) + np.pi) % (2.0 * np.pi) - np.pi


def phase_steps(phase: np.ndarray, axis: int = -1) -> np.ndarray:
    """Increments of a phase between successive points of a path, in ``[-pi, pi)``.

    Parameters
    ----------
    phase : array_like of float
        The phase at the points (modulo ``2 pi``), along ``axis``.
    axis : int, optional
        The path's axis; default the last.

    Returns
    -------
    numpy.ndarray of float
        One fewer along ``axis``; their sum is the unwrapped change.
    """
    return wrap_phase(np.diff(np.asarray(phase), axis=axis))


def log_det(b: np.ndarray) -> np.ndarray:
    """``log |det b| + i arg det b`` of a stack of square matrices.

    Parameters
    ----------
    b : numpy.ndarray, shape S + (n, n)

    Returns
    -------
    numpy.ndarray of complex, shape S
        Real part ``-inf`` where the determinant is zero; NaN where ``b`` is not finite.
    """
    sign, logabs = np.linalg.slogdet(b)
    return logabs + 1j * np.angle(sign)


def det_phase(b: np.ndarray, log_pivots: np.ndarray | None = None) -> np.ndarray:
    """``arg det b`` of a stack of square matrices (modulo ``2 pi``).

    Parameters
    ----------
    b : numpy.ndarray, shape S + (n, n)
    log_pivots : numpy.ndarray of complex, shape S, optional
        Logarithms of further factors of the determinant (pivots eliminated before):
        their imaginary part is added.

    Returns
    -------
    numpy.ndarray of float, shape S
        NaN where the determinant is zero or not finite.
    """
    with np.errstate(all="ignore"):
        ld = log_det(b)
        ph = ld.imag if log_pivots is None else ld.imag + np.imag(log_pivots)
        return np.where(np.isfinite(ld.real) & np.isfinite(ph), ph, np.nan)
