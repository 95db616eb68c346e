"""The compiled (numba) step loop of :mod:`hiirs.numerics.ode.compiled`.

:func:`advance` is :func:`hiirs.numerics.ode.radau.radau`'s loop statement by statement
(the step's algebra in :mod:`hiirs.numerics.ode.compiled_newton`), on arrays: the run's
scalars live in ``fs`` (floats) and ``ist`` (integers) at the indices of that module, so
that the loop can return to the Python side (a crossed bound, a pause for the progress
display, a failure, the end) and resume where it left. A new step size's matrices are
made inside (:mod:`hiirs.numerics.ode.compiled_slots`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit
from numba.core import cgutils, types
from numba.extending import intrinsic

from hiirs.numerics.kernel_cache import guard
from hiirs.numerics.ode.compiled_newton import (
    DONE, EVENT, F_ERR_OLD, F_FACCON, F_H, F_H_ABS, F_H_OLD, F_H_START, F_MAX_STEP, F_NEWTON_TOL, F_PREV_H,
    F_RTOL, F_T, F_T1, F_T_NEW, FAIL_FINITE, FAIL_SINGULAR, FAIL_STEP, I_HAVE_F, I_HAVE_PREV,
    I_HAVE_FP, I_JAC, I_K_EVAL, I_LU, I_PAUSE_EVERY, I_REJECTED, I_REJECTS, I_RHS, I_STEPS, MAX_FACTOR, MIN_FACTOR,
    PAUSE, FAIL_PIVOT, _C, _E, _PT, _collocation, attempt_arrays, copy1, copy2, workspace, _filtered, _forcing, _matvec, _on_grid, _predict, _ulp)
from hiirs.numerics.ode.compiled_passengers import passenger_error, passenger_rates, passenger_stages
from hiirs.numerics.ode.compiled_slots import slot_of
from hiirs.numerics.ode.radau_newton import MAXITER

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["advance", "borrowed"]


def _strip(context, builder, ty, value):
    """``value`` of type ``ty`` with each array's memory record and parent set to null;
    anything else is the same value, with a reference of its own."""
    if isinstance(ty, types.Array):
        ary = context.make_array(ty)(context, builder, value=value)
        ary.meminfo = cgutils.get_null_value(ary.meminfo.type)
        ary.parent = cgutils.get_null_value(ary.parent.type)
        return ary._getvalue()
    if isinstance(ty, types.BaseTuple):
        items = [_strip(context, builder, t, builder.extract_value(value, i)) for i, t in enumerate(ty)]
        return context.make_tuple(builder, ty, items)
    context.nrt.incref(builder, ty, value)
    return value


@intrinsic
def borrowed(typingctx, x):
    """``x`` (an array, or a tuple of arrays and other values, nested) as borrowed views:
    the same memory, without numba's reference count.

    Numba counts the references to every array it passes, takes from a tuple or slices,
    each count an atomic increment or decrement of the array's memory record. The loop
    passes its long-lived arrays (the system's matrices, the slots' factors, the run's
    state and the iteration's work arrays) through a dozen calls a step; ``perf`` put
    those counts at a sixth of the compiled code's time (``physical_hiirs``, 2026-12-25).
    On a borrowed view, and on every view made from it, they test a null pointer and
    return. A borrowed view does not keep its memory alive: :func:`advance` borrows only
    what its caller holds for the whole call.

    Parameters
    ----------
    x : numpy.ndarray or tuple
        What to borrow; its owner must outlive every use of the result.

    Returns
    -------
    numpy.ndarray or tuple
        The same type and memory, arrays without a reference count.
    """
    def codegen(context, builder, signature, args):
        return _strip(context, builder, signature.args[0], args[0])

    return x(x), codegen


@njit(cache=True)
def _rhs_at(law, lin, frc, outer, t, y):
    """The whole right-hand side at one point (the rejected step's second error estimate)."""
    out = _matvec(lin, y)
    g = _forcing(frc, np.array([t]))
    for r in range(out.size):
        out[r] += g[r, 0]
    ys = np.empty((outer.size, 1))
    for j in range(outer.size):
        ys[j, 0] = y[outer[j]]
    fn, ints, floats = law
    phi = np.empty((outer.size, 1))
    jac = np.empty((1, outer.size, outer.size))
    fn(ys, ints, floats, phi, jac)
    for j in range(outer.size):
        out[outer[j]] += phi[j, 0]
    return out


@njit(cache=True)
def _output(t_eval, out, ist, t_old, h, y_old, q, stop):
    """The dense output at the requested times up to ``stop`` (``Dense.__call__``)."""
    k = ist[I_K_EVAL]
    while k < t_eval.size and t_eval[k] <= stop:
        x = (t_eval[k] - t_old) / h
        x2 = x * x
        x3 = x2 * x
        for r in range(y_old.size):
            out[r, k] = (q[r, 0] * x + q[r, 1] * x2 + q[r, 2] * x3) + y_old[r]
        k += 1
    ist[I_K_EVAL] = k


@njit(cache=True)
def _scaled_rms(x, scale):
    """The RMS of ``x / scale`` without the quotient's array."""
    acc = 0.0
    for r in range(x.size):
        v = x[r] / scale[r]
        acc += v * v
    return math.sqrt(acc / x.size)


@njit(cache=True)
def _start_guess(q_prev, h_prev, h, n, z0):
    """``Dense.extrapolate``: the previous polynomial at this step's stage times, in ``z0``."""
    for i in range(3):
        x = 1.0 + _C[i] * (h / h_prev)
        p0, p1, p2 = x - 1.0, x * x - 1.0, x * x * x - 1.0
        for r in range(n):
            z0[i, r] = q_prev[r, 0] * p0 + q_prev[r, 1] * p1 + q_prev[r, 2] * p2
    return z0


@njit(cache=True)
def _attempt(law, pas, lin, frc, fac_r, fac_c, dense, slot, outer, atol, y, f, block, q_prev, fs, ist, abs_y,
             scale, wk, aw):
    """One trial of a step of size ``fs[F_H]``: ``(status, accepted, z, y_new, error_norm,
    safety)``; a rejection has set the next trial's ``fs[F_H_ABS]``. ``y``, ``f``, ``z``
    carry the passengers after the ``n`` states."""
    n, h, t, rtol = lin[0].size - 1, fs[F_H], fs[F_T], fs[F_RTOL]
    n_p = y.size - n
    z0 = aw[0]
    if ist[I_HAVE_PREV]:
        _start_guess(q_prev, fs[F_PREV_H], h, n, z0)
    else:
        for i in range(3):
            for r in range(n):
                z0[i, r] = 0.0
    first = ist[I_HAVE_F] == 0
    conv, n_iter, z_n, faccon, f_start, block_start = _collocation(
        law, lin, frc, fac_r, fac_c, dense, slot, t, y[:n], h, z0, scale[:n], fs[F_NEWTON_TOL], fs[F_FACCON],
        first, outer, ist, wk, aw)
    fs[F_FACCON] = faccon
    if first:
        copy1(f[:n], f_start)
        copy2(block, block_start)
        ist[I_HAVE_F] = 1
        if not np.isfinite(f[:n]).all():
            return FAIL_FINITE, False, z_n, y, 0.0, 0.0
    if not conv:
        fs[F_H_ABS] *= 0.5
        ist[I_REJECTS] += 1
        return DONE, False, z_n, y, 0.0, 0.0
    z = aw[12]
    copy2(z[:, :n], z_n)
    if n_p:                                       # the same collocation, from the stages
        with_start = ist[I_HAVE_FP] == 0
        copy2(z[:, n:], passenger_stages(pas, frc, n_p, t, h, y, z_n, f, with_start))
        ist[I_HAVE_FP] = 1
        if with_start and not np.isfinite(f).all():
            return FAIL_FINITE, False, z, y, 0.0, 0.0
    y_new, ze, rates, error_scale, error = aw[13:18]
    for r in range(y.size):
        y_new[r] = y[r] + z[2, r]
        ze[r] = (_E[0] * z[0, r] + _E[1] * z[1, r] + _E[2] * z[2, r]) / h
        v = abs(y_new[r])
        error_scale[r] = atol[r] + (abs_y[r] if abs_y[r] >= v else v) * rtol
    for r in range(n):
        rates[r] = f[r] + ze[r]
    error_n, ok = _filtered(fac_r, dense, slot, block, outer, rates, aw)
    copy1(error[:n], error_n)
    copy1(error[n:], passenger_error(f, ze, n, h))
    error_norm = _scaled_rms(error, error_scale)
    safety = 0.9 * (2 * MAXITER + 1) / (2 * MAXITER + n_iter)
    if ok and ist[I_REJECTED] and error_norm > 1.0:
        ist[I_RHS] += 1
        ye = np.empty(y.size)
        for r in range(y.size):
            ye[r] = y[r] + error[r]
        rates = _rhs_at(law, lin, frc, outer, t, ye[:n])
        for r in range(n):
            rates[r] += ze[r]
        error_n, ok = _filtered(fac_r, dense, slot, block, outer, rates, aw)
        copy1(error[:n], error_n)
        if n_p:
            fe = np.empty(y.size)
            ys = np.empty((n, 1))
            for r in range(n):
                ys[r, 0] = ye[r]
            rates_p = passenger_rates(pas, frc, n_p, np.array([t]), ys)
            for r in range(n_p):
                fe[n + r] = rates_p[r, 0]
            copy1(error[n:], passenger_error(fe, ze, n, h))
        error_norm = _scaled_rms(error, error_scale)
    if not ok:
        return FAIL_SINGULAR, False, z, y_new, error_norm, safety
    if error_norm > 1.0:
        fs[F_H_ABS] *= max(MIN_FACTOR, safety * _predict(fs[F_H_ABS], fs[F_H_OLD], error_norm, fs[F_ERR_OLD]))
        ist[I_REJECTED] = 1
        ist[I_REJECTS] += 1
        return DONE, False, z, y_new, error_norm, safety
    return DONE, True, z, y_new, error_norm, safety


@njit(cache=True)
def _sign(x):
    """``numpy.sign`` of a float (``nan`` for ``nan``)."""
    return 1.0 if x > 0.0 else -1.0 if x < 0.0 else 0.0 if x == 0.0 else x


@njit(cache=True)
def _crossed(bound_idx, bound_val, y_new, g_old):
    """Whether a bound is crossed in the step (``radau``'s test); else ``g_old`` moves on."""
    if not bound_idx.size:
        return False
    g_new = np.empty(bound_idx.size)
    touched = changed = False
    for k in range(bound_idx.size):
        g_new[k] = y_new[bound_idx[k]] - bound_val[k]
        touched = touched or g_new[k] * g_old[k] <= 0.0
        changed = changed or _sign(g_new[k]) != _sign(g_old[k])
    if touched and changed:
        return True
    copy1(g_old, g_new)
    return False


@njit(cache=True, nogil=True)
def advance(law, pas, lin, frc, fac_r, fac_c, dense, consts, keys, used, outer, atol, t_eval, out, bound_idx,
            bound_val, y, f, block, q_prev, q_step, y_step, g_old, fs, ist, work):
    """Run the step loop from the state in the arrays until it must return; the status.

    Parameters
    ----------
    law, pas, lin, frc : tuple
        ``φ`` and the passengers' rates (each a compiled function and its two arrays,
        :mod:`hiirs.numerics.ode.compiled_passengers`), ``A`` (CSR) and the forcing.
    fac_r, fac_c, dense, consts : tuple
        The slots' real and complex factors (with the symbolic factorisation) and dense
        matrices, and the constants that make them
        (:class:`~hiirs.numerics.ode.compiled_slots.Slots`); ``keys``, ``used`` their
        step sizes (``nan``: empty) and last uses.
    outer, atol, t_eval, out, bound_idx, bound_val : numpy.ndarray
        ``S``, the tolerances, the output times and values, the bounds (states and
        passengers: ``n + n_p`` rows).
    y, f, block, q_prev, q_step, y_step, g_old, fs, ist : numpy.ndarray
        The run's state (updated).
    work : tuple
        The iteration's and the attempt's arrays
        (:func:`~hiirs.numerics.ode.compiled_newton.workspace`,
        :func:`~hiirs.numerics.ode.compiled_newton.attempt_arrays`) and three more of the
        state's size: ``|y|``, the error scale and the dense output's coefficients ``(n, 3)``.

    Returns
    -------
    int
    """
    # every array below is its caller's for the whole call: borrowed, its counts cost nothing
    law, pas, lin, frc, fac_r, fac_c, dense, consts = borrowed((law, pas, lin, frc, fac_r, fac_c, dense, consts))
    keys, used, outer, atol, t_eval, out, bound_idx, bound_val = borrowed(
        (keys, used, outer, atol, t_eval, out, bound_idx, bound_val))
    y, f, block, q_prev, q_step, y_step, g_old, fs, ist = borrowed((y, f, block, q_prev, q_step, y_step, g_old, fs, ist))
    wk, aw, abs_y, scale, q = borrowed(work)
    n = y.size
    t1, max_step, steps_here = fs[F_T1], fs[F_MAX_STEP], 0
    while fs[F_T] < t1:
        t = fs[F_T]
        min_step = 10.0 * _ulp(t)
        if ist[I_PAUSE_EVERY] and steps_here >= ist[I_PAUSE_EVERY]:
            return PAUSE
        fs[F_H_START] = fs[F_H_ABS]
        if fs[F_H_ABS] > max_step or fs[F_H_ABS] < min_step:
            fs[F_H_ABS] = max_step if fs[F_H_ABS] > max_step else min_step
            fs[F_H_OLD] = fs[F_ERR_OLD] = math.nan
        ist[I_REJECTED] = 0
        for r in range(n):
            abs_y[r] = abs(y[r])
            scale[r] = atol[r] + abs_y[r] * fs[F_RTOL]
        while True:
            if fs[F_H_ABS] < min_step:
                return FAIL_STEP
            h = _on_grid(fs[F_H_ABS])
            t_new = t + h
            if t_new >= t1:
                t_new, h = t1, t1 - t
            fs[F_H_ABS] = fs[F_H] = h
            fs[F_T_NEW] = t_new
            slot = slot_of(consts, keys, used, h, fac_r, fac_c, dense, outer, ist)
            if slot < 0:
                return FAIL_PIVOT
            status, accepted, z, y_new, error_norm, safety = _attempt(
                law, pas, lin, frc, fac_r, fac_c, dense, slot, outer, atol, y, f, block, q_prev, fs, ist, abs_y,
                scale, wk, aw)
            if status != DONE:
                return status
            if accepted:
                break
        h, t_new = fs[F_H], fs[F_T_NEW]
        ist[I_STEPS] += 1
        fac = min(MAX_FACTOR, safety * _predict(fs[F_H_ABS], fs[F_H_OLD], error_norm, fs[F_ERR_OLD]))
        fs[F_H_OLD], fs[F_ERR_OLD] = fs[F_H_START], error_norm
        for r in range(n):                        # the dense output's coefficients, P z
            for i in range(3):
                q[r, i] = _PT[i, 0] * z[0, r] + _PT[i, 1] * z[1, r] + _PT[i, 2] * z[2, r]
        if _crossed(bound_idx, bound_val, y_new, g_old):
            copy2(q_step, q)
            copy1(y_step, y_new)
            return EVENT
        _output(t_eval, out, ist, t, h, y, q, t_new)
        copy2(q_prev, q)
        fs[F_PREV_H] = h
        ist[I_HAVE_PREV] = 1
        fs[F_T] = t_new
        copy1(y, y_new)
        ist[I_HAVE_F] = ist[I_HAVE_FP] = 0
        fs[F_H_ABS] = fs[F_H_ABS] * fac
        steps_here += 1
    return DONE
