"""The matrices of the step sizes visited, made and kept inside the compiled loop.

:class:`~hiirs.numerics.ode.radau_algebra.StepMatrices` of the numpy path, on arrays: per
step size ``h`` the sparse factors of ``M_0 = (μ_0/h) I − A`` and ``M_1 = (μ_1/h) I − A``
(:mod:`hiirs.numerics.ode.compiled_sparse`), ``U_k = M_k⁻¹ P``, ``H_k = Pᵀ U_k``, ``E``
with its column blocks transposed, and ``𝕄₀⁻¹ Q₁`` as two dense matrices, in slot ``k``
of the pools of :class:`Slots`; the least recently used slot is replaced when all are
taken. The numpy path factorises with SuperLU in Python once per new step size; here
nothing leaves the compiled loop.
"""

from __future__ import annotations

import numpy as np
from numba import njit

from hiirs.numerics.ode.compiled_newton import I_CLOCK, I_LU
from hiirs.numerics.ode.compiled_sparse import backward_error, factor, solve
from hiirs.numerics.ode.radau_tableau import MU_COMPLEX, MU_REAL, T, TI

__all__ = ["SLOTS", "Slots", "slot_of"]

#: step sizes whose matrices are kept (the least recently used is replaced)
SLOTS = 256
#: the largest backward error of a factorisation's solves (else the run goes to the numpy path)
MAX_BACKWARD_ERROR = 1e-10
_TI, _T = np.array(TI), np.array(T)
_TI_COMPLEX = TI[1] + 1j * TI[2]
_REAL = np.multiply.outer(T[:, 0], TI[0])
_CPLX = np.multiply.outer(T[:, 1] - 1j * T[:, 2], _TI_COMPLEX)


def _t_hat(s: int) -> np.ndarray:
    """``T̂``: the stages' values on ``S`` from ``ξ`` (as ``StepMatrices.t_hat``)."""
    t_hat = np.zeros((3, s, s, 3))
    t_hat[:, np.arange(s), np.arange(s), :] = T[:, None, :]
    t_hat = t_hat.reshape(3 * s, s, 3)
    return np.concatenate([t_hat[:, :, 0], t_hat[:, :, 1:].reshape(3 * s, 2 * s)], axis=1)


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
        #: ``(sym, L, U, diagonal)`` of the real and the complex factorisations
        self.real = (sym,) + real
        self.complex = (sym,) + tuple(np.zeros_like(a, dtype=np.complex128) for a in real)
        self.dense = (np.zeros((k, 3 * s, 3 * s)), np.zeros((k, 3, s, 3 * s)),
                      np.broadcast_to(_t_hat(s), (k, 3 * s, 3 * s)).copy(), np.zeros((k, n, 3 * s)),
                      np.zeros((k, 2 * n, 3 * s)), np.zeros((k, n, s)), np.zeros((k, s, s)))
        self.constants = (_REAL, _CPLX, _TI[0].copy(), _TI_COMPLEX.copy())


@njit(cache=True)
def _level(fac, c, k, outer, x):
    """Factorise ``c I − A`` into slot ``k`` of ``fac`` (``(sym, L, U, diagonal)``) and
    solve for ``U = M⁻¹ P``; ``(False, U)`` when a pivot is zero or a solve's backward
    error too large."""
    sym, l_val, u_val, u_diag = fac[0], fac[1][k], fac[2][k], fac[3][k]
    n, s = x.size, outer.size
    u = np.zeros((n, s), dtype=x.dtype)
    if not factor(sym, c, l_val, u_val, u_diag, x):
        return False, u
    e = np.zeros(n, dtype=x.dtype)
    for j in range(s):
        e[outer[j]] = 1.0
        col = solve(sym, l_val, u_val, u_diag, e)
        if backward_error(sym, c, col, e) > MAX_BACKWARD_ERROR:
            return False, u
        u[:, j] = col
        e[outer[j]] = 0.0
    return True, u


@njit(cache=True)
def _fill(consts, h, k, real, cplx, dense, outer, ist):
    """Make the matrices of step size ``h`` in slot ``k``; False when a factorisation fails."""
    n, s = dense[3].shape[1], outer.size
    ok_r, u_r = _level(real, MU_REAL / h, k, outer, np.zeros(n))
    ok_c, u_c = _level(cplx, MU_COMPLEX / h, k, outer, np.zeros(n, dtype=np.complex128))
    ist[I_LU] += 2
    if not (ok_r and ok_c):
        return False
    h_r, h_c = u_r[outer], u_c[outer]
    e, e_t, w_real, w_cplx = dense[0][k], dense[1][k], dense[3][k], dense[4][k]
    real, cpl, ti0, ti_c = consts
    for i in range(3):
        for j in range(3):
            for a in range(s):
                for b in range(s):
                    v = real[i, j] * h_r[a, b] + (cpl[i, j] * h_c[a, b]).real
                    e[i * s + a, j * s + b] = v
                    e_t[j, b, i * s + a] = v
    for j in range(3):
        for r in range(n):
            for b in range(s):
                w_real[r, j * s + b] = ti0[j] * u_r[r, b]
                wc = ti_c[j] * u_c[r, b]
                w_cplx[2 * r, j * s + b] = wc.real
                w_cplx[2 * r + 1, j * s + b] = wc.imag
    dense[5][k][:] = u_r
    dense[6][k][:] = h_r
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
