"""The fluctuation problem's statistics: the σ the mean problem needs, with or without the legs' remnant.

Under the road PSD the equivalent linear circuit gives, by band integrals over the
analysis band, the σ of every valve's pressure drop, of every accumulator's gas pressure
(the node pressure through ``1/(1 + s R_v C)``) and of every rectifier leg's flow, and
each leg flow's zero up-crossing rate ``ν⁺ = sqrt(∫f² S df / ∫S df)`` (Rice):
:func:`sigmas`. With the legs' switching remnant (:mod:`hiirs.statlin.remnant`) the
remnant's response is added to every one of them: :func:`remnant_sigmas`.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass

import numpy as np

from hiirs.elements import statistical_equivalent
from hiirs.numerics.grid import hz_to_s
from hiirs.spectra import band_integral, response_psd
from hiirs.statlin.remnant import RemnantLoop, cross_psd
from hiirs.system import CoupledSystem
from hiirs.system.response import frequency_response

__all__ = ["pressure_columns", "closed_legs", "leg_flows", "sigmas", "leg_jumps", "RemnantState", "remnant_sigmas",
           "remnant_accelerations"]


def pressure_columns(system: CoupledSystem, circuit, h: np.ndarray, s: np.ndarray) -> list[np.ndarray]:
    """Each valve's pressure drop and each accumulator's gas pressure from the node pressures.

    Parameters
    ----------
    system : CoupledSystem
        The equivalent system (its accumulators' valve resistance and capacitance).
    circuit : hiirs.statlin.mean.MeanCircuit
    h : numpy.ndarray
        ``(nfreq, N, m)``: node pressures (order of ``circuit.nodes``) per unit of each input.
    s : numpy.ndarray
        ``(nfreq,)`` rad/s.

    Returns
    -------
    list of numpy.ndarray
        ``(nfreq, m)`` each: the valves (order of ``circuit.valves``), then the accumulators.
    """
    cols = [h[:, i, :] - h[:, o, :] for (_, _, i, o) in circuit.valves]
    shunts = {sh.name: sh.element for sh in system.network.shunts}
    for name, _, k in circuit.accumulators:
        acc = statistical_equivalent(shunts[name])
        cols.append(h[:, k, :] / (1.0 + s[:, None] * float(acc.valve_resistance) * float(acc.capacitance)))
    return cols


def closed_legs(system: CoupledSystem, circuit, legs) -> CoupledSystem:
    """The system with the valves of some rectifier legs closed.

    Parameters
    ----------
    system : CoupledSystem
        An equivalent system of ``circuit``.
    circuit : hiirs.statlin.mean.MeanCircuit
    legs : iterable of int
        Indices into ``circuit.legs``.

    Returns
    -------
    CoupledSystem
        Each of those legs' valves the linear element of its reverse (leakage) conductance
        that its class declares; everything else as in ``system``.
    """
    closed = {}
    for k in legs:
        for i in circuit.legs[k][1:]:
            name, valve = circuit.valves[i][:2]
            eq = statistical_equivalent(valve)
            closed[name] = eq.linear(eq.reverse_conductance)
    net = system.network
    branches = tuple(dataclasses.replace(b, element=closed[b.name]) if b.name in closed else b for b in net.branches)
    return CoupledSystem(system.mechanics, dataclasses.replace(net, branches=branches), system.chambers)


def _node_pressures(resp, circuit) -> np.ndarray:
    return resp.node_pressure[:, [resp.node_names.index(n) for n in circuit.nodes], :]


def leg_flows(resp, circuit) -> list[np.ndarray]:
    """Each rectifier leg's chamber flow (into its node) per unit of each input.

    Parameters
    ----------
    resp : hiirs.system.FrequencyResponse
        The equivalent circuit's response.
    circuit : hiirs.statlin.mean.MeanCircuit

    Returns
    -------
    list of numpy.ndarray
        ``(nfreq, m)`` each, in the order of ``circuit.legs``: the flow out through the valve to
        the high side less the flow in through the valve from the low side, m³/s.
    """
    return [resp.flow(circuit.valves[a][0]) - resp.flow(circuit.valves[b][0]) for _, a, b in circuit.legs]


def _rates(f, flow_psd, var, band) -> np.ndarray:
    second = np.asarray(band_integral(f, flow_psd * (f ** 2)[:, None], band), dtype=np.float64)
    return np.sqrt(second / np.where(var > 0, var, 1.0))


def sigmas(system: CoupledSystem, circuit, f, psd, band, resp=None) -> tuple[np.ndarray, ...]:
    """σ of each valve's pressure drop, each accumulator's gas pressure and each leg's flow under the
    road PSD, and each leg flow's zero up-crossing rate ``sqrt(∫f² S df / ∫S df)`` (Rice).

    Parameters
    ----------
    system : CoupledSystem
        The equivalent system.
    circuit : hiirs.statlin.mean.MeanCircuit
    f : numpy.ndarray
        Analysis grid, Hz.
    psd : numpy.ndarray
        ``(nfreq, r, r)``: the road input PSD matrix on ``f``.
    band : tuple of float
        Hz.
    resp : hiirs.system.FrequencyResponse, optional
        ``system``'s response on ``f``, when the caller has it (computed here otherwise).

    Returns
    -------
    tuple of numpy.ndarray
        σ of the valves (Pa), of the gases (Pa), of the legs' flows (m³/s), and the legs' rates (1/s).
    """
    s = hz_to_s(f)
    resp = frequency_response(system, s) if resp is None else resp
    cols = pressure_columns(system, circuit, _node_pressures(resp, circuit), s) + leg_flows(resp, circuit)
    spectra = response_psd(np.stack(cols, axis=1), psd)
    var = np.maximum(np.asarray(band_integral(f, spectra, band), dtype=np.float64), 0.0)
    nv, na = len(circuit.valves), len(circuit.accumulators)
    rate = _rates(f, spectra[:, nv + na:], var[nv + na:], band)
    sig = np.sqrt(var)
    return sig[:nv], sig[nv:nv + na], sig[nv + na:], rate


def leg_jumps(circuit, pressure: np.ndarray) -> np.ndarray:
    """Each leg's ``J = p_hi − p_lo + 2 p_c`` at the mean pressures, Pa.

    Parameters
    ----------
    circuit : hiirs.statlin.mean.MeanCircuit
    pressure : numpy.ndarray
        Mean node pressures (order of ``circuit.nodes``), Pa.

    Returns
    -------
    numpy.ndarray
        ``(L,)``, Pa.
    """
    return np.array([pressure[circuit.valves[a][3]] - pressure[circuit.valves[b][2]]
                     + 2.0 * float(circuit.valves[a][1].cracking_pressure) for _, a, b in circuit.legs])


@dataclass(frozen=True, eq=False)
class RemnantState:
    """The remnant's fixed point in one equivalent circuit.

    Parameters
    ----------
    loop : RemnantLoop
        Its responses per unit remnant.
    spectrum : numpy.ndarray
        ``(nfreq, L, L)``: the remnants' cross-spectra, Pa²/Hz.
    """

    loop: RemnantLoop
    spectrum: np.ndarray


def remnant_sigmas(system: CoupledSystem, circuit, solution, f, psd, band) -> tuple:
    """:func:`sigmas` with the rectifier legs' switching remnant (:mod:`hiirs.statlin.remnant`) added.

    Parameters
    ----------
    system : CoupledSystem
        The equivalent system.
    circuit : hiirs.statlin.mean.MeanCircuit
    solution : hiirs.statlin.mean.MeanSolution
        The mean state it was formed at (the legs' ``J`` and valve conductances).
    f : numpy.ndarray
        Analysis grid, Hz.
    psd : numpy.ndarray
        ``(nfreq, r, r)``: the road input PSD matrix on ``f``.
    band : tuple of float
        Hz.

    Returns
    -------
    tuple
        The four arrays of :func:`sigmas`, then the :class:`RemnantState` (None for a circuit
        without rectifier legs, which has no remnant).
    """
    if not circuit.legs:
        return (*sigmas(system, circuit, f, psd, band), None)
    s = hz_to_s(f)
    resp = frequency_response(system, s)
    road = np.stack(pressure_columns(system, circuit, _node_pressures(resp, circuit), s), axis=1)
    flows = np.stack(leg_flows(resp, circuit), axis=1)
    loop = RemnantLoop(system, circuit, [solution.valves[a].gain for _, a, _ in circuit.legs], f, band)
    s_e, s_q = loop.solve(cross_psd(flows, psd), leg_jumps(circuit, solution.pressure))
    rem = np.stack(pressure_columns(system, circuit, loop.pressure, s), axis=1)
    var = band_integral(f, response_psd(road, psd), band) + band_integral(f, response_psd(rem, s_e), band)
    var = np.maximum(np.asarray(var, dtype=np.float64), 0.0)
    flow_psd = np.real(np.diagonal(s_q, axis1=1, axis2=2))
    flow_var = np.maximum(np.asarray(band_integral(f, flow_psd, band), dtype=np.float64), 0.0)
    nv = len(circuit.valves)
    return (np.sqrt(var[:nv]), np.sqrt(var[nv:]), np.sqrt(flow_var), _rates(f, flow_psd, flow_var, band),
            RemnantState(loop, s_e))


def remnant_accelerations(system: CoupledSystem, state: RemnantState, band) -> dict[str, float]:
    """Variance the remnant adds to each body acceleration over the band.

    Parameters
    ----------
    system : CoupledSystem
    state : RemnantState or None
        None: no remnant (an empty result).
    band : tuple of float

    Returns
    -------
    dict
        ``"heave_acc"`` (and ``"roll_acc"`` when the body rolls) -> variance, (m/s²)² or (rad/s²)².
    """
    if state is None:
        return {}
    mech = system.mechanics
    f = state.loop.f
    s2 = hz_to_s(f) ** 2
    names = ["heave_acc"] + (["roll_acc"] if mech.has_role("roll") else [])
    rows = np.stack([state.loop.displacement[:, mech.role_index(n.removesuffix("_acc")), :] * s2[:, None]
                     for n in names], axis=1)
    var = np.asarray(band_integral(f, response_psd(rows, state.spectrum), band), dtype=np.float64)
    return {n: float(v) for n, v in zip(names, var)}
