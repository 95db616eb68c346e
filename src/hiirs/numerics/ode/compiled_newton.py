"""The compiled (numba) algebra of a step, for :mod:`hiirs.numerics.ode.compiled_loop`.

The forcing, the sparse and dense solves, the Newton iteration on the stages
(:func:`hiirs.numerics.ode.radau_newton.collocation` statement by statement, on
arrays: the same constants, iteration and stopping rule) and the error estimate's
filter. What a step size fixes (the sparse LU factors of ``M_0`` and ``M_1``, ``E``,
``T̂``, ``𝕄₀⁻¹ Q₁``, ``U_0``, ``H_0``) is made on the Python side by
:class:`~hiirs.numerics.ode.radau_algebra.StepMatrices` and read here from slots.

The run's scalars live in ``fs`` (floats) and ``ist`` (integers), at the indices below,
so that the loop can be left and resumed; ``nan`` stands for "not known yet"; the
statuses are the loop's reasons to return.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hiirs.numerics.ode.compiled_dense import lu_factor_columns, lu_solve_columns
from hiirs.numerics.ode.compiled_sparse import solve
from hiirs.numerics.ode.radau_control import EPS, GRID
from hiirs.numerics.ode.radau_newton import MAXITER
from hiirs.numerics.ode.radau_tableau import C, E, P, T, TI

__all__ = ["DONE", "NEED", "EVENT", "FAIL_STEP", "FAIL_FINITE", "FAIL_SINGULAR", "PAUSE", "FAIL_PIVOT"]

DONE, NEED, EVENT, FAIL_STEP, FAIL_FINITE, FAIL_SINGULAR, PAUSE, FAIL_PIVOT = 0, 1, 2, 3, 4, 5, 6, 7
# fs: floats of the run
F_T, F_T1, F_H_ABS, F_H_OLD, F_ERR_OLD, F_FACCON, F_H_START, F_RTOL, F_NEWTON_TOL, F_MAX_STEP = range(10)
F_PREV_T, F_PREV_H, F_H, F_T_NEW = 10, 11, 12, 13
# ist: integers of the run
I_K_EVAL, I_IN_STEP, I_REJECTED, I_HAVE_F, I_HAVE_PREV, I_STEPS, I_REJECTS, I_RHS, I_JAC = range(9)
I_CLOCK, I_PAUSE_EVERY, I_LU, I_HAVE_FP = 9, 10, 11, 12
MIN_FACTOR, MAX_FACTOR = 0.2, 10.0
_C, _E, _P, _T, _TI = (np.array(a) for a in (C, E, P, T, TI))
_PT = np.ascontiguousarray(_P.T)


@njit(cache=True)
def _ulp(t):
    """``math.ulp(t)`` (for a normal ``t``, and 0)."""
    if t == 0.0:
        return 5e-324
    return math.ldexp(1.0, math.frexp(abs(t))[1] - 53)


@njit(cache=True)
def _on_grid(h):
    return 2.0 ** (math.floor(math.log2(h) * GRID) / GRID)


@njit(cache=True)
def _predict(h_abs, h_old, err, err_old):
    """:func:`hiirs.numerics.ode.radau_control.predict_factor`, ``nan`` for None."""
    if math.isnan(err_old) or math.isnan(h_old) or err == 0.0 or err_old == 0.0:
        multiplier = 1.0
    else:
        multiplier = h_abs / h_old * (err_old / err) ** 0.25
    return math.inf if err == 0.0 else min(1.0, multiplier) * err ** -0.25


@njit(cache=True)
def _rms(x):
    acc = 0.0
    for v in x.ravel():
        acc += v * v
    return math.sqrt(acc / x.size)


@njit(cache=True)
def _forcing(frc, t):
    """``g(t) = B u(t) + c`` at each time of ``t``, ``(n, m)`` (``RoadInput``'s cubic:
    Horner's rule at one time, the powers at several, as the numpy path)."""
    b, c, coef, period, dt = frc[0], frc[1], frc[2], frc[3][0], frc[3][1]
    n, r2 = b.shape
    out = np.empty((n, t.size))
    u = np.empty(r2)
    for j in range(t.size):
        tt = t[j] % period
        k = min(int(tt / dt), coef.shape[0] - 1)
        x = tt - k * dt
        for i in range(r2):
            if t.size == 1:
                u[i] = ((coef[k, 0, i] * x + coef[k, 1, i]) * x + coef[k, 2, i]) * x + coef[k, 3, i]
            else:
                u[i] = (math.pow(x, 3.0) * coef[k, 0, i] + math.pow(x, 2.0) * coef[k, 1, i]
                        + x * coef[k, 2, i] + coef[k, 3, i])
        for i in range(n):
            acc = 0.0
            for q in range(r2):
                if b[i, q] != 0.0:
                    acc += b[i, q] * u[q]
            out[i, j] = acc + c[i]
    return out


@njit(cache=True)
def _mul3(m, x):
    """``m @ x`` for a ``(3, 3)`` ``m`` and a ``(3, n)`` ``x`` (no BLAS call at this size)."""
    out = np.empty(x.shape)
    for i in range(3):
        a, b, c = m[i, 0], m[i, 1], m[i, 2]
        for r in range(x.shape[1]):
            out[i, r] = a * x[0, r] + b * x[1, r] + c * x[2, r]
    return out


@njit(cache=True)
def _matvec(lin, y):
    """``A y`` for the CSR ``A``."""
    ptr, ind, val = lin
    out = np.zeros(ptr.size - 1)
    for i in range(ptr.size - 1):
        acc = 0.0
        for p in range(ptr[i], ptr[i + 1]):
            acc += val[p] * y[ind[p]]
        out[i] = acc
    return out


@njit(cache=True)
def _lu_solve(fac, k, b):
    """``x = M⁻¹ b`` from the factors in slot ``k`` of ``fac``: ``(sym, L, U, diagonal)``
    (:mod:`hiirs.numerics.ode.compiled_sparse`)."""
    return solve(fac[0], fac[1][k], fac[2][k], fac[3][k], b)


@njit(cache=True)
def _phi(law, ys, ist):
    """``φ`` ``(s, m)`` and ``∂φ/∂y_S`` ``(m, s, s)`` at the columns of ``ys``, counted."""
    fn, ints, floats = law
    s, m = ys.shape
    phi = np.empty((s, m))
    jac = np.empty((m, s, s))
    fn(np.ascontiguousarray(ys), ints, floats, phi, jac)
    ist[I_RHS] += m
    ist[I_JAC] += m
    return phi, jac


@njit(cache=True)
def _linear_stages(lin, frc, fac_r, fac_c, slot, t, h, y, with_start):
    """``W_lin`` ``(3, n)`` from the two sparse solves, and ``ẏ``'s linear part and forcing
    at ``t`` when asked for."""
    n = y.size
    ay = _matvec(lin, y)
    times = np.empty(4 if with_start else 3)
    times[times.size - 3:] = t + h * _C
    if with_start:
        times[0] = t
    g_all = _forcing(frc, times)
    f_start = g_all[:, 0] + ay
    off = times.size - 3
    r0 = np.empty(n)
    r1 = np.empty(n, dtype=np.complex128)
    for q in range(n):
        g0, g1, g2 = g_all[q, off] + ay[q], g_all[q, off + 1] + ay[q], g_all[q, off + 2] + ay[q]
        r0[q] = g0 * _TI[0, 0] + g1 * _TI[0, 1] + g2 * _TI[0, 2]
        r1[q] = complex(g0 * _TI[1, 0] + g1 * _TI[1, 1] + g2 * _TI[1, 2],
                        g0 * _TI[2, 0] + g1 * _TI[2, 1] + g2 * _TI[2, 2])
    x0 = _lu_solve(fac_r, slot, r0)
    x1 = _lu_solve(fac_c, slot, r1)
    w_lin = np.empty((3, n))
    w_lin[0] = x0
    w_lin[1] = x1.real
    w_lin[2] = x1.imag
    return w_lin, x0, x1, f_start


@njit(cache=True)
def _stage_values(t_hat, x0, x1, y_s, z0, outer):
    """The stages' values on ``S`` without ``φ`` (``σ_lin = T̂ ξ + 1 ⊗ y_S``) and at the
    starting guess, stage by stage."""
    s = outer.size
    xi = np.empty(3 * s)
    for j in range(s):
        xi[j] = x0[outer[j]]
        xi[s + 2 * j] = x1[outer[j]].real
        xi[s + 2 * j + 1] = x1[outer[j]].imag
    sigma_lin = t_hat @ xi
    sigma = np.empty(3 * s)
    for i in range(3):
        for j in range(s):
            sigma_lin[i * s + j] += y_s[j]
            sigma[i * s + j] = y_s[j] + z0[i, outer[j]]
    return sigma_lin, sigma


@njit(cache=True)
def _collocation(law, lin, frc, fac_r, fac_c, dense, slot, t, y, h, z0, scale, tol, faccon, with_start,
                 outer, ist):
    """:func:`hiirs.numerics.ode.radau_newton.collocation` on a slot's matrices: returns
    ``(converged, iterations, z, faccon, f_start, block_start)``."""
    e, e_t, t_hat, w_real, w_cplx = dense[0][slot], dense[1][slot], dense[2][slot], dense[3][slot], dense[4][slot]
    s, n = outer.size, y.size
    w_lin, x0, x1, f_start = _linear_stages(lin, frc, fac_r, fac_c, slot, t, h, y, with_start)
    w = _mul3(_TI, z0)
    faccon = max(faccon, EPS) ** 0.8
    y_s = y[outer]
    sigma_lin, sigma = _stage_values(t_hat, x0, x1, y_s, z0, outer)
    block_start = np.zeros((s, s))
    piv = np.empty(3 * s, dtype=np.int64)
    dw_norm_old = thq_old = math.nan
    k = 0
    for k in range(MAXITER):
        ys = np.empty((s, 4 if (with_start and k == 0) else 3))
        off = ys.shape[1] - 3
        if off:
            ys[:, 0] = y_s
        for i in range(3):
            ys[:, off + i] = sigma[i * s:(i + 1) * s]
        phi_all, jac_all = _phi(law, ys, ist)
        if off:
            block_start = jac_all[0].copy()
            for j in range(s):
                f_start[outer[j]] += phi_all[j, 0]
        jac = jac_all[off:]
        big_phi = np.ascontiguousarray(phi_all[:, off:].T).ravel()
        rho = e @ big_phi
        rho += sigma_lin
        rho -= sigma
        # the Newton matrix I − E D by columns (column i s + a: δ − Σ_b D_i[b, a] E[:, i s + b],
        # E's column blocks contiguous in e_t); D's zeros skipped
        a_cols = np.eye(3 * s)
        for i in range(3):
            for bb in range(s):
                for aa in range(s):
                    d = jac[i, bb, aa]
                    if d != 0.0:
                        row = a_cols[i * s + aa]
                        src = e_t[i, bb]
                        for col in range(3 * s):
                            row[col] -= d * src[col]
        d_sigma = rho.copy()
        if not lu_factor_columns(a_cols, piv, np.empty(3 * s)):
            return False, k + 1, _mul3(_T, w), faccon, f_start, block_start
        lu_solve_columns(a_cols, piv, d_sigma)
        lin_phi = big_phi.copy()
        for i in range(3):
            for aa in range(s):
                acc = 0.0
                for bb in range(s):
                    acc += jac[i, aa, bb] * d_sigma[i * s + bb]
                lin_phi[i * s + aa] += acc
        w_new = w_lin.copy()
        w_new[0] += w_real @ lin_phi
        wc = w_cplx @ lin_phi
        for r in range(n):
            w_new[1, r] += wc[2 * r]
            w_new[2, r] += wc[2 * r + 1]
        acc = 0.0
        for i in range(3):
            for r in range(n):
                v = (w_new[i, r] - w[i, r]) / scale[r]
                acc += v * v
        dw_norm = math.sqrt(acc / (3 * n))
        if not math.isfinite(dw_norm):
            return False, k + 1, _mul3(_T, w), faccon, f_start, block_start
        if not math.isnan(dw_norm_old):
            thq = dw_norm / dw_norm_old
            theta = thq if math.isnan(thq_old) else math.sqrt(thq * thq_old)
            thq_old = thq
            if theta >= 0.99:
                return False, k + 1, _mul3(_T, w), faccon, f_start, block_start
            faccon = theta / (1.0 - theta)
        dw_norm_old = max(dw_norm, EPS)
        w = w_new
        sigma = sigma + d_sigma
        if faccon * dw_norm <= tol:
            return True, k + 1, _mul3(_T, w), faccon, f_start, block_start
    return False, k + 1, _mul3(_T, w), faccon, f_start, block_start


@njit(cache=True)
def _filtered(fac_r, dense, slot, block, outer, b):
    """``(M_0 − P N Pᵀ)⁻¹ b`` by the Woodbury identity (``StepMatrices.start``)."""
    u, h_real = dense[5][slot], dense[6][slot]
    s = outer.size
    y = _lu_solve(fac_r, slot, b)
    columns = np.ascontiguousarray((np.eye(s) - block @ h_real).T)     # I − N H by columns
    piv = np.empty(s, dtype=np.int64)
    k = block @ y[outer]
    ok = lu_factor_columns(columns, piv, np.empty(s))
    if ok:
        lu_solve_columns(columns, piv, k)
        y += u @ k
    return y, ok


