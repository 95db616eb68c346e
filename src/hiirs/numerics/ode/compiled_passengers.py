"""Passengers of the compiled loop (:mod:`hiirs.numerics.ode.compiled_loop`): states that
feed nothing back (the energy run's quadratures), as the numpy path treats them.

Their rates are a compiled function of :data:`SIGNATURE`, ``rates(x, ints, floats, out)``
with ``x = [y; u]`` ``(n + 2r, m)`` (the states and the road input ``u = [ξ, ξ̇]`` at
``m`` times) writing ``out`` ``(n_p, m)``; :data:`no_passengers` is the one of a run
without. They are integrated by the collocation from the converged stages
(``Z_p = h A F_p``), their rows of the error filter are ``h/μ₀``
(:class:`~hiirs.numerics.ode.radau.RadauIIA`).
"""

from __future__ import annotations

import math

import numpy as np
from numba import cfunc, njit, types

from hiirs.numerics.kernel_cache import guard
from hiirs.numerics.ode.radau_tableau import A_RADAU, C, MU_REAL
from hiirs.numerics.ode.road_kinds import BUMP, PERIODIC, SINE

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["SIGNATURE", "no_passengers", "passenger_rates", "passenger_stages", "road_input", "road_input_into"]

#: the signature of the passengers' rates: ``(x, ints, floats, out)``
SIGNATURE = types.void(types.float64[:, ::1], types.int64[::1], types.float64[::1], types.float64[:, ::1])
_A = np.array(A_RADAU)
_C = np.array(C)


@cfunc(SIGNATURE, cache=True)
def no_passengers(x, ints, floats, out):
    """No passenger: writes nothing (``out`` has no rows)."""
    return


@njit(cache=True)
def _cubic(coef, k, x, i, horner):
    if horner:
        return ((coef[k, 0, i] * x + coef[k, 1, i]) * x + coef[k, 2, i]) * x + coef[k, 3, i]
    return math.pow(x, 3.0) * coef[k, 0, i] + math.pow(x, 2.0) * coef[k, 1, i] + x * coef[k, 2, i] + coef[k, 3, i]


@njit(cache=True)
def _analytic(kind, par, r, t, u, j):
    """``u[:, j]`` of a sine (``par = [kind, ω, A, φ...]``) or a bump (``[kind, h, L, speed,
    start, 2π/L, τ...]``), the formulas of ``SineInput`` and ``BumpInput`` in their order."""
    for i in range(r):
        if kind == SINE:
            arg = par[1] * t + par[3 + i]
            u[i, j] = par[2] * math.sin(arg)
            u[r + i, j] = par[2] * par[1] * math.cos(arg)
        else:
            length, speed = par[2], par[3]
            s = speed * (t - par[4] - par[6 + i])
            k = par[5]
            on = s >= 0.0 and s <= length
            u[i, j] = 0.5 * par[1] * (1.0 - math.cos(k * s)) if on else 0.0
            u[r + i, j] = 0.5 * par[1] * k * speed * math.sin(k * s) if on else 0.0


@njit(cache=True)
def road_input_into(frc, t, u):
    """``u = [ξ, ξ̇]`` ``(2r, m)`` at the times ``t`` (the kinds of
    :mod:`hiirs.numerics.ode.road_kinds`): a periodic table as
    ``RoadInput.__call__`` (Horner's rule at one time, the powers at several), a sine or a
    bump by their formulas, a table on breakpoints by Horner's rule at the time clamped to
    its span (``ξ̇ = 0`` outside), in the first ``t.size`` columns of ``u`` ``(2r, ≥ m)``."""
    coef, par = frc[2], frc[3]
    kind, r2 = int(par[0]), coef.shape[2]
    for j in range(t.size):
        if kind == SINE or kind == BUMP:
            _analytic(kind, par, r2 // 2, t[j], u, j)
            continue
        if kind == PERIODIC:
            period, dt = par[1], par[2]
            tt = t[j] % period
            k = min(int(tt / dt), coef.shape[0] - 1)
            x = tt - k * dt
            for i in range(r2):
                u[i, j] = _cubic(coef, k, x, i, t.size == 1)
            continue
        nb = par.size - 1                         # breakpoints par[1:]
        tt = min(max(t[j], par[1]), par[nb])
        k = min(max(np.searchsorted(par[1:], tt, side="right") - 1, 0), nb - 2)
        x = tt - par[1 + k]
        inside = t[j] >= par[1] and t[j] <= par[nb]
        for i in range(r2):
            u[i, j] = _cubic(coef, k, x, i, True) if inside or i < r2 // 2 else 0.0
    return u


@njit(cache=True)
def road_input(frc, t):
    """:func:`road_input_into` in a new array ``(2r, m)``."""
    return road_input_into(frc, t, np.empty((frc[2].shape[2], t.size)))


@njit(cache=True)
def passenger_rates(pas, frc, n_p, t, ys):
    """The passengers' rates ``(n_p, m)`` at times ``t`` ``(m,)`` and states ``ys`` ``(n, m)``."""
    fn, ints, floats = pas
    n, m = ys.shape
    u = road_input(frc, t)
    x = np.empty((n + u.shape[0], m))
    for c in range(m):
        for r in range(n):
            x[r, c] = ys[r, c]
        for r in range(u.shape[0]):
            x[n + r, c] = u[r, c]
    out = np.zeros((n_p, m))
    fn(x, ints, floats, out)
    return out


@njit(cache=True)
def passenger_stages(pas, frc, n_p, t, h, y, z, f, with_start):
    """``Z_p = h A F_p`` ``(3, n_p)`` from the converged stages ``y + z[i]`` (``z`` on the
    ``n`` states), with their rates at the step's start written into ``f`` too."""
    n = z.shape[1]
    off = 1 if with_start else 0
    tt = np.empty(3 + off)
    ys = np.empty((n, 3 + off))
    if off:
        tt[0] = t
        for r in range(n):
            ys[r, 0] = y[r]
    for i in range(3):
        tt[off + i] = t + h * _C[i]
        for r in range(n):
            ys[r, off + i] = y[r] + z[i, r]
    rates = passenger_rates(pas, frc, n_p, tt, ys)
    if off:
        for r in range(n_p):
            f[n + r] = rates[r, 0]
    zp = np.zeros((3, n_p))
    for i in range(3):
        for r in range(n_p):
            zp[i, r] = h * (_A[i, 0] * rates[r, off] + _A[i, 1] * rates[r, off + 1] + _A[i, 2] * rates[r, off + 2])
    return zp


@njit(cache=True)
def passenger_error(f, ze, n, h):
    """The passengers' rows of the filtered error, ``h/μ₀ (f + ze)``."""
    out = np.empty(f.size - n)
    for r in range(out.size):
        out[r] = (f[n + r] + ze[n + r]) * (h / MU_REAL)
    return out
