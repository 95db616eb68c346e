"""Compiled (numba) kernels of the nonlinear law groups: ``φ`` and ``∂φ/∂y_S`` on ``S``.

The numpy path evaluates a group's ``terms(p, x)`` (:class:`~hiirs.laws.valves.CheckValveBatch`,
the batched :class:`~hiirs.laws.storage.GasAccumulatorLaw`, :class:`~hiirs.laws.orifice.OrificeBatch`) and assembles ``φ`` and its
Jacobian on the nonlinear states ``S`` (``hiirs.simulation.split``). Here the same
arithmetic, term by term, runs in one compiled function, :func:`laws_on_s`, driven by
the two flat arrays of :func:`hiirs.laws.packing.pack`. The module imports without numba
(``AVAILABLE`` is then False).
"""

from __future__ import annotations

import math

import numpy as np

from hiirs.laws.kernels_orifice import orifice_point
from hiirs.laws.packing import HEADER, KIND_GAS, KIND_ORIFICE, KIND_VALVE, pack

try:                                            # the optional extra ``hiirs[fast]``
    from numba import cfunc, njit, types

    from hiirs.numerics.kernel_cache import guard
    guard()                                     # numba's cache of the kernels matches their sources
    AVAILABLE = True
except ImportError:                             # pragma: no cover - exercised without numba
    AVAILABLE = False

__all__ = ["AVAILABLE", "KIND_GAS", "KIND_ORIFICE", "KIND_VALVE", "SIGNATURE", "laws_on_s", "laws_on_s_pointer", "pack"]


def _valve(y: np.ndarray, ints: np.ndarray, floats: np.ndarray, g: int, parts: np.ndarray,
           values: np.ndarray) -> None:
    """One check-valve batch: flows ``[q, −q]`` and the block ``g [[1, −1], [−1, 1]]``
    (``CheckValve._opening``, ``_flow`` and ``_conductance`` term by term)."""
    k, pos, par, po, vo = ints[g + 1], ints[g + 2], ints[g + 3], ints[g + 4], ints[g + 5]
    for i in range(k):
        pc, reg, orifice = floats[par + i], floats[par + k + i], floats[par + 2 * k + i]
        res, flow_coef, gain = floats[par + 3 * k + i], floats[par + 4 * k + i], floats[par + 5 * k + i]
        reverse = floats[par + 6 * k + i]
        a, b = ints[pos + i], ints[pos + k + i]
        for c in range(y.shape[1]):
            dp = y[a, c] - y[b, c]
            x = dp - pc
            root = math.hypot(x, reg)
            twice_ramp = x + root
            d_ramp = 0.5 * (1.0 + x / root)
            if orifice == 0.0:
                q = twice_ramp * (0.5 / res)
                cond = d_ramp / res
            else:
                q = math.sqrt(twice_ramp) * flow_coef
                cond = gain * d_ramp / (2.0 * math.sqrt(0.5 * (x + root)))
            q = q + reverse * dp
            cond = cond + reverse
            parts[po + i, c] = q
            parts[po + k + i, c] = -q
            values[vo + i, c] = cond
            values[vo + k + i, c] = -cond
            values[vo + 2 * k + i, c] = -cond
            values[vo + 3 * k + i, c] = cond


def _orifice(y: np.ndarray, ints: np.ndarray, floats: np.ndarray, g: int, parts: np.ndarray,
             values: np.ndarray) -> None:
    """One orifice batch: flows ``[q, −q]`` and the block ``g [[1, −1], [−1, 1]]``
    (:func:`hiirs.laws.orifice.orifice_flow` term by term)."""
    k, pos, par, po, vo = ints[g + 1], ints[g + 2], ints[g + 3], ints[g + 4], ints[g + 5]
    for i in range(k):
        gated, pc, pf, width = floats[par + i], floats[par + k + i], floats[par + 2 * k + i], floats[par + 3 * k + i]
        gain, pt, leak = floats[par + 4 * k + i], floats[par + 5 * k + i], floats[par + 6 * k + i]
        a, b = ints[pos + i], ints[pos + k + i]
        for c in range(y.shape[1]):
            dp = y[a, c] - y[b, c]
            q, cond = orifice_point(dp, gated, pc, pf, width, gain, pt, leak)
            parts[po + i, c] = q
            parts[po + k + i, c] = -q
            values[vo + i, c] = cond
            values[vo + k + i, c] = -cond
            values[vo + 2 * k + i, c] = -cond
            values[vo + 3 * k + i, c] = cond


def _gas(y: np.ndarray, ints: np.ndarray, floats: np.ndarray, g: int, parts: np.ndarray,
         values: np.ndarray) -> None:
    """One gas-accumulator batch: ``q = V̇ = (p − p_g)/R_v`` and its four blocks
    (``GasAccumulatorLaw.terms`` term by term)."""
    k, pos, par, po, vo = ints[g + 1], ints[g + 2], ints[g + 3], ints[g + 4], ints[g + 5]
    for i in range(k):
        p_bar, v_gas, v_pre = floats[par + i], floats[par + k + i], floats[par + 2 * k + i]
        gamma, res = floats[par + 3 * k + i], floats[par + 4 * k + i]
        a, b = ints[pos + i], ints[pos + k + i]
        cond = 1.0 / res
        for c in range(y.shape[1]):
            gas = v_pre - y[b, c]
            pg = p_bar * (v_gas / gas) ** gamma
            q = (y[a, c] - pg) / res
            dq_dx = -cond * (gamma * pg / gas)
            parts[po + i, c] = q
            parts[po + k + i, c] = q
            values[vo + i, c] = cond
            values[vo + k + i, c] = dq_dx
            values[vo + 2 * k + i, c] = cond
            values[vo + 3 * k + i, c] = dq_dx


def _laws_on_s(y: np.ndarray, ints: np.ndarray, floats: np.ndarray, phi: np.ndarray, jac: np.ndarray) -> None:
    """``φ`` ``(|S|, m)`` and ``∂φ/∂y_S`` ``(m, |S|, |S|)`` at the ``m`` columns of ``y``
    ``(|S|, m)``, written into ``phi`` and ``jac``."""
    n_groups, s, n_parts, n_values = ints[0], ints[1], ints[2], ints[3]
    scatter, scale, cells = ints[4], ints[5], ints[6]
    m = y.shape[1]
    parts = np.zeros((n_parts, m))
    values = np.zeros((n_values, m))
    for j in range(n_groups):
        g = HEADER * (1 + j)
        if ints[g] == KIND_VALVE:
            _valve(y, ints, floats, g, parts, values)
        elif ints[g] == KIND_ORIFICE:
            _orifice(y, ints, floats, g, parts, values)
        else:
            _gas(y, ints, floats, g, parts, values)
    for i in range(s):                           # the scatter's nonzeros, in the order of the parts
        for c in range(m):
            phi[i, c] = 0.0
        for j in range(n_parts):
            coef = floats[scatter + i * n_parts + j]
            if coef != 0.0:
                for c in range(m):
                    phi[i, c] += coef * parts[j, c]
    for c in range(m):
        for r in range(s):
            for col in range(s):
                jac[c, r, col] = 0.0
    for v in range(n_values):
        cell = ints[cells + v]
        r, col = cell // s, cell % s
        for c in range(m):
            jac[c, r, col] += values[v, c] * floats[scale + v]


if AVAILABLE:
    #: the signature of the compiled ``φ``: ``(y_S, ints, floats, φ out, J out)``
    SIGNATURE = types.void(types.float64[:, ::1], types.int64[::1], types.float64[::1],
                           types.float64[:, ::1], types.float64[:, :, ::1])
    _valve = njit(cache=True)(_valve)
    _gas = njit(cache=True)(_gas)
    _orifice = njit(cache=True)(_orifice)
    #: :func:`_laws_on_s` compiled (callable from Python and from compiled code)
    laws_on_s = njit(SIGNATURE, cache=True)(_laws_on_s)
    #: the same as a C function pointer, for a compiled integrator
    laws_on_s_pointer = cfunc(SIGNATURE, cache=True)(_laws_on_s)
else:                                            # pragma: no cover
    SIGNATURE = None
    laws_on_s = _laws_on_s
    laws_on_s_pointer = None
