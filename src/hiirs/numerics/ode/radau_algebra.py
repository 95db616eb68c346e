"""The linear algebra of :mod:`hiirs.numerics.ode.radau`: what a step size fixes.

The system is :class:`~hiirs.numerics.ode.semilinear.Semilinear`, ``ẏ = A y + g(t) + P
φ(Pᵀ y)`` with ``φ`` on a few states ``S`` (``P`` the identity's columns there). In the
transformed stage variables ``W = (T⁻¹ ⊗ I) Z`` the collocation equations are

``𝕄₀ W = (T⁻¹ 1) ⊗ A y + (T⁻¹ ⊗ I) g + Q₁ Φ``,   ``𝕄₀ = Λ/h ⊗ I − I ⊗ A``,

with ``Φ = (φ(σ_i))_i`` at the stage values ``σ_i`` on ``S``, ``Q₁ = T⁻¹ ⊗ P`` and
``σ = 1 ⊗ y_S + Q₂ W``, ``Q₂ = T ⊗ Pᵀ``. ``𝕄₀`` is block-diagonal: ``M_0 = (μ_0/h) I −
A`` on the real eigen-component of the inverse Radau matrix and ``M_1 = (μ_1/h) I − A``
on its complex pair. Per step size :class:`StepMatrices` holds, kept across the run
(the step sizes lie on a grid):

* ``M_0`` and ``M_1`` factorised by SuperLU, ``U_k = M_k⁻¹ P`` and ``H_k = Pᵀ U_k``;
* ``E = Q₂ 𝕄₀⁻¹ Q₁`` (``3|S| × 3|S|``): the stage values' response on ``S`` to ``Φ``;
* ``𝕄₀⁻¹ Q₁`` as two dense matrices (the real component, and the complex pair with
  its real and imaginary parts on interleaved rows), which give ``W`` from ``Φ``.

The linear part then costs two sparse solves per step, and the Newton iteration on the
``3|S|`` values ``σ`` (:mod:`hiirs.numerics.ode.radau_newton`) dense work on ``S`` only.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import sparse
from scipy.linalg import lapack
from scipy.sparse.linalg import splu

from hiirs.numerics.ode.radau_tableau import MU_COMPLEX, MU_REAL, T, TI

__all__ = ["IterationMatrices", "StepMatrices"]

#: the complex eigen-component's weights of the stages: ``T⁻¹[1] + i T⁻¹[2]``
_TI_COMPLEX = TI[1] + 1j * TI[2]


class _Level:
    """``M = c I − A`` factorised, with ``U = M⁻¹ P`` and ``H = Pᵀ M⁻¹ P`` on the block's states."""

    def __init__(self, c: complex, a: sparse.csc_matrix, outer: np.ndarray) -> None:
        dtype = np.complex128 if isinstance(c, complex) else np.float64
        self.lu = splu(sparse.csc_matrix(c * sparse.identity(a.shape[0], dtype=dtype, format="csc") - a))
        columns = np.zeros((a.shape[0], outer.size), dtype=dtype)
        columns[outer, np.arange(outer.size)] = 1.0
        self.u = self.lu.solve(columns) if outer.size else columns
        self.h = self.u[outer]


class StepMatrices:
    """What a step size ``h`` fixes: ``M_0``, ``M_1`` factorised, ``U_k``, ``H_k`` and ``E``.

    Parameters
    ----------
    h : float
        The step size.
    a : scipy.sparse.csc_matrix
        ``(n, n)`` the system's linear part ``A``.
    outer : numpy.ndarray
        The states ``S`` of its nonlinear part.
    """

    def __init__(self, h: float, a: sparse.csc_matrix, outer: np.ndarray) -> None:
        self.real = _Level(MU_REAL / h, a, outer)
        self.complex = _Level(MU_COMPLEX / h, a, outer)
        self.outer = outer
        n, s = a.shape[0], outer.size
        # On S the increment is read as ξ = [x_0 on S, (Re, Im) of x_1 on S interleaved]
        # (3|S|, the complex array's own layout); the stages' values there are v = T̂ ξ.
        t_hat = np.zeros((3, s, s, 3))
        t_hat[:, np.arange(s), np.arange(s), :] = T[:, None, :]
        t_hat = t_hat.reshape(3 * s, s, 3)
        self.t_hat = np.concatenate([t_hat[:, :, 0], t_hat[:, :, 1:].reshape(3 * s, 2 * s)], axis=1)
        # E[i, :, j, :] = T[i, 0] T⁻¹[0, j] H_0 + Re((T[i, 1] − i T[i, 2]) (T⁻¹[1, j] + i T⁻¹[2, j]) H_1)
        real = np.multiply.outer(T[:, 0], TI[0])
        cplx = np.multiply.outer(T[:, 1] - 1j * T[:, 2], _TI_COMPLEX)
        e = (real[:, None, :, None] * self.real.h.real[None, :, None, :]
             + (cplx[:, None, :, None] * self.complex.h[None, :, None, :]).real)
        self.e = e.reshape(3 * s, 3 * s)
        # E's column blocks transposed, (3, |S|, 3|S|): (E D)ᵀ = Σ_j D_jᵀ E_jᵀ row block by
        # row block, the C-order layout of the Fortran-order E D that LAPACK takes
        self.e_t = np.ascontiguousarray(e.reshape(3 * s, 3, s).transpose(1, 2, 0))
        self.eye = np.eye(3 * s)
        # 𝕄₀⁻¹ Q₁ u: U_0 (T⁻¹[0] ⊗ I) u, and U_1 ((T⁻¹[1] + i T⁻¹[2]) ⊗ I) u with its
        # real and imaginary parts on interleaved rows (the complex array's layout)
        self.w_real = np.concatenate([TI[0, j] * self.real.u for j in range(3)], axis=1)
        w_complex = np.concatenate([_TI_COMPLEX[j] * self.complex.u for j in range(3)], axis=1)
        self.w_complex = np.stack([w_complex.real, w_complex.imag], axis=1).reshape(2 * n, 3 * s)

    def start(self, block: np.ndarray) -> Callable[[np.ndarray], np.ndarray]:
        """``b ↦ (M_0 − P N Pᵀ)⁻¹ b``: the real eigenvalue's matrix with one block ``N``
        (the error estimate's, with the Jacobian at the step's start).

        Parameters
        ----------
        block : numpy.ndarray
            ``(|S|, |S|)``.

        Returns
        -------
        callable
        """
        lu, outer = self.real.lu, self.outer
        if not outer.size:
            return lu.solve
        # x = y + U (I − N H)⁻¹ N y_S with y = M⁻¹ b (the Woodbury identity)
        capacitance = np.eye(outer.size) - block @ self.real.h
        u = self.real.u

        def solve(b: np.ndarray) -> np.ndarray:
            y = lu.solve(b)
            k, info = lapack.dgesv(capacitance, block @ y[outer])[2:]
            if info:
                raise np.linalg.LinAlgError("singular iteration matrix at a step's start")
            y += u @ k
            return y
        return solve


class IterationMatrices:
    """The :class:`StepMatrices` of the step sizes visited, the most recent ``MAX_SIZES`` kept.

    Parameters
    ----------
    linear : scipy.sparse matrix
        ``(n, n)`` the system's linear part ``A``.
    indices : numpy.ndarray
        The states ``S`` of its nonlinear part.
    """

    #: sizes kept: the step sizes of a run span some 13 octaves, 16 grid sizes each
    #: (radau_control.GRID)
    MAX_SIZES = 512

    def __init__(self, linear: object, indices: np.ndarray) -> None:
        self.a = sparse.csc_matrix(linear, dtype=np.float64)
        self.outer = np.asarray(indices, dtype=np.intp)
        self.cache: dict = {}
        #: sparse factorisations made (two per step size)
        self.levels = 0

    def step(self, h: float) -> StepMatrices:
        """The matrices of step size ``h``.

        Parameters
        ----------
        h : float
            The step size.

        Returns
        -------
        StepMatrices
        """
        matrices = self.cache.pop(h, None)
        if matrices is None:
            matrices = StepMatrices(h, self.a, self.outer)
            self.levels += 2
            if len(self.cache) >= self.MAX_SIZES:
                self.cache.pop(next(iter(self.cache)))
        self.cache[h] = matrices                 # the most recently used last
        return matrices
