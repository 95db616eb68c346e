"""Trade-off studies: harvested power against load resistance and against ride comfort.

A design variable is changed with :func:`dataclasses.replace` on the elements and the
network is rebuilt; for every design value the frequency response is computed at all
frequencies at once and the mean powers (:mod:`hiirs.energy.mean`) and RMS body
accelerations (``heave_acc_rms``, ``roll_acc_rms`` of :mod:`hiirs.outputs`) follow from it
(a Python loop runs over the few design values only). The plots are in
:mod:`hiirs.energy.plots`, the paper's Table 7 in :mod:`hiirs.energy.table7`.
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, replace

import numpy as np

from hiirs import outputs
from hiirs.elements import element_type
from hiirs.elements.accumulator import Accumulator
from hiirs.elements.motor import MotorGenerator
from hiirs.energy.band import readonly
from hiirs.numerics.grid import FrequencyGrid, resolve_grid
from hiirs.energy.mean import mean_power
from hiirs.energy.power import power_spectra
from hiirs.errors import ConfigError, ModelError
from hiirs.network.graph import Branch, Network, Shunt
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import frequency_response

__all__ = [
    "TRADEOFF_PARAMETERS",
    "TradeoffResult",
    "replace_elements",
    "with_design",
    "tradeoff_study",
]

#: Design variables understood by :func:`with_design`.
TRADEOFF_PARAMETERS = ("load_resistance", "displacement", "accumulator_pressure_scale")
#: The comfort quantities of a trade-off (catalogue names, :mod:`hiirs.outputs`).
COMFORT = ("heave_acc", "roll_acc")

def replace_elements(system: CoupledSystem, kind: type, change: Callable[[object], object]
                     ) -> CoupledSystem:
    """Copy of ``system`` with every network element of type ``kind`` replaced.

    Parameters
    ----------
    system : CoupledSystem
        Must have a network.
    kind : type
        Element class (``MotorGenerator``, ``Accumulator``, …); an element is replaced
        when its type declaration is that of ``kind`` (a subclass with a type of its
        own, such as :class:`~hiirs.elements.Leakage` for ``Resistance``, is not).
    change : callable
        ``element -> new element`` (e.g. ``lambda m: dataclasses.replace(m, load_resistance=5)``).

    Returns
    -------
    CoupledSystem
    """
    net = system.network
    if net is None:
        raise ModelError("this system has no hydraulic network")
    found = False

    def sub(el):
        nonlocal found
        if element_type(el) is kind.TYPE:
            found = True
            return change(el)
        return el

    branches = tuple(Branch(b.name, sub(b.element), b.inlet, b.outlet) for b in net.branches)
    shunts = tuple(Shunt(x.name, sub(x.element), x.node) for x in net.shunts)
    if not found:
        raise ModelError(f"the network has no element of type {kind.__name__}")
    new = Network(net.ports, net.nodes, branches, shunts, net.aliases)
    return CoupledSystem(system.mechanics, new, system.chambers)


def with_design(system: CoupledSystem, parameter: str, value: float) -> CoupledSystem:
    """Set one design variable on every motor or accumulator.

    Parameters
    ----------
    system : CoupledSystem
        System with a hydraulic network containing the elements to change (not modified).
    parameter : {"load_resistance", "displacement", "accumulator_pressure_scale"}
        ``load_resistance`` R_e in Ω and ``displacement`` D in m³/rev of every motor;
        ``accumulator_pressure_scale`` multiplies the mean working pressure of every
        accumulator (dimensionless; each must stay at or above its pre-charge).
    value : float
        New value (Ω, m³/rev) or scale factor.

    Returns
    -------
    CoupledSystem
        A copy of ``system`` with the changed elements.

    Raises
    ------
    ConfigError
        For an unknown ``parameter`` or an invalid element value.
    ModelError
        If the system has no network or no element of the needed type.
    """
    if parameter == "load_resistance":
        return replace_elements(system, MotorGenerator, lambda m: replace(m, load_resistance=value))
    if parameter == "displacement":
        return replace_elements(system, MotorGenerator, lambda m: replace(m, displacement=value))
    if parameter == "accumulator_pressure_scale":
        return replace_elements(system, Accumulator,
                                lambda a: replace(a, mean_pressure=a.mean_pressure * value))
    raise ConfigError("tradeoff.parameter", parameter, f"one of {TRADEOFF_PARAMETERS}")


@dataclass(frozen=True, eq=False)
class TradeoffResult:
    """Harvested power and comfort for a sweep of one design variable.

    Attributes
    ----------
    parameter : str
    values : numpy.ndarray
        Design values, ``(n,)``.
    harvested : numpy.ndarray
        Total ``R_e E[I²]`` in W, ``(n,)``.
    road_input : numpy.ndarray
        Power put in by the road in W, ``(n,)``.
    heave_acc_rms : numpy.ndarray
        RMS body heave (the paper's bounce) acceleration in m/s², ``(n,)``.
    roll_acc_rms : numpy.ndarray
        RMS body roll acceleration in rad/s², ``(n,)``.
    band : tuple of float
    speed : float
    """

    parameter: str
    values: np.ndarray
    harvested: np.ndarray
    road_input: np.ndarray
    heave_acc_rms: np.ndarray
    roll_acc_rms: np.ndarray
    band: tuple[float, float]
    speed: float

    @property
    def efficiency(self) -> np.ndarray:
        """``harvested / road_input``, ``(n,)``."""
        return self.harvested / self.road_input

    @property
    def optimum(self) -> tuple[float, float]:
        """``(value, harvested)`` at the largest harvested power among the design values."""
        k = int(np.argmax(self.harvested))
        return float(self.values[k]), float(self.harvested[k])


def tradeoff_study(system: CoupledSystem, parameter: str, values: Sequence[float], spectrum,
                   coherence, speed: float, grid: FrequencyGrid | None = None, *,
                   band: tuple[float, float] | None = None) -> TradeoffResult:
    """Sweep a design variable (see :func:`with_design`).

    Parameters
    ----------
    system : CoupledSystem
    parameter : str
    values : sequence of float
    spectrum, coherence : road spectrum and coherence model
    speed : float
        m/s.
    grid : FrequencyGrid, optional
        Frequencies of the integrals; default the log grid of ``hiirs.defaults``
        ``energy.tradeoff_points`` points over ``band``.
    band : tuple of float, optional
        Hz, for both the mean power and the RMS accelerations; default the grid's band
        (without a grid, ``hiirs.defaults`` ``frequency.band``).

    Returns
    -------
    TradeoffResult
    """
    from hiirs.road.tracks import wheel_positions_psd
    from hiirs.spectra import band_rms, response_psd

    grid, band = resolve_grid(grid, band, points="energy.tradeoff_points")
    vals = np.asarray(values, dtype=float)
    if vals.ndim != 1 or vals.size == 0:
        raise ConfigError("tradeoff.values", values, "a non-empty 1-D sequence of numbers")
    f = grid.f
    psd = wheel_positions_psd(system.mechanics, spectrum, coherence, speed, f)
    out = np.zeros((4, vals.size))
    for i, v in enumerate(vals):
        sys_i = with_design(system, parameter, float(v))
        resp = frequency_response(sys_i, grid)
        res = mean_power(power_spectra(sys_i, grid, psd, resp), band)
        acc = np.stack([outputs.transfer(resp, sys_i.mechanics, q) for q in COMFORT], axis=1)
        rms = band_rms(f, response_psd(acc, psd), band)
        out[:, i] = res.total_harvested, res.total_input, rms[0], rms[1]
    return TradeoffResult(parameter, readonly(vals), *(readonly(x) for x in out), band,
                          float(speed))
