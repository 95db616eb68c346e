"""Compiled (numba) rates of the energy balance (:mod:`hiirs.simulation.energy`), the
passengers of the compiled integrator.

Every rate but the nonlinear laws' dissipation is a sum of products of linear forms of
``x = [z; u]`` (the states and the road input): the tyres' road work and damping, the
suspension dampers' ``ẏᵀ C_s ẏ`` and the linear laws' ``wᵀ M w``. :func:`energy_rates`
evaluates them from tables, in two levels as the numpy terms are formed:

* ``w = S x − o`` (differences: ``ξ_j − y_d``, a state less its ``x0`` or ``p_ref``);
* ``l = G w``; each rate is ``Σ l_a l_b`` over its pairs ``(a, b)``;

and the dissipation of the check-valve, orifice and gas-accumulator batches by their laws
(``Δp q(Δp)``, ``(p − p_g)² / R_v``), term by term as the numpy laws. :func:`pack`
builds the flat ``(ints, floats)``: ``ints`` a header of :data:`_HEADER` offsets and
counts, then the index arrays; ``floats`` the values.
"""

from __future__ import annotations

import math

import numpy as np

from hiirs.laws.kernels_orifice import orifice_point
from hiirs.laws.packing import gas_group, orifice_group, valve_group

__all__ = ["energy_rates", "energy_rates_pointer", "pack"]

_HEADER = 20
# the header: counts, then offsets of the index arrays in ints and of the values in floats
_N_W, _N_L, _N_PAIRS, _N_V, _N_G = range(5)
_S_PTR, _S_IDX, _G_PTR, _G_IDX, _PAIRS, _V_IDX, _GAS_IDX = range(5, 12)
_S_VAL, _OFFSET, _G_VAL, _V_PAR, _GAS_PAR = range(12, 17)
_N_O, _O_IDX, _O_PAR = range(17, 20)


def pack(linear: tuple, groups: list) -> tuple[np.ndarray, np.ndarray] | None:
    """The flat ``(ints, floats)`` of :func:`energy_rates`.

    Parameters
    ----------
    linear : tuple
        ``(S, o, G, pairs)``: ``S`` (CSR over ``x``) and ``o`` give ``w``, ``G`` (CSR over
        ``w``) gives ``l``; ``pairs`` ``(n_pairs, 3)`` the ``(rate, a, b)`` products.
    groups : list of tuple
        ``(law, p_rows, x_rows, rows)`` per nonlinear group (``EnergyTerms.forms.nonlinear``).

    Returns
    -------
    tuple of numpy.ndarray or None
        None when a group is neither check valves, orifices nor gas accumulators.
    """
    s, o, g, pairs = linear
    valves, gases, orifices = [], [], []
    for law, p_rows, x_rows, rows in groups:
        k = p_rows.shape[1]
        shape = (p_rows.shape[0], x_rows.shape[0])
        if shape == (2, 0) and (par := valve_group(law, k)) is not None:
            valves.append((np.stack([rows[0], p_rows[0], p_rows[1]], axis=1), par.T))
        elif shape == (2, 0) and (par := orifice_group(law, k)) is not None:
            orifices.append((np.stack([rows[0], p_rows[0], p_rows[1]], axis=1), par.T))
        elif shape == (1, 1) and (par := gas_group(law, k)) is not None:
            gases.append((np.stack([rows[0], p_rows[0], x_rows[0]], axis=1), par.T))
        else:
            return None
    cat = lambda items, i, w: np.concatenate([it[i] for it in items]) if items else np.zeros((0, w))  # noqa: E731
    v_idx, v_par, g_idx, g_par = cat(valves, 0, 3), cat(valves, 1, 7), cat(gases, 0, 3), cat(gases, 1, 5)
    o_idx, o_par = cat(orifices, 0, 3), cat(orifices, 1, 7)
    int_parts = [s.indptr, s.indices, g.indptr, g.indices, np.asarray(pairs).ravel(), v_idx.ravel(), g_idx.ravel(),
                 o_idx.ravel()]
    float_parts = [s.data, o, g.data, v_par.ravel(), g_par.ravel(), o_par.ravel()]
    header = np.zeros(_HEADER, dtype=np.int64)
    header[:5] = s.shape[0], g.shape[0], len(pairs), v_idx.shape[0], g_idx.shape[0]
    header[_N_O] = o_idx.shape[0]
    int_slots = (*range(_S_PTR, _GAS_IDX + 1), _O_IDX)
    float_slots = (*range(_S_VAL, _GAS_PAR + 1), _O_PAR)
    at = _HEADER
    for slot, part in zip(int_slots, int_parts, strict=True):
        header[slot] = at
        at += part.size
    ints = np.concatenate([header] + [np.asarray(p, dtype=np.int64) for p in int_parts])
    at = 0
    offsets = []
    for part in float_parts:
        offsets.append(at)
        at += part.size
    ints[list(float_slots)] = offsets
    floats = np.concatenate([np.asarray(p, dtype=np.float64) for p in float_parts])
    return ints, floats


def _forms(x, ints, floats, out):
    """The products of linear forms: ``out[rate] += l_a l_b``."""
    n_w, n_l, n_pairs = ints[_N_W], ints[_N_L], ints[_N_PAIRS]
    s_ptr, s_idx, g_ptr, g_idx, pr = ints[_S_PTR], ints[_S_IDX], ints[_G_PTR], ints[_G_IDX], ints[_PAIRS]
    s_val, o, g_val = ints[_S_VAL], ints[_OFFSET], ints[_G_VAL]
    m = x.shape[1]
    w = np.zeros((n_w, m))                       # each entry's sum in the order of its terms
    for i in range(n_w):
        for p in range(ints[s_ptr + i], ints[s_ptr + i + 1]):
            v, j = floats[s_val + p], ints[s_idx + p]
            for c in range(m):
                w[i, c] += v * x[j, c]
        for c in range(m):
            w[i, c] -= floats[o + i]
    lf = np.zeros((n_l, m))
    for i in range(n_l):
        for p in range(ints[g_ptr + i], ints[g_ptr + i + 1]):
            v, j = floats[g_val + p], ints[g_idx + p]
            for c in range(m):
                lf[i, c] += v * w[j, c]
    for k in range(n_pairs):
        r, a, b = ints[pr + 3 * k], ints[pr + 3 * k + 1], ints[pr + 3 * k + 2]
        for c in range(m):
            out[r, c] += lf[a, c] * lf[b, c]


def _laws(x, ints, floats, out):
    """The check valves' ``Δp q(Δp)`` (``CheckValve._opening`` and ``_flow``), the orifices'
    ``Δp q(Δp)`` (``orifice_flow``) and the accumulators' ``(p − p_g)² / R_v``
    (``GasAccumulatorLaw.dissipation``)."""
    vi, vp, gi, gp = ints[_V_IDX], ints[_V_PAR], ints[_GAS_IDX], ints[_GAS_PAR]
    for i in range(ints[_N_V]):
        r, a, b = ints[vi + 3 * i], ints[vi + 3 * i + 1], ints[vi + 3 * i + 2]
        pc, reg, orifice = floats[vp + 7 * i], floats[vp + 7 * i + 1], floats[vp + 7 * i + 2]
        res, flow_coef, reverse = floats[vp + 7 * i + 3], floats[vp + 7 * i + 4], floats[vp + 7 * i + 6]
        for c in range(x.shape[1]):
            dp = x[a, c] - x[b, c]
            y = dp - pc
            twice_ramp = y + math.hypot(y, reg)
            q = twice_ramp * (0.5 / res) if orifice == 0.0 else math.sqrt(twice_ramp) * flow_coef
            out[r, c] += dp * (q + reverse * dp)
    oi, op = ints[_O_IDX], ints[_O_PAR]
    for i in range(ints[_N_O]):
        r, a, b = ints[oi + 3 * i], ints[oi + 3 * i + 1], ints[oi + 3 * i + 2]
        o = op + 7 * i
        for c in range(x.shape[1]):
            dp = x[a, c] - x[b, c]
            q, _ = orifice_point(dp, floats[o], floats[o + 1], floats[o + 2], floats[o + 3], floats[o + 4],
                                 floats[o + 5], floats[o + 6])
            out[r, c] += dp * q
    for i in range(ints[_N_G]):
        r, a, b = ints[gi + 3 * i], ints[gi + 3 * i + 1], ints[gi + 3 * i + 2]
        p_bar, v_gas, v_pre = floats[gp + 5 * i], floats[gp + 5 * i + 1], floats[gp + 5 * i + 2]
        gamma, res = floats[gp + 5 * i + 3], floats[gp + 5 * i + 4]
        for c in range(x.shape[1]):
            drop = x[a, c] - p_bar * (v_gas / (v_pre - x[b, c])) ** gamma
            out[r, c] += drop ** 2 / res


def _energy_rates(x, ints, floats, out):
    """Every rate at the columns of ``x`` ``(n_z + 2r, m)``, into ``out`` ``(n_rates, m)``."""
    for r in range(out.shape[0]):
        for c in range(out.shape[1]):
            out[r, c] = 0.0
    _forms(x, ints, floats, out)
    _laws(x, ints, floats, out)


try:                                            # the optional extra ``hiirs[fast]``
    from numba import cfunc, njit

    from hiirs.numerics.kernel_cache import guard
    guard()                                     # numba's cache of the kernels matches their sources

    from hiirs.numerics.ode.compiled_passengers import SIGNATURE
    _forms = njit(cache=True)(_forms)
    _laws = njit(cache=True)(_laws)
    #: :func:`_energy_rates` compiled (callable from Python and from compiled code)
    energy_rates = njit(SIGNATURE, cache=True)(_energy_rates)
    #: the same as a C function pointer, for the compiled integrator's passengers
    energy_rates_pointer = cfunc(SIGNATURE, cache=True)(_energy_rates)
except ImportError:                             # pragma: no cover - exercised without numba
    energy_rates, energy_rates_pointer = _energy_rates, None
