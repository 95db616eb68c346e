"""Real eigenvalues by sign changes of a scaled determinant on the real axis.

For a real system ``B(s)`` is real for real ``s``, so ``det B(s)`` is real. It is
replaced by the continuous, sign-preserving and overflow-free

    g(s) = sign(det B(s)) * exp((log|det B(s)| - L0) / n),

with ``L0`` the median of ``log|det B|`` over the grid. Sign changes of ``g`` on a
grid are bracketed and shrunk by vectorised bisection (every bracket at once, sixteen
interior points per round) to a relative width of ``xtol``. A sign change at which ``log|det B|`` rises instead
of falling (a pole) is reported separately. Neighbourhoods of accumulation points
(``singular_points``), where infinitely many roots cluster, are excluded and
listed. Roots of even multiplicity (no sign change) and two roots closer than the grid
spacing are not found here; :mod:`hiirs.modal.realcert` counts the roots of each segment
and finds those.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from hiirs.errors import ConfigError, ModelError
from hiirs.modal._arrays import frozen
from hiirs.modal.refine import matrix_and_derivative, residuals
from hiirs.numerics.bracket import multisect

__all__ = [
    "RealResult",
    "find_real_eigenvalues",
    "excluded_intervals",
    "DEFAULT_EXCLUSION",
    "DEFAULT_N_GRID",
    "DEFAULT_XTOL",
    "DEFAULT_IMAG_TOL",
    "BISECTION_ROUNDS",
    "BISECTION_POINTS",
    "MAX_ROUNDS",
    "CLUSTER_FRACTION",
]

#: Half-width of an excluded neighbourhood relative to ``max(|s_k|, 1)``.
DEFAULT_EXCLUSION = 1e-3
#: Uniform grid points over the interval (plus geometric points clustered towards every
#: excluded neighbourhood and interval end: :data:`CLUSTER_FRACTION` as many).
DEFAULT_N_GRID = 4000
#: Geometric points towards each excluded neighbourhood and interval end, as a fraction of the
#: uniform ones (a quarter: 23 per decade of distance for the modal analysis's 1 000). As many
#: as the uniform ones found the same roots on every preset (the certificate of
#: :mod:`hiirs.modal.realcert` finds a close pair that the grid misses) in 20-35 % more time
#: of the whole modal analysis.
CLUSTER_FRACTION = 0.25
#: Relative width to which each sign change is bisected (``DEFAULT_XTOL * max(|s|, 1)``).
DEFAULT_XTOL = 1e-14
#: Largest accepted ``max|Im B| / max|B|`` on the real axis.
DEFAULT_IMAG_TOL = 1e-10
#: Vectorised bisection rounds on the grid's brackets before the pole test, each with this
#: many interior points; the sign changes are then bisected to ``xtol`` in at most
#: ``MAX_ROUNDS`` rounds (17 times narrower each).
BISECTION_ROUNDS = 2
BISECTION_POINTS = 16
MAX_ROUNDS = 40


@dataclass(frozen=True)
class RealResult:
    """Real eigenvalues in an interval.

    Attributes
    ----------
    roots : numpy.ndarray of float, shape (k,)
        Sorted real eigenvalues (sign changes of ``det B``).
    residuals : numpy.ndarray of float, shape (k,)
        Relative residuals (definition in :mod:`hiirs.modal.refine`).
    eigenvectors : numpy.ndarray of complex, shape (k, n)
    poles : numpy.ndarray of float, shape (p,)
        Sign changes through infinity (poles of ``det B``), not eigenvalues.
    excluded : numpy.ndarray of float, shape (m, 2)
        Excluded intervals ``[lo, hi]`` around ``singular_points``.
    singular_points : numpy.ndarray of float, shape (m,)
        The accumulation points inside the interval.
    interval : tuple of float
    n_grid : int
        Grid points actually evaluated.
    """

    roots: np.ndarray
    residuals: np.ndarray
    eigenvectors: np.ndarray
    poles: np.ndarray
    excluded: np.ndarray
    singular_points: np.ndarray
    interval: tuple[float, float]
    n_grid: int

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation (eigenvectors left out)."""
        return {
            "roots": [float(x) for x in self.roots],
            "residuals": [float(x) for x in self.residuals],
            "poles": [float(x) for x in self.poles],
            "excluded": [[float(a), float(b)] for a, b in self.excluded],
            "singular_points": [float(x) for x in self.singular_points],
            "interval": [float(self.interval[0]), float(self.interval[1])],
            "n_grid": int(self.n_grid),
        }


def _validate_interval(interval: Sequence[float]) -> tuple[float, float]:
    try:
        a, b = (float(x) for x in interval)
    except (TypeError, ValueError):
        raise ConfigError("interval", interval, "a pair (a, b) of finite reals with a < b") from None
    if not (math.isfinite(a) and math.isfinite(b) and a < b):
        raise ConfigError("interval", interval, "a pair (a, b) of finite reals with a < b")
    return a, b


def excluded_intervals(singular_points: Sequence[float], a: float, b: float,
                       exclusion: float = DEFAULT_EXCLUSION) -> tuple[np.ndarray, np.ndarray]:
    """The singular points near ``[a, b]`` and the neighbourhoods a search of it leaves out.

    Parameters
    ----------
    singular_points : sequence of float
        Accumulation points of eigenvalues on the real axis.
    a, b : float
        The interval searched.
    exclusion : float, optional
        Relative half-width of each neighbourhood (:func:`find_real_eigenvalues`).

    Returns
    -------
    points : numpy.ndarray
        The sorted singular points whose neighbourhood meets ``[a, b]``.
    excluded : numpy.ndarray
        Their neighbourhoods ``[s_k - w_k, s_k + w_k]``, ``w_k = exclusion * max(|s_k|, 1)``,
        shape (m, 2): :attr:`RealResult.excluded` of a search of ``[a, b]``.
    """
    sp = np.sort(np.asarray(tuple(singular_points), dtype=float).ravel())
    if not np.all(np.isfinite(sp)):
        raise ConfigError("singular_points", tuple(singular_points), "finite real numbers")
    sp = sp[(sp > a - exclusion * np.maximum(np.abs(sp), 1.0)) & (sp < b + exclusion * np.maximum(np.abs(sp), 1.0))]
    hw = exclusion * np.maximum(np.abs(sp), 1.0)
    excl = np.stack([sp - hw, sp + hw], axis=1) if sp.size else np.zeros((0, 2))
    return sp, excl


def _excluded(excl: np.ndarray, x: np.ndarray) -> np.ndarray:
    """Mask of the points of ``x`` inside an excluded interval."""
    m = np.zeros(x.shape, dtype=bool)
    for lo, hi in excl:
        m |= (x >= lo) & (x <= hi)
    return m


def _grid(a: float, b: float, n_grid: int, excl: np.ndarray) -> np.ndarray:
    """Uniform grid plus geometric clusters towards the exclusion edges and the ends
    (:data:`CLUSTER_FRACTION` of ``n_grid`` points each, at least 16)."""
    pts = [np.linspace(a, b, int(n_grid))]
    length = b - a
    edges = [(a, +1.0), (b, -1.0)] + [(lo, -1.0) for lo, _ in excl] + [(hi, +1.0) for _, hi in excl]
    for e, direction in edges:
        d0 = max(1e-9 * max(abs(e), 1.0), 1e-12 * length)
        pts.append(e + direction * np.geomspace(d0, length, max(16, int(CLUSTER_FRACTION * n_grid))))
    x = np.unique(np.concatenate(pts))
    return x[(x >= a) & (x <= b) & ~_excluded(excl, x)]


def _logdet(matrix: Callable[[np.ndarray], np.ndarray], xs: np.ndarray,
            imag_tol: float) -> tuple[np.ndarray, np.ndarray, int]:
    """``sign(det B)``, ``log|det B|`` (NaN where ``B`` is not finite) and ``n`` at real ``xs``.

    A point may fall on a pole of ``B`` (a bisection converges onto one): ``B`` is then not
    finite there, which is expected and handled, so floating-point warnings of the evaluation
    are silenced."""
    with np.errstate(all="ignore"):
        bm = np.asarray(matrix(np.asarray(xs, dtype=complex)))
    if bm.ndim != 3 or bm.shape[0] != xs.size or bm.shape[1] != bm.shape[2]:
        raise ModelError(f"matrix: returned shape {bm.shape} for {xs.size} points, expected ({xs.size}, n, n)")
    with np.errstate(all="ignore"):
        big = np.max(np.abs(bm), axis=(1, 2))
        im = np.max(np.abs(np.imag(bm)), axis=(1, 2))
        finite = np.isfinite(big)
        if np.any(finite & (im > imag_tol * np.maximum(big, np.finfo(float).tiny))):
            i = int(np.flatnonzero(finite & (im > imag_tol * big))[0])
            raise ModelError(
                f"matrix: not real at s = {xs[i]!r} (max |Im B| = {im[i]:.3g}, max |B| = {big[i]:.3g});"
                " expected a real system"
            )
        sign, la = np.linalg.slogdet(np.where(finite[:, None, None], np.real(bm), 0.0))
    sign = np.where(finite, sign, np.nan)
    la = np.where(finite, la, np.nan)
    return sign, la, bm.shape[1]


@dataclass(frozen=True)
class _Scaled:
    """The scaled determinant ``g`` of one search: ``L0`` and ``n`` fixed on the grid."""

    matrix: Callable[[np.ndarray], np.ndarray]
    imag_tol: float
    l0: float
    n: int

    def logdet(self, xs: np.ndarray) -> tuple[np.ndarray, np.ndarray, int]:
        """:func:`_logdet` of this search's matrix."""
        return _logdet(self.matrix, xs, self.imag_tol)

    def g(self, sg: np.ndarray, lg: np.ndarray) -> np.ndarray:
        """``g`` from the sign and the log-modulus of ``det B``."""
        with np.errstate(all="ignore"):
            return np.where(sg == 0, 0.0, sg * np.exp(np.clip((lg - self.l0) / self.n, -700.0, 700.0)))



def _brackets(x: np.ndarray, g: np.ndarray,
              excl: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Exact zeros on the grid and sign-change brackets ``lo, hi, g(lo)``.

    A bracket is two consecutive grid points, both usable, not separated by an excluded zone.
    """
    ok = np.isfinite(g[:-1]) & np.isfinite(g[1:])
    mid = 0.5 * (x[:-1] + x[1:])
    cont = ~_excluded(excl, mid)
    for lo, hi in excl:
        cont &= ~((x[:-1] < lo) & (x[1:] > hi))
    exact = np.flatnonzero(g == 0)
    brk = np.flatnonzero(ok & cont & (np.sign(g[:-1]) * np.sign(g[1:]) < 0))
    return x[exact], x[brk].copy(), x[brk + 1].copy(), g[brk].copy()


def _bisect(scaled: _Scaled, lo_x: np.ndarray, hi_x: np.ndarray, glo: np.ndarray,
            xtol: float | None = None) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Shrink every bracket by vectorised rounds of :data:`BISECTION_POINTS` interior points.

    Without ``xtol``, :data:`BISECTION_ROUNDS` rounds; with it, until every bracket is no wider
    than ``xtol * max(|lo|, 1)`` (at most :data:`MAX_ROUNDS`). Returns ``lo, hi`` and a mask of
    the brackets whose sign change sits exactly on a sample (``g == 0`` there: ``lo == hi``).
    """
    def g(x: np.ndarray) -> np.ndarray:
        sg, lg, _ = scaled.logdet(x)
        return scaled.g(sg, lg)

    if xtol is None:
        return multisect(g, lo_x, hi_x, glo, points=BISECTION_POINTS, rounds=BISECTION_ROUNDS)
    return multisect(g, lo_x, hi_x, glo, points=BISECTION_POINTS, rounds=MAX_ROUNDS,
                     narrow=lambda lo, hi: ~((hi - lo) > xtol * np.maximum(np.abs(lo), 1.0)))


def _sign_changes(scaled: _Scaled, exact_zeros: np.ndarray, lo_x: np.ndarray, hi_x: np.ndarray,
                  xtol: float) -> np.ndarray:
    """The sorted sign changes of ``g``: the exact grid zeros and each bracket bisected to ``xtol``.

    A bracket whose end values no longer differ in sign (``g`` re-evaluated there) holds no
    sign change and is dropped; the rest are bisected together, all brackets in one
    evaluation per round (the sign change sits within half the final width of the midpoint).
    """
    if lo_x.size:
        sg, lg, _ = scaled.logdet(np.concatenate([lo_x, hi_x]))
        ge = scaled.g(sg, lg)
        flo, fhi = ge[:lo_x.size], ge[lo_x.size:]
        keep = (flo == 0.0) | (fhi == 0.0) | (np.sign(flo) * np.sign(fhi) < 0)
        at_lo, at_hi = keep & (flo == 0.0), keep & (flo != 0.0) & (fhi == 0.0)
        inner = keep & ~at_lo & ~at_hi
        lo, hi, exact = _bisect(scaled, lo_x[inner].copy(), hi_x[inner].copy(), flo[inner].copy(), xtol)
        found = np.concatenate([lo_x[at_lo], hi_x[at_hi], np.where(exact, lo, 0.5 * (lo + hi))])
    else:
        found = np.zeros(0)
    return np.sort(np.concatenate([np.asarray(exact_zeros, dtype=float), found]))


def _split_poles(scaled: _Scaled, roots_arr: np.ndarray, x: np.ndarray,
                 la: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Zeros and poles among the sign changes.

    At a zero ``log|det B|`` drops below the bracketing grid values, at a pole it rises; a
    sign change where ``B`` is not finite (the bisection landed on the pole itself) is a pole.
    """
    if not roots_arr.size:
        return roots_arr, np.zeros(0)
    _, lr, _ = scaled.logdet(roots_arr)
    idx = np.clip(np.searchsorted(x, roots_arr), 1, x.size - 1)
    ref2 = np.minimum(la[idx - 1], la[idx])
    is_pole = np.isnan(lr) | (np.isfinite(lr) & (lr > ref2 - math.log(10.0)))
    return roots_arr[~is_pole], roots_arr[is_pole]


def find_real_eigenvalues(
    matrix: Callable[[np.ndarray], np.ndarray],
    interval: Sequence[float],
    *,
    singular_points: Sequence[float] = (),
    exclusion: float = DEFAULT_EXCLUSION,
    n_grid: int = DEFAULT_N_GRID,
    xtol: float = DEFAULT_XTOL,
    imag_tol: float = DEFAULT_IMAG_TOL,
) -> RealResult:
    """Bracket and refine the real eigenvalues of ``B(s) v = 0`` in an interval.

    Parameters
    ----------
    matrix : callable
        ``(k,) complex -> (k, n, n)``, real-valued for real ``s``.
    interval : (float, float)
        ``(a, b)`` with ``a < b``.
    singular_points : sequence of float, optional
        Accumulation points of eigenvalues; ``|s - s_k| <= exclusion *
        max(|s_k|, 1)`` is excluded. Default: none.
    exclusion : float, optional
        Relative half-width of excluded neighbourhoods; default
        :data:`DEFAULT_EXCLUSION` (1e-3).
    n_grid : int, optional
        Uniform grid size; default :data:`DEFAULT_N_GRID` (4000). A quarter as many
        (:data:`CLUSTER_FRACTION`) geometrically spaced points are added towards each excluded
        neighbourhood (both sides) and each interval end.
    xtol : float, optional
        Relative width of the final brackets; default :data:`DEFAULT_XTOL` (1e-14).
    imag_tol : float, optional
        Tolerance on the imaginary part of ``B`` for real ``s``; default
        :data:`DEFAULT_IMAG_TOL` (1e-10).

    Returns
    -------
    RealResult

    Raises
    ------
    ConfigError
        For invalid options.
    ModelError
        If ``matrix`` has the wrong shape or is not real on the real axis.
    """
    a, b = _validate_interval(interval)
    if not (math.isfinite(exclusion) and exclusion > 0):
        raise ConfigError("exclusion", exclusion, "a finite number > 0")
    if int(n_grid) != n_grid or n_grid < 16:
        raise ConfigError("n_grid", n_grid, "an integer >= 16")
    sp, excl = excluded_intervals(singular_points, a, b, exclusion)
    x = _grid(a, b, n_grid, excl)
    sign, la, n = _logdet(matrix, x, imag_tol)
    finite_la = la[np.isfinite(la)]
    scaled = _Scaled(matrix, imag_tol, float(np.median(finite_la)) if finite_la.size else 0.0, n)
    exact_zeros, lo_x, hi_x, glo = _brackets(x, scaled.g(sign, la), excl)
    lo_x, hi_x, _ = _bisect(scaled, lo_x, hi_x, glo)
    roots_arr, pls = _split_poles(scaled, _sign_changes(scaled, exact_zeros, lo_x, hi_x, xtol), x, la)
    if roots_arr.size:
        bm, db = matrix_and_derivative(matrix, roots_arr.astype(complex))
        res, vecs = residuals(bm, db, roots_arr.astype(complex))
    else:
        res, vecs = np.zeros(0), np.zeros((0, n), complex)
    return RealResult(
        roots=frozen(roots_arr, float),
        residuals=frozen(res, float),
        eigenvectors=frozen(vecs, complex),
        poles=frozen(np.asarray(pls, dtype=float), float),
        excluded=frozen(excl, float),
        singular_points=frozen(sp, float),
        interval=(a, b),
        n_grid=int(x.size),
    )
