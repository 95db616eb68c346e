"""One run of a simulation campaign: a design on a seeded road, reduced to its statistics.

A run synthesises the ISO 8608 road (class, speed, seed) over ``warmup + duration``,
starts from the static state over the road's initial elevation (or level), integrates
the physical model and summarises the window after the warm-up
(:func:`hiirs.analysis.time_summary.summarize`): RMS and ISO 2631-1 weighted
accelerations, harvested power, mean pressures, cavitation and reverse-rotation time
and the energy balance's relative residual; beside them, from the recorded states, the
band RMS of each cylinder's travel and of each tyre's dynamic load. A run that fails
(an accumulator empties, the integrator gives up) keeps its place: every value NaN, not
converged, with the reason.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field

import numpy as np

from hiirs import defaults
from hiirs.analysis.ensemble import summary_values
from hiirs.analysis.time_summary import DEFAULT_VAPOUR_PRESSURE, band_rms, summarize
from hiirs.errors import HiirsError
from hiirs.numerics.ode.methods import OWN_METHOD
from hiirs.road.speed import kmh_to_ms
from hiirs.simulation.inputs import SynthesisedRoad
from hiirs.simulation.simulate import simulate

__all__ = ["RunSettings", "RunResult", "run_values", "start_state", "run_case", "STARTS"]

#: where a run starts: the static state over the road's initial elevation, or the level road's
STARTS = ("road", "level")


@dataclass(frozen=True)
class RunSettings:
    """How each run of a campaign is simulated (plain, picklable data).

    Parameters
    ----------
    duration : float
        Summarised window, s.
    warmup : float
        Start-up simulated first and left out, s.
    dt : float
        Road sample and output step, s (default ``simulation.output_step``, :mod:`hiirs.defaults`).
    seeds : tuple of int
        Road realisations of each design and road.
    method : str
        Integrator (:func:`hiirs.simulation.simulate.simulate`).
    rtol, atol : float
        Tolerances.
    start : str
        ``"road"`` or ``"level"`` (:data:`STARTS`).
    linear : bool
        The linearised laws instead of the nonlinear ones.
    charge_pressure : float or None
        Pa absolute (None: the configuration's accumulators' common mean pressure).
    energy : bool
        Integrate the energy balance (its residual is a column; the compiled step loop
        runs only without it).
    max_residual : float
        Largest relative energy residual of a converged run.
    vapour_pressure : float
        Pa absolute, for the cavitation time.
    """

    duration: float = 2.0
    warmup: float = 0.5
    dt: float = field(default_factory=lambda: float(defaults.get("simulation.output_step")))
    seeds: tuple[int, ...] = (0,)
    method: str = OWN_METHOD
    rtol: float = 1e-5
    atol: float = 1e-5
    start: str = "road"
    linear: bool = False
    charge_pressure: float | None = None
    energy: bool = True
    max_residual: float = 1e-3
    vapour_pressure: float = DEFAULT_VAPOUR_PRESSURE


@dataclass(frozen=True)
class RunResult:
    """What one run gives.

    Parameters
    ----------
    values : mapping
        Statistic name -> value (NaN for a failed run).
    converged : bool
        The run completed (and, with the energy balance, its residual is within
        :attr:`RunSettings.max_residual`).
    reason : str
        Why it did not converge ("" when it did).
    """

    values: Mapping[str, float]
    converged: bool
    reason: str


def run_values(sim, system, road, *, discard: float, band, linear: bool, vapour_pressure: float) -> dict[str, float]:
    """The statistics of a run: the summary's and the band RMS of travel and tyre load.

    Parameters
    ----------
    sim : Simulation
    system : CoupledSystem
    road : input of :mod:`hiirs.simulation.inputs`
        ``road(t) -> [ξ, ξ̇]``.
    discard : float
        s left out.
    band : tuple of float
        Hz.
    linear : bool
    vapour_pressure : float
        Pa.

    Returns
    -------
    dict
        :func:`hiirs.analysis.ensemble.summary_values` with ``travel[<cylinder>]_rms`` (m)
        and ``tyre_load[<road>]_rms`` (N).
    """
    summ = summarize(sim, system, discard=discard, band=band, linear=linear, vapour_pressure=vapour_pressure)
    out = summary_values(summ)
    mech = system.mechanics
    keep = sim.t >= sim.t[0] + discard - 1e-9 * max(1.0, abs(sim.t[0]))
    dt = float(sim.t[1] - sim.t[0])
    for cyl in mech.cylinders:
        out[f"travel[{cyl.name}]_rms"] = band_rms(sim.displacement[keep] @ np.asarray(cyl.kinematics), dt, band)
    u = np.asarray(road(sim.t[keep]))
    n_road = len(mech.road_names)
    for j, name in enumerate(mech.road_names):
        w, kt, ct = mech.tyre(name)
        load = kt * (u[j] - sim.displacement[keep, w]) + ct * (u[n_road + j] - sim.velocity[keep, w])
        out[f"tyre_load[{name}]_rms"] = band_rms(load, dt, band)
    return out


def start_state(model, road, start: str, t0: float = 0.0) -> np.ndarray:
    """The initial state of a run: static over the road's elevation at ``t0``, or level.

    Parameters
    ----------
    model : PhysicalModel
    road : input of :mod:`hiirs.simulation.inputs`
    start : str
        ``"road"`` or ``"level"``.
    t0 : float
        s.

    Returns
    -------
    numpy.ndarray
    """
    if start == "level":
        return model.initial_state
    n = len(model.system.mechanics.road_names)
    return model.static_state(np.asarray(road(t0), dtype=np.float64)[:n])


def run_case(model, cfg, road_class: str, speed_kmh: float, seed: int, settings: RunSettings,
             names, *, band: tuple[float, float] | None = None) -> RunResult:
    """One run of a design on a seeded road (a failure is a result, never an exception).

    Parameters
    ----------
    model : PhysicalModel
    cfg : Config
        The design's configuration (road settings, analysis band).
    road_class : str
    speed_kmh : float
    seed : int
    settings : RunSettings
    names : sequence of str
        The statistics wanted (NaN where the run has none of that name).
    band : tuple of float, optional
        Band of the RMS statistics, Hz (default the configuration's ``analysis.band``).

    Returns
    -------
    RunResult
    """
    band = tuple(cfg.analysis.band) if band is None else tuple(band)
    try:
        mech = model.system.mechanics
        span = settings.warmup + settings.duration
        road = SynthesisedRoad.from_config(cfg, mech, road_class, kmh_to_ms(speed_kmh, "metrics.roads.speed_kmh"),
                                           span, seed, settings.dt)
        t = np.minimum(settings.dt * np.arange(int(round(span / settings.dt)) + 1), span)
        sim = simulate(model, road, (0.0, span), t, method=settings.method, rtol=settings.rtol,
                       atol=settings.atol, max_step=road.max_step, energy=settings.energy,
                       initial_state=start_state(model, road, settings.start))
        found = run_values(sim, model.system, road, discard=settings.warmup, band=band, linear=model.linear,
                           vapour_pressure=settings.vapour_pressure)
    except (HiirsError, ArithmeticError, ValueError, np.linalg.LinAlgError) as exc:
        return RunResult({n: math.nan for n in names}, False, f"{type(exc).__name__}: {exc}")
    values = {n: float(found.get(n, math.nan)) for n in names}
    residual = found.get("energy_residual", math.nan)
    if settings.energy and not residual <= settings.max_residual:
        return RunResult(values, False, f"energy residual {residual:.3g} above {settings.max_residual:g}")
    return RunResult(values, True, "")
