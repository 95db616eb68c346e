"""The nonlinear law groups packed for their compiled twins (:mod:`hiirs.laws.kernels`, the
C port of the FMU export): two flat arrays that :func:`pack` builds from the groups.

* ``ints``: a header ``[n_groups, |S|, n_parts, n_values, scatter, scale, cells, 0]``
  (the last three: offsets into ``floats`` / ``ints``), then per group ``[kind, k,
  positions, parameters, parts offset, values offset, n_terminals, n_states]``, then the
  groups' positions in ``S`` (terminals then states, each ``k`` long) and the Jacobian
  cell of every value;
* ``floats``: the scatter matrix (``|S| × n_parts``, row-major), the values' row scales
  (``−1/C`` on a pressure row), and each group's parameters, ``k`` per field.

A group of another law (no compiled twin) makes :func:`pack` return None: the caller
keeps the numpy path (the simulation) or refuses (the FMU's C port, which has every kind).
Plain numpy: packing needs no numba.
"""

from __future__ import annotations

import numpy as np

from hiirs.laws.orifice import OrificeBatch
from hiirs.laws.storage import GasAccumulatorLaw
from hiirs.laws.valves import CheckValveBatch

__all__ = ["HEADER", "KIND_GAS", "KIND_ORIFICE", "KIND_VALVE", "gas_group", "orifice_group", "pack", "valve_group"]

#: group kinds
KIND_VALVE, KIND_GAS, KIND_ORIFICE = 0, 1, 2
#: parameters per law of each kind
_GAS_FIELDS = ("pressure", "gas_volume", "precharge_volume", "polytropic_index", "valve_resistance")
HEADER = 8


def valve_group(law: object, k: int) -> np.ndarray | None:
    """A batch of ``k`` check valves' parameters.

    Parameters
    ----------
    law : object
        A group's batch law.
    k : int
        Its number of laws.

    Returns
    -------
    numpy.ndarray or None
        ``(7, k)``, or None for a law that is not a :class:`~hiirs.laws.valves.CheckValveBatch`.
    """
    if not isinstance(law, CheckValveBatch):
        return None
    column = law._column
    field = lambda v: np.broadcast_to(np.asarray(v, dtype=np.float64).ravel(), (k,))  # noqa: E731
    orifice = column.law != "linear"
    # the constants exactly as CheckValve._flow and _conductance form them
    flow_coef = column.discharge_coefficient * column.orifice_area / np.sqrt(column.fluid.density)
    gain = column.discharge_coefficient * column.orifice_area * np.sqrt(2.0 / column.fluid.density)
    return np.stack([field(column.cracking_pressure), field(column.regularisation),
                     field(1.0 if orifice else 0.0), field(column.resistance), field(flow_coef),
                     field(gain), field(column.reverse_conductance)])


def orifice_group(law: object, k: int) -> np.ndarray | None:
    """A batch of ``k`` orifice laws' parameters.

    Parameters
    ----------
    law : object
        A group's batch law.
    k : int
        Its number of laws.

    Returns
    -------
    numpy.ndarray or None
        ``(7, k)`` (:data:`hiirs.laws.orifice.ORIFICE_PARAMETERS`), or None for a law that
        is not a :class:`~hiirs.laws.orifice.OrificeBatch`.
    """
    if not isinstance(law, OrificeBatch):
        return None
    return np.ascontiguousarray(law.parameters, dtype=np.float64)


def _two_terminal(law: object, k: int) -> tuple:
    """``(kind, parameters)`` of a stateless two-terminal group (parameters None: no kernel)."""
    par = valve_group(law, k)
    if par is not None:
        return KIND_VALVE, par
    return KIND_ORIFICE, orifice_group(law, k)


def gas_group(law: object, k: int) -> np.ndarray | None:
    """A batch of ``k`` gas accumulators' parameters.

    Parameters
    ----------
    law : object
        A group's batch law.
    k : int
        Its number of laws.

    Returns
    -------
    numpy.ndarray or None
        ``(5, k)``, or None for a law that is not a :class:`~hiirs.laws.storage.GasAccumulatorLaw`.
    """
    if not isinstance(law, GasAccumulatorLaw):
        return None
    values = [np.asarray(getattr(law, f), dtype=np.float64).ravel() for f in _GAS_FIELDS]
    return np.stack([np.broadcast_to(v, (k,)) for v in values])


def pack(groups: list, scatter: np.ndarray, cells: np.ndarray, value_scale: np.ndarray,
         s: int) -> tuple[np.ndarray, np.ndarray] | None:
    """The flat ``(ints, floats)`` of :func:`hiirs.laws.kernels.laws_on_s` for the law groups on ``S``.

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
    n_ints = HEADER * (1 + len(groups))
    n_floats = scatter.size + value_scale.size
    parts = values = 0
    for law, p_pos, x_pos, blocks in groups:
        n_t, n_s, k = p_pos.shape[0], x_pos.shape[0], p_pos.shape[1]
        kind, par = (_two_terminal(law, k) if (n_t, n_s) == (2, 0)
                     else (KIND_GAS, gas_group(law, k)) if (n_t, n_s) == (1, 1) else (KIND_GAS, None))
        expected = (0, 1, 2, 3) if kind == KIND_GAS else (0,)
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
