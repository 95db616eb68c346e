"""Simulation campaigns: sweep metrics from the nonlinear simulation (``metrics.linearisation = "simulation"``).

Every design is simulated on every road (``metrics.roads``) with every seed of the
``[simulation]`` table (:class:`hiirs.analysis.campaign_run.RunSettings`): designs ×
roads × seeds runs, in the sweep's chunks, on its back ends (in this process, local
processes, Dask), resumable chunk by chunk. Each design's row holds, per road, every
statistic as ``<name>_mean`` and ``<name>_ci95`` (the Student t 95 % half-width over the
seeds, :mod:`hiirs.analysis.ensemble`; NaN with one seed): the metrics asked for, then
``mean_pressure[<node>]`` (Pa), ``cavitation_time`` (s), ``reverse_rotation_time[<motor>]``
(s) and ``energy_residual`` (the energy balance's relative residual); then
``converged`` (1 when every run completed within the residual bound), ``runs_failed``
and ``failure`` (the reasons, ``seed <n>: …``). A run that fails keeps its place: its
values are NaN and left out of the means; a design that cannot be built fails all its runs.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from hiirs import defaults
from hiirs.analysis.campaign_run import STARTS, RunResult, RunSettings, run_case
from hiirs.analysis.ensemble import BYTES_PER_SEED, statistic_unit, student_ci95
from hiirs.analysis.time_summary import check_window
from hiirs.config import Config, build_model, with_overrides
from hiirs.config.plausible import check_physical
from hiirs.config.vehicle import vehicle_mechanics
from hiirs.elements import element_type
from hiirs.errors import ConfigError, HiirsError
from hiirs.numerics.ode.driver import check_tolerances
from hiirs.numerics.ode.methods import METHODS, default_method
from hiirs.output.guards import check_memory
from hiirs.sweep.keys import check_keys, int_value, si_value
from hiirs.sweep.metrics import is_modal

__all__ = ["SIMULATED_STATISTICS", "CONVERGED", "RUNS_FAILED", "FAILURE", "parse_simulation", "simulated_columns",
           "simulated_unit", "check_simulated", "simulated_metrics"]

#: Column: 1 where every run of the design on the road converged.
CONVERGED = "converged"
#: Column: runs of the design on the road that did not converge.
RUNS_FAILED = "runs_failed"
#: Text column: why (``seed <n>: <reason>``, ``|`` between runs; empty when none failed).
FAILURE = "failure"
#: Statistics the simulation gives beside the catalogue's accelerations, travel and tyre load.
SIMULATED_STATISTICS = ("harvested_power",)
#: bytes per output sample of one run: the states, the outputs, the road record, the summary
_BYTES_PER_SAMPLE = 8.0e3
_KEYS = {"duration", "warmup", "dt", "seeds", "seed", "method", "rtol", "atol", "start", "laws", "charge_pressure",
         "energy", "max_residual", "vapour_pressure"}


def _number(table: Mapping, name: str, default: float, unit: str, bound: str = "positive") -> float:
    if name not in table:
        return float(default)
    v = table[name]
    if isinstance(v, bool) or not isinstance(v, (int, float, str)):
        raise ConfigError(f"simulation.{name}", v, f"a number in {unit}")
    out = si_value(f"simulation.{name}", v, unit, bound)
    if not math.isfinite(out):
        raise ConfigError(f"simulation.{name}", v, f"a finite number in {unit}")
    return out


def _pressure(table: Mapping, name: str, default: float) -> float:
    """An absolute pressure within the commands' bounds (``hiirs simulate --charge-pressure``)."""
    return check_physical(f"simulation.{name}", _number(table, name, default, "Pa"), "pressure", table.get(name))


def _choice(table: Mapping, name: str, default, choices) -> str:
    v = table.get(name, default)
    if v not in choices:
        raise ConfigError(f"simulation.{name}", v, f"one of {list(choices)}")
    return v


def parse_simulation(table, config: Config) -> RunSettings:
    """The ``[simulation]`` table of a campaign.

    Parameters
    ----------
    table : mapping
        ``duration``, ``warmup``, ``dt`` (s), ``seeds`` (count) from ``seed``, ``method``,
        ``rtol``, ``atol``, ``start`` ("road", "level"), ``laws`` ("nonlinear", "linear"),
        ``charge_pressure``, ``energy``, ``max_residual``, ``vapour_pressure``.
    config : Config
        The base configuration (a charge pressure for the nonlinear laws).

    Returns
    -------
    RunSettings
    """
    if not isinstance(table, Mapping):
        raise ConfigError("simulation", table, "a table")
    check_keys(table, "simulation", _KEYS)
    duration, warmup = _number(table, "duration", 2.0, "s"), _number(table, "warmup", 0.5, "s", "nonnegative")
    default_dt = float(defaults.get("simulation.output_step"))
    dt = _number(table, "dt", default_dt, "s")
    steps = (duration + warmup) / dt
    if not (steps >= 8 and abs(steps - round(steps)) <= 1e-9 * steps):
        raise ConfigError("simulation.dt", dt, f"a step dividing warmup + duration ({duration + warmup:g} s) into "
                          "a whole number (>= 8) of steps (the road record's period)")
    check_window("simulation.duration", duration, dt)
    # the key the size comes from: a step below its default, else the longer of warmup and duration
    key, value = ("simulation.dt", dt) if dt < default_dt else \
        ("simulation.warmup", warmup) if warmup > duration else ("simulation.duration", duration)
    check_memory((duration + warmup) / dt * _BYTES_PER_SAMPLE, "the simulated states of one run", key, value,
                 "a larger simulation.dt" if key == "simulation.dt" else f"a shorter {key} or a larger simulation.dt")
    n, first = int_value(table, "simulation", "seeds", 1, 1), int_value(table, "simulation", "seed", 0, 0)
    check_memory(n * BYTES_PER_SEED, "the runs of one design's seeds", "simulation.seeds", n, "fewer seeds")
    rtol, atol = _number(table, "rtol", 1e-5, "1"), _number(table, "atol", 1e-5, "1")
    check_tolerances(rtol, atol, keys=("simulation.rtol", "simulation.atol"))   # every integrator's range
    if not atol < 1:
        raise ConfigError("simulation.atol", atol, "a tolerance in (0, 1)")
    energy = table.get("energy", True)
    if not isinstance(energy, bool):
        raise ConfigError("simulation.energy", energy, "true or false")
    linear = _choice(table, "laws", "nonlinear", ("nonlinear", "linear")) == "linear"
    charge = None if "charge_pressure" not in table else _pressure(table, "charge_pressure", 0.0)
    if linear and charge is not None:
        raise ConfigError("simulation.charge_pressure", table["charge_pressure"],
                          "no charge pressure with laws = 'linear'")
    settings = RunSettings(duration, warmup, dt, tuple(range(first, first + n)),
                           _choice(table, "method", default_method(), METHODS), rtol, atol,
                           _choice(table, "start", "road", STARTS), linear, charge, energy,
                           _number(table, "max_residual", 1e-3, "1"), _pressure(table, "vapour_pressure", 1e3))
    try:
        build_model(config, linear=linear, charge_pressure=charge)
    except ConfigError as exc:
        raise ConfigError("simulation.charge_pressure", table.get("charge_pressure"), exc.expected) from None
    return settings


def _motors(config: Config) -> list[str]:
    return [b.name for b in config.network.branches if element_type(b.element).harvests]


def check_simulated(config: Config, names, roads, coherence) -> None:
    """What a campaign needs: statistics the simulation gives, roads, the configuration's coherence.

    Parameters
    ----------
    config : Config
    names : sequence of str
        ``metrics.names`` (catalogue names, already checked).
    roads : sequence of RoadCase
    coherence : str or None
        ``metrics.coherence``.
    """
    cyl = [c for c, _ in config.cylinders]
    mech = vehicle_mechanics(config.vehicle)
    allowed = set(SIMULATED_STATISTICS) | {f"travel[{c}]_rms" for c in cyl} | \
        {f"tyre_load[{r}]_rms" for r in mech.road_names}
    for role, w in (("heave", "wk"), ("roll", "we"), ("pitch", "we")):
        if mech.has_role(role):
            allowed |= {f"{role}_acc_rms", f"{role}_acc_rms_{w}"}
    for j, m in enumerate(names):
        if is_modal(m) or m not in allowed:
            raise ConfigError(f"metrics.names.{j}", m, "a statistic of the simulation with metrics.linearisation = "
                              f"'simulation', one of {sorted(allowed)}")
    if not roads:
        raise ConfigError("metrics.roads", [], "at least one road for a simulation campaign")
    if coherence is not None:
        raise ConfigError("metrics.coherence", coherence, "no coherence with metrics.linearisation = 'simulation' "
                          "(the simulated road takes the configuration's road.coherence)")


def _statistics(config: Config, names) -> list[str]:
    return [*names, *(f"mean_pressure[{n}]" for n in config.network.all_nodes), "cavitation_time",
            *(f"reverse_rotation_time[{m}]" for m in _motors(config)), "energy_residual"]


def simulated_columns(config: Config, names) -> tuple[str, ...]:
    """The columns of a campaign (each once per road).

    Parameters
    ----------
    config : Config
    names : sequence of str

    Returns
    -------
    tuple of str
    """
    return tuple(f"{s}_{k}" for s in _statistics(config, names) for k in ("mean", "ci95")) + \
        (CONVERGED, RUNS_FAILED, FAILURE)


def simulated_unit(name: str) -> str | None:
    """The unit of a campaign column (without its road suffix).

    Parameters
    ----------
    name : str

    Returns
    -------
    str or None
    """
    if name in (CONVERGED, RUNS_FAILED):
        return "1"
    if name == FAILURE:
        return None
    return statistic_unit(name.rsplit("_", 1)[0])


def _row(results: list[RunResult], stats, seeds) -> dict:
    row = {}
    for s in stats:
        mean, half, _ = student_ci95([r.values[s] for r in results])
        row[f"{s}_mean"], row[f"{s}_ci95"] = mean, half
    bad = [(seed, r.reason) for seed, r in zip(seeds, results) if not r.converged]
    row[CONVERGED], row[RUNS_FAILED] = float(not bad), float(len(bad))
    row[FAILURE] = " | ".join(f"seed {seed}: {why}" for seed, why in bad)
    return row


def simulated_metrics(config: Config, keys, values, metrics, roads, band, settings: RunSettings) -> Mapping:
    """Every campaign column of every design (see the module docstring).

    Parameters
    ----------
    config : Config
    keys : sequence of str
    values : array_like, shape (n_design, len(keys))
    metrics : sequence of str
    roads : tuple of RoadCase
    band : tuple of float
        Hz.
    settings : RunSettings or None
        None: the defaults of a ``[simulation]`` table.

    Returns
    -------
    Mapping
        Column (``<column>@<road>`` with several roads) -> ``(n_design,)`` read-only array
        (``failure``: strings).
    """
    values = np.asarray(values, dtype=float)
    settings = RunSettings(method=default_method()) if settings is None else settings
    stats = _statistics(config, metrics)
    cols = simulated_columns(config, metrics)
    label = (lambda c, r: c) if len(roads) == 1 else (lambda c, r: f"{c}@{r.label}")
    rows: list[list[dict]] = []
    for row in values:
        try:
            cfg = with_overrides(config, [f"{k}={float(v)!r}" for k, v in zip(keys, row)])
            model = build_model(cfg, linear=settings.linear, charge_pressure=settings.charge_pressure)
        except HiirsError as exc:
            failed = RunResult({s: math.nan for s in stats}, False, f"design: {type(exc).__name__}: {exc}")
            rows.append([_row([failed] * len(settings.seeds), stats, settings.seeds) for _ in roads])
            continue
        rows.append([_row([run_case(model, cfg, r.road_class, r.speed_kmh, s, settings, stats, band=band)
                           for s in settings.seeds], stats, settings.seeds) for r in roads])
    out = {}
    for c in cols:
        for j, r in enumerate(roads):
            a = np.array([rr[j][c] for rr in rows], dtype=object if c == FAILURE else float)
            a.setflags(write=False)
            out[label(c, r)] = a
    return MappingProxyType(out)
