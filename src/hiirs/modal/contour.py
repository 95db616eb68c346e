"""Beyn's block contour-integral method on a rectangle.

For a rectangle ``box`` with centre ``c`` and half-diagonal ``r`` and the scaled
variable ``zeta = (s - c) / r``, the moments

    A_p = (1 / 2 pi i) \\oint zeta^p B(s)^{-1} V ds,   p = 0 .. 2K - 1,

are computed with Gauss-Legendre quadrature on each side (``V`` is an ``n x L``
random probe matrix from a seeded generator). The block Hankel matrices
``H0 = [A_{i+j}]`` and ``H1 = [A_{i+j+1}]`` (``K x K`` blocks) give the
linearisation ``U_r^H H1 W_r S_r^{-1}`` whose eigenvalues approximate the
eigenvalues inside the box.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable

import numpy as np

from hiirs.modal.region import Rectangle

__all__ = ["BeynOutput", "beyn"]


@dataclass(frozen=True)
class BeynOutput:
    """Approximate eigenpairs from one contour integral.

    Attributes
    ----------
    eigenvalues : numpy.ndarray of complex, shape (r,)
    eigenvectors : numpy.ndarray of complex, shape (r, n)
    rank : int
        Numerical rank of ``H0`` used.
    moments : int
        Number ``K`` of Hankel block rows used.
    ok : bool
        False if a quadrature node hit a singular matrix or a non-finite value.
    """

    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    rank: int
    moments: int
    ok: bool


def _moments(solves: np.ndarray, zeta: np.ndarray, weights: np.ndarray, n_mom: int) -> list[np.ndarray]:
    out = []
    zp = np.ones_like(zeta)
    for _ in range(n_mom):
        out.append(np.einsum("q,qnl->nl", weights * zp, solves) / (2j * np.pi))
        zp = zp * zeta
    return out


def beyn(
    matrix: Callable[[np.ndarray], np.ndarray],
    box: Rectangle,
    count: int,
    *,
    n: int,
    n_quad: int,
    n_probe: int,
    rank_tol: float,
    seed: int,
    max_moments: int = 4,
) -> BeynOutput:
    """Approximate the eigenpairs inside ``box``.

    Parameters
    ----------
    matrix : callable
        ``(k,) -> (k, n, n)``.
    box : Rectangle
    count : int
        Number of eigenvalues inside, with multiplicity (from the argument
        principle). The rank of ``H0`` is taken as ``count`` when its
        ``count``-th singular value exceeds ``rank_tol`` times the largest;
        otherwise more moments are used (up to ``max_moments``) and finally the
        numerical rank.
    n : int
        Matrix size.
    n_quad : int
        Gauss-Legendre nodes per side.
    n_probe : int
        Columns ``L`` of the probe matrix.
    rank_tol : float
        Relative singular-value threshold for the rank.
    seed : int
        Seed of the probe matrix generator.
    max_moments : int, optional
        Largest number ``K`` of Hankel block rows; default 4.

    Returns
    -------
    BeynOutput
    """
    empty = BeynOutput(np.zeros(0, complex), np.zeros((0, n), complex), 0, 0, False)
    if count <= 0:
        return BeynOutput(np.zeros(0, complex), np.zeros((0, n), complex), 0, 0, True)
    rng = np.random.default_rng(seed)
    v = rng.standard_normal((n, n_probe)) + 1j * rng.standard_normal((n, n_probe))
    nodes, weights = box.quadrature(n_quad)
    with np.errstate(all="ignore"):
        b = np.asarray(matrix(nodes), dtype=complex)
        if not np.all(np.isfinite(b)):
            return empty
        try:
            x = np.linalg.solve(b, np.broadcast_to(v, (nodes.size, n, n_probe)))
        except np.linalg.LinAlgError:
            return empty
    if not np.all(np.isfinite(x)):
        return empty
    c, r = box.center, box.half_diagonal
    zeta = (nodes - c) / r
    k0 = max(1, int(np.ceil(count / min(n_probe, n))))
    best = None
    for kk in range(k0, max(k0, max_moments) + 1):
        a = _moments(x, zeta, weights, 2 * kk)
        h0 = np.block([[a[i + j] for j in range(kk)] for i in range(kk)])
        h1 = np.block([[a[i + j + 1] for j in range(kk)] for i in range(kk)])
        u, sv, wh = np.linalg.svd(h0, full_matrices=False)
        if sv.size == 0 or sv[0] == 0:
            continue
        numrank = int(np.sum(sv > rank_tol * sv[0]))
        if numrank >= count and count <= sv.size:
            rk = count
        else:
            rk = numrank
        best = (u, sv, wh, h1, rk, kk)
        if rk == count:
            break
    if best is None or best[4] == 0:
        return BeynOutput(np.zeros(0, complex), np.zeros((0, n), complex), 0, 0, True)
    u, sv, wh, h1, rk, kk = best
    ur, wr, sr = u[:, :rk], np.conj(wh[:rk]).T, sv[:rk]
    lin = (np.conj(ur).T @ h1 @ wr) / sr[None, :]
    mu, y = np.linalg.eig(lin)
    vecs = (ur[:n] @ y).T
    return BeynOutput(c + r * mu, vecs, rk, kk, True)
