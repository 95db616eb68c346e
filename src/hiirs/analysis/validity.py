"""Where the linear model holds: the frequency model against the nonlinear simulation.

For each road (ISO 8608 class and speed) the frequency-domain model of a configuration
(every check valve linearised at its ``operating_pressure_drop``, the accumulators at
their assumed mean pressures) and a time-domain simulation of the same configuration
with the nonlinear laws (one-way valves, polytropic gas), started from the static
operating point of the charged circuit (:mod:`hiirs.system.operating`), are put side
by side:

* ``harvested_power`` (W): the frequency model's mean electrical power
  (:func:`hiirs.energy.road_mean_power`) against the simulated mean;
* ``heave_acc_rms``, ``roll_acc_rms``: RMS over the configuration's analysis band, the
  frequency model's integral of the PSD against the simulated record's band RMS
  (:func:`hiirs.analysis.time_summary.summarize`);
* ``pressure[<node>]`` at every accumulator node and every chamber: the frequency
  model's assumed mean (an accumulator's ``mean_pressure``; the charge pressure
  elsewhere) against the simulated mean.

The road realisation is synthesised (seeded) over ``warmup + duration``; the first
``warmup`` seconds are the start-up transient and are left out. The run also reports
whether the mean pressures settled (the relative change of each accumulator's mean
pressure between the two halves of the window), the slowest (most negative) shaft
speed of each motor against what the valves' reverse leakage can drive backwards, and
the cavitation time.

The simulated side is a random estimate: each simulated value carries its statistical
error, the Student t 95 % half-width (:mod:`hiirs.analysis.ensemble`). With one seed it
comes from the compared window cut into ``windows`` consecutive pieces (batch means:
they stand in for independent records when each is long against the response's
correlation time; on a short window the pieces' band RMS also misses the harmonics
below one over their length, so the interval is then rough); with ``seeds > 1`` from
the independent realisations (seed, seed + 1, …), whose mean is then the simulated value.
A difference within that half-width is not resolved by the simulation.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hiirs import defaults
from hiirs.config.model import RoadSettings
from hiirs.output.provenance import unit_text
from hiirs.elements import element_type
from hiirs.energy import road_mean_power
from hiirs.errors import ConfigError, ModelError
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.analysis.road_response import road_response
from hiirs.system.physical import PhysicalModel
from hiirs.numerics.ode.driver import check_tolerances
from hiirs.numerics.ode.methods import DEFAULT_METHOD, METHODS
from hiirs.numerics.parallel import run_pool, run_serial
from hiirs.simulation.simulate import RoadInput, simulate
from hiirs.analysis.time_summary import DEFAULT_VAPOUR_PRESSURE, summarize
from hiirs.analysis.ensemble import INTERVAL, student_ci95, summary_values, window_values

__all__ = ["Comparison", "ValidityCase", "ValidityTable", "validate_linear", "CLASSES", "SPEEDS_KMH"]

#: the validity table's roads: ISO 8608 classes and speeds in km/h
CLASSES = ("B", "C")
SPEEDS_KMH = (36.0, 72.0, 108.0)


@dataclass(frozen=True)
class Comparison:
    """One quantity of the frequency model against the simulation.

    Parameters
    ----------
    name : str
        Catalogue name (``harvested_power``, ``heave_acc_rms``, ``pressure[<node>]``).
    unit : str
        SI unit.
    frequency : float
        The frequency-domain model's value.
    time : float
        The simulated value.
    time_ci95 : float
        Its statistical error: the Student t 95 % half-width (NaN when unknown).
    """

    name: str
    unit: str
    frequency: float
    time: float
    time_ci95: float = float("nan")

    @property
    def resolved(self) -> bool:
        """Whether the difference exceeds the simulation's statistical error."""
        return bool(abs(self.difference) > self.time_ci95)

    @property
    def difference(self) -> float:
        """``time − frequency``."""
        return self.time - self.frequency

    @property
    def relative(self) -> float:
        """``(time − frequency) / |frequency|`` (NaN for a zero reference)."""
        return self.difference / abs(self.frequency) if self.frequency else float("nan")


@dataclass(frozen=True)
class ValidityCase:
    """One road of the table.

    Parameters
    ----------
    road_class : str
    speed_kmh : float
    comparisons : tuple of Comparison
    settling : float
        Largest relative change of an accumulator's mean pressure between the two
        halves of the window.
    motor_min_speed : mapping
        Motor -> its lowest shaft speed over the run, rad/s.
    reverse_allowance : mapping
        Motor -> the backward speed the check valves' reverse leakage could drive at
        most (``Σ g_r · (p_max − p_min) · ω/Q``), rad/s.
    cavitation_time : float
        s in the window with some node below the vapour pressure.
    wall_time : float
        s of the simulation.
    n_rhs : int
        Right-hand side evaluations.
    """

    road_class: str
    speed_kmh: float
    comparisons: tuple[Comparison, ...]
    settling: float
    motor_min_speed: Mapping[str, float]
    reverse_allowance: Mapping[str, float]
    cavitation_time: float
    wall_time: float
    n_rhs: int

    def comparison(self, name: str) -> Comparison:
        """The comparison named ``name``.

        Parameters
        ----------
        name : str

        Returns
        -------
        Comparison
        """
        for c in self.comparisons:
            if c.name == name:
                return c
        raise KeyError(name)

    @property
    def turns_backwards(self) -> bool:
        """Whether some motor turned backwards beyond its reverse-leakage allowance."""
        return any(self.motor_min_speed[m] < -self.reverse_allowance[m] for m in self.motor_min_speed)


@dataclass(frozen=True)
class ValidityTable:
    """The validity table (see the module docstring).

    Parameters
    ----------
    config_name : str
    charge_pressure : float
        Pa.
    duration, warmup : float
        s of the compared window, s of start-up left out.
    seed : int
    rtol : float
        The integrator's tolerance.
    vapour_pressure : float
        Pa.
    cases : tuple of ValidityCase
    error_method : str
        Where the simulated values' statistical error comes from: ``"windows"`` or ``"seeds"``.
    error_samples : int
        Windows of the record, or seeds.
    integrator : str
        The simulation's integration method (:data:`hiirs.numerics.ode.methods.METHODS`).
    band : tuple of float, optional
        The RMS statistics' band, Hz (what a window must hold: :attr:`caveat`).
    """

    config_name: str
    charge_pressure: float
    duration: float
    warmup: float
    seed: int
    rtol: float
    vapour_pressure: float
    cases: tuple[ValidityCase, ...]
    error_method: str = "windows"
    error_samples: int = 4
    integrator: str = DEFAULT_METHOD
    band: tuple[float, float] | None = None

    @property
    def window_s(self) -> float:
        """Length of each record the interval is taken over, s (a window, or a seed's whole record)."""
        return self.duration / self.error_samples if self.error_method == "windows" else self.duration

    @property
    def caveat(self) -> str:
        """Why the interval understates the error (windows shorter than the period of the band's lower
        end: correlated, and without that end's content), or ``""``."""
        if self.error_method != "windows" or self.band is None or self.window_s * self.band[0] >= 1.0:
            return ""
        return (f"windows of {self.window_s:.3g} s are shorter than the period of the band's lower end "
                f"({1.0 / self.band[0]:.3g} s at {self.band[0]:g} Hz): the interval understates the error "
                "(a longer --duration or --seeds gives a sound one)")

    def to_dict(self) -> dict:
        """JSON-serialisable form, units under ``units``.

        Returns
        -------
        dict
        """
        units = {}
        cases = []
        for c in self.cases:
            units.update({k.name: k.unit for k in c.comparisons})
            cases.append({
                "road_class": c.road_class, "speed_kmh": c.speed_kmh,
                "frequency": {k.name: k.frequency for k in c.comparisons},
                "time": {k.name: k.time for k in c.comparisons},
                "difference": {k.name: k.difference for k in c.comparisons},
                "relative_difference": {k.name: k.relative for k in c.comparisons},
                "time_ci95": {k.name: _number(k.time_ci95) for k in c.comparisons},
                "resolved": {k.name: k.resolved for k in c.comparisons},
                "settling": c.settling, "motor_min_speed_rad_s": dict(c.motor_min_speed),
                "reverse_allowance_rad_s": dict(c.reverse_allowance), "turns_backwards": c.turns_backwards,
                "cavitation_time_s": c.cavitation_time, "wall_time_s": c.wall_time, "rhs_evaluations": c.n_rhs})
        return {"config": self.config_name, "charge_pressure_pa": self.charge_pressure,
                "duration_s": self.duration, "warmup_s": self.warmup, "seed": self.seed, "rtol": self.rtol,
                "integrator": self.integrator, "vapour_pressure_pa": self.vapour_pressure,
                "statistical_error": {"method": self.error_method, "samples": self.error_samples,
                                      "interval": INTERVAL, "window_s": self.window_s, "caveat": self.caveat},
                "units": {k: unit_text(u) for k, u in units.items()}, "cases": cases}

    def table(self) -> str:
        """The side-by-side table as plain text (one row per road and quantity).

        Returns
        -------
        str
        """
        lines = [f"{'road':<10}{'quantity':<26}{'unit':<9}{'frequency':>12}{'time':>12}{'±95 %':>11}"
                 f"{'difference':>12}{'rel. %':>9}"]
        for c in self.cases:
            road = f"{c.road_class} {c.speed_kmh:g}"
            for k in c.comparisons:
                lines.append(f"{road:<10}{k.name:<26}{k.unit:<9}{k.frequency:>12.5g}{k.time:>12.5g}"
                             f"{k.time_ci95:>11.3g}{k.difference:>12.4g}{100 * k.relative:>9.1f}")
            speeds = ", ".join(f"{m} {v:.3g} rad/s (allowance {c.reverse_allowance[m]:.3g})"
                               for m, v in c.motor_min_speed.items())
            lines.append(f"{road:<10}lowest motor speed: {speeds}; mean pressures settle to "
                         f"{100 * c.settling:.2f} %; cavitation {c.cavitation_time:.3g} s")
        lines.append(f"±95 %: the simulated value's statistical error, Student t over {self.error_samples} "
                     f"{'independent seeds' if self.error_method == 'seeds' else 'windows of the record'}")
        if self.caveat:
            lines.append(f"  NOTE: {self.caveat}")
        return "\n".join(lines)


def _number(v: float) -> float | None:
    return float(v) if np.isfinite(v) else None


def _assumed_pressures(system, charge: float) -> dict[str, float]:
    """Node -> the frequency model's assumed mean pressure (accumulator nodes and chambers)."""
    out = {}
    for sh in system.network.shunts:
        if "mean_pressure" in {f.name for f in element_type(sh.element).fields}:
            out[sh.node] = float(sh.element.mean_pressure)
    for port in system.network.ports:
        out.setdefault(port, charge)
    return out


def _reverse_allowance(system, sim) -> dict[str, float]:
    """Motor -> backward speed the valves' reverse leakage can drive at most, rad/s."""
    spread = float(sim.node_pressure.max() - sim.node_pressure.min())
    leak = sum(float(b.element.reverse_conductance) for b in system.network.branches
               if element_type(b.element).one_way)
    motors = {b.name: b.element for b in system.network.branches}
    return {m: leak * spread * float(motors[m].flow_to_speed) for m in sim.motor_names}


def _run(model: PhysicalModel, spectrum, coherence, speed: float, band, *, span: float, dt: float, seed: int,
         rtol: float, method: str):
    tracks = synthesize_wheel_tracks(spectrum, coherence, model.system.mechanics.wheel_positions, speed, span, dt,
                                     seed, band=band)
    # dt * n can round one ulp past warmup + duration (0.2 + 0.5): clip the grid to the span
    t_eval = np.minimum(dt * np.arange(int(round(span / dt)) + 1), span)
    return simulate(model, RoadInput.from_tracks(tracks), (0.0, span), t_eval, method=method, rtol=rtol, atol=rtol)


def _case(model: PhysicalModel, road: RoadSettings, band, road_class: str, speed_kmh: float, *, duration: float,
          warmup: float, seed: int, rtol: float, dt: float, vapour_pressure: float, seeds: int = 1,
          windows: int = 4, method: str = DEFAULT_METHOD) -> ValidityCase:
    system, charge = model.system, model.charge_pressure
    speed = kmh_to_ms(speed_kmh, "--speed")
    spectrum = road_spectrum(road, road_class)
    coherence = coherence_model(road)
    power_f = road_mean_power(system, spectrum, coherence, speed, band=band).total_harvested
    resp = road_response(system, spectrum, coherence, speed, band=band)
    run = dict(span=warmup + duration, dt=dt, rtol=rtol, method=method)
    sim = _run(model, spectrum, coherence, speed, band, seed=seed, **run)
    summ = summarize(sim, system, discard=warmup, band=band, linear=False, vapour_pressure=vapour_pressure)
    first = summary_values(summ)
    options = dict(discard=warmup, band=band, linear=False, vapour_pressure=vapour_pressure)
    if seeds > 1:       # independent realisations: their mean and its interval
        rows = [first] + [summary_values(summarize(_run(model, spectrum, coherence, speed, band, seed=seed + k, **run),
                                                   system, **options)) for k in range(1, seeds)]
        value = lambda key: student_ci95([r[key] for r in rows])[:2]                    # noqa: E731
    else:               # one record: its value, the interval from its windows (batch means), if it has enough
        try:
            rows = window_values(sim, system, n_windows=windows, **options)
        except ModelError:
            rows = []
        value = lambda key: (first[key], student_ci95([r[key] for r in rows])[1])     # noqa: E731
    comps = [Comparison("harvested_power", "W", float(power_f), *value("harvested_power")),
             Comparison("heave_acc_rms", "m/s**2", float(resp.heave_acc_rms), *value("heave_acc_rms"))]
    if system.mechanics.has_role("roll"):
        comps.append(Comparison("roll_acc_rms", "rad/s**2", float(resp.roll_acc_rms), *value("roll_acc_rms")))
    assumed = _assumed_pressures(system, charge)
    for node, p_assumed in assumed.items():
        comps.append(Comparison(f"pressure[{node}]", "Pa", p_assumed, *value(f"mean_pressure[{node}]")))
    keep = sim.t >= warmup - 1e-9
    half = np.count_nonzero(keep) // 2
    settle = 0.0
    for sh in system.network.shunts:
        if sh.node in assumed and sh.node not in system.network.ports:
            p = sim.node_pressure[keep, sim.node_names.index(sh.node)]
            a, b = p[:half].mean(), p[half:].mean()
            settle = max(settle, abs(b - a) / abs(b))
    min_speed = {m: float(sim.motor_speed[:, k].min()) for k, m in enumerate(sim.motor_names)}
    return ValidityCase(road_class, float(speed_kmh), tuple(comps), float(settle), MappingProxyType(min_speed),
                        MappingProxyType(_reverse_allowance(system, sim)), float(summ.cavitation_time), sim.wall_time, sim.n_rhs)


def _case_task(task) -> tuple[int, ValidityCase]:
    """One road of :func:`validate_linear` (a picklable task of its process pool)."""
    k, model, road, band, cls, v, options = task
    return k, _case(model, road, band, cls, v, **options)


def validate_linear(model: PhysicalModel, road: RoadSettings, band: tuple[float, float], *,
                    classes: Sequence[str] = CLASSES, speeds_kmh: Sequence[float] = SPEEDS_KMH,
                    duration: float = 16.0, warmup: float = 2.0, seed: int = 1, rtol: float = 1e-4,
                    dt: float | None = None, vapour_pressure: float = DEFAULT_VAPOUR_PRESSURE,
                    progress: Callable[[str], None] | None = None, seeds: int = 1,
                    windows: int = 4, method: str = DEFAULT_METHOD, workers: int = 1) -> ValidityTable:
    """The frequency model against the nonlinear simulation on every road.

    Parameters
    ----------
    model : PhysicalModel
        Charged (nonlinear laws, :func:`hiirs.config.build_model`; the ``physical_hiirs``
        preset for the rectifier). Its system is the frequency model.
    road : RoadSettings
        The roads' waviness, coherence and track (``cfg.road``).
    band : tuple of float
        Analysis band in Hz (``cfg.analysis.band``).
    classes : sequence of str
        ISO 8608 classes.
    speeds_kmh : sequence of float
        Speeds in km/h.
    duration : float
        Compared window, s (> 0).
    warmup : float
        Start-up left out, s (>= 0).
    seed : int
        Seed of the road synthesis (the same realisation for every case of one class).
    rtol : float
        Tolerance of the integrator (relative, and absolute in state scales).
    dt : float or None
        Road sample and output step, s (None: the default ``simulation.output_step``).
    vapour_pressure : float
        Pa absolute, for the cavitation time.
    progress : callable, optional
        Called with a line of text after each road.
    seeds : int
        Road realisations (``seed``, ``seed + 1`` …): with more than one, each simulated
        value is their mean and its statistical error their Student t interval.
    windows : int
        With one seed, the compared window is cut into this many pieces (>= 2) for the
        statistical error (batch means).
    method : str
        Integrator of the simulations, one of :data:`hiirs.numerics.ode.methods.METHODS`
        (``"RadauIIA-numba"``: the compiled engine, same steps as the default).
    workers : int
        Local processes the roads are simulated on (:func:`hiirs.numerics.parallel.run_pool`;
        1: in this process). The table is the same whatever the number.

    Returns
    -------
    ValidityTable

    Raises
    ------
    ConfigError
        For a bad duration, warm-up, tolerance or method.
    ModelError
        For a model with the linear laws.
    """
    for key, value, ok, expected in (("--duration", duration, duration > 0, "a duration > 0 s"),
                                     ("--warmup", warmup, warmup >= 0, "a start-up interval >= 0 s"),
                                     ("--seeds", seeds, seeds >= 1 and seeds == int(seeds), "a whole number >= 1"),
                                     ("--windows", windows, windows >= 2 and windows == int(windows),
                                      "a whole number >= 2"),
                                     ("--workers", workers, workers >= 1 and workers == int(workers),
                                      "a whole number >= 1")):
        if not (np.isfinite(value) and ok):
            raise ConfigError(key, value, expected)
    check_tolerances(rtol, rtol, keys=("--rtol", "--rtol"))   # the runs' atol is rtol: every integrator's range
    if method not in METHODS:
        raise ConfigError("--method", method, f"one of {list(METHODS)}")
    if model.linear:
        raise ModelError("validate_linear: the model's laws are linear (build it with a charge pressure)")
    dt = float(defaults.get("simulation.output_step")) if dt is None else dt
    options = dict(duration=duration, warmup=warmup, seed=seed, rtol=rtol, dt=dt, vapour_pressure=vapour_pressure,
                   seeds=int(seeds), windows=int(windows), method=method)
    roads = [(cls, v) for cls in classes for v in speeds_kmh]
    cases: list = [None] * len(roads)

    def done(k: int, case: ValidityCase) -> None:
        cases[k] = case
        if progress is not None:
            cls, v = roads[k]
            progress(f"Class {cls} at {v:g} km/h: {warmup + duration:g} s simulated"
                     + (f" for each of {seeds} seeds" if seeds > 1 else ""))

    tasks = [(k, model, road, band, cls, v, options) for k, (cls, v) in enumerate(roads)]
    if workers > 1 and len(tasks) > 1:
        run_pool(tasks, done, _case_task, min(int(workers), len(tasks)))
    else:
        run_serial(tasks, done, _case_task)
    return ValidityTable(model.name, model.charge_pressure, float(duration), float(warmup), int(seed), float(rtol),
                         float(vapour_pressure), tuple(cases), "seeds" if seeds > 1 else "windows",
                         int(seeds) if seeds > 1 else int(windows), str(method),
                         (float(band[0]), float(band[1])))
