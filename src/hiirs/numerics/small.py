"""Inverses of stacks of 1x1, 2x2 and 4x4 matrices by explicit formulas.

``numpy.linalg.inv``/``solve`` call LAPACK once per matrix of a stack; for matrices this
small that call costs more than the arithmetic. Here the 2x2 inverse is the adjugate over
the determinant and the 4x4 one the 2x2-block inverse through the Schur complement, each
an element-wise formula over the stack (timings: ``docs/architecture.md``).

The block formula does not pivot. It is exact unless the leading 2x2 block or its
Schur complement is (nearly) singular, which a passive circuit's port admittance is not
on ``jω``; wherever either determinant is small against the product of its rows' norms
(relative :data:`PIVOT_TOLERANCE`), or a result is not finite, those matrices are
inverted by LAPACK instead.

:func:`small_inverse` takes and gives the stack first (``S + (n, n)``);
:func:`small_inverse_entries` takes the entries (the reduction's, without forming the
matrix) and gives the stack last (``(n, n) + S``, :mod:`hiirs.numerics.stacked`).
"""

from __future__ import annotations

import numpy as np

__all__ = ["PIVOT_TOLERANCE", "SMALL_STACK", "small_inverse", "small_inverse_entries"]

#: Relative size of a 2x2 determinant below which LAPACK takes over.
PIVOT_TOLERANCE = 1e-8
#: Stacks shorter than this are faster in LAPACK (each formula is a few dozen array
#: operations, whose overhead dominates on a handful of matrices).
SMALL_STACK = 64


def _inv2(a, b, c, d):
    with np.errstate(all="ignore"):
        det = a * d - b * c
        r = 1.0 / det
        scale = np.hypot(np.abs(a), np.abs(b)) * np.hypot(np.abs(c), np.abs(d))
        weak = ~(np.abs(det) > PIVOT_TOLERANCE * scale)
        return d * r, -b * r, -c * r, a * r, weak


def _block4(e) -> tuple[list[list[np.ndarray]], np.ndarray]:
    """The inverse of the 4x4 matrices whose entries are ``e[i][j]`` (arrays of one shape)."""
    with np.errstate(all="ignore"):
        p00, p01, p10, p11, weak_p = _inv2(e[0][0], e[0][1], e[1][0], e[1][1])   # P^-1
        r00, r01 = e[2][0] * p00 + e[2][1] * p10, e[2][0] * p01 + e[2][1] * p11  # R P^-1
        r10, r11 = e[3][0] * p00 + e[3][1] * p10, e[3][0] * p01 + e[3][1] * p11
        q00, q01 = p00 * e[0][2] + p01 * e[1][2], p00 * e[0][3] + p01 * e[1][3]  # P^-1 Q
        q10, q11 = p10 * e[0][2] + p11 * e[1][2], p10 * e[0][3] + p11 * e[1][3]
        s00 = e[2][2] - (r00 * e[0][2] + r01 * e[1][2])                          # S - R P^-1 Q
        s01 = e[2][3] - (r00 * e[0][3] + r01 * e[1][3])
        s10 = e[3][2] - (r10 * e[0][2] + r11 * e[1][2])
        s11 = e[3][3] - (r10 * e[0][3] + r11 * e[1][3])
        t00, t01, t10, t11, weak_s = _inv2(s00, s01, s10, s11)                   # Schur^-1
        u00, u01 = -(q00 * t00 + q01 * t10), -(q00 * t01 + q01 * t11)            # -P^-1 Q T
        u10, u11 = -(q10 * t00 + q11 * t10), -(q10 * t01 + q11 * t11)
        out = [[p00 - (u00 * r00 + u01 * r10), p01 - (u00 * r01 + u01 * r11), u00, u01],
               [p10 - (u10 * r00 + u11 * r10), p11 - (u10 * r01 + u11 * r11), u10, u11],
               [-(t00 * r00 + t01 * r10), -(t00 * r01 + t01 * r11), t00, t01],
               [-(t10 * r00 + t11 * r10), -(t10 * r01 + t11 * r11), t10, t11]]
    return out, weak_p | weak_s


def _inverse(m: np.ndarray) -> np.ndarray:
    """``small_inverse`` of a stack ``S + (n, n)``."""
    n = m.shape[-1]
    if n not in (1, 2, 4):
        return np.linalg.inv(m)
    inv, weak = _inverse_entries([[m[..., i, j] for j in range(n)] for i in range(n)])
    out = np.empty(m.shape, dtype=np.complex128)
    for i in range(n):
        for j in range(n):
            out[..., i, j] = inv[i][j]
    weak = weak | ~np.all(np.isfinite(out), axis=(-2, -1))
    if np.any(weak):
        out[weak] = np.linalg.inv(m[weak])
    return out


def _inverse_entries(e) -> tuple[list[list[np.ndarray]], np.ndarray]:
    """The explicit inverse of a 1x1, 2x2 or 4x4 stack given by its entries, and where it is weak."""
    n = len(e)
    if n == 1:
        with np.errstate(all="ignore"):
            return [[1.0 / e[0][0]]], ~(np.abs(e[0][0]) > 0)
    if n == 2:
        a, b, c, d, weak = _inv2(e[0][0], e[0][1], e[1][0], e[1][1])
        return [[a, b], [c, d]], weak
    return _block4(e)


def small_inverse(m: np.ndarray) -> np.ndarray:
    """The inverse of every matrix of a stack.

    Parameters
    ----------
    m : numpy.ndarray, shape S + (n, n)
        Complex; ``n`` of 1, 2 or 4 by formula, any other ``n`` by ``numpy.linalg.inv``.

    Returns
    -------
    numpy.ndarray of complex128, shape S + (n, n)

    Raises
    ------
    numpy.linalg.LinAlgError
        If a matrix is singular (as ``numpy.linalg.inv``).
    """
    return _inverse(np.asarray(m, dtype=np.complex128))


def small_inverse_entries(e, shape: tuple[int, ...]) -> np.ndarray:
    """The inverse of every matrix of a stack given by its entries, stored with the stack last.

    The same formulas as :func:`small_inverse` (bitwise the same results), with every
    entry one array over the stack: the layout ``(n, n) + S`` of :mod:`hiirs.numerics.stacked`.

    Parameters
    ----------
    e : sequence of sequences
        ``e[i][j]``, ``0 <= i, j < n``: arrays of shape ``shape`` or numbers (an entry
        constant over the stack); ``n`` of 1, 2 or 4 by formula, any other ``n`` by
        ``numpy.linalg.inv``.
    shape : tuple of int
        The stack shape ``S``.

    Returns
    -------
    numpy.ndarray of complex128, shape (n, n) + S

    Raises
    ------
    numpy.linalg.LinAlgError
        If a matrix is singular (as ``numpy.linalg.inv``).
    """
    n = len(e)
    out = np.empty((n, n) + tuple(shape), dtype=np.complex128)
    if n in (1, 2, 4):
        inv, weak = _inverse_entries(e)
        for i in range(n):
            for j in range(n):
                out[i, j] = inv[i][j]
        weak = np.broadcast_to(weak, out.shape[2:]) | ~np.all(np.isfinite(out), axis=(0, 1))
    else:
        weak = np.ones(out.shape[2:], dtype=bool)
    if np.any(weak):
        m = np.empty((int(np.count_nonzero(weak)), n, n), dtype=np.complex128)
        for i in range(n):
            for j in range(n):
                m[:, i, j] = np.broadcast_to(e[i][j], out.shape[2:])[weak]
        out[:, :, weak] = np.moveaxis(np.linalg.inv(m), 0, -1)
    return out
