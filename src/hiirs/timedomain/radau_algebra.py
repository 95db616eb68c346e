"""The linear algebra of :mod:`hiirs.timedomain.radau`: the iteration matrices ``c I − J``.

Two forms, one interface (``update(t, y)`` takes a new Jacobian, ``factor(c)`` returns
an object whose ``solve(b)`` solves ``(c I − J) x = b``, ``cheap`` says whether a new
Jacobian is cheap to factorise, ``levels`` counts the sparse factorisations):

* :class:`_General`: a full sparse Jacobian, its values written on a fixed CSC pattern
  with the diagonal and factorised by SuperLU at every ``factor``;
* :class:`_Split`: a :class:`SplitJacobian` ``J = A + P N(y) Pᵀ``, constant but for a
  dense block ``N`` on a few states ``S`` (``P`` the identity's columns there).
  ``M = c I − A`` is factorised once per ``c`` (the integrator's step sizes lie on a
  grid, so a few hundred factorisations serve a whole run), with ``U = M⁻¹ P`` and
  ``H = Pᵀ U``; a new Jacobian costs the small solve ``K = (I − N H)⁻¹ N``, and
  ``(c I − J)⁻¹ b = y + U K y_S`` with ``y = M⁻¹ b`` (the Woodbury identity).
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy import sparse
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

__all__ = ["SplitJacobian", "algebra_for"]


@dataclass(frozen=True, eq=False)
class SplitJacobian:
    """A Jacobian ``J(y) = A + P N(y) Pᵀ``: constant but for a dense block on a few states.

    The iteration matrices ``c I − J`` then share their large part for every ``c``:
    :func:`hiirs.timedomain.radau.radau` factorises ``c I − A`` once per step size (its
    step sizes lie on a grid, so the factorisations are reused) and, whenever the
    Jacobian changes, solves only a small dense system on those states.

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
    """``M = c I − A`` factorised, with ``U = M⁻¹ P`` and ``H = Pᵀ M⁻¹ P`` on the block's states."""

    def __init__(self, c: complex, a: sparse.csc_matrix, diagonal: np.ndarray, outer: np.ndarray) -> None:
        m = a.astype(np.complex128 if isinstance(c, complex) else np.float64)
        np.negative(m.data, out=m.data)
        m.data[diagonal] += c
        self.lu = splu(m)
        columns = np.zeros((a.shape[0], outer.size), dtype=m.dtype)
        columns[outer, np.arange(outer.size)] = 1.0
        self.u = self.lu.solve(columns) if outer.size else columns
        self.h = self.u[outer]


class _WoodburySolve:
    """``(c I − J) x = b`` for ``J = A + P N Pᵀ``: ``x = y + U K y_S`` with ``y = M⁻¹ b``
    and ``K = (I − N H)⁻¹ N`` (the Woodbury identity; ``U K`` is formed once)."""

    def __init__(self, lu: object, uk: np.ndarray, outer: np.ndarray) -> None:
        self.lu, self.uk, self.outer = lu, uk, outer

    def solve(self, b: np.ndarray) -> np.ndarray:
        y = self.lu.solve(b)
        y += self.uk @ y[self.outer]
        return y


class _Split:
    """Iteration matrices of a :class:`SplitJacobian`: one sparse factorisation per step
    size (kept for the last ``MAX_LEVELS`` of them) and a small dense solve per Jacobian."""

    #: sizes kept: the step sizes of a run span some 13 octaves, 16 grid sizes each
    #: (radau_control.GRID), each with a real and a complex factorisation
    MAX_LEVELS = 1024
    #: a new Jacobian costs a small dense solve
    cheap = True

    def __init__(self, split: SplitJacobian, n: int) -> None:
        a = sparse.csc_matrix(split.constant)
        self.pattern = _Pattern(a)
        self.a = sparse.csc_matrix((np.zeros(self.pattern.indices.size), self.pattern.indices,
                                    self.pattern.indptr), shape=a.shape)
        self.a.data[self.pattern.positions] = a.data
        self.outer, self.split = np.asarray(split.indices, dtype=np.intp), split
        self.eye = np.eye(self.outer.size)
        self.cache: dict = {}
        self.levels = 0

    def update(self, t: float, y: np.ndarray) -> None:
        self.block = np.asarray(self.split.block(y), dtype=np.float64)
        self.block_complex = self.block.astype(np.complex128)

    def factor(self, c: complex) -> _WoodburySolve:
        level = self.cache.pop(c, None)
        if level is None:
            level = _Level(c, self.a, self.pattern.diagonal, self.outer)
            self.levels += 1
            if len(self.cache) >= self.MAX_LEVELS:
                self.cache.pop(next(iter(self.cache)))
        self.cache[c] = level                   # the most recently used last
        if not self.outer.size:                 # linear laws only: J = A
            return _WoodburySolve(level.lu, level.u, self.outer)
        # K = (I − N H)⁻¹ N by LAPACK's gesv (numpy's solve costs more in checks than in work)
        if isinstance(c, complex):
            block, gesv = self.block_complex, lapack.zgesv
        else:
            block, gesv = self.block, lapack.dgesv
        k, info = gesv(self.eye - block @ level.h, block)[2:]
        if info:
            raise np.linalg.LinAlgError(f"singular iteration matrix (c = {c!r})")
        return _WoodburySolve(level.lu, level.u @ k, self.outer)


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
