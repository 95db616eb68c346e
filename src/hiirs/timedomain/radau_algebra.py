"""The linear algebra of :mod:`hiirs.timedomain.radau`: the iteration matrices ``c I − J``.

Two forms, one interface (``update(t, y)`` takes a new Jacobian, ``factor(c)`` returns
an object whose ``solve(b)`` solves ``(c I − J) x = b``, ``cheap`` says whether a new
Jacobian is cheap to factorise, ``levels`` counts the sparse factorisations):

* :class:`_General`: a full sparse Jacobian, its values written on a fixed CSC pattern
  with the diagonal and factorised by SuperLU at every ``factor``;
* :class:`_Split`: a :class:`SplitJacobian`, constant but for a dense block on a few
  states ``S``. ``c I − A`` off those states (``I``) is factorised once per ``c`` (the
  integrator's step sizes lie on a grid, so a few hundred factorisations serve a whole
  run) and a new Jacobian costs only the inverse of the small Schur complement
  ``Σ = c I − A_SS − N(y) − A_SI (c I − A_II)⁻¹ A_IS``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.sparse.linalg import splu

__all__ = ["SplitJacobian", "algebra_for"]


@dataclass(frozen=True, eq=False)
class SplitJacobian:
    """A Jacobian ``J(y) = A + P N(y) Pᵀ``: constant but for a dense block on a few states.

    The iteration matrices ``c I − J`` then share their large part for every ``c``:
    :func:`hiirs.timedomain.radau.radau` factorises ``c I − A`` off those states once
    per step size (its step sizes lie on a grid, so the factorisations are reused) and,
    whenever the Jacobian changes, only the small Schur complement on them.

    Parameters
    ----------
    constant : scipy.sparse matrix
        ``(n, n)`` the constant part ``A``.
    indices : numpy.ndarray
        The states ``S`` (increasing) of the varying block.
    block : callable
        ``block(y) -> (|S|, |S|)``: the varying part ``N(y)``.
    """

    constant: object
    indices: np.ndarray
    block: Callable[[np.ndarray], np.ndarray]


class _Pattern:
    """A CSC pattern with its diagonal, and where a Jacobian's entries go in it."""

    def __init__(self, jac: sparse.csc_matrix) -> None:
        n = jac.shape[0]
        j = jac.tocoo()
        key = np.concatenate([j.col.astype(np.int64) * n + j.row, np.arange(n, dtype=np.int64) * (n + 1)])
        uniq, where = np.unique(key, return_inverse=True)
        self.n = n
        self.indices = (uniq % n).astype(np.int32)
        self.indptr = np.searchsorted(uniq // n, np.arange(n + 1)).astype(np.int32)
        self.diagonal = where[j.nnz:]
        self.source = (jac.indptr.copy(), jac.indices.copy())
        # positions of the Jacobian's own CSC entries (its coo order is its data order)
        self.positions = where[:j.nnz]

    def matches(self, jac: sparse.csc_matrix) -> bool:
        indptr, indices = self.source
        return (jac.indptr.size == indptr.size and jac.indices.size == indices.size
                and np.array_equal(jac.indptr, indptr) and np.array_equal(jac.indices, indices))


def _jacobian_data(jac: object, pattern: _Pattern | None) -> tuple[np.ndarray, _Pattern]:
    """The values of ``J`` on its pattern (a new pattern when its structure changed)."""
    m = sparse.csc_matrix(jac) if not (sparse.issparse(jac) and jac.format == "csc") else jac
    if not m.has_canonical_format:
        m = m.copy()
        m.sum_duplicates()
    if pattern is None or not pattern.matches(m):
        pattern = _Pattern(m)
    data = np.zeros(pattern.indices.size)
    data[pattern.positions] = m.data
    return data, pattern


class _General:
    """Iteration matrices from a full sparse Jacobian, factorised by SuperLU."""

    #: a new Jacobian costs a sparse factorisation
    cheap = False

    def __init__(self, jac: Callable, n: int) -> None:
        self.jac, self.n = jac, n
        self.pattern = None
        self.matrices: dict = {}
        self.levels = 0

    def update(self, t: float, y: np.ndarray) -> None:
        self.jdata, self.pattern = _jacobian_data(self.jac(t, y), self.pattern)

    def factor(self, c: complex) -> object:
        # c I - J written into one matrix per pattern and type, refilled in place
        pattern, cplx = self.pattern, isinstance(c, complex)
        held = self.matrices.get(cplx)
        if held is None or held[0] is not pattern:
            dtype = np.complex128 if cplx else np.float64
            held = self.matrices[cplx] = (pattern, sparse.csc_matrix(
                (np.zeros(pattern.indices.size, dtype), pattern.indices, pattern.indptr), shape=(self.n, self.n)))
        m = held[1]
        np.negative(self.jdata, out=m.data, casting="unsafe")
        m.data[pattern.diagonal] += c
        self.levels += 1
        return splu(m)


class _Level:
    """``c I − A`` off the block's states, factorised, and the Schur complement's constant part."""

    def __init__(self, c: complex, a_ii: sparse.csc_matrix, diagonal: np.ndarray, a_is: np.ndarray,
                 a_si: np.ndarray, a_ss: np.ndarray) -> None:
        m = a_ii.astype(np.complex128 if isinstance(c, complex) else np.float64)
        np.negative(m.data, out=m.data)
        m.data[diagonal] += c
        self.lu = splu(m)
        self.g = self.lu.solve(-a_is) if a_is.shape[1] else np.zeros((a_ii.shape[0], 0))  # M_II⁻¹ M_IS
        self.a_si = a_si
        self.sigma0 = c * np.eye(a_ss.shape[0]) - a_ss + a_si @ self.g


class _SchurSolve:
    """``(c I − J) x = b`` by the Schur complement on the block's states."""

    def __init__(self, level: _Level, sigma_inv: np.ndarray, inner: np.ndarray, outer: np.ndarray) -> None:
        self.level, self.sigma_inv, self.inner, self.outer = level, sigma_inv, inner, outer

    def solve(self, b: np.ndarray) -> np.ndarray:
        lev = self.level
        y = lev.lu.solve(b[self.inner])
        xs = self.sigma_inv @ (b[self.outer] + lev.a_si @ y)
        x = np.empty_like(b)
        x[self.inner] = y - lev.g @ xs
        x[self.outer] = xs
        return x


class _Split:
    """Iteration matrices of a :class:`SplitJacobian`: one sparse factorisation per step
    size (kept for the last ``MAX_LEVELS`` of them) and a dense Schur complement per Jacobian."""

    #: sizes kept: the step sizes of a run span about a factor 50, some 45 grid sizes,
    #: each with a real and a complex factorisation
    MAX_LEVELS = 256
    #: a new Jacobian costs a small dense inverse
    cheap = True

    def __init__(self, split: SplitJacobian, n: int) -> None:
        a = sparse.csc_matrix(split.constant)
        outer = np.asarray(split.indices, dtype=np.intp)
        inner = np.setdiff1d(np.arange(n), outer)
        a_ii = a[inner][:, inner].tocsc()
        self.pattern = _Pattern(a_ii)
        self.a_ii = sparse.csc_matrix((np.zeros(self.pattern.indices.size), self.pattern.indices,
                                       self.pattern.indptr), shape=a_ii.shape)
        self.a_ii.data[self.pattern.positions] = a_ii.data
        self.a_is = a[inner][:, outer].toarray()
        self.a_si = a[outer][:, inner].toarray()
        self.a_ss = a[outer][:, outer].toarray()
        self.inner, self.outer, self.split = inner, outer, split
        self.cache: dict = {}
        self.levels = 0

    def update(self, t: float, y: np.ndarray) -> None:
        self.block = np.asarray(self.split.block(y), dtype=np.float64)

    def factor(self, c: complex) -> _SchurSolve:
        level = self.cache.pop(c, None)
        if level is None:
            level = _Level(c, self.a_ii, self.pattern.diagonal, self.a_is, self.a_si, self.a_ss)
            self.levels += 1
            if len(self.cache) >= self.MAX_LEVELS:
                self.cache.pop(next(iter(self.cache)))
        self.cache[c] = level                   # the most recently used last
        return _SchurSolve(level, np.linalg.inv(level.sigma0 - self.block), self.inner, self.outer)


def algebra_for(jac: object, n: int) -> _General | _Split:
    """The iteration-matrix form for ``jac``.

    Parameters
    ----------
    jac : SplitJacobian or callable
        A split Jacobian, or ``jac(t, y)`` returning a sparse matrix or an array.
    n : int
        Number of states.

    Returns
    -------
    object
        With ``update(t, y)``, ``factor(c)``, ``cheap`` and ``levels``.
    """
    return _Split(jac, n) if isinstance(jac, SplitJacobian) else _General(jac, n)
