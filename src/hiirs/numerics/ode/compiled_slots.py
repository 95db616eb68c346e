"""The matrices of the step sizes visited, made and kept inside the compiled loop.

:class:`~hiirs.numerics.ode.radau_algebra.StepMatrices` of the numpy path, on arrays: per
step size ``h`` the sparse factors of ``M_0 = (μ_0/h) I − A`` and ``M_1 = (μ_1/h) I − A``
(:mod:`hiirs.numerics.ode.compiled_sparse`), ``U_k = M_k⁻¹ P`` (transposed, ``U_1`` as
its real and imaginary parts: ``𝕄₀⁻¹ Q₁`` is applied through them), ``H_0 = Pᵀ U_0`` and
``E`` with its column blocks transposed, in slot ``k``
of the pools of :class:`Slots`; the least recently used slot is replaced when all are
taken. The numpy path factorises with SuperLU in Python once per new step size; here
nothing leaves the compiled loop.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hiirs.numerics.kernel_cache import guard
from hiirs.numerics.ode.compiled_newton import I_CLOCK, I_LU
from hiirs.numerics.ode.compiled_sparse import backward_error, factor, solve
from hiirs.numerics.ode.radau_tableau import MU_COMPLEX, MU_REAL, T, TI

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["SLOTS", "Slots", "slot_of"]

#: step sizes whose matrices are kept (the least recently used is replaced)
SLOTS = 256
#: the largest backward error of a factorisation's solves (else the run goes to the numpy path)
MAX_BACKWARD_ERROR = 1e-10
_TI_COMPLEX = TI[1] + 1j * TI[2]
_REAL = np.multiply.outer(T[:, 0], TI[0])
_CPLX = np.multiply.outer(T[:, 1] - 1j * T[:, 2], _TI_COMPLEX)


class Slots:
    """The pools of up to ``SLOTS`` step sizes' matrices.

    Parameters
    ----------
    sym : tuple
        :func:`hiirs.numerics.ode.compiled_sparse.analyse` of ``A``.
    n, s : int
        The number of states and of nonlinear states.
    """

    def __init__(self, sym: tuple, n: int, s: int) -> None:
        k, n_l, n_u = SLOTS, sym[6].size, sym[8].size
        self.keys = np.full(k, np.nan)
        self.used = np.zeros(k, dtype=np.int64)
        real = (np.zeros((k, n_l)), np.zeros((k, n_u)), np.ones((k, n)))
        #: ``(sym, L, U, 1 / diagonal)`` of the real and the complex factorisations
        self.real = (sym,) + real
        self.complex = (sym,) + tuple(np.zeros_like(a, dtype=np.complex128) for a in real)
        #: ``E``'s column blocks transposed, ``U_0ᵀ``, ``H_0`` and ``U_1ᵀ``'s real and imaginary parts
        self.dense = (np.zeros((k, 3, s, 3 * s)), np.zeros((k, s, n)),
                      np.zeros((k, s, s)), np.zeros((k, s, n)), np.zeros((k, s, n)))
        self.constants = (_REAL, _CPLX)


@njit(cache=True)
def _level(fac, c, k, outer, x):
    """Factorise ``c I − A`` into slot ``k`` of ``fac`` (``(sym, L, U, 1 / diagonal)``) and
    solve for ``U = M⁻¹ P``; ``(False, U)`` when a pivot is zero or a solve's backward
    error too large."""
    sym, l_val, u_val, u_inv = fac[0], fac[1][k], fac[2][k], fac[3][k]
    n, s = x.size, outer.size
    u = np.zeros((n, s), dtype=x.dtype)
    if not factor(sym, c, l_val, u_val, u_inv, x):
        return False, u
    e = np.zeros(n, dtype=x.dtype)
    for j in range(s):
        e[outer[j]] = 1.0
        col = solve(sym, l_val, u_val, u_inv, e)
        if backward_error(sym, c, col, e) > MAX_BACKWARD_ERROR:
            return False, u
        for r in range(n):
            u[r, j] = col[r]
        e[outer[j]] = 0.0
    return True, u


@njit(cache=True)
def _fill(consts, h, k, real, cplx, dense, outer, ist):
    """Make the matrices of step size ``h`` in slot ``k``; False when a factorisation fails."""
    n, s = dense[1].shape[2], outer.size
    ok_r, u_r = _level(real, MU_REAL / h, k, outer, np.zeros(n))
    ok_c, u_c = _level(cplx, MU_COMPLEX / h, k, outer, np.zeros(n, dtype=np.complex128))
    ist[I_LU] += 2
    if not (ok_r and ok_c):
        return False
    h_r, h_c = u_r[outer], u_c[outer]
    e_t = dense[0][k]
    real, cpl = consts
    for i in range(3):
        for j in range(3):
            for a in range(s):
                for b in range(s):
                    e_t[j, b, i * s + a] = real[i, j] * h_r[a, b] + (cpl[i, j] * h_c[a, b]).real
    u_t, h_k, re_t, im_t = dense[1][k], dense[2][k], dense[3][k], dense[4][k]
    for b in range(s):
        for r in range(n):
            u_t[b, r] = u_r[r, b]
            re_t[b, r] = u_c[r, b].real
            im_t[b, r] = u_c[r, b].imag
        for a in range(s):
            h_k[a, b] = h_r[a, b]
    return True


@njit(cache=True)
def slot_of(consts, keys, used, h, real, cplx, dense, outer, ist):
    """The slot of step size ``h``, its matrices made if new (the least recently used
    slot replaced); −1 when they cannot be made."""
    ist[I_CLOCK] += 1
    for k in range(keys.size):
        if keys[k] == h:
            used[k] = ist[I_CLOCK]
            return k
    k = 0
    for j in range(keys.size):
        if np.isnan(keys[j]):
            k = j
            break
        if used[j] < used[k]:
            k = j
    keys[k] = np.nan
    if not _fill(consts, h, k, real, cplx, dense, outer, ist):
        return -1
    keys[k] = h
    used[k] = ist[I_CLOCK]
    return k
