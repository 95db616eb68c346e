"""Compiled (numba) kernels of the nonlinear law groups: ``φ`` and ``∂φ/∂y_S`` on ``S``.

The numpy path evaluates a group's ``terms(p, x)`` (:class:`~hiirs.laws.valves.CheckValveBatch`,
the batched :class:`~hiirs.laws.storage.GasAccumulatorLaw`) and assembles ``φ`` and its
Jacobian on the nonlinear states ``S`` (``hiirs.simulation.split``). Here the same
arithmetic, term by term, runs in one compiled function, :func:`laws_on_s`, driven by
two flat arrays that :func:`pack` builds from the groups:

* ``ints``: a header ``[n_groups, |S|, n_parts, n_values, scatter, scale, cells, 0]``
  (the last three: offsets into ``floats`` / ``ints``), then per group ``[kind, k,
  positions, parameters, parts offset, values offset, n_terminals, n_states]``, then the
  groups' positions in ``S`` (terminals then states, each ``k`` long) and the Jacobian
  cell of every value;
* ``floats``: the scatter matrix (``|S| × n_parts``, row-major), the values' row scales
  (``−1/C`` on a pressure row), and each group's parameters, ``k`` per field.

A group of another law (no kernel) makes :func:`pack` return None: the caller keeps the
numpy path. The module imports without numba (``AVAILABLE`` is then False).
"""

from __future__ import annotations

import math

import numpy as np

try:                                            # the optional extra ``hiirs[fast]``
    from numba import cfunc, njit, types
    AVAILABLE = True
except ImportError:                             # pragma: no cover - exercised without numba
    AVAILABLE = False

__all__ = ["AVAILABLE", "KIND_GAS", "KIND_VALVE", "SIGNATURE", "laws_on_s", "laws_on_s_pointer", "pack"]

#: group kinds
KIND_VALVE, KIND_GAS = 0, 1
#: parameters per law of each kind
_GAS_FIELDS = ("pressure", "gas_volume", "precharge_volume", "polytropic_index", "valve_resistance")
_HEADER = 8


def _valve_group(law: object, k: int) -> np.ndarray | None:
    """A batch of ``k`` check valves' parameters, ``(7, k)``, or None for another law."""
    column = getattr(law, "_column", None)
    if column is None or type(law).__name__ != "CheckValveBatch":
        return None
    field = lambda v: np.broadcast_to(np.asarray(v, dtype=np.float64).ravel(), (k,))  # noqa: E731
    orifice = column.law != "linear"
    # the constants exactly as CheckValve._flow and _conductance form them
    flow_coef = column.discharge_coefficient * column.orifice_area / np.sqrt(column.fluid.density)
    gain = column.discharge_coefficient * column.orifice_area * np.sqrt(2.0 / column.fluid.density)
    return np.stack([field(column.cracking_pressure), field(column.regularisation),
                     field(1.0 if orifice else 0.0), field(column.resistance), field(flow_coef),
                     field(gain), field(column.reverse_conductance)])


def _gas_group(law: object, k: int) -> np.ndarray | None:
    """A batch of ``k`` gas accumulators' parameters, ``(5, k)``, or None for another law."""
    if type(law).__name__ != "GasAccumulatorLaw":
        return None
    values = [np.asarray(getattr(law, f), dtype=np.float64).ravel() for f in _GAS_FIELDS]
    return np.stack([np.broadcast_to(v, (k,)) for v in values])


def pack(groups: list, scatter: np.ndarray, cells: np.ndarray, value_scale: np.ndarray,
         s: int) -> tuple[np.ndarray, np.ndarray] | None:
    """The flat ``(ints, floats)`` of :func:`laws_on_s` for the law groups on ``S``.

    Parameters
    ----------
    groups : list of tuple
        ``(law, p_pos, x_pos, blocks)`` per group: its batch law, the positions in ``S``
        of its terminal pressures ``(n_t, k)`` and states ``(n_s, k)``, and which of its
        four Jacobian blocks carry values (``hiirs.simulation.split._LawsOnS``).
    scatter : numpy.ndarray
        ``(|S|, n_parts)`` the groups' flows and state derivatives to ``φ``.
    cells : numpy.ndarray
        ``(n_values,)`` the cell ``i |S| + j`` of ``∂φ/∂y_S`` of every Jacobian value.
    value_scale : numpy.ndarray
        ``(n_values,)`` the values' row scales.
    s : int
        ``|S|``.

    Returns
    -------
    tuple of numpy.ndarray or None
        None when a group has no compiled kernel.
    """
    heads, positions, params = [], [], []
    n_ints = _HEADER * (1 + len(groups))
    n_floats = scatter.size + value_scale.size
    parts = values = 0
    for law, p_pos, x_pos, blocks in groups:
        n_t, n_s, k = p_pos.shape[0], x_pos.shape[0], p_pos.shape[1]
        par = _valve_group(law, k) if (n_t, n_s) == (2, 0) else _gas_group(law, k) if (n_t, n_s) == (1, 1) else None
        kind = KIND_VALVE if n_s == 0 else KIND_GAS
        expected = (0,) if kind == KIND_VALVE else (0, 1, 2, 3)
        if par is None or par.shape[1] != k or tuple(blocks) != expected:
            return None
        pos = np.concatenate([p_pos, x_pos]).astype(np.int64).ravel()
        heads.append([kind, k, n_ints, n_floats, parts, values, n_t, n_s])
        positions.append(pos)
        params.append(par.ravel())
        n_ints += pos.size
        n_floats += par.size
        parts += (n_t + n_s) * k
        values += 4 * k
    if parts != scatter.shape[1] or values != cells.size:
        return None
    header = [len(groups), s, parts, values, 0, scatter.size, n_ints, 0]
    ints = np.concatenate([np.array(header + sum(heads, []), dtype=np.int64)] + positions
                          + [np.asarray(cells, dtype=np.int64)])
    floats = np.concatenate([np.ascontiguousarray(scatter, dtype=np.float64).ravel(),
                             np.asarray(value_scale, dtype=np.float64)] + params)
    return ints, floats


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
        g = _HEADER * (1 + j)
        if ints[g] == KIND_VALVE:
            _valve(y, ints, floats, g, parts, values)
        else:
            _gas(y, ints, floats, g, parts, values)
    for i in range(s):
        for c in range(m):
            acc = 0.0
            for j in range(n_parts):
                acc += floats[scatter + i * n_parts + j] * parts[j, c]
            phi[i, c] = acc
    jac[:] = 0.0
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
    #: :func:`_laws_on_s` compiled (callable from Python and from compiled code)
    laws_on_s = njit(SIGNATURE, cache=True)(_laws_on_s)
    #: the same as a C function pointer, for a compiled integrator
    laws_on_s_pointer = cfunc(SIGNATURE, cache=True)(_laws_on_s)
else:                                            # pragma: no cover
    SIGNATURE = None
    laws_on_s = _laws_on_s
    laws_on_s_pointer = None
