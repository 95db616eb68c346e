"""The fixed point of the mean problem and the fluctuation problem.

Given the standard deviations ``σ`` of every valve's pressure drop and every
accumulator's gas pressure, the mean problem (:mod:`hiirs.statlin.mean`) gives the mean
pressures and, from them, each nonlinear element's equivalent gain. The fluctuation
problem is the ordinary frequency-domain model (:mod:`hiirs.system`,
:mod:`hiirs.analysis`, unchanged) of the same circuit with each valve replaced by a
linear valve of its equivalent conductance and each accumulator by one whose
compliance is its equivalent compliance; under the road PSD it gives new ``σ``. The
iteration starts from the configuration's own linear model (the preset's values: valves
at their ``operating_pressure_drop``, accumulators at their ``mean_pressure``) and stops
when no equivalent parameter changes by more than ``tol`` (relative) from one iteration
to the next. If the change grows, the update of ``σ`` is damped (halved, down to
1/16). No convergence within ``max_iter`` iterations is a :class:`ModelError`.
"""

from __future__ import annotations

import dataclasses
import math
from types import MappingProxyType

import numpy as np

from hiirs.analysis.road_response import road_response
from hiirs.config import build_model
from hiirs.elements import statistical_equivalent
from hiirs.energy import road_mean_power
from hiirs.numerics.grid import FrequencyGrid, hz_to_rad, hz_to_s
from hiirs.numerics.arrays import check_count
from hiirs.errors import ConfigError, ModelError
from hiirs.road.tracks import wheel_positions_psd
from hiirs.spectra import band_integral, response_psd
from hiirs.statlin.equivalent import stick_fraction
from hiirs.statlin.fluctuation import closed_legs, remnant_accelerations, remnant_sigmas, sigmas as _sigmas
from hiirs.statlin.leg_laws import LEG_LAWS, PULSATION_LAWS, REMNANT_LAWS, STICKING_LAWS
from hiirs.statlin.mean import mean_circuit, solve_mean
from hiirs.statlin.pulsation import gas_pulsation_variance, pulsation_gains, pumping_response, strut_damping
from hiirs.statlin.result import AccumulatorState, FixedPoint, StatLinResult, ValveState
from hiirs.system import CoupledSystem
from hiirs.system.physical import PhysicalModel
from hiirs.system.response import frequency_response

__all__ = ["statistical_linearisation", "fixed_point", "FixedPoint", "supported_charge", "equivalent_system",
           "LEG_LAWS"]

#: the smallest damping factor of the σ update
MIN_DAMPING = 1.0 / 16.0


def _equivalent_valve(valve, conductance: float):
    """The linear element of small-signal conductance ``conductance`` its one-way valve's class declares."""
    return statistical_equivalent(valve).linear(conductance)


def _equivalent_accumulator(acc, compliance: float, name: str):
    """The linear element of compliance ``compliance`` its gas store's class declares (a
    :class:`~hiirs.errors.ModelError` where the Gaussian gas model does not reach it)."""
    return statistical_equivalent(acc).linear(compliance, name)


def equivalent_system(system: CoupledSystem, circuit, solution, extra_shunts: tuple = (),
                      extra_damping: np.ndarray | None = None) -> CoupledSystem:
    """The system with every nonlinear element replaced by its equivalent linear element.

    Parameters
    ----------
    system : CoupledSystem
        The configuration's system.
    circuit : hiirs.statlin.mean.MeanCircuit
        Its DC description.
    solution : hiirs.statlin.mean.MeanSolution
        The mean state (equivalent gains).
    extra_shunts : tuple of Shunt
        Added to the network (:meth:`hiirs.system.physical.PhysicalModel.chamber_shunts`).
    extra_damping : numpy.ndarray, optional
        ``(n_dof, n_dof)``, N·s/m, added to the mechanics' damping (the legs' joint
        pulsation, :func:`hiirs.statlin.pulsation.strut_damping`).

    Returns
    -------
    CoupledSystem
        Same mechanics, chambers and topology; each check valve a linear valve of its
        equivalent conductance, each accumulator at its equivalent compliance.
    """
    net = system.network
    valve_g = {name: eq.gain for (name, *_), eq in zip(circuit.valves, solution.valves)}
    acc_c = {name: eq.gain for (name, *_), eq in zip(circuit.accumulators, solution.gases)}
    branches = tuple(dataclasses.replace(b, element=_equivalent_valve(b.element, valve_g[b.name]))
                     if b.name in valve_g else b for b in net.branches)
    shunts = tuple(dataclasses.replace(s, element=_equivalent_accumulator(s.element, acc_c[s.name], s.name))
                   if s.name in acc_c else s for s in net.shunts) + tuple(extra_shunts)
    mech = system.mechanics if extra_damping is None else \
        dataclasses.replace(system.mechanics, damping=system.mechanics.damping + extra_damping)
    return CoupledSystem(mech, dataclasses.replace(net, branches=branches, shunts=shunts), system.chambers)


def _stuck_rates(system: CoupledSystem, circuit, f, psd, band) -> np.ndarray:
    """σ of each leg node's pressure rate with its strut locked: the legs of every chamber
    of its cylinder closed (valves at their reverse conductance), Pa/s."""
    cylinder = {ch.node: ch.cylinder for ch in system.chambers}
    groups: dict = {}
    for k, ports in enumerate(circuit.leg_ports):
        cyls = {cylinder[p] for p in ports if p in cylinder}
        if len(cyls) != 1:
            raise ModelError(f"rectifier leg at node {circuit.nodes[circuit.legs[k][0]]!r}: the stick-slip law needs "
                             f"its trapped oil to reach the chambers of one cylinder (found {sorted(cyls)})")
        groups.setdefault(cyls.pop(), []).append(k)
    rates = np.zeros(len(circuit.legs))
    s = hz_to_s(f)
    for legs in groups.values():
        resp = frequency_response(closed_legs(system, circuit, legs), s)
        h = np.stack([resp.node_pressure[:, resp.node_names.index(circuit.nodes[circuit.legs[k][0]]), :]
                      for k in legs], axis=1)
        rate = band_integral(f, response_psd(h, psd) * hz_to_rad(f[:, None]) ** 2, band)
        rates[legs] = np.sqrt(np.maximum(np.asarray(rate, dtype=np.float64), 0.0))
    return rates


def _stick(system: CoupledSystem, circuit, pressure, rate, f, psd, band) -> np.ndarray:
    """Each leg's stick fraction (:func:`~hiirs.statlin.equivalent.stick_fraction`) about the mean ``pressure``."""
    stuck = _stuck_rates(system, circuit, f, psd, band)
    out = []
    for k, (_, a, b) in enumerate(circuit.legs):
        jump = pressure[circuit.valves[a][3]] - pressure[circuit.valves[b][2]] \
            + 2.0 * float(circuit.valves[a][1].cracking_pressure)
        out.append(stick_fraction(jump, rate[k], stuck[k]))
    return np.array(out)


def _fluctuations(system, circuit, f, psd, band, pulsing: bool, resp=None, pumping=None) -> tuple:
    """The σ's of :func:`hiirs.statlin.fluctuation.sigmas`; while the legs pulse (the pulsation
    law, a circuit with legs) the gases' σ with the legs' pulsation added
    (:func:`hiirs.statlin.pulsation.gas_pulsation_variance`, from ``pumping`` when given)."""
    valves, gases, legs, rates = _sigmas(system, circuit, f, psd, band, resp)
    if pulsing:
        gases = np.sqrt(gases ** 2 + gas_pulsation_variance(system, circuit, f, psd, band, resp, pumping))
    return valves, gases, legs, rates


def _mean_step(circuit, sig, target, damping, start):
    """The mean problem at ``σ + d (σ_target − σ)``, halving ``d`` (from ``damping``) while it has no solution.

    The first iteration steps from ``σ = 0`` (the circuit at rest, always solvable) towards
    the linear model's ``σ``, so a start whose mean problem has no solution (a gas
    pressure driven to zero) is approached by continuation instead of failing.
    """
    d = damping
    while True:
        trial = tuple(old + d * (new - old) for old, new in zip(sig, target))
        try:
            return solve_mean(circuit, *trial, start=start), trial
        except ModelError:
            if d <= MIN_DAMPING / 4:
                raise
            d *= 0.5


def _with_leg_resistance(solution, circuit, added: np.ndarray):
    """The mean state with each rectifier leg's valves at the conductance of the leg's
    resistance plus ``added`` (the leg's ``1/(2 g)``, its two valves in parallel from the node)."""
    valves = list(solution.valves)
    for (node, a, b), extra in zip(circuit.legs, added):
        for k in (a, b):
            g = valves[k].gain
            factor = 1.0 + 2.0 * g * float(extra)
            if not (math.isfinite(factor) and factor > 0.0):
                raise ModelError(f"rectifier leg at node {circuit.nodes[node]!r}: the pulsation's resistance "
                                 f"{float(extra):.3g} Pa*s/m^3 leaves its valves no positive conductance")
            valves[k] = dataclasses.replace(valves[k], gain=g / factor)
    return dataclasses.replace(solution, valves=tuple(valves))


def _parameters(solution) -> np.ndarray:
    return np.array([e.gain for e in solution.valves] + [e.gain for e in solution.gases])


def supported_charge(cfg) -> float:
    """The charge pressure of a configuration the statistical linearisation can take, Pa.

    Parameters
    ----------
    cfg : hiirs.config.Config

    Returns
    -------
    float
        The accumulators' common mean pressure.

    Raises
    ------
    ConfigError
        When the circuit has no accumulator, when the accumulators' mean pressures differ
        (the paper preset: a charged circuit at rest has one pressure), or when the
        charge does not exceed a pre-charge; the message of ``hiirs simulate``.
    """
    return build_model(cfg).charge_pressure


def _check_iteration(tol: float, max_iter: int, n_freq: int) -> None:
    """One-line ConfigErrors for a tolerance, an iteration budget or a grid the fixed point cannot use."""
    if isinstance(tol, bool) or not isinstance(tol, (int, float)) or not (math.isfinite(tol) and tol >= 0):
        raise ConfigError("tol", tol, "a finite tolerance >= 0")
    check_count("max_iter", max_iter, 1)
    check_count("n_freq", n_freq, 2)


def fixed_point(model: PhysicalModel, spectrum, coherence, speed: float, *, band: tuple[float, float],
                tol: float = 1e-4, max_iter: int = 30, n_freq: int = 600, chamber_compliance: bool = True,
                bridge_legs: bool = True, leg_law: str = "relay") -> FixedPoint:
    """The fixed point of the mean and fluctuation problems (parameters as :func:`statistical_linearisation`).

    Parameters
    ----------
    model : PhysicalModel
    spectrum : hiirs.road.RoadSpectrum
    coherence : hiirs.road coherence model
    speed : float
        m/s.
    band : tuple of float
        Hz.
    tol : float
    max_iter : int
    n_freq : int
    chamber_compliance : bool
    bridge_legs : bool
    leg_law : str

    Returns
    -------
    FixedPoint

    Raises
    ------
    ModelError
        If the fixed point (or a mean problem) does not converge, or the Gaussian model
        breaks down (a gas pressure reaching zero).
    ConfigError
        For an unknown leg law, or a road that does not move the struts (``speed``).
    """
    if leg_law not in LEG_LAWS:
        raise ConfigError("leg_law", leg_law, f"one of {list(LEG_LAWS)}")
    _check_iteration(tol, max_iter, n_freq)
    stick, remnant, pumped = leg_law in STICKING_LAWS, leg_law in REMNANT_LAWS, leg_law in PULSATION_LAWS
    system = model.system
    circuit = mean_circuit(model, bridge_legs=bridge_legs)
    pulsing = pumped and bool(circuit.legs)
    if pulsing:    # the gas σ holds the legs' pulsation, comparable with the low side's mean
        circuit = dataclasses.replace(circuit, gas_pressures="lognormal")
    charge = circuit.charge_pressure
    extra = model.chamber_shunts() if chamber_compliance else ()
    f = FrequencyGrid.from_band(band, n_freq).f
    psd = wheel_positions_psd(system.mechanics, spectrum, coherence, speed, f)
    target = (*_fluctuations(system, circuit, f, psd, band, pulsing), np.zeros(len(circuit.legs)))
    if circuit.legs and not np.any(target[2] > 0.0):
        raise ConfigError("speed", speed, "a speed at which the road moves the struts (the rectifier legs' "
                                          "flows have no variance in the band)")
    sig = tuple(np.zeros_like(t) for t in target)
    history: list[float] = []
    damping, start, previous, pump, strut = 1.0, None, None, np.zeros(len(circuit.legs)), None
    for it in range(1, max_iter + 1):
        sol, sig = _mean_step(circuit, sig, target, damping, start)
        start = sol.pressure
        sol = _with_leg_resistance(sol, circuit, pump) if pumped else sol
        params = (_parameters(sol), sig[4])
        if previous is not None:
            # relative for the conductances and compliances, absolute for the stick fractions
            change = max(float(np.max(np.abs(params[0] - previous[0]) / np.abs(previous[0]))),
                         float(np.max(np.abs(params[1] - previous[1]), initial=0.0)))
            if history and change > history[-1]:
                damping = max(0.5 * damping, MIN_DAMPING)
            history.append(change)
            if change <= tol:
                return FixedPoint(system, circuit, sol, equivalent_system(system, circuit, sol, extra, strut), charge,
                                  it, tuple(history), float(tol), leg_law, tuple(map(float, sig[4])))
        previous = params
        eq = equivalent_system(system, circuit, sol, extra, strut)
        resp = frequency_response(eq, hz_to_s(f)) if pumped else None   # the σ's and the pulsation's
        pumping = pumping_response(eq, circuit, f)[1] if pulsing else None   # the gases' and the legs' share
        target = remnant_sigmas(eq, circuit, sol, f, psd, band)[:4] if remnant else \
            _fluctuations(eq, circuit, f, psd, band, pulsing, resp, pumping)
        target = (*target, _stick(eq, circuit, sol.pressure, target[3], f, psd, band) if stick else sig[4])
        if pulsing:
            pump, gain = pulsation_gains(eq, circuit, f, psd, band, resp, pumping)
            strut = strut_damping(system, circuit, gain - np.diag(pump))
    raise ModelError(f"statistical linearisation of {model.name!r} did not converge in {max_iter} iterations: "
                     f"largest relative change of an equivalent parameter {history[-1]:.3g} "
                     f"(tolerance {tol:g})")


def statistical_linearisation(model: PhysicalModel, spectrum, coherence, speed: float, *,
                              band: tuple[float, float], tol: float = 1e-4, max_iter: int = 30,
                              n_freq: int = 600, chamber_compliance: bool = True, bridge_legs: bool = True,
                              leg_law: str = "relay") -> StatLinResult:
    """Statistical linearisation of a physical model's circuit on a random road.

    Parameters
    ----------
    model : PhysicalModel
        Charged (:func:`hiirs.config.build_model`), its circuit with check valves and/or
        accumulators (``physical_hiirs``).
    spectrum : hiirs.road.RoadSpectrum
        Roughness spectrum of each track.
    coherence : hiirs.road coherence model
        Between the tracks.
    speed : float
        m/s.
    band : tuple of float
        Analysis band in Hz (``cfg.analysis.band``): the σ integrals and the responses.
    tol : float
        Convergence: largest relative change of an equivalent parameter.
    max_iter : int
        Iterations allowed.
    n_freq : int
        Log-spaced frequencies of the σ integrals over the analysis band.
    chamber_compliance : bool
        Add each chamber's oil compliance at mid-stroke to the equivalent circuit, as the
        simulator has it (:meth:`~hiirs.system.physical.PhysicalModel.chamber_shunts`); the
        configuration's linear model has none.
    bridge_legs : bool
        Model each rectifier leg as driven by its chamber's Gaussian flow (default); False:
        every valve driven by its own Gaussian pressure drop.
    leg_law : str
        One of :data:`LEG_LAWS`: ``"relay"`` (default), ``"stick-slip"`` (each leg's
        mean flow with its node sticking in the dead band,
        docs/statistical-linearisation.md Section 2) or ``"stick-slip-remnant"`` (that, with
        the relay's switching remnant driving the fluctuation problem and added to the
        accelerations, Section 8) or ``"relay-pulsation"`` (the relay with each leg's
        resistance raised by the legs' pulsation, the legs' joint pulsation on the struts
        as a damping matrix, and the pulsation's share of the accumulators' gas σ with a
        log-normal gas pressure, :mod:`hiirs.statlin.pulsation`, Section 8).

    Returns
    -------
    StatLinResult

    Raises
    ------
    ModelError, ConfigError
        As :func:`fixed_point`.
    """
    fp = fixed_point(model, spectrum, coherence, speed, band=band, tol=tol, max_iter=max_iter, n_freq=n_freq,
                     chamber_compliance=chamber_compliance, bridge_legs=bridge_legs, leg_law=leg_law)
    circuit, sol, eq = fp.circuit, fp.solution, fp.equivalent
    f = FrequencyGrid.from_band(band, n_freq).f
    psd = wheel_positions_psd(fp.system.mechanics, spectrum, coherence, speed, f)
    if fp.leg_law in REMNANT_LAWS:
        sig_v, sig_g, *_, state = remnant_sigmas(eq, circuit, sol, f, psd, band)
        added = remnant_accelerations(eq, state, band)
    else:
        pulsing = fp.leg_law in PULSATION_LAWS and bool(circuit.legs)
        (sig_v, sig_g, *_), added = _fluctuations(eq, circuit, f, psd, band, pulsing), {}
    p = sol.pressure
    valves = []
    for k, ((name, v, i, o), e, s) in enumerate(zip(circuit.valves, sol.valves, sig_v)):
        mu = float(p[i] - p[o])
        x = mu - float(statistical_equivalent(v).cracking_pressure)
        a = x / s if s > 0 else math.copysign(math.inf, x)
        leg = circuit.leg_of(k)
        opened = 0.5 * (1.0 - fp.leg_stick[leg]) if leg is not None else 0.5 * math.erfc(-a / math.sqrt(2.0))
        valves.append(ValveState(name, mu, float(s), e.mean, e.gain, float(opened)))
    accs = tuple(AccumulatorState(name, float(p[k]), float(s), e.gain, float(a.precharge_volume) - e.mean)
                 for (name, a, k), e, s in zip(circuit.accumulators, sol.gases, sig_g))
    flows, powers = fp.motor_means()
    harvested = float(sum(powers.values()))
    response = road_response(eq, spectrum, coherence, speed, band=band)
    power = road_mean_power(eq, spectrum, coherence, speed, band=band)
    return StatLinResult(model.name, float(speed), fp.charge_pressure, fp.mean_pressure, tuple(valves), accs, flows,
                         harvested, response, power, fp.iterations, fp.history, fp.tolerance, eq, fp.leg_law,
                         MappingProxyType(added))
