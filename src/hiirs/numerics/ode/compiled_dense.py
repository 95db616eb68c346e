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

    Parameters
    ----------
    at : numpy.ndarray
        ``(n, n)``; on return ``L``'s multipliers below the diagonal and ``U`` on and
        above it, by columns.
    piv : numpy.ndarray
        ``(n,)`` integers: the row swapped with row ``k`` at step ``k``.
    work : numpy.ndarray
        ``(n,)`` floats, overwritten.

    Returns
    -------
    bool
        False when a pivot is zero (``A`` singular).
    """
    n = at.shape[0]
    for k in range(n):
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
        m = n - k - 1
        for i in range(m):                   # the multipliers, also copied (the update vectorises)
            v = at[k, k + 1 + i] * inv
            at[k, k + 1 + i] = v
            work[i] = v
        for j in range(k + 1, n):
            f = at[j, k]
            if f != 0.0:
                for i in range(m):
                    at[j, k + 1 + i] -= f * work[i]
    return True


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
