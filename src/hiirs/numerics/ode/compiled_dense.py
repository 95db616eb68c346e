"""Small dense solves of the compiled engine (numba), in place and without LAPACK calls.

The Newton matrix on the stages (``3|S|`` square) and the error estimate's capacitance
matrix (``|S|`` square) are factorised here by Gaussian elimination with partial
pivoting, LAPACK's ``dgetf2`` step by step (the first largest entry of a column is the
pivot, the multipliers scaled by the pivot's reciprocal), on the matrix stored by
columns: ``at[j, i]`` is entry ``(i, j)``, so that every inner loop runs along
contiguous memory. A call through numba's ``np.linalg.solve`` copied the matrix and
the right-hand side, checked them and called LAPACK: several times the elimination's
own work at these sizes.
"""

from __future__ import annotations

from numba import njit

from hiirs.numerics.kernel_cache import guard

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["lu_factor_columns", "lu_solve_columns"]


@njit(cache=True)
def lu_factor_columns(at, piv, work):
    """Factorise ``A = P L U`` in place, ``A`` stored by columns (``at[j, i] = A[i, j]``).

    The elimination of ``dgetf2`` with its updates delayed by panels of four pivots: a
    panel's columns are eliminated one pivot at a time, then every later column takes the
    panel's four updates in one pass over its entries, in the order of the one-pivot
    elimination (so the factors are the same to the bit: each entry has the same
    subtractions in the same order), loading and storing it once instead of four times.

    Parameters
    ----------
    at : numpy.ndarray
        ``(n, n)``; on return ``L``'s multipliers below the diagonal and ``U`` on and
        above it, by columns.
    piv : numpy.ndarray
        ``(n,)`` integers: the row swapped with row ``k`` at step ``k``.
    work : numpy.ndarray
        ``(4, n)`` floats, overwritten.

    Returns
    -------
    bool
        False when a pivot is zero (``A`` singular).
    """
    n = at.shape[0]
    for k0 in range(0, n, 4):
        k1 = min(k0 + 4, n)
        for k in range(k0, k1):              # the panel, one pivot at a time (rows swapped in every column)
            p, big = k, abs(at[k, k])
            for i in range(k + 1, n):
                v = abs(at[k, i])
                if v > big:
                    p, big = i, v
            piv[k] = p
            if big == 0.0:
                return False
            if p != k:
                for j in range(n):
                    at[j, k], at[j, p] = at[j, p], at[j, k]
            inv = 1.0 / at[k, k]
            for i in range(k + 1, n):
                at[k, i] = at[k, i] * inv
            for j in range(k + 1, k1):
                f = at[j, k]
                if f != 0.0:
                    for i in range(k + 1, n):
                        at[j, i] -= f * at[k, i]
        if k1 < n:                           # a full panel: the later columns' four updates at once
            _panel_update(at, k0, work)
    return True


@njit(cache=True)
def _panel_update(at, k0, work):
    """The updates of the four pivots ``k0 … k0 + 3`` on every column after them: each column's
    entries of ``U`` in the panel's rows (its unit lower triangle solved), then its rows below
    (the multipliers copied to ``work``, apart from ``at``: the update vectorises)."""
    n, k1 = at.shape[0], k0 + 4
    m = n - k1
    for r in range(4):
        for i in range(m):
            work[r, i] = at[k0 + r, k1 + i]
    w0, w1, w2, w3 = work[0], work[1], work[2], work[3]
    l01, l02, l03 = at[k0, k0 + 1], at[k0, k0 + 2], at[k0, k0 + 3]
    l12, l13, l23 = at[k0 + 1, k0 + 2], at[k0 + 1, k0 + 3], at[k0 + 2, k0 + 3]
    for j in range(k1, n):
        f0 = at[j, k0]
        f1 = at[j, k0 + 1] - f0 * l01
        f2 = (at[j, k0 + 2] - f0 * l02) - f1 * l12
        f3 = ((at[j, k0 + 3] - f0 * l03) - f1 * l13) - f2 * l23
        at[j, k0 + 1], at[j, k0 + 2], at[j, k0 + 3] = f1, f2, f3
        if f0 == 0.0 and f1 == 0.0 and f2 == 0.0 and f3 == 0.0:
            continue
        col = at[j, k1:]
        for i in range(m):
            col[i] = (((col[i] - f0 * w0[i]) - f1 * w1[i]) - f2 * w2[i]) - f3 * w3[i]


@njit(cache=True)
def lu_solve_columns(at, piv, b):
    """Solve ``A x = b`` in place (``b`` becomes ``x``) from :func:`lu_factor_columns`.

    Parameters
    ----------
    at, piv : numpy.ndarray
        The factors.
    b : numpy.ndarray
        ``(n,)`` the right-hand side, overwritten.
    """
    n = b.size
    for k in range(n):
        p = piv[k]
        if p != k:
            b[k], b[p] = b[p], b[k]
    for k in range(n):
        bk = b[k]
        if bk != 0.0:
            for i in range(k + 1, n):
                b[i] -= at[k, i] * bk
    for k in range(n - 1, -1, -1):
        b[k] /= at[k, k]
        bk = b[k]
        if bk != 0.0:
            for i in range(k):
                b[i] -= at[k, i] * bk
