"""The compiled engine's sparse LU of ``M = c I − A``: pivots on the diagonal, a fixed order.

The pattern of ``M`` is the same for every step size, so it is analysed once
(:func:`analyse`, on the Python side): a fill-reducing symmetric order (SuperLU's
minimum degree on ``Aᵀ + A``) and the pattern of the factors of the permuted matrix
``B = M[q][:, q]`` (``q`` the order) by elimination on booleans. Each step size's
factorisation is then numeric only and compiled (:func:`factor`, left-looking column by
column on that pattern, no pivot search), and :func:`solve` uses it. The pivots stay on
the diagonal: ``M``'s diagonal is ``c − A_ii`` with ``Re c > 0``, and for the passive
networks of the models the Schur complements grow on it; :func:`backward_error` checks
it, and a factorisation that fails the check sends the run to the numpy path
(SuperLU with partial pivoting).
"""

from __future__ import annotations

import numpy as np
from numba import njit
from scipy import sparse
from scipy.sparse.linalg import splu

from hiirs.numerics.kernel_cache import guard

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["analyse", "backward_error", "factor", "solve", "solve_slot"]


def _fill(pattern: np.ndarray) -> np.ndarray:
    """The boolean pattern of ``L + U`` of the square pattern, diagonal pivots."""
    b = pattern.copy()
    for k in range(b.shape[0]):
        rows = np.flatnonzero(b[k + 1:, k]) + k + 1
        cols = np.flatnonzero(b[k, k + 1:]) + k + 1
        if rows.size and cols.size:
            b[np.ix_(rows, cols)] = True
    return b


def _by_columns(mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """CSC pointers and rows (increasing in each column) of a boolean matrix."""
    csc = sparse.csc_matrix(mask.astype(np.int8))
    csc.sort_indices()
    return csc.indptr.astype(np.int64), csc.indices.astype(np.int64)


def analyse(a: sparse.csc_matrix) -> tuple:
    """The symbolic factorisation of ``c I − A``.

    Parameters
    ----------
    a : scipy.sparse.csc_matrix
        ``(n, n)`` the linear part.

    Returns
    -------
    tuple
        ``(order, b_ptr, b_row, b_val, b_diag, l_ptr, l_row, u_ptr, u_row)``: the order
        ``q``, ``B``'s pattern by columns with ``−A``'s values and a diagonal flag, and the
        strict lower (``L``) and upper (``U``) patterns of its factors by columns.
    """
    n = a.shape[0]
    lu = splu(sparse.csc_matrix(sparse.identity(n, format="csc") - a), permc_spec="MMD_AT_PLUS_A",
              diag_pivot_thresh=0.0, options={"SymmetricMode": True})
    order = np.empty(n, dtype=np.int64)
    order[lu.perm_c] = np.arange(n)
    # B = M[q][:, q]: −A's entries and a slot on every diagonal, by columns (rows increasing)
    coo = sparse.coo_matrix(a)
    rows = lu.perm_c[np.concatenate([coo.row, np.arange(n)])]
    cols = lu.perm_c[np.concatenate([coo.col, np.arange(n)])]
    m = sparse.csc_matrix((np.concatenate([-coo.data, np.zeros(n)]), (rows, cols)), shape=(n, n))
    m.sum_duplicates()
    m.sort_indices()
    b_ptr, b_row = m.indptr.astype(np.int64), m.indices.astype(np.int64)
    b_diag = (b_row == np.repeat(np.arange(n), np.diff(b_ptr))).astype(np.float64)
    full = _fill(sparse.csc_matrix((np.ones(m.nnz), m.indices, m.indptr), shape=(n, n)).toarray() != 0)
    l_ptr, l_row = _by_columns(np.tril(full, -1))
    u_ptr, u_row = _by_columns(np.triu(full, 1))
    return order, b_ptr, b_row, m.data.astype(np.float64), b_diag, l_ptr, l_row, u_ptr, u_row


@njit(cache=True)
def factor(sym, c, l_val, u_val, u_inv, x):
    """``B = L U`` of ``B = (c I − A)[q][:, q]`` on the pattern of :func:`analyse`.

    Parameters
    ----------
    sym : tuple
        :func:`analyse`'s arrays.
    c : float or complex
        The shift.
    l_val, u_val, u_inv : numpy.ndarray
        Out: ``L``'s multipliers (unit diagonal), ``U``'s strict upper values and the
        reciprocals of its diagonal (a solve multiplies by them: a division, complex above
        all, costs several multiplications, and a solve makes ``n`` of them in a chain).
    x : numpy.ndarray
        ``(n,)`` work array of ``c``'s type, zero on entry and on return.

    Returns
    -------
    bool
        False for a zero pivot.
    """
    _, b_ptr, b_row, b_val, b_diag, l_ptr, l_row, u_ptr, u_row = sym
    n = x.size
    for j in range(n):
        for p in range(b_ptr[j], b_ptr[j + 1]):
            x[b_row[p]] = c * b_diag[p] + b_val[p]
        for q in range(u_ptr[j], u_ptr[j + 1]):          # rows k < j, increasing
            k = u_row[q]
            xk = x[k]
            u_val[q] = xk
            x[k] = 0.0
            for r in range(l_ptr[k], l_ptr[k + 1]):
                x[l_row[r]] -= l_val[r] * xk
        pivot = x[j]
        x[j] = 0.0
        if pivot == 0.0:
            return False
        u_inv[j] = 1.0 / pivot
        for r in range(l_ptr[j], l_ptr[j + 1]):
            i = l_row[r]
            l_val[r] = x[i] / pivot
            x[i] = 0.0
    return True


@njit(cache=True)
def solve_slot(sym, l_val, u_val, u_inv, k, b, w, x):
    """``x = M⁻¹ b`` from :func:`factor`'s factors in row ``k`` of the pools ``l_val``,
    ``u_val``, ``u_inv`` (``b``, ``x`` and the work array ``w`` of the factors' type)."""
    order, l_ptr, l_row, u_ptr, u_row = sym[0], sym[5], sym[6], sym[7], sym[8]
    n = b.size
    for i in range(n):
        w[i] = b[order[i]]
    for j in range(n):
        wj = w[j]
        if wj != 0.0:
            for r in range(l_ptr[j], l_ptr[j + 1]):
                w[l_row[r]] -= l_val[k, r] * wj
    for j in range(n - 1, -1, -1):
        w[j] *= u_inv[k, j]
        wj = w[j]
        if wj != 0.0:
            for q in range(u_ptr[j], u_ptr[j + 1]):
                w[u_row[q]] -= u_val[k, q] * wj
    for i in range(n):
        x[order[i]] = w[i]


@njit(cache=True)
def solve(sym, l_val, u_val, u_inv, b):
    """``x = M⁻¹ b`` from :func:`factor`'s factors (``b`` of the factors' type)."""
    n = b.size
    w = np.empty(n, dtype=u_inv.dtype)
    x = np.empty(n, dtype=u_inv.dtype)
    solve_slot(sym, l_val.reshape((1, -1)), u_val.reshape((1, -1)), u_inv.reshape((1, -1)), 0, b, w, x)
    return x


@njit(cache=True)
def backward_error(sym, c, x, b):
    """``‖M x − b‖∞ / (‖M‖∞ ‖x‖∞ + ‖b‖∞)`` of a solve of ``M = c I − A``."""
    order, b_ptr, b_row, b_val, b_diag = sym[0], sym[1], sym[2], sym[3], sym[4]
    n = x.size
    r = np.zeros(n, dtype=x.dtype)
    row_sum = np.zeros(n)
    for j in range(n):
        xj = x[order[j]]
        for p in range(b_ptr[j], b_ptr[j + 1]):
            v = c * b_diag[p] + b_val[p]
            r[b_row[p]] += v * xj
            row_sum[b_row[p]] += abs(v)
    err = 0.0
    for i in range(n):
        err = max(err, abs(r[i] - b[order[i]]))
    return err / (row_sum.max() * np.abs(x).max() + np.abs(b).max())
