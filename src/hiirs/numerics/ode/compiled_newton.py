"""The compiled (numba) algebra of a step, for :mod:`hiirs.numerics.ode.compiled_loop`.

The forcing, the sparse and dense solves, the Newton iteration on the stages
(:func:`hiirs.numerics.ode.radau_newton.collocation` step by step, on arrays: the same
constants, iteration and stopping rule; its products written as loops over what is
not zero, so that rounding may differ in the last bits) and the error estimate's
filter. What a step size fixes (the sparse LU factors of ``M_0`` and ``M_1``, ``E``,
``U_0``, ``U_1``, ``H_0``) is made in the loop by
:mod:`hiirs.numerics.ode.compiled_slots` and read here from slots; the iteration's and
the attempt's arrays are made once per run, by the loop's caller (:func:`workspace`,
:func:`attempt_arrays`).

The run's scalars live in ``fs`` (floats) and ``ist`` (integers), at the indices below,
so that the loop can be left and resumed; ``nan`` stands for "not known yet"; the
statuses are the loop's reasons to return.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from hiirs.numerics.kernel_cache import guard
from hiirs.numerics.ode.compiled_dense import lu_factor_columns, lu_solve_columns
from hiirs.numerics.ode.compiled_passengers import road_input_into
from hiirs.numerics.ode.compiled_sparse import solve_slot
from hiirs.numerics.ode.radau_control import EPS, GRID
from hiirs.numerics.ode.radau_newton import MAXITER
from hiirs.numerics.ode.radau_tableau import C, E, P, T, TI

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["attempt_arrays", "copy1", "copy2", "workspace", "DONE", "NEED", "EVENT", "FAIL_STEP", "FAIL_FINITE", "FAIL_SINGULAR", "PAUSE", "FAIL_PIVOT"]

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
def copy1(dst, src):
    """``dst[:] = src`` for 1-D arrays, as a loop (numba's broadcasting assignment costs
    seconds of compile time per pair of types)."""
    for i in range(dst.shape[0]):
        dst[i] = src[i]


@njit(cache=True)
def copy2(dst, src):
    """``dst[:, :] = src`` for 2-D arrays of any layout, as loops."""
    for i in range(dst.shape[0]):
        for j in range(dst.shape[1]):
            dst[i, j] = src[i, j]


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
def _forcing(frc, t):
    """:func:`_forcing_into` in new arrays: ``(n, m)``."""
    n, r2 = frc[0].shape[0], frc[2].shape[2]
    return _forcing_into(frc, t, np.empty((n, t.size)), np.empty((r2, t.size)))


@njit(cache=True)
def _forcing_into(frc, t, out, u):
    """``g(t) = B u(t) + c`` at each time of ``t`` in the first ``m`` columns of ``out``
    ``(n, ≥ m)`` (``u`` the road input of
    :func:`~hiirs.numerics.ode.compiled_passengers.road_input_into`, in ``u`` ``(2r, ≥ m)``;
    ``B``'s nonzeros by rows, ``frc[4:7]``, added in the order of its columns)."""
    c = frc[1]
    b_ptr, b_col, b_val = frc[4], frc[5], frc[6]
    n = frc[0].shape[0]
    road_input_into(frc, t, u)
    for j in range(t.size):
        for i in range(n):
            out[i, j] = c[i]
        for i in range(n):
            if b_ptr[i + 1] > b_ptr[i]:
                acc = 0.0
                for p in range(b_ptr[i], b_ptr[i + 1]):
                    acc += b_val[p] * u[b_col[p], j]
                out[i, j] = acc + c[i]
    return out


@njit(cache=True)
def _mul3(m, x):
    """``m @ x`` for a ``(3, 3)`` ``m`` and a ``(3, n)`` ``x``, in a new array (:func:`_mul3_into`)."""
    return _mul3_into(m, x, np.empty(x.shape))


@njit(cache=True)
def _matvec(lin, y):
    """``A y`` for the CSR ``A``, in a new array."""
    return _matvec_into(lin, y, np.zeros(lin[0].size - 1))


@njit(cache=True)
def _matvec_into(lin, y, out):
    """``out = A y`` for the CSR ``A``."""
    ptr, ind, val = lin
    for i in range(ptr.size - 1):
        acc = 0.0
        for p in range(ptr[i], ptr[i + 1]):
            acc += val[p] * y[ind[p]]
        out[i] = acc
    return out


@njit(cache=True)
def _lu_solve(fac, k, b, w, x):
    """``x = M⁻¹ b`` from the factors in slot ``k`` of ``fac``: ``(sym, L, U, 1 / diagonal)``
    (:mod:`hiirs.numerics.ode.compiled_sparse`), ``w`` a work array."""
    solve_slot(fac[0], fac[1], fac[2], fac[3], k, b, w, x)


@njit(cache=True)
def _linear_stages(lin, frc, fac_r, fac_c, slot, t, h, y, with_start, wk, aw):
    """``W_lin`` ``(3, n)`` from the two sparse solves, and ``ẏ``'s linear part and forcing
    at ``t`` when asked for (in the arrays of :func:`workspace` and :func:`attempt_arrays`)."""
    n = y.size
    r0, x0, w0, r1, x1, w1, w_lin = wk[13:]
    ay, stage_times, g_all, u, f_start = aw[18:23]
    _matvec_into(lin, y, ay)
    times = stage_times[:4] if with_start else stage_times[:3]
    off = times.size - 3
    for i in range(3):
        times[off + i] = t + h * _C[i]
    if with_start:
        times[0] = t
    _forcing_into(frc, times, g_all, u)
    for q in range(n):
        f_start[q] = g_all[q, 0] + ay[q]
    for q in range(n):
        g0, g1, g2 = g_all[q, off] + ay[q], g_all[q, off + 1] + ay[q], g_all[q, off + 2] + ay[q]
        r0[q] = g0 * _TI[0, 0] + g1 * _TI[0, 1] + g2 * _TI[0, 2]
        r1[q] = complex(g0 * _TI[1, 0] + g1 * _TI[1, 1] + g2 * _TI[1, 2],
                        g0 * _TI[2, 0] + g1 * _TI[2, 1] + g2 * _TI[2, 2])
    _lu_solve(fac_r, slot, r0, w0, x0)
    _lu_solve(fac_c, slot, r1, w1, x1)
    for q in range(n):
        w_lin[0, q] = x0[q]
        w_lin[1, q] = x1[q].real
        w_lin[2, q] = x1[q].imag
    return w_lin, x0, x1, f_start


@njit(cache=True)
def workspace(n, s):
    """The Newton iteration's arrays, made once per call of the loop: the stage values
    ``(s, 3)`` and ``(s, 4)`` (with the step's start), ``φ`` and its Jacobian at them,
    the Newton matrix by columns, its pivots and its elimination's work array
    ``(4, 3|S|)``, three ``3|S|`` vectors and the iterate ``W`` (``wk[:13]``); then the
    linear stages' right-hand side, solution and work array, real and complex, and
    ``W_lin`` (``wk[13:]``)."""
    m = 3 * s
    return (np.empty((s, 3)), np.empty((s, 4)), np.empty((s, 3)), np.empty((s, 4)), np.empty((3, s, s)),
            np.empty((4, s, s)), np.empty((m, m)), np.empty(m, dtype=np.int64), np.empty((4, m)), np.empty(m),
            np.empty(m), np.empty(m), np.empty((3, n)), np.empty(n), np.empty(n), np.empty(n),
            np.empty(n, dtype=np.complex128), np.empty(n, dtype=np.complex128), np.empty(n, dtype=np.complex128),
            np.empty((3, n)))


@njit(cache=True)
def attempt_arrays(n, s, n_all, r2):
    """The arrays of an attempt that it used to make each time (made once per run, as
    :func:`workspace`): the starting guess, the transformed iterate and the stages
    ``(3, n)`` each, the start's block of the laws' Jacobian ``(s, s)``, the stages' values
    on ``S`` without and with ``φ`` ``(3s,)`` each; the error filter's solution, work
    array, capacitance matrix, right-hand side, pivots and elimination work ``(4, s)``;
    the stages and the new state, ``ż_e``, the rates, the error scale and the error (with the passengers);
    the linear stages' ``A y``, times, forcing ``(n, 4)``, road input ``(r2, 4)`` and ``ẏ``
    at the start."""
    return (np.empty((3, n)), np.empty((3, n)), np.empty((3, n)), np.empty((s, s)), np.empty(3 * s),
            np.empty(3 * s), np.empty(n), np.empty(n), np.empty((s, s)), np.empty(s), np.empty(s, dtype=np.int64),
            np.empty((4, s)), np.empty((3, n_all)), np.empty(n_all), np.empty(n_all), np.empty(n), np.empty(n_all),
            np.empty(n_all), np.empty(n), np.empty(4), np.empty((n, 4)), np.empty((r2, 4)), np.empty(n))


@njit(cache=True)
def _mul3_into(m, x, out):
    """``out = m @ x`` for a ``(3, 3)`` ``m`` and a ``(3, n)`` ``x`` (no BLAS call at this size)."""
    for i in range(3):
        a, b, c = m[i, 0], m[i, 1], m[i, 2]
        for r in range(x.shape[1]):
            out[i, r] = a * x[0, r] + b * x[1, r] + c * x[2, r]
    return out


@njit(cache=True)
def _stage_values(x0, x1, y_s, z0, outer, sigma_lin, sigma):
    """The stages' values on ``S`` without ``φ`` (``σ_lin = T̂ ξ + 1 ⊗ y_S``: on each
    nonlinear state ``T`` times its transformed increments) and at the starting guess,
    stage by stage."""
    s = outer.size
    for j in range(s):
        a, b, c = x0[outer[j]], x1[outer[j]].real, x1[outer[j]].imag
        for i in range(3):
            sigma_lin[i * s + j] = (_T[i, 0] * a + _T[i, 1] * b + _T[i, 2] * c) + y_s[j]
            sigma[i * s + j] = y_s[j] + z0[i, outer[j]]
    return sigma_lin, sigma


@njit(cache=True)
def _newton_matrix(a_cols, e_t, jac, s):
    """``I − E D`` by columns (column ``i s + a``: ``δ − Σ_b D_i[b, a] E[:, i s + b]``,
    ``E``'s column blocks contiguous in ``e_t``); ``D``'s zeros skipped."""
    m = 3 * s
    for r in range(m):
        for col in range(m):
            a_cols[r, col] = 0.0
        a_cols[r, r] = 1.0
    for i in range(3):
        for bb in range(s):
            for aa in range(s):
                d = jac[i, bb, aa]
                if d != 0.0:
                    for col in range(m):
                        a_cols[i * s + aa, col] -= d * e_t[i, bb, col]


@njit(cache=True)
def _iterate(w_lin, u_r, u_re, u_im, lin_phi, w_new):
    """``W = W_lin + 𝕄₀⁻¹ Q₁ Λ`` (``Λ = Φ + D Δσ``): ``T⁻¹``'s rows combine ``Λ``'s stages
    into one real and one complex vector on ``S``, which ``U_0`` and ``U_1`` (by rows of
    ``Uᵀ``, the complex one as its real and imaginary parts) map to the states."""
    s, n = u_r.shape
    copy2(w_new, w_lin)
    for b in range(s):
        p0, p1, p2 = lin_phi[b], lin_phi[s + b], lin_phi[2 * s + b]
        v_r = _TI[0, 0] * p0 + _TI[0, 1] * p1 + _TI[0, 2] * p2
        v_re = _TI[1, 0] * p0 + _TI[1, 1] * p1 + _TI[1, 2] * p2
        v_im = _TI[2, 0] * p0 + _TI[2, 1] * p1 + _TI[2, 2] * p2
        for r in range(n):
            w_new[0, r] += u_r[b, r] * v_r
            w_new[1, r] += u_re[b, r] * v_re - u_im[b, r] * v_im
            w_new[2, r] += u_re[b, r] * v_im + u_im[b, r] * v_re


@njit(cache=True)
def _first_iterate(w_lin, w, z0, scale):
    """A linear system's iteration (``radau_newton.collocation`` without ``S``): ``W_lin`` is
    the solution, ``(True, T W_lin)``; ``(False, z0)`` when its increment is not finite."""
    acc = 0.0
    for i in range(3):
        for r in range(w.shape[1]):
            v = (w_lin[i, r] - w[i, r]) / scale[r]
            acc += v * v
    if not math.isfinite(acc):
        return False, z0.copy()
    return True, _mul3(_T, w_lin)


@njit(cache=True)
def _collocation(law, lin, frc, fac_r, fac_c, dense, slot, t, y, h, z0, scale, tol, faccon, with_start,
                 outer, ist, wk, aw):
    """:func:`hiirs.numerics.ode.radau_newton.collocation` on a slot's matrices (``wk``
    from :func:`workspace`): returns ``(converged, iterations, z, faccon, f_start,
    block_start)``."""
    e_t, u_r, u_re, u_im = dense[0][slot], dense[1][slot], dense[3][slot], dense[4][slot]
    ys3, ys4, phi3, phi4, jac3, jac4, a_cols, piv, work, rho, d_sigma, lin_phi, w_new = wk[:13]
    s, n = outer.size, y.size
    fn, ints, floats = law
    w_lin, x0, x1, f_start = _linear_stages(lin, frc, fac_r, fac_c, slot, t, h, y, with_start, wk, aw)
    w, z_out, block_start, sigma_lin, sigma = aw[1:6]
    _mul3_into(_TI, z0, w)
    faccon = max(faccon, EPS) ** 0.8
    for i in range(s):
        for j in range(s):
            block_start[i, j] = 0.0
    if s == 0:                                    # without a nonlinear part the first iterate is the solution
        ist[I_RHS] += 4 if with_start else 3      # the stages' columns (and the start's) are the forcing's
        ok, z = _first_iterate(w_lin, w, z0, scale)
        return ok, 1, z, faccon, f_start, block_start
    y_s = y[outer]
    _stage_values(x0, x1, y_s, z0, outer, sigma_lin, sigma)
    dw_norm_old = thq_old = math.nan
    k = 0
    for k in range(MAXITER):
        start = with_start and k == 0
        ys, phi, jac = (ys4, phi4, jac4) if start else (ys3, phi3, jac3)
        off = 1 if start else 0
        for j in range(s):
            if start:
                ys[j, 0] = y_s[j]
            for i in range(3):
                ys[j, off + i] = sigma[i * s + j]
        fn(ys, ints, floats, phi, jac)
        ist[I_RHS] += 3 + off
        ist[I_JAC] += 3 + off
        if start:
            copy2(block_start, jac[0])
            for j in range(s):
                f_start[outer[j]] += phi[j, 0]
        for r in range(3 * s):                    # E Φ from E's column blocks, by columns
            rho[r] = 0.0
        for i in range(3):
            for a in range(s):
                v = phi[a, off + i]
                for r in range(3 * s):
                    rho[r] += e_t[i, a, r] * v
        for r in range(3 * s):
            rho[r] = rho[r] + sigma_lin[r] - sigma[r]
        _newton_matrix(a_cols, e_t, jac[off:], s)
        copy1(d_sigma, rho)
        if not lu_factor_columns(a_cols, piv, work):
            return False, k + 1, _mul3_into(_T, w, z_out), faccon, f_start, block_start
        lu_solve_columns(a_cols, piv, d_sigma)
        for i in range(3):
            for aa in range(s):
                acc = phi[aa, off + i]
                for bb in range(s):
                    acc += jac[off + i, aa, bb] * d_sigma[i * s + bb]
                lin_phi[i * s + aa] = acc
        _iterate(w_lin, u_r, u_re, u_im, lin_phi, w_new)
        acc = 0.0
        for i in range(3):
            for r in range(n):
                v = (w_new[i, r] - w[i, r]) / scale[r]
                acc += v * v
        dw_norm = math.sqrt(acc / (3 * n))
        if not math.isfinite(dw_norm):
            return False, k + 1, _mul3_into(_T, w, z_out), faccon, f_start, block_start
        if not math.isnan(dw_norm_old):
            thq = dw_norm / dw_norm_old
            theta = thq if math.isnan(thq_old) else math.sqrt(thq * thq_old)
            thq_old = thq
            if theta >= 0.99:
                return False, k + 1, _mul3_into(_T, w, z_out), faccon, f_start, block_start
            faccon = theta / (1.0 - theta)
        dw_norm_old = max(dw_norm, EPS)
        copy2(w, w_new)
        sigma += d_sigma
        if faccon * dw_norm <= tol:
            return True, k + 1, _mul3_into(_T, w, z_out), faccon, f_start, block_start
    return False, k + 1, _mul3_into(_T, w, z_out), faccon, f_start, block_start


@njit(cache=True)
def _filtered(fac_r, dense, slot, block, outer, b, aw):
    """``(M_0 − P N Pᵀ)⁻¹ b`` by the Woodbury identity (``StepMatrices.start``), in the
    arrays ``aw[6:12]`` of :func:`attempt_arrays`."""
    u, h_real = dense[1][slot], dense[2][slot]
    s = outer.size
    y, w, columns, k, piv, col = aw[6:12]        # columns: I − N H by columns
    _lu_solve(fac_r, slot, b, w, y)
    for j in range(s):
        acc_k = 0.0
        for i in range(s):
            acc = 0.0
            for m in range(s):
                acc += block[i, m] * h_real[m, j]
            columns[j, i] = (1.0 if i == j else 0.0) - acc
            acc_k += block[j, i] * y[outer[i]]
        k[j] = acc_k
    ok = lu_factor_columns(columns, piv, col)
    if ok:
        lu_solve_columns(columns, piv, k)
        for j in range(s):
            for r in range(y.size):
                y[r] += u[j, r] * k[j]
    return y, ok


