"""The numbers an FMU of the physical model carries: the assembled system, its nonlinear laws
packed for the C kernel, the outputs' maps and the start state.

The FMU's right-hand side is the assembly's (:meth:`hiirs.system.assemble.Assembly.derivative`)
in its semilinear form (:mod:`hiirs.simulation.split`): ``ż = A z + B u + c`` plus, on the
states ``S`` the nonlinear laws read and write, ``φ(z_S)`` evaluated from the packed
``(ints, floats)`` of :func:`hiirs.laws.packing.pack` by the C port of
:func:`hiirs.laws.kernels.laws_on_s` (``fmu_model.c``). Every output is a row of
``y = C z + D u + e`` (``e``: the constant of an acceleration row), and a motor's electrical
power is ``k ω²`` of its speed output.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
from scipy import sparse

from hiirs.errors import ConfigError
from hiirs.export.model import Channel
from hiirs.export.statespace import _output_rows, _state_channels
from hiirs.laws.packing import pack
from hiirs.laws.motor import MotorLaw
from hiirs.simulation.simulate import _bounds
from hiirs.simulation.split import _LawsOnS
from hiirs.system.physical import PhysicalModel

__all__ = ["FmuTables", "fmu_tables", "output_names"]


@dataclass(frozen=True, eq=False)
class FmuTables:
    """What the generated C data holds (arrays in SI units).

    Parameters
    ----------
    states, inputs, outputs : tuple of Channel
        Names, units and descriptions.
    start : numpy.ndarray
        ``(n_z,)`` the start state (the static operating point).
    nominal : numpy.ndarray
        ``(n_z,)`` each state's typical magnitude.
    a, b : scipy.sparse.csr_matrix
        ``(n_z, n_z)``, ``(n_z, 2 r)``.
    c : numpy.ndarray
        ``(n_z,)``.
    s_index : numpy.ndarray
        The states ``S`` of the nonlinear laws.
    law_ints, law_floats : numpy.ndarray
        The packed law groups (empty without a nonlinear law).
    out_c, out_d : scipy.sparse.csr_matrix
        ``(n_lin, n_z)``, ``(n_lin, 2 r)`` the linear outputs' rows.
    out_e : numpy.ndarray
        ``(n_lin,)``.
    power_of, power_gain : numpy.ndarray
        Per motor power output: the index of its speed output and ``k`` of ``P = k ω²``.
    limit_index, limit_low, limit_high : numpy.ndarray
        States with bounds (an accumulator's gas volume) and the open interval.
    limit_names : tuple of str
        The bounded states' names.
    linear : bool
        Whether the laws are the linearised ones.
    """

    states: tuple[Channel, ...]
    inputs: tuple[Channel, ...]
    outputs: tuple[Channel, ...]
    start: np.ndarray
    nominal: np.ndarray
    a: sparse.csr_matrix
    b: sparse.csr_matrix
    c: np.ndarray
    s_index: np.ndarray
    law_ints: np.ndarray
    law_floats: np.ndarray
    out_c: sparse.csr_matrix
    out_d: sparse.csr_matrix
    out_e: np.ndarray
    power_of: np.ndarray
    power_gain: np.ndarray
    limit_index: np.ndarray
    limit_low: np.ndarray
    limit_high: np.ndarray
    limit_names: tuple[str, ...]
    linear: bool

    @property
    def n_linear_outputs(self) -> int:
        """Outputs that are rows of ``C z + D u + e`` (the powers follow them)."""
        return self.out_c.shape[0]


def _inputs(mech) -> tuple[Channel, ...]:
    """``u = [ξ, ξ̇]``: every wheel's road elevation, then every rate."""
    return tuple([Channel(f"road[{w}]", "m", "road elevation under the wheel (up positive)")
                  for w in mech.road_names]
                 + [Channel(f"road_rate[{w}]", "m/s", "rate of the road elevation under the wheel")
                    for w in mech.road_names])


def _all_outputs(asm, linear: bool) -> tuple[list[Channel], np.ndarray, np.ndarray, np.ndarray, list]:
    """Every output: the linear rows (with their constants) and the motors' power terms."""
    a = asm.a.toarray()
    chans, c_rows, d_rows = _output_rows(asm, a, asm.b)
    mech, n = asm.system.mechanics, asm.n_dof
    e = np.zeros(len(chans))
    for i, ch in enumerate(chans):
        role = ch.name[:-4]
        if ch.name.endswith("_acc") and mech.has_role(role):   # a row of ż: it carries its constant
            e[i] = asm.c[n + mech.role_index(role)]
        if ch.name.startswith("pressure[") and not linear:
            chans[i] = Channel(ch.name, "Pa", "node pressure (absolute)")
    powers = []
    for sl in asm.slots:
        if isinstance(sl.law, MotorLaw):
            gain = 0.0 if not np.isfinite(sl.law.load_resistance) else \
                sl.law.load_resistance * sl.law.current_per_speed ** 2
            powers.append((sl.name, chans.index(next(ch for ch in chans if ch.name == f"motor_speed[{sl.name}]")),
                           float(gain)))
    return chans, c_rows, d_rows, e, powers


def output_names(model: PhysicalModel) -> tuple[str, ...]:
    """Every output name the FMU of ``model`` can have, in their order.

    Parameters
    ----------
    model : PhysicalModel

    Returns
    -------
    tuple of str
    """
    chans, _, _, _, powers = _all_outputs(model.assembly(), model.linear)
    return tuple([ch.name for ch in chans] + [f"electrical_power[{p[0]}]" for p in powers]
                 + (["harvested_power"] if powers else []))


def select_outputs(names: tuple[str, ...], wanted: list[str] | None, key: str = "--outputs") -> list[str]:
    """The outputs ``wanted`` (names, or a group such as ``travel`` for every ``travel[...]``).

    Parameters
    ----------
    names : tuple of str
        Every output, in order.
    wanted : list of str or None
        None: every output.
    key : str
        The option, for the message.

    Returns
    -------
    list of str
        The chosen ones in the order of ``names``.

    Raises
    ------
    ConfigError
        For a name that is no output nor group.
    """
    if wanted is None:
        return list(names)
    chosen = set()
    groups = sorted({n.split("[")[0] for n in names if "[" in n})
    for w in wanted:
        hit = [n for n in names if n == w or n.startswith(w + "[")]
        if not hit:
            raise ConfigError(key, w, "output names or groups among " + ", ".join(
                groups + [n for n in names if "[" not in n]))
        chosen.update(hit)
    return [n for n in names if n in chosen]


def _laws(asm) -> tuple[np.ndarray, np.ndarray]:
    """The packed nonlinear law groups, or ConfigError for a law without a C kernel."""
    if not asm.nonlinear:
        return np.zeros(8, np.int64), np.zeros(0)
    laws = _LawsOnS(asm)
    # every kind of the compiled kernels (valves, gases, orifices): the C port has them all
    packed = pack(laws.groups, laws.scatter, asm._block_map[1], np.asarray(asm._value_scale), laws.s)
    if packed is None:
        kinds = sorted({type(sl.law).__name__ for sl in asm.nonlinear})
        raise ConfigError("--config", ", ".join(kinds), "nonlinear laws the FMU's C kernel has (check valves, gas "
                          "accumulators, orifices and relief valves), or --linear")
    return packed


def fmu_tables(model: PhysicalModel, outputs: list[str] | None = None) -> FmuTables:
    """The tables of the FMU of ``model``.

    Parameters
    ----------
    model : PhysicalModel
        One design with a network, linear or nonlinear laws.
    outputs : list of str, optional
        Output names or groups (:func:`select_outputs`); default every output.

    Returns
    -------
    FmuTables

    Raises
    ------
    ConfigError
        For an unknown output, a law without a C kernel or state names that collide.
    """
    asm = model.assembly()
    chans, c_rows, d_rows, e, powers = _all_outputs(asm, model.linear)
    names = output_names(model)
    chosen = select_outputs(names, outputs)
    lin = [i for i, ch in enumerate(chans) if ch.name in chosen]
    pw = [p for p in powers if f"electrical_power[{p[0]}]" in chosen or "harvested_power" in chosen]
    for p in pw:                                   # a chosen power needs its speed row
        if p[1] not in lin:
            lin.append(p[1])
    lin.sort()
    out = [chans[i] for i in lin] + [Channel(f"electrical_power[{p[0]}]", "W", "electrical power to the load")
                                     for p in pw]
    if pw and "harvested_power" in chosen:
        out.append(Channel("harvested_power", "W", "electrical power to every load"))
    states = tuple(Channel("state." + s.name, s.unit, s.description) for s in _state_channels(asm))
    if len({s.name for s in states}) != len(states):
        raise ConfigError("--config", model.name, "element names that give distinct state names")
    bounds, _ = _bounds(asm)
    lim = {}
    for bd in bounds:
        lo, hi = lim.get(bd.index, (-np.inf, np.inf))
        lim[bd.index] = (max(lo, bd.value), hi) if bd.value <= asm.z0[bd.index] else (lo, min(hi, bd.value))
    start = model.initial_state if model.initial_state is not None else asm.z0
    law_ints, law_floats = _laws(asm)
    idx = np.array(sorted(lim), dtype=np.int64)
    return FmuTables(states, _inputs(asm.system.mechanics), tuple(out), np.array(start, dtype=np.float64),
                     np.asarray(asm.scale, dtype=np.float64), sparse.csr_matrix(asm.a), sparse.csr_matrix(asm.b),
                     np.asarray(asm.c, dtype=np.float64), np.asarray(asm.nonlinear_indices, dtype=np.int64),
                     law_ints, law_floats, sparse.csr_matrix(c_rows[lin]), sparse.csr_matrix(d_rows[lin]), e[lin],
                     np.array([lin.index(p[1]) for p in pw], dtype=np.int64), np.array([p[2] for p in pw]),
                     idx, np.array([lim[i][0] for i in idx]), np.array([lim[i][1] for i in idx]),
                     tuple(states[i].name for i in idx), model.linear)
