"""Small matrices over a long stack, stored with the stack axes last.

``(n, m) + S`` instead of ``S + (n, m)``: every entry is one contiguous array over the
stack (the frequencies, then any design axes), so that a formula written entry by entry
costs a few element-wise operations, whatever the length of the stack. The frequency
response of a long stack is formed in this layout.

``numpy.linalg.solve`` on a stack ``S + (n, n)`` calls LAPACK once per matrix; for small
matrices those calls cost more than their arithmetic. In this layout Gaussian
elimination is a few element-wise updates per row, with results equal to rounding
(timings: ``docs/architecture.md``).

The elimination keeps every pivot on the diagonal, and is accepted only where that is
safe: at every step the diagonal entry's size (``|Re| + |Im|``, LAPACK's measure) is at
least :data:`PIVOT_THRESHOLD` times the largest below it in its column (threshold
partial pivoting, as sparse direct solvers use it: a step grows the entries by at most
``1 + 1/PIVOT_THRESHOLD``, against 2 for partial pivoting). Systems that fail the test
at any step, or whose solution is not finite, are reported, and solved with LAPACK's
partial pivoting instead.
"""

from __future__ import annotations

import numpy as np

from hiirs.errors import ModelError

__all__ = ["CHUNK", "PIVOT_THRESHOLD", "eliminate", "nonzero_entries", "real_product", "solve_last"]

#: Smallest accepted ratio of a diagonal pivot to the largest entry below it.
PIVOT_THRESHOLD = 0.5
#: Columns of :func:`real_product` per BLAS call: few enough that BLAS runs each call on
#: one thread (a threaded call on a loaded machine waits for the other core, and its idle
#: threads keep spinning after it, slowing the element-wise operations that follow).
CHUNK = 4096


def solve_last(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    """Solve ``a x = b`` for every system of a stack stored with the stack axes last.

    Parameters
    ----------
    a : numpy.ndarray, shape (n, n) + S
        Complex matrices.
    b : numpy.ndarray, shape (n, m) + S
        Right-hand sides.

    Returns
    -------
    numpy.ndarray of complex128, shape (n, m) + S

    Raises
    ------
    numpy.linalg.LinAlgError
        If a matrix is singular (as ``numpy.linalg.solve``).
    """
    n = a.shape[0]
    stack = np.broadcast_shapes(a.shape[2:], b.shape[2:])
    aug = np.empty((n, n + b.shape[1]) + stack, dtype=np.complex128)
    aug[:, :n] = a
    aug[:, n:] = b
    x, rejected = eliminate(aug, n)
    if np.any(rejected):
        am = np.moveaxis(np.broadcast_to(a, (n, n) + stack)[:, :, rejected], -1, 0)
        bm = np.moveaxis(np.broadcast_to(b, b.shape[:2] + stack)[:, :, rejected], -1, 0)
        x[:, :, rejected] = np.moveaxis(np.linalg.solve(am, bm), 0, -1)
    return np.ascontiguousarray(x)


def eliminate(aug: np.ndarray, n: int) -> tuple[np.ndarray, np.ndarray]:
    """Gaussian elimination with diagonal pivots on an augmented stack, in place.

    Parameters
    ----------
    aug : numpy.ndarray, shape (n, n + m) + S
        Complex ``[a | b]``, overwritten.
    n : int
        Order of the matrices.

    Returns
    -------
    x : numpy.ndarray, shape (n, m) + S
        The solutions (a view into ``aug``), valid where not ``rejected``.
    rejected : numpy.ndarray of bool, shape S
        The systems whose elimination failed the pivot test (see the module docstring)
        or gave a value that is not finite: solve them otherwise.
    """
    stack = aug.shape[2:]
    rejected = np.zeros(stack, dtype=bool)
    work = np.empty((aug.shape[1],) + stack, dtype=np.complex128)
    with np.errstate(all="ignore"):
        for k in range(n - 1):
            col = aug[k:, k]
            size = np.abs(col.real) + np.abs(col.imag)
            rejected |= ~(size[0] >= PIVOT_THRESHOLD * size[1:].max(axis=0))
            inv = 1.0 / aug[k, k]
            pivot_row = aug[k, k + 1:]
            tail = work[k + 1:]
            for i in range(k + 1, n):
                factor = aug[i, k] * inv
                np.multiply(factor, pivot_row, out=tail)
                aug[i, k + 1:] -= tail
        x = aug[:, n:]
        row = work[:x.shape[1]]
        for k in range(n - 1, -1, -1):
            for j in range(k + 1, n):
                np.multiply(aug[k, j], x[j], out=row)
                x[k] -= row
            x[k] /= aug[k, k]
    rejected |= ~np.all(np.isfinite(x), axis=(0, 1))
    return x, rejected


def real_product(a: np.ndarray, z: np.ndarray, out: np.ndarray) -> None:
    """``out = a z`` for a real matrix ``a`` and a complex stack ``z``, in place.

    ``a`` multiplies the real and imaginary parts at once (the float view of ``z``: exact,
    since ``a`` is real), in column chunks of :data:`CHUNK`.

    Parameters
    ----------
    a : numpy.ndarray, shape (M, K)
        Real.
    z : numpy.ndarray, shape (K,) + T
        Complex.
    out : numpy.ndarray, shape (M,) + T
        Complex, receives the product: each ``out[i]`` contiguous (a slice of the rows of
        an augmented matrix will do).
    """
    outr = out.reshape(out.shape[0], -1)
    if not (np.may_share_memory(outr, out) and outr.strides[-1] == out.itemsize):
        raise ModelError(f"real_product: out of strides {out.strides}, expected contiguous rows")
    outr = outr.view(np.float64)
    zr = np.ascontiguousarray(z).reshape(z.shape[0], -1).view(np.float64)
    for i in range(0, zr.shape[1], CHUNK):
        np.matmul(a, zr[:, i:i + CHUNK], out=outr[:, i:i + CHUNK])


def nonzero_entries(ndim: int, *mats: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
    """The entries non-zero in any of ``mats``, and each matrix's values there.

    Parameters
    ----------
    ndim : int
        Number of stack axes the values will broadcast against (the design axes last).
    *mats : numpy.ndarray
        Real or complex, shapes ``D + (n, m)`` broadcasting to one shape (``D`` the design
        axes, possibly none).

    Returns
    -------
    index : numpy.ndarray of int
        Flat indices ``i * m + j`` of the entries non-zero in any matrix for any design.
    values : list of numpy.ndarray
        Per matrix, shape ``(index.size,) + (1,) * (ndim - len(D)) + D``.
    """
    mats = np.broadcast_arrays(*mats)
    lead = mats[0].shape[:-2]
    flat = [x.reshape(lead + (-1,)) for x in mats]
    used = np.zeros(flat[0].shape[-1], dtype=bool)
    for x in flat:
        used |= np.any(x != 0, axis=tuple(range(len(lead))))
    index = np.flatnonzero(used)
    shape = (index.size,) + (1,) * (ndim - len(lead)) + lead
    return index, [np.moveaxis(x[..., index], -1, 0).reshape(shape) for x in flat]
