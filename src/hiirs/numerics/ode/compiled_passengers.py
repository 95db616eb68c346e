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

guard()                                          # numba's cache of the kernels matches their sources

__all__ = ["SIGNATURE", "no_passengers", "passenger_rates", "passenger_stages", "road_input"]

#: the signature of the passengers' rates: ``(x, ints, floats, out)``
SIGNATURE = types.void(types.float64[:, ::1], types.int64[::1], types.float64[::1], types.float64[:, ::1])
_A = np.array(A_RADAU)
_C = np.array(C)


@cfunc(SIGNATURE, cache=True)
def no_passengers(x, ints, floats, out):
    """No passenger: writes nothing (``out`` has no rows)."""
    return


@njit(cache=True)
def road_input(frc, t):
    """``u = [ξ, ξ̇]`` ``(2r, m)`` at the times ``t`` (``RoadInput.__call__``: Horner's rule at
    one time, the powers at several)."""
    coef, period, dt = frc[2], frc[3][0], frc[3][1]
    r2 = coef.shape[2]
    u = np.empty((r2, t.size))
    for j in range(t.size):
        tt = t[j] % period
        k = min(int(tt / dt), coef.shape[0] - 1)
        x = tt - k * dt
        for i in range(r2):
            if t.size == 1:
                u[i, j] = ((coef[k, 0, i] * x + coef[k, 1, i]) * x + coef[k, 2, i]) * x + coef[k, 3, i]
            else:
                u[i, j] = (math.pow(x, 3.0) * coef[k, 0, i] + math.pow(x, 2.0) * coef[k, 1, i]
                           + x * coef[k, 2, i] + coef[k, 3, i])
    return u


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
