"""Ensembles of simulated statistics: a mean with its 95 % confidence interval.

A statistic of a random road run (an RMS acceleration, a mean power) is itself random:
another realisation of the same road gives another value. Over ``n`` independent
realisations (seeds) with values ``x_i``, the mean ``x̄`` is reported with the half-width

``ci95 = t_{0.975, n−1} · s / √n``, ``s`` the sample standard deviation (Student t).

What the interval assumes: the ``x_i`` are independent and identically distributed
(independent seeds of the same road, the same start-up interval left out) and their
mean is close to normally distributed (a statistic over many road periods is an average
of many nearly independent contributions). It is the interval of the *expected value*
of the statistic over a record of this length, not of the long-run value: a short
record's RMS is biased low by the harmonics below ``1/T`` it cannot hold. With one
value there is no interval (NaN).

When there is a single long record, :func:`window_values` cuts it into consecutive
windows (batch means): the windows stand in for independent seeds when each is long
against the correlation time of the response (seconds for a vehicle's body modes).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np

from hiirs.errors import ModelError
from hiirs.output.provenance import unit_text

__all__ = ["CONFIDENCE", "INTERVAL", "BYTES_PER_SEED", "student_ci95", "ensemble", "ensemble_document",
           "statistic_unit", "summary_values", "window_values"]

#: confidence level of the intervals
CONFIDENCE = 0.95
#: memory one seed's run leaves behind until its ensemble is reduced: its statistics (a dict of
#: about 25 floats, 3.1 kB measured with tracemalloc), their values in the summary's lists and
#: their JSON text; for the memory check of ``hiirs simulate --seeds`` and a campaign's seeds
BYTES_PER_SEED = 5_000
#: what the intervals are, for the documents that report them
INTERVAL = ("Student t 95 % interval of the mean over independent realisations: t(0.975, n-1) s / sqrt(n); "
            "assumes independent, identically distributed values with a near-normal mean")


def student_ci95(values: Sequence[float]) -> tuple[float, float, int]:
    """Mean and 95 % half-width of the finite values (NaN ones are left out).

    Parameters
    ----------
    values : sequence of float

    Returns
    -------
    mean : float
        NaN without a finite value.
    ci95 : float
        ``t_{0.975, n−1} s / √n``; NaN for fewer than 2 values.
    n : int
        Finite values used.
    """
    x = np.asarray(values, dtype=np.float64).reshape(-1)
    x = x[np.isfinite(x)]
    n = int(x.size)
    if n == 0:
        return math.nan, math.nan, 0
    mean = float(x.mean())
    if n < 2:
        return mean, math.nan, n
    from scipy import stats                      # only an ensemble needs it (a slow import)

    half = float(stats.t.ppf(0.5 + CONFIDENCE / 2.0, n - 1) * x.std(ddof=1) / math.sqrt(n))
    return mean, half, n


def ensemble(rows: Sequence[Mapping[str, float]]) -> dict[str, dict]:
    """Each statistic of several realisations as a mean with its interval.

    Parameters
    ----------
    rows : sequence of mapping
        One mapping name -> value per realisation (the names of the first row).

    Returns
    -------
    dict
        Name -> ``{"mean", "ci95", "n", "samples"}``.
    """
    if not rows:
        raise ModelError("ensemble: no realisation")
    out = {}
    for name in rows[0]:
        samples = [float(r.get(name, math.nan)) for r in rows]
        mean, half, n = student_ci95(samples)
        out[name] = {"mean": mean, "ci95": half, "n": n, "samples": samples}
    return out


def statistic_unit(name: str) -> str:
    """The SI unit of a statistic of :func:`summary_values` (or of a run's travel and tyre load).

    Parameters
    ----------
    name : str

    Returns
    -------
    str
    """
    from hiirs.outputs import unit_of

    if name.startswith("mean_pressure["):
        return "Pa"
    if name == "cavitation_time" or name.startswith("reverse_rotation_time["):
        return "s"
    if name == "energy_residual":
        return "1"
    return unit_of(name)


def ensemble_document(stats: Mapping[str, dict], seeds: Sequence[int]) -> dict:
    """The JSON form of :func:`ensemble` (NaN written as null), with what the interval is.

    Parameters
    ----------
    stats : mapping
        From :func:`ensemble`.
    seeds : sequence of int
        The seed of each realisation.

    Returns
    -------
    dict
    """
    def num(v):
        return None if not math.isfinite(v) else float(v)

    return {"seeds": [int(s) for s in seeds], "confidence": CONFIDENCE, "interval": INTERVAL,
            "values": {k: {"mean": num(v["mean"]), "ci95": num(v["ci95"]), "n": v["n"],
                           "samples": [num(x) for x in v["samples"]]} for k, v in stats.items()},
            "units": {k: unit_text(statistic_unit(k)) for k in stats}}


def summary_values(summary) -> dict[str, float]:
    """The numbers of a :class:`~hiirs.analysis.time_summary.SimulationSummary`, flat.

    Parameters
    ----------
    summary : SimulationSummary

    Returns
    -------
    dict
        Its ``values``, ``mean_pressure[<node>]`` (Pa), ``cavitation_time`` (s, absolute
        pressures only), ``reverse_rotation_time[<motor>]`` (s) and, with an energy
        balance, ``energy_residual`` (its relative residual).
    """
    out = dict(summary.values)
    out.update({f"mean_{k}": v for k, v in summary.mean_pressure.items()})
    if summary.cavitation_time is not None:
        out["cavitation_time"] = float(summary.cavitation_time)
    out.update({f"reverse_rotation_time[{m}]": v for m, v in summary.reverse_rotation_time.items()})
    if summary.energy is not None:
        out["energy_residual"] = float(summary.energy.relative_residual)
    return out


def window_values(sim, system, *, discard: float, n_windows: int, band: tuple[float, float] | None = None,
                  linear: bool = True, vapour_pressure: float = 1e3) -> list[dict[str, float]]:
    """The summary numbers of consecutive windows of one record (batch means).

    Parameters
    ----------
    sim : Simulation
        Uniform output times.
    system : CoupledSystem
    discard : float
        Start-up interval left out, s.
    n_windows : int
        Windows the rest is cut into (>= 2), each at least 4 samples.
    band : tuple of float, optional
        Band of the RMS statistics, Hz.
    linear : bool
        Whether the run used the linear laws.
    vapour_pressure : float
        Pa absolute.

    Returns
    -------
    list of dict
        :func:`summary_values` of each window (the energy balance left out).
    """
    from dataclasses import replace

    from hiirs.analysis.time_summary import summarize

    keep = np.flatnonzero(sim.t >= sim.t[0] + discard - 1e-9 * max(1.0, abs(sim.t[0])))
    if n_windows < 2 or keep.size < 4 * n_windows:
        raise ModelError(f"window_values: {keep.size} samples cannot be cut into {n_windows} windows of 4 or more")
    fields = ("t", "displacement", "velocity", "acceleration", "node_pressure", "branch_flow", "shunt_flow",
              "electrical_power", "motor_speed")
    rows = []
    for part in np.array_split(keep, n_windows):
        cut = replace(sim, energy=None, **{f: getattr(sim, f)[part] for f in fields})
        rows.append(summary_values(summarize(cut, system, discard=0.0, band=band, linear=linear,
                                             vapour_pressure=vapour_pressure)))
    return rows
