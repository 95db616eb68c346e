"""Results of the statistical linearisation: the converged equivalent circuit and its statistics."""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field, fields
from types import MappingProxyType

import numpy as np

from hiirs.output.provenance import unit_text
from hiirs.elements import element_type
from hiirs.network.plan import admittance_parameters

__all__ = ["ValveState", "AccumulatorState", "StatLinResult", "FixedPoint"]


@dataclass(frozen=True)
class ValveState:
    """A check valve at the fixed point.

    Parameters
    ----------
    name : str
        The branch.
    mean_pressure_drop : float
        ``μ = E[Δp]``, Pa.
    sigma : float
        Standard deviation of ``Δp``, Pa.
    mean_flow : float
        ``E[q]``, m³/s.
    conductance : float
        Equivalent conductance ``E[dq/dΔp]``, m³/(s·Pa).
    open_fraction : float
        ``Φ((μ − p_c)/σ)``: the fraction of time the valve is above its cracking pressure
        (a rectifier leg's valve: ``(1 − P)/2``, ``P`` its stick fraction).
    """

    name: str
    mean_pressure_drop: float = field(metadata={"unit": "Pa"})
    sigma: float = field(metadata={"unit": "Pa"})
    mean_flow: float = field(metadata={"unit": "m**3/s"})
    conductance: float = field(metadata={"unit": "m**3/(s*Pa)"})
    open_fraction: float = field(metadata={"unit": "1"})


@dataclass(frozen=True)
class AccumulatorState:
    """An accumulator at the fixed point.

    Parameters
    ----------
    name : str
        The shunt.
    mean_pressure : float
        Mean gas (and node) pressure, Pa.
    sigma : float
        Standard deviation of the gas pressure, Pa.
    compliance : float
        Equivalent compliance ``E[G/(γ p)]``, m³/Pa.
    mean_oil_volume : float
        ``V_p − E[G]``, m³.
    """

    name: str
    mean_pressure: float = field(metadata={"unit": "Pa"})
    sigma: float = field(metadata={"unit": "Pa"})
    compliance: float = field(metadata={"unit": "m**3/Pa"})
    mean_oil_volume: float = field(metadata={"unit": "m**3"})


#: the units of the fields of :class:`ValveState` and :class:`AccumulatorState`
_FIELD_UNITS = {f.name: f.metadata["unit"] for cls in (ValveState, AccumulatorState) for f in fields(cls)
                if "unit" in f.metadata}
#: the unit of each quantity of :meth:`StatLinResult.to_dict` (pint syntax)
UNITS = {"harvested_power": "W", "heave_acc_rms": "m/s**2", "roll_acc_rms": "rad/s**2",
         "mean_pressure": "Pa", "motor_mean_flow": "m**3/s", "mean_pressure_drop": "Pa", **_FIELD_UNITS}


@dataclass(frozen=True, eq=False)
class StatLinResult:
    """The statistically linearised circuit on one road at one speed.

    Parameters
    ----------
    config_name : str
    speed : float
        m/s.
    charge_pressure : float
        Pa.
    mean_pressure : mapping
        Node -> mean pressure, Pa (every node of the network).
    valves : tuple of ValveState
    accumulators : tuple of AccumulatorState
    motor_mean_flow : mapping
        Motor -> mean inlet flow, m³/s.
    harvested_mean : float
        Electrical power of the mean motor flow, W.
    response : hiirs.analysis.RoadResponse
        RMS statistics of the equivalent linear system (the fluctuations).
    power : hiirs.energy.PowerResult
        Mean powers of the fluctuations in the equivalent linear system.
    iterations : int
        Fixed-point iterations to convergence.
    history : tuple of float
        Largest relative change of an equivalent parameter at each iteration.
    tolerance : float
        The convergence criterion on that change.
    system : hiirs.system.CoupledSystem
        The equivalent linear system (valves at their equivalent conductances,
        accumulators at their equivalent compliances).
    leg_law : str
        The rectifier legs' law (:data:`hiirs.statlin.fixedpoint.LEG_LAWS`).
    remnant_variance : mapping
        Output -> the variance the legs' switching remnant adds to it (``heave_acc``,
        ``roll_acc``; the ``"stick-slip-remnant"`` law only, else empty).
    """

    config_name: str
    speed: float
    charge_pressure: float
    mean_pressure: Mapping[str, float]
    valves: tuple[ValveState, ...]
    accumulators: tuple[AccumulatorState, ...]
    motor_mean_flow: Mapping[str, float]
    harvested_mean: float
    response: object
    power: object
    iterations: int
    history: tuple[float, ...]
    tolerance: float
    system: object
    leg_law: str
    remnant_variance: Mapping[str, float] = field(default_factory=dict)

    @property
    def harvested_power(self) -> float:
        """Mean electrical power, W: the mean flow's plus the fluctuations'."""
        return float(self.harvested_mean + self.power.total_harvested)

    def _rms(self, name: str) -> float:
        value = float(getattr(self.response, f"{name}_rms"))
        if name not in self.remnant_variance:
            return value
        return math.sqrt(value ** 2 + float(self.remnant_variance[name]))

    @property
    def heave_acc_rms(self) -> float:
        """RMS heave acceleration over the band, m/s²: the equivalent circuit's, with the remnant's part."""
        return self._rms("heave_acc")

    @property
    def roll_acc_rms(self) -> float:
        """RMS roll acceleration over the band, rad/s² (NaN without roll), with the remnant's part."""
        return self._rms("roll_acc")

    def to_dict(self) -> dict:
        """JSON-serialisable form (SI units, named under ``units``).

        Returns
        -------
        dict
        """
        return {
            "linearisation": "statistical", "leg_law": self.leg_law, "config": self.config_name,
            "speed_m_s": self.speed,
            "charge_pressure_pa": self.charge_pressure, "iterations": self.iterations,
            "history": list(self.history), "tolerance": self.tolerance,
            "harvested_power": self.harvested_power, "harvested_power_mean_flow": self.harvested_mean,
            "harvested_power_fluctuation": float(self.power.total_harvested),
            "heave_acc_rms": self.heave_acc_rms,
            "roll_acc_rms": self.roll_acc_rms,
            "mean_pressure": {k: float(v) for k, v in self.mean_pressure.items()},
            "motor_mean_flow": {k: float(v) for k, v in self.motor_mean_flow.items()},
            "valves": [dict(v.__dict__) for v in self.valves],
            "accumulators": [dict(a.__dict__) for a in self.accumulators],
            "units": {k: unit_text(u) for k, u in UNITS.items()},
        }


@dataclass(frozen=True, eq=False)
class FixedPoint:
    """The converged equivalent circuit, before its response statistics are formed.

    Parameters
    ----------
    system : hiirs.system.CoupledSystem
        The configuration's system.
    circuit : hiirs.statlin.mean.MeanCircuit
    solution : hiirs.statlin.mean.MeanSolution
        The mean state at the fixed point.
    equivalent : hiirs.system.CoupledSystem
        The equivalent linear system (:func:`equivalent_system`, with the chamber shunts).
    charge_pressure : float
        Pa.
    iterations : int
    history : tuple of float
        Largest relative change of an equivalent parameter at each iteration.
    tolerance : float
    leg_law : str
        One of :data:`hiirs.statlin.fixedpoint.LEG_LAWS`.
    leg_stick : tuple of float
        Each rectifier leg's stick fraction (zeros for the relay), order of ``circuit.legs``.
    """

    system: object
    circuit: object
    solution: object
    equivalent: object
    charge_pressure: float
    iterations: int
    history: tuple[float, ...]
    tolerance: float
    leg_law: str
    leg_stick: tuple[float, ...]

    @property
    def mean_pressure(self) -> Mapping[str, float]:
        """Node -> mean pressure, Pa (every node of the network)."""
        return MappingProxyType(dict(zip(self.circuit.nodes, map(float, self.solution.pressure))))

    def motor_means(self) -> tuple[Mapping[str, float], Mapping[str, float]]:
        """Each motor's mean inlet flow and the electrical power of that mean flow.

        Returns
        -------
        flows : Mapping
            Motor branch -> mean inlet flow, m³/s.
        powers : Mapping
            Motor branch -> ``R_e (k_e/(R_e + R_in) · 2π η_v/D · Q̄)²``, W (zero for an open circuit).
        """
        flows, powers = {}, {}
        net = self.system.network
        p = self.solution.pressure
        for b in net.branches:
            if not element_type(b.element).harvests:
                continue
            q = _branch_dc_flow(b.element, p[net.node_index(b.inlet)], p[net.node_index(b.outlet)])
            flows[b.name] = q
            current = float(b.element.speed_to_current) * float(b.element.flow_to_speed) * q
            load = float(b.element.load_resistance)
            powers[b.name] = load * current ** 2 if math.isfinite(load) else 0.0
        return MappingProxyType(flows), MappingProxyType(powers)


def _branch_dc_flow(element, p_in: float, p_out: float) -> float:
    """DC inlet flow of a linear series element."""
    y = [complex(np.asarray(v).ravel()[0]) for v in admittance_parameters(element.transfer(np.array([1e-3j])))]
    return (y[0] * p_in + y[1] * p_out).real
