"""The summary of a simulated run: RMS accelerations, mean powers and pressures, valves, cavitation.

Every statistic is taken over the window after a stated start-up interval
(``discard``), on the output samples (a uniform grid):

* ``heave_acc_rms``, ``roll_acc_rms``, ``pitch_acc_rms`` (the roles the vehicle has) and
  the ISO 2631-1 weighted ``heave_acc_rms_wk``, ``roll_acc_rms_we``,
  ``pitch_acc_rms_we``. As the frequency model's statistics
  (:mod:`hiirs.analysis.road_response`) integrate ``|W(f)|² S(f)`` over the analysis
  band, these sum ``|W(f_k)|²`` times the one-sided periodogram of the window over the
  harmonics ``f_k`` inside the band (:func:`band_rms`); by Parseval, with the whole band
  and no weighting this is the RMS of the signal about its mean. The weightings are
  those of :func:`hiirs.comfort.weighting` (Wk heave, We roll and pitch).
* ``harvested_power``: the mean electrical power of every motor, and their sum.
* ``pressure[<node>]``: the mean of each node pressure (absolute for the nonlinear laws,
  deviations from the operating point for the linear ones).
* valve switches: a check valve (element type ``check_valve``) is open while its
  pressure drop exceeds its cracking pressure; a switch is a change between open and
  closed from one output sample to the next (faster chatter is not seen).
* cavitation time: how long the lowest node pressure is below the oil's vapour pressure
  (absolute pressures only; the line-internal pressures are not nodes).
* reverse-rotation time: how long each motor's shaft speed is negative.
* the energy balance, when the caller computed one (any value with ``to_dict()``).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from types import MappingProxyType

import numpy as np

from hiirs.comfort import weighting
from hiirs.elements import element_type
from hiirs.errors import ConfigError, ModelError
from hiirs.outputs import statistic_name, unit_of
from hiirs.spectra import check_band

__all__ = ["DEFAULT_VAPOUR_PRESSURE", "WEIGHTING_OF_ROLE", "SimulationSummary", "band_rms", "summarize",
           "check_valve_states", "check_window"]

#: Vapour pressure of a mineral hydraulic oil, Pa absolute: a stated assumption (the
#: configuration has no such field); below it the oil boils (air comes out of solution
#: at higher pressures, which this criterion does not count).
DEFAULT_VAPOUR_PRESSURE = 1.0e3
#: the ISO 2631-1 weighting applied to each body role's acceleration
WEIGHTING_OF_ROLE = {"heave": "Wk", "roll": "We", "pitch": "We"}
#: relative tolerance on the spacing of the output times
_UNIFORM_RTOL = 1e-6


def band_rms(x: np.ndarray, dt: float, band: tuple[float, float] | None = None,
             weighting_name: str | None = None) -> float:
    """RMS of a sampled signal over a band, optionally ISO 2631-1 weighted, from its spectrum.

    Parameters
    ----------
    x : array_like
        ``(n,)`` samples at the step ``dt``.
    dt : float
        s.
    band : tuple of float, optional
        ``(f_lo, f_hi)`` Hz; harmonics ``k/(n dt)`` inside it are summed (default: every
        harmonic above 0, i.e. the RMS about the mean).
    weighting_name : str, optional
        ``"Wk"``, ``"We"`` … (:func:`hiirs.comfort.weighting`).

    Returns
    -------
    float
    """
    x = np.asarray(x, dtype=np.float64)
    n = x.size
    if n < 2:
        raise ModelError(f"band_rms: got {n} samples, expected at least 2")
    spec = np.fft.rfft(x - x.mean())
    f = np.fft.rfftfreq(n, dt)
    power = 2.0 * np.abs(spec) ** 2 / n ** 2
    power[0] /= 2.0
    if n % 2 == 0:
        power[-1] /= 2.0
    keep = f > 0 if band is None else (f >= band[0]) & (f <= band[1])
    if weighting_name is not None:
        power = power * np.abs(weighting(f, weighting_name)) ** 2
    return float(np.sqrt(power[keep].sum()))


def check_window(key: str, duration: float, dt: float) -> None:
    """A one-line :class:`ConfigError` naming ``key`` unless the summarised window spans at least two
    output steps (the statistics' least; a command checks it before it simulates).

    Parameters
    ----------
    key : str
        The option or entry of the duration.
    duration : float
        The window after the start-up, s.
    dt : float
        The output step, s.
    """
    if duration < 2 * dt:
        raise ConfigError(key, duration, f"at least two output steps (2 dt = {2 * dt:g} s)")


def _uniform_step(t: np.ndarray) -> float:
    if t.size < 2:
        raise ModelError(f"summary: got {t.size} samples after the start-up interval, expected at least 2")
    d = np.diff(t)
    if not np.allclose(d, d[0], rtol=_UNIFORM_RTOL, atol=0):
        raise ModelError("summary: the output times are not uniformly spaced (simulate with a uniform t_eval)")
    return float(d[0])


@dataclass(frozen=True)
class ValveState:
    """Open/closed samples of one check valve.

    Parameters
    ----------
    name : str
    open : numpy.ndarray
        ``(nt,)`` bool.
    """

    name: str
    open: np.ndarray

    @property
    def switches(self) -> int:
        """Open↔closed transitions between consecutive samples."""
        return int(np.count_nonzero(self.open[1:] != self.open[:-1]))


def check_valve_states(sim, network, linear: bool) -> tuple[ValveState, ...]:
    """Each check valve's open state on the output samples.

    A branch is a check valve when its element type declares ``one_way``; it is open
    while ``Δp > cracking_pressure``. With the linear laws the pressures are deviations
    and the valve's operating pressure drop is added back.

    Parameters
    ----------
    sim : Simulation
    network : Network
    linear : bool
        Whether ``sim`` used the linear laws.

    Returns
    -------
    tuple of ValveState
    """
    out = []
    for b in network.branches:
        if not element_type(b.element).one_way:
            continue
        el = b.element
        dp = sim.node_pressure[:, network.node_index(b.inlet)] - sim.node_pressure[:, network.node_index(b.outlet)]
        if linear:
            dp = dp + float(el.operating_pressure_drop)
        out.append(ValveState(b.name, dp > float(el.cracking_pressure)))
    return tuple(out)


def _frozen(d: Mapping) -> Mapping:
    return MappingProxyType(dict(d))


@dataclass(frozen=True)
class SimulationSummary:
    """What a simulated run amounts to (see the module docstring for each quantity).

    Parameters
    ----------
    window : tuple of float
        First and last time of the window, s.
    band : tuple of float or None
        Band of the RMS statistics, Hz (None: every harmonic).
    values : mapping
        Catalogue statistic -> value: ``heave_acc_rms``, ``heave_acc_rms_wk``,
        ``roll_acc_rms``, ``roll_acc_rms_we`` (…), ``harvested_power`` (W, all motors).
    mean_pressure : mapping
        ``pressure[<node>]`` -> mean pressure, Pa.
    absolute_pressure : bool
        Whether the pressures are absolute (nonlinear laws) or deviations (linear).
    harvested_power_by_motor : mapping
        Motor -> mean electrical power, W.
    valve_switches : mapping
        Check valve -> open/closed transitions.
    cavitation_time : float or None
        s with the lowest node pressure below ``vapour_pressure`` (None for deviations).
    cavitation_time_by_node : mapping
        Node -> s below ``vapour_pressure`` (empty for deviations).
    reverse_rotation_time : mapping
        Motor -> s with a negative shaft speed.
    vapour_pressure : float
        Pa absolute.
    energy : object or None
        An energy balance with ``to_dict()``, when computed.
    """

    window: tuple[float, float]
    band: tuple[float, float] | None
    values: Mapping[str, float]
    mean_pressure: Mapping[str, float]
    absolute_pressure: bool
    harvested_power_by_motor: Mapping[str, float]
    valve_switches: Mapping[str, int]
    cavitation_time: float | None
    cavitation_time_by_node: Mapping[str, float]
    reverse_rotation_time: Mapping[str, float]
    vapour_pressure: float
    energy: object | None = field(default=None, compare=False)

    def to_dict(self) -> dict:
        """Plain-Python summary (JSON-serialisable).

        Returns
        -------
        dict
            ``values`` and ``mean_pressure`` under catalogue names with their units in
            ``units``; the other entries carry their unit in the key (``_s``, ``_w``,
            ``_pa``, ``_hz``).
        """
        units = {name: unit_of(name) for name in self.values}
        units.update({name: "Pa" for name in self.mean_pressure})
        return {
            "window_s": list(self.window),
            "band_hz": None if self.band is None else list(self.band),
            "values": dict(self.values),
            "mean_pressure": dict(self.mean_pressure),
            "units": units,
            "pressures": "absolute" if self.absolute_pressure else "deviation from the operating point",
            "harvested_power_by_motor_w": dict(self.harvested_power_by_motor),
            "valve_switches": dict(self.valve_switches),
            "cavitation_time_s": self.cavitation_time,
            "cavitation_time_by_node_s": dict(self.cavitation_time_by_node),
            "reverse_rotation_time_s": dict(self.reverse_rotation_time),
            "vapour_pressure_pa": self.vapour_pressure,
            "energy": None if self.energy is None else self.energy.to_dict(),
        }


def summarize(sim, system, *, discard: float, band: tuple[float, float] | None = None, linear: bool = True,
              vapour_pressure: float = DEFAULT_VAPOUR_PRESSURE, energy: object | None = None) -> SimulationSummary:
    """Summarise a simulation after a start-up interval.

    Parameters
    ----------
    sim : Simulation
        Output times uniformly spaced.
    system : CoupledSystem
        The system simulated (roles of its mechanics, element types of its network).
    discard : float
        Start-up interval left out, s from the first output time.
    band : tuple of float, optional
        Band of the RMS statistics, Hz (the frequency model's ``analysis.band``).
    linear : bool
        Whether the run used the linear laws (pressures are then deviations: no
        cavitation time, and the check valves' operating pressure drop is added back).
    vapour_pressure : float
        Pa absolute.
    energy : object, optional
        An energy balance with ``to_dict()`` (default: the balance of ``sim.energy``
        over the window, when the run recorded one: ``simulate(..., energy=True)``).

    Returns
    -------
    SimulationSummary

    Raises
    ------
    ModelError
        For fewer than 2 samples after ``discard`` or non-uniform output times.
    """
    if not (np.isfinite(discard) and discard >= 0):
        raise ModelError(f"summary: discard = {discard!r}, expected a start-up interval >= 0 s")
    if band is not None:
        band = check_band("band", band)
    keep = sim.t >= sim.t[0] + discard - 1e-9 * max(1.0, abs(sim.t[0]))
    t = sim.t[keep]
    dt = _uniform_step(t)
    mech, net = system.mechanics, system.network
    values: dict[str, float] = {}
    for role, wname in WEIGHTING_OF_ROLE.items():
        if not mech.has_role(role):
            continue
        a = sim.acceleration[keep, mech.role_index(role)]
        values[statistic_name(f"{role}_acc", "rms")] = band_rms(a, dt, band)
        values[statistic_name(f"{role}_acc", f"rms_{wname.lower()}")] = band_rms(a, dt, band, wname)
    power = {m: float(sim.electrical_power[keep, k].mean()) for k, m in enumerate(sim.motor_names)}
    values["harvested_power"] = float(sum(power.values()))
    p = sim.node_pressure[keep]
    mean_p = {f"pressure[{n}]": float(p[:, k].mean()) for k, n in enumerate(sim.node_names)}
    valves = {v.name: ValveState(v.name, v.open[keep]).switches for v in check_valve_states(sim, net, linear)}
    if linear:
        cav, cav_nodes = None, {}
    else:
        below = p < vapour_pressure
        cav = float(np.count_nonzero(below.any(axis=1)) * dt)
        cav_nodes = {n: float(np.count_nonzero(below[:, k]) * dt) for k, n in enumerate(sim.node_names)}
    if energy is None and getattr(sim, "energy", None) is not None:
        energy = sim.energy.balance(float(t[0]), float(t[-1]))
    reverse = {m: float(np.count_nonzero(sim.motor_speed[keep, k] < 0) * dt) for k, m in enumerate(sim.motor_names)}
    return SimulationSummary((float(t[0]), float(t[-1])), band, _frozen(values), _frozen(mean_p), not linear,
                             _frozen(power), _frozen(valves), cav, _frozen(cav_nodes), _frozen(reverse),
                             float(vapour_pressure), energy)
