"""The mean (DC) problem of a circuit with one-way valves and gas accumulators.

Averaged over a stationary run, every node's oil balance has no storage term, so the
mean flows obey Kirchhoff's law; the one exception is the total oil volume, which is
conserved and fixes the pressure level. With node pressures ``P`` (absolute, Pa):

* a **linear series element** (line, motor, resistance, piston leakage) carries its DC
  flows ``[Q_in, −Q_out] = Re Y(jω₀) [P_in, P_out]``, ``Y`` its admittance parameters
  (:func:`hiirs.network.plan.admittance_parameters`) at ``ω₀ = 10⁻³ rad/s``;
* a **check valve** carries ``E[q(Δp)]`` under ``Δp ~ N(P_in − P_out, σ²)``
  (:func:`hiirs.statlin.equivalent.valve_equivalent`), ``σ`` from the fluctuation problem;
* the two valves of a **rectifier leg** (a node with one valve out of it to a high side
  and one alike into it from a low side) each carry ``E[q⁺] = σ_q/√(2π)`` of the
  Gaussian flow ``q`` from the node's chamber (:func:`~hiirs.statlin.equivalent.leg_equivalent`),
  whatever the pressures; the node then sits half the time at each side, so its mean
  pressure is ``(P_hi + P_lo)/2`` (the leg's equation in place of its node balance, which
  the two equal flows satisfy already); the oil trapped between the valves takes
  ``C J ν⁺`` of each valve's mean flow; with a stick fraction ``P`` each valve passes
  ``√(1 − P) σ_q/√(2π)`` (the ``"stick-slip"`` leg law of :mod:`hiirs.statlin.fixedpoint`);
* an **accumulator** carries no mean flow, so its mean gas pressure is its node's mean
  pressure; it holds the mean oil volume ``V_p − E[G]`` (:func:`gas_equivalent`);
* a **linear shunt** (a compliance) carries no mean flow.

The volume equation: the oil stored in the node compliances (the line ends,
``Im ΣY/ω₀``, half to each end; the chambers' ``A · stroke/2 / β``), the chambers'
displaced volume (the mean pressures shift the car's static position,
``ȳ = −K⁻¹ Wᵀ (P̄ − p̄₀)``, which sends ``W ȳ`` out of the chambers) and the
accumulators' oil add up to what the charged circuit held at the charge pressure
``p̄₀`` (the operating point of :mod:`hiirs.system.operating`).

This is not the static operating point of :mod:`hiirs.system.operating` (``ż = 0`` of
the exact laws at rest): it is the balance of the means under Gaussian fluctuations of
size ``σ``, which at ``σ = 0`` comes to the same pressures up to the valves'
regularisation. The two share the physical model's chamber compliance and charge and the
accumulators' charged gas volumes (:func:`hiirs.system.operating.accumulator_charges`).

The ``n`` node balances (one of them dependent) and the volume equation are solved by
Newton's method (least-squares steps on the scaled system); its Jacobian is exact,
because ``∂E[q]/∂μ`` is the valve's equivalent gain and ``∂E[G]/∂μ`` minus the
accumulator's equivalent compliance.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from hiirs.elements import statistical_equivalent
from hiirs.errors import ModelError
from hiirs.network.plan import admittance_parameters
from hiirs.system.operating import accumulator_charges
from hiirs.system.physical import PhysicalModel
from hiirs.statlin.equivalent import Equivalent, gas_equivalent, leg_equivalent, valve_equivalent

__all__ = ["MeanCircuit", "MeanSolution", "mean_circuit", "solve_mean"]

_OMEGA0 = 1e-3


@dataclass(frozen=True, eq=False)
class MeanCircuit:
    """The DC description of a circuit (see the module docstring).

    Parameters
    ----------
    nodes : tuple of str
        The network's nodes, ports first (:attr:`hiirs.network.Network.all_nodes`).
    conductance : numpy.ndarray
        ``(n, n)`` DC admittance of the linear series elements (flows leaving the nodes), m³/(s·Pa).
    compliance : numpy.ndarray
        ``(n, n)`` oil volume stored per unit mean pressure (node compliances and the
        chambers' displaced volume), m³/Pa.
    valves : tuple of (str, element, int, int)
        Name, check valve, inlet and outlet node index.
    accumulators : tuple of (str, element, int)
        Name, accumulator, node index.
    charge_pressure : float
        Pa: the charge of the static circuit.
    legs : tuple of (int, int, int)
        Rectifier legs: node index, index (in ``valves``) of the valve out of the node
        and of the valve into it.
    trapped : tuple of float
        Each leg's oil compliance between its valves (its node and the nodes joined to
        it by branches that conduct better than its open valve: line and chamber), m³/Pa.
    leg_ports : tuple of tuple of str
        The chamber ports among each leg's trapped nodes (its strut's chambers).
    gas_volumes : mapping
        Accumulator name -> its gas volume at the charge, m³.
    gas_pressures : str
        The gas pressure's distribution (:func:`hiirs.laws.gaussian.gas_equivalent`): ``"gaussian"``
        (default) or ``"lognormal"`` (the pulsation law's, whose σ holds the rectifiers'
        pulsation, comparable with the low side's mean).
    """

    nodes: tuple[str, ...]
    conductance: np.ndarray
    compliance: np.ndarray
    valves: tuple[tuple[str, object, int, int], ...]
    accumulators: tuple[tuple[str, object, int], ...]
    charge_pressure: float
    legs: tuple[tuple[int, int, int], ...] = ()
    trapped: tuple[float, ...] = ()
    leg_ports: tuple[tuple[str, ...], ...] = ()
    gas_volumes: Mapping[str, float] = field(default_factory=dict)
    gas_pressures: str = "gaussian"

    def leg_of(self, valve: int) -> int | None:
        """The leg (index into ``legs``) a valve belongs to, or None.

        Parameters
        ----------
        valve : int
            Index into ``valves``.

        Returns
        -------
        int or None
        """
        for k, (_, a, b) in enumerate(self.legs):
            if valve in (a, b):
                return k
        return None

    def charged_gas_volume(self, name: str) -> float:
        """Gas volume of an accumulator filled isothermally to the charge, m³.

        Parameters
        ----------
        name : str
            The accumulator's shunt name.

        Returns
        -------
        float
            As the static operating point has it (:func:`hiirs.system.operating.accumulator_charges`).
        """
        return self.gas_volumes[name]


@dataclass(frozen=True, eq=False)
class MeanSolution:
    """The mean state for given fluctuation levels.

    Parameters
    ----------
    pressure : numpy.ndarray
        ``(n,)`` mean node pressures, Pa (read-only).
    valves : tuple of Equivalent
        Each valve's mean flow and equivalent conductance at its mean and σ.
    gases : tuple of Equivalent
        Each accumulator's mean gas volume and equivalent compliance.
    newton_iterations : int
    """

    pressure: np.ndarray
    valves: tuple[Equivalent, ...]
    gases: tuple[Equivalent, ...]
    newton_iterations: int


def _legs(valves, n: int) -> tuple[tuple[int, int, int], ...]:
    """Nodes with exactly one valve out and one alike valve in, from two different nodes."""
    legs = []
    for node in range(n):
        out = [k for k, (_, _, i, _) in enumerate(valves) if i == node]
        into = [k for k, (_, _, _, o) in enumerate(valves) if o == node]
        if len(out) == 1 and len(into) == 1 and valves[out[0]][3] != valves[into[0]][2] \
                and valves[out[0]][1] == valves[into[0]][1]:
            legs.append((node, out[0], into[0]))
    return tuple(legs)


def _trapped(g: np.ndarray, node: int, valve_g: float) -> set[int]:
    """The nodes joined to ``node`` by linear branches conducting more than ``valve_g``."""
    seen, stack = {node}, [node]
    while stack:
        k = stack.pop()
        for m in np.flatnonzero(-g[k] > valve_g):
            if m not in seen:
                seen.add(int(m))
                stack.append(int(m))
    return seen


def mean_circuit(model: PhysicalModel, *, bridge_legs: bool = True) -> MeanCircuit:
    """The DC description of a physical model's circuit.

    Parameters
    ----------
    model : PhysicalModel
        Charged (its charge pressure, its chambers' compliance, its accumulators'
        charged gas volumes: :func:`hiirs.system.operating.accumulator_charges`).
    bridge_legs : bool
        Treat the rectifier legs as legs (flow-driven); False: every valve on its own
        (pressure-driven).

    Returns
    -------
    MeanCircuit

    Raises
    ------
    ModelError
        For linear laws, or for a linear shunt with a DC conductance.
    """
    if model.linear:
        raise ModelError("the mean problem needs a charged model (a charge pressure)")
    system, charge_pressure = model.system, model.charge_pressure
    net = system.network
    nodes = net.all_nodes
    n = len(nodes)
    g = np.zeros((n, n))
    c = np.zeros((n, n))
    s0 = np.array([1j * _OMEGA0])
    valves, accs = [], []
    for b in net.branches:
        i, o = net.node_index(b.inlet), net.node_index(b.outlet)
        if statistical_equivalent(b.element).nonlinear:     # a one-way valve
            valves.append((b.name, b.element, i, o))
            continue
        y = np.array([complex(np.asarray(v).ravel()[0]) for v in admittance_parameters(b.element.transfer(s0))])
        g[np.ix_([i, o], [i, o])] += y.real.reshape(2, 2)
        stored = float(y.sum().imag) / _OMEGA0
        c[i, i] += 0.5 * stored
        c[o, o] += 0.5 * stored
    for sh in net.shunts:
        k = net.node_index(sh.node)
        if statistical_equivalent(sh.element).nonlinear:    # a gas store
            accs.append((sh.name, sh.element, k))
            continue
        y = complex(np.asarray(sh.element.admittance(s0)).ravel()[0])
        if abs(y.real) > 1e-9 * abs(y):
            raise ModelError(f"shunt {sh.name!r}: a DC conductance {y.real:.3g} m^3/(s*Pa) to the reference is "
                             "not supported by the mean problem")
        c[k, k] += y.imag / _OMEGA0
    for port, cap in model.capacitances.items():
        k = net.node_index(port)
        c[k, k] += float(cap)
    valves = tuple(valves)
    legs = _legs(valves, n) if bridge_legs else ()
    reach = [_trapped(g, node, float(statistical_equivalent(valves[a][1]).operating_conductance))
             for node, a, _ in legs]
    oil = np.diag(c)
    trapped = tuple(float(sum(oil[k] for k in seen)) for seen in reach)
    leg_ports = tuple(tuple(nodes[k] for k in sorted(seen) if nodes[k] in net.ports) for seen in reach)
    w = np.asarray(system.displacement_map, dtype=np.float64)
    ports = [net.node_index(p) for p in net.ports]
    c[np.ix_(ports, ports)] += w @ np.linalg.solve(np.asarray(system.mechanics.stiffness, dtype=np.float64), w.T)
    for a in (g, c):
        a.setflags(write=False)
    gas = {a.name: a.gas_volume for a in accumulator_charges(system, charge_pressure)}
    return MeanCircuit(nodes, g, c, valves, tuple(accs), float(charge_pressure), legs, trapped, leg_ports,
                       MappingProxyType(gas))


def _valves(circuit: MeanCircuit, p: np.ndarray, valve_sigma, leg_sigma, leg_rate, leg_stick) -> tuple[Equivalent, ...]:
    out = []
    for k, ((_, v, i, o), s) in enumerate(zip(circuit.valves, valve_sigma)):
        leg = circuit.leg_of(k)
        if leg is None:
            out.append(valve_equivalent(v, p[i] - p[o], s))
            continue
        _, a, b = circuit.legs[leg]
        jump = p[circuit.valves[a][3]] - p[circuit.valves[b][2]] + 2.0 * float(v.cracking_pressure)
        out.append(leg_equivalent(v, leg_sigma[leg], jump, crossing_rate=leg_rate[leg],
                                  trapped_compliance=circuit.trapped[leg], stick=leg_stick[leg]))
    return tuple(out)


def _state(circuit: MeanCircuit, p: np.ndarray, valve_sigma, gas_sigma, leg_sigma, leg_rate, leg_stick):
    valves = _valves(circuit, p, valve_sigma, leg_sigma, leg_rate, leg_stick)
    gases = tuple(gas_equivalent(p[k], s, charge_pressure=circuit.charge_pressure,
                                 gas_volume=circuit.charged_gas_volume(name), polytropic_index=float(a.polytropic_index),
                                 name=name, pressures=circuit.gas_pressures)
                  for (name, a, k), s in zip(circuit.accumulators, gas_sigma))
    n = p.size
    kcl = circuit.conductance @ p
    jac = np.array(circuit.conductance)
    for k, ((_, _, i, o), eq) in enumerate(zip(circuit.valves, valves)):
        kcl[i] += eq.mean
        kcl[o] -= eq.mean
        leg = circuit.leg_of(k)
        if leg is None:
            jac[np.ix_([i, o], [i, o])] += eq.gain * np.array([[1.0, -1.0], [-1.0, 1.0]])
            continue
        _, a, b = circuit.legs[leg]
        slope = circuit.trapped[leg] * leg_rate[leg]          # −∂E[q]/∂J
        for node, sign in ((i, 1.0), (o, -1.0)):
            jac[node, circuit.valves[a][3]] -= sign * slope
            jac[node, circuit.valves[b][2]] += sign * slope
    legs = np.zeros((len(circuit.legs), n))
    for k, (node, a, b) in enumerate(circuit.legs):
        legs[k, node] += 1.0
        legs[k, circuit.valves[a][3]] -= 0.5
        legs[k, circuit.valves[b][2]] -= 0.5
    ones = np.ones(n)
    vol = float(ones @ circuit.compliance @ (p - circuit.charge_pressure))
    vol_row = ones @ circuit.compliance
    for (name, _, k), eq in zip(circuit.accumulators, gases):
        vol += circuit.charged_gas_volume(name) - eq.mean
        vol_row = vol_row.copy()
        vol_row[k] += eq.gain
    return valves, gases, np.concatenate([kcl, legs @ p, [vol]]), np.vstack([jac, legs, vol_row])


def solve_mean(circuit: MeanCircuit, valve_sigma, gas_sigma, leg_sigma=(), leg_rate=(), leg_stick=(),
               start: np.ndarray | None = None, *,
               tol: float = 1e-10, max_iter: int = 60) -> MeanSolution:
    """Mean node pressures for given standard deviations of the valves' and gases' inputs.

    Parameters
    ----------
    circuit : MeanCircuit
    valve_sigma : sequence of float
        σ of each valve's pressure drop, Pa (order of ``circuit.valves``).
    gas_sigma : sequence of float
        σ of each accumulator's gas pressure, Pa.
    leg_sigma : sequence of float
        σ of the flow into each rectifier leg's node, m³/s (order of ``circuit.legs``).
    leg_rate : sequence of float
        Zero up-crossings per second of each leg's flow (default none: the trapped oil
        is not counted).
    leg_stick : sequence of float
        Each leg's stick fraction (:func:`~hiirs.statlin.equivalent.stick_fraction`;
        default none: the relay, no sticking).
    start : numpy.ndarray, optional
        Initial mean pressures (default: every node at the charge).
    tol : float
        Convergence: largest Newton step relative to the charge pressure.
    max_iter : int
        Newton iterations allowed.

    Returns
    -------
    MeanSolution

    Raises
    ------
    ModelError
        If Newton's method does not converge.
    """
    p0 = circuit.charge_pressure
    leg_rate = tuple(leg_rate) if len(leg_rate) else (0.0,) * len(circuit.legs)
    leg_stick = tuple(leg_stick) if len(leg_stick) else (0.0,) * len(circuit.legs)
    p = np.full(len(circuit.nodes), p0) if start is None else np.array(start, dtype=np.float64)
    scale_q = max(float(np.abs(np.diag(circuit.conductance)).max()), 1e-30) * p0
    vol_scale = max(float(np.abs(circuit.compliance).sum()) * p0, 1e-30)
    for (name, _, _) in circuit.accumulators:
        vol_scale += circuit.charged_gas_volume(name)
    row = np.concatenate([np.full(len(circuit.nodes), 1.0 / scale_q), np.full(len(circuit.legs), 1.0 / p0),
                          [1.0 / vol_scale]])

    def merit(res):
        return float(np.linalg.norm(row * res))

    valves, gases, res, jac = _state(circuit, p, valve_sigma, gas_sigma, leg_sigma, leg_rate, leg_stick)
    for it in range(1, max_iter + 1):
        step = np.linalg.lstsq(row[:, None] * jac * p0, -row * res, rcond=None)[0] * p0
        lam, m0 = 1.0, merit(res)
        while True:
            trial = p + lam * step
            try:
                t_valves, t_gases, t_res, t_jac = _state(circuit, trial, valve_sigma, gas_sigma, leg_sigma, leg_rate,
                                                              leg_stick)
                ok = merit(t_res) <= (1.0 - 1e-4 * lam) * m0 or lam < 1e-3
            except ModelError:
                ok = False
                if lam < 1e-3:
                    raise
            if ok:
                break
            lam *= 0.5
        p, valves, gases, res, jac = trial, t_valves, t_gases, t_res, t_jac
        if np.max(np.abs(lam * step)) <= tol * p0:
            p.setflags(write=False)
            return MeanSolution(p, valves, gases, it)
    raise ModelError(f"mean problem: Newton's method did not converge in {max_iter} iterations "
                     f"(last step {np.max(np.abs(lam * step)):.3g} Pa, scaled residual {merit(res):.3g})")
