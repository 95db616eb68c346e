"""The front of a search, verified by simulation ensembles, beside its references.

From every design the search evaluated, the feasible non-dominated ones (comfort
minimised, power maximised, :func:`hiirs.sweep.pareto.pareto_mask`) form the front; when
it has fewer than ``points`` designs the next non-dominated layers are added (each point
keeps its ``rank``, 1 on the front), and a longer one is thinned to ``points`` spread
evenly along the comfort axis, both ends kept. Those designs and the base configuration
are then simulated as a campaign (:mod:`hiirs.sweep.simulated`, the ``[simulation]``
table: seeds × duration on every road), and each of the search's metrics is compared
with its ensemble mean: a point is *verified* when comfort and power are within the
tolerance of the ensemble mean on every road, else it is marked. The references are the
configuration's traditional car (the same vehicle on conventional springs and dampers,
no power) and the paper preset's linear prediction (the frequency-domain model).
"""

from __future__ import annotations

import math
import time
from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from hiirs.analysis.road_response import road_response
from hiirs.config import build_traditional, load_config
from hiirs.numerics.grid import FrequencyGrid
from hiirs.optimise.search import SearchResult
from hiirs.optimise.spec import OptimiseSpec, column
from hiirs.outputs import split_name, unit_of
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.sweep.evaluate import evaluate_designs
from hiirs.sweep.metrics import POWER_METRICS
from hiirs.sweep.pareto import pareto_mask

__all__ = ["FrontResult", "front_indices", "verify_front", "references", "REFERENCE_PRESET"]

#: The preset whose linear prediction the front is shown against (the paper's car).
REFERENCE_PRESET = "paper"


def front_indices(search: SearchResult, points: int) -> tuple[np.ndarray, np.ndarray]:
    """The designs of the front (indices into the search's designs) and their ranks.

    Parameters
    ----------
    search : SearchResult
    points : int
        How many at most.

    Returns
    -------
    tuple of numpy.ndarray
        Indices sorted by comfort, and the non-dominated layer of each (1: the front).
    """
    left = np.flatnonzero(search.feasible)
    # the same design may have been evaluated twice: keep its first evaluation
    _, first = np.unique(search.values[left], axis=0, return_index=True)
    left = left[np.sort(first)]
    chosen, ranks, rank = [], [], 1
    while left.size and len(chosen) < points:
        mask = pareto_mask(search.comfort[left], search.power[left], maximise_b=True)
        layer = left[mask]
        layer = layer[np.argsort(search.comfort[layer], kind="stable")]
        room = points - len(chosen)
        if layer.size > room:
            layer = layer[np.unique(np.round(np.linspace(0, layer.size - 1, room)).astype(int))]
        chosen.extend(layer.tolist())
        ranks.extend([rank] * layer.size)
        left, rank = left[~mask], rank + 1
    idx, rk = np.array(chosen, dtype=int), np.array(ranks, dtype=int)
    order = np.argsort(search.comfort[idx], kind="stable")
    return idx[order], rk[order]


def _response_value(resp, metric: str) -> float:
    """A road metric of a purely mechanical car's :class:`RoadResponse` (no harvesting: power 0)."""
    base, index, stat = split_name(metric)
    if metric in POWER_METRICS:
        return 0.0
    if stat == "rms_wk":
        return float(resp.heave_acc_rms_wk)
    if stat == "rms_we":
        return float(resp.roll_acc_rms_we)
    if base == "stroke_usage":
        return float(resp.stroke_usage[index])
    name = base if index is None else f"{base}[{index}]"
    if stat != "rms" or name not in resp.rms:
        return math.nan
    return float(resp.rms[name])


def references(spec: OptimiseSpec) -> dict:
    """The traditional car and the paper preset's linear prediction on every road.

    Parameters
    ----------
    spec : OptimiseSpec

    Returns
    -------
    dict
        ``{"traditional": {road label: {metric: value}}, "paper_linear": {...}}`` (SI).
    """
    s, cfg = spec.search, spec.config
    grid = FrequencyGrid.from_band(s.band, s.n_freq)
    trad = build_traditional(cfg)
    coh = coherence_model(cfg.road, s.coherence)
    out: dict = {"traditional": {}, REFERENCE_PRESET + "_linear": {}}
    for road in s.roads:
        resp = road_response(trad, road_spectrum(cfg.road, road.road_class), coh,
                             kmh_to_ms(road.speed_kmh, "metrics.roads.speed_kmh"), grid, band=s.band)
        out["traditional"][road.label] = {m: _response_value(resp, m) for m in (spec.comfort, spec.power)}
    paper = load_config(REFERENCE_PRESET)
    lin = evaluate_designs(paper, (), np.zeros((1, 0)), (spec.comfort, spec.power), s.roads, n_freq=s.n_freq,
                           band=s.band, coherence=s.coherence)
    for road in s.roads:
        out[REFERENCE_PRESET + "_linear"][road.label] = {
            m: float(lin[column(s, m, road)][0]) for m in (spec.comfort, spec.power)}
    return out


@dataclass(frozen=True, eq=False)
class FrontResult:
    """A verified front.

    Attributes
    ----------
    spec : OptimiseSpec
    search : SearchResult
    index, rank : numpy.ndarray
        ``(m,)`` the front's designs (into ``search``) and their non-dominated layers.
    surrogate : Mapping
        ``(metric, road label)`` -> ``(m + 1,)`` the search's values, the base design last.
    simulated, ci95 : Mapping
        The same keys -> ensemble means and Student t 95 % half-widths.
    converged : numpy.ndarray
        ``(m + 1,)`` every run of the design converged on every road.
    references : dict
        :func:`references`.
    verify_time : float
        Seconds of the verification campaign.
    """

    spec: OptimiseSpec
    search: SearchResult
    index: np.ndarray
    rank: np.ndarray
    surrogate: Mapping
    simulated: Mapping
    ci95: Mapping
    converged: np.ndarray
    references: dict
    verify_time: float

    def difference(self, metric: str, road: str) -> np.ndarray:
        """The surrogate's difference from the ensemble mean, relative to the mean.

        Parameters
        ----------
        metric : str
            A metric of the search.
        road : str
            Its road's label (``"C_72kmh"``).

        Returns
        -------
        numpy.ndarray
            ``(m + 1,)``, the base design last.
        """
        sim = self.simulated[metric, road]
        with np.errstate(divide="ignore", invalid="ignore"):
            return (self.surrogate[metric, road] - sim) / np.abs(sim)

    @property
    def verified(self) -> np.ndarray:
        """``(m + 1,)`` bool: comfort and power within the tolerance on every road, every run converged."""
        ok = self.converged.astype(bool).copy()
        for m in (self.spec.comfort, self.spec.power):
            for road in self.spec.search.roads:
                ok &= np.abs(self.difference(m, road.label)) <= self.spec.tolerance
        return ok

    @property
    def simulated_feasible(self) -> np.ndarray:
        """``(m + 1,)`` bool: every constraint holds on the ensemble means."""
        ok = np.ones(self.index.size + 1, dtype=bool)
        for c in self.spec.constraints:
            for road in self.spec.search.roads:
                ok &= self.simulated[c.metric, road.label] <= c.limit
        return ok


def _campaign(spec: OptimiseSpec, values: np.ndarray, keys) -> Mapping:
    v = spec.verify
    return evaluate_designs(v.config, keys, values, v.metrics, v.roads, n_freq=v.n_freq, band=v.band,
                            coherence=v.coherence, linearisation="simulation", simulation=v.simulation)


def _base_surrogate(spec: OptimiseSpec) -> Mapping:
    s = spec.search
    return evaluate_designs(s.config, (), np.zeros((1, 0)), s.metrics, s.roads, n_freq=s.n_freq, band=s.band,
                            coherence=s.coherence, linearisation="statistical", leg_law=s.leg_law)


def verify_front(spec: OptimiseSpec, search: SearchResult, *, progress=None) -> FrontResult:
    """Simulate the front's designs and the base design as an ensemble campaign.

    Parameters
    ----------
    spec : OptimiseSpec
    search : SearchResult
    progress : callable, optional
        Called with 1 after each design's campaign (progress display).

    Returns
    -------
    FrontResult
    """
    index, rank = front_indices(search, spec.points)
    s = spec.search
    base_sur = _base_surrogate(spec)
    t0 = time.perf_counter()
    parts = []
    for k in index:
        parts.append(_campaign(spec, search.values[k:k + 1], s.keys))
        if progress is not None:
            progress(1)
    parts.append(_campaign(spec, np.zeros((1, 0)), ()))
    if progress is not None:
        progress(1)
    wall = time.perf_counter() - t0
    sur, sim, ci = {}, {}, {}
    for m in s.metrics:
        for road in s.roads:
            col = column(s, m, road)
            sur[m, road.label] = np.append(np.asarray(search.columns[col])[index], base_sur[col][0])
            sim[m, road.label] = np.array([p[column(spec.verify, f"{m}_mean", road)][0] for p in parts])
            ci[m, road.label] = np.array([p[column(spec.verify, f"{m}_ci95", road)][0] for p in parts])
    conv = np.array([all(p[column(spec.verify, "converged", r)][0] == 1.0 for r in s.roads) for p in parts])
    return FrontResult(spec, search, index, rank, sur, sim, ci, conv, references(spec), wall)


def _metric_table(res: FrontResult, j: int) -> dict:
    s = res.spec.search
    return {m: {road.label: {"surrogate": res.surrogate[m, road.label][j],
                             "simulated_mean": res.simulated[m, road.label][j],
                             "simulated_ci95": res.ci95[m, road.label][j],
                             "difference": res.difference(m, road.label)[j]} for road in s.roads}
            for m in s.metrics}


def front_document(res: FrontResult) -> dict:
    """The front as a JSON-ready dict (SI units, named in ``units``).

    Parameters
    ----------
    res : FrontResult

    Returns
    -------
    dict
    """
    spec, search, s = res.spec, res.search, res.spec.search
    sim = spec.verify.simulation
    verified, feasible = res.verified, res.simulated_feasible
    points = [{"design": int(k), "rank": int(r), "generation": int(search.generation[k]),
               "values": {p.key: float(search.values[k, i]) for i, p in enumerate(s.parameters)},
               "verified": bool(verified[j]), "simulated_feasible": bool(feasible[j]),
               "converged": bool(res.converged[j]), "metrics": _metric_table(res, j)}
              for j, (k, r) in enumerate(zip(res.index, res.rank))]
    last = res.index.size
    units = {m: unit_of(m) for m in s.metrics} | {p.key: p.unit for p in s.parameters}
    return {
        "configuration": spec.config.name,
        "search": {"algorithm": "NSGA-II (pymoo)", "surrogate": "statistical linearisation", "leg_law": s.leg_law,
                   "population": spec.population, "generations": spec.generations, "seed": spec.seed,
                   "evaluations": int(search.values.shape[0]), "feasible": int(np.sum(search.feasible)),
                   "wall_time_s": search.wall_time,
                   "parameters": [{"key": p.key, "low": p.low, "high": p.high, "scale": p.scale}
                                  for p in s.parameters]},
        "objectives": {"comfort": spec.comfort, "power": spec.power, "road": spec.road.label},
        "constraints": [{"metric": c.metric, "max": c.limit} for c in spec.constraints],
        "roads": [r.label for r in s.roads],
        "verification": {"seeds": len(sim.seeds), "duration_s": sim.duration, "warmup_s": sim.warmup,
                         "method": sim.method, "rtol": sim.rtol, "tolerance": spec.tolerance,
                         "points": last, "verified": int(np.sum(verified[:last])), "wall_time_s": res.verify_time},
        "points": points,
        "base": {"verified": bool(verified[last]), "simulated_feasible": bool(feasible[last]),
                 "converged": bool(res.converged[last]), "metrics": _metric_table(res, last)},
        "references": res.references,
        "units": units,
    }
