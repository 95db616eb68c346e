"""Road metrics of many designs at their statistical fixed points (``metrics.linearisation = "statistical"``).

Each design's circuit is linearised on each road by
:func:`hiirs.statlin.fixedpoint.fixed_point` (docs/statistical-linearisation.md), one
design after the other (about 0.15-0.2 s each). The converged equivalent circuits of a
chunk are then stacked into one :class:`~hiirs.sweep.batch.DesignBatch` (the valves'
equivalent resistances, the accumulators' equivalent mean pressures and the chambers'
oil compliances as arrays over the designs) and their road metrics come from
:func:`hiirs.sweep.road_metrics.road_metrics`, the formulas of the linear sweep. The
harvested power adds each design's mean motor flow's electrical power to the
fluctuations'; ``efficiency`` is that total over the road power of the equivalent
circuit. Beside them go the mean pressure of every node (``mean_pressure[<node>]``, Pa),
``statlin_converged`` (1, or 0 where the fixed point failed) and ``statlin_iterations``.
A design whose fixed point fails keeps its row: NaN metrics and pressures,
``statlin_converged = 0``; it is never evaluated by the linear model instead.
"""

from __future__ import annotations

from dataclasses import replace

import numpy as np

from hiirs.config import Config, build_model, with_overrides
from hiirs.elements import element_type
from hiirs.errors import ModelError
from hiirs.network import Branch, Network, Shunt
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.statlin.fixedpoint import fixed_point
from hiirs.sweep.batch import DesignBatch, build_batch
from hiirs.sweep.road_metrics import road_metrics
from hiirs.system import CoupledSystem

__all__ = ["STATLIN_CONVERGED", "STATLIN_ITERATIONS", "MEAN_PRESSURE", "statistical_columns",
           "statistical_metrics", "equivalent_batch"]

#: Column: 1 where the design's fixed point converged, 0 where it failed (its metrics NaN).
STATLIN_CONVERGED = "statlin_converged"
#: Column: fixed-point iterations to convergence (NaN where it failed).
STATLIN_ITERATIONS = "statlin_iterations"
#: Column stem of the mean node pressures, ``mean_pressure[<node>]`` in Pa.
MEAN_PRESSURE = "mean_pressure"


def statistical_columns(config: Config) -> tuple[str, ...]:
    """The columns a statistical sweep adds after the road metrics (each once per road).

    Parameters
    ----------
    config : Config

    Returns
    -------
    tuple of str
        ``mean_pressure[<node>]`` for every node of the network, then
        :data:`STATLIN_CONVERGED` and :data:`STATLIN_ITERATIONS`.
    """
    return tuple(f"{MEAN_PRESSURE}[{n}]" for n in config.network.all_nodes) + (STATLIN_CONVERGED,
                                                                                 STATLIN_ITERATIONS)


def _stacked(template, elements):
    """``template`` with every field in which ``elements`` differ from it as an array over them.

    Where the designs' equivalent elements are of another type than ``template`` (an element
    whose equivalent is a plain resistance, as a bypass orifice's), the first of them is the
    template; equivalents of different types cannot be stacked.
    """
    kinds = {type(e) for e in elements}
    if len(kinds) > 1:
        raise ModelError(f"{type(template).__name__}: the designs' equivalent elements are of different types "
                         f"({sorted(k.__name__ for k in kinds)}) and cannot be stacked")
    if type(template) not in kinds:
        template = elements[0]
    changes = {}
    for fld in element_type(template).fields:
        values = [getattr(e, fld.name) for e in elements]
        if fld.unit is None:
            if any(v != values[0] for v in values):
                raise ModelError(f"{type(template).__name__}.{fld.name}: the designs' equivalent elements "
                                 f"differ ({values[0]!r}, ...) where they cannot be stacked")
            if values[0] != getattr(template, fld.name):
                changes[fld.name] = values[0]
            continue
        col = np.array([float(np.asarray(v)) for v in values])
        if not np.array_equal(np.broadcast_to(np.asarray(getattr(template, fld.name), dtype=float), col.shape), col):
            changes[fld.name] = col
    return replace(template, **changes) if changes else template


def equivalent_batch(batch: DesignBatch, equivalents) -> DesignBatch:
    """The batch with each design's circuit replaced by its equivalent linear circuit.

    Parameters
    ----------
    batch : DesignBatch
        The designs (:func:`hiirs.sweep.batch.build_batch`).
    equivalents : sequence of CoupledSystem
        One per design, in order: :attr:`hiirs.statlin.fixedpoint.FixedPoint.equivalent`
        (the same topology, the valves and accumulators replaced, the chamber shunts added).

    Returns
    -------
    DesignBatch
        Same chambers, keys and values; each element of the network stacked over the designs'
        equivalent elements (an array wherever they differ); the same mechanics, with the
        designs' equivalent damping matrices stacked where they differ from it.
    """
    nets = [e.network for e in equivalents]
    base = batch.system.network
    branches = []
    for k, b in enumerate(base.branches):
        branches.append(Branch(b.name, _stacked(b.element, [n.branches[k].element for n in nets]), b.inlet, b.outlet))
    shunts = []
    for k, sh in enumerate(nets[0].shunts):
        template = base.shunts[k].element if k < len(base.shunts) else sh.element
        shunts.append(Shunt(sh.name, _stacked(template, [n.shunts[k].element for n in nets]), sh.node))
    network = Network(base.ports, base.nodes, tuple(branches), tuple(shunts), base.aliases)
    return replace(batch, system=CoupledSystem(_equivalent_mechanics(batch.system.mechanics, equivalents), network,
                                               batch.system.chambers))


def _equivalent_mechanics(mechanics, equivalents):
    """The batch's mechanics, with the designs' equivalent damping where a leg law adds to it
    (the legs' joint pulsation, :func:`hiirs.statlin.pulsation.strut_damping`)."""
    damping = np.stack([np.asarray(e.mechanics.damping) for e in equivalents])
    if np.array_equal(damping, np.broadcast_to(mechanics.damping, damping.shape)):
        return mechanics
    return replace(mechanics, damping=damping)


def statistical_metrics(config: Config, keys, values, metrics, roads, f: np.ndarray, psds, band, *,
                        coherence: str | None, leg_law: str = "relay") -> dict[tuple[int, str], np.ndarray]:
    """Road metrics, mean pressures and convergence flags of designs at their statistical fixed points.

    Parameters
    ----------
    config : Config
        Base configuration (a charged circuit, :func:`hiirs.statlin.fixedpoint.supported_charge`).
    keys : sequence of str
        Swept keys.
    values : numpy.ndarray
        ``(n_design, len(keys))`` SI values.
    metrics : sequence of str
        Road metric names.
    roads : sequence of RoadCase
    f : numpy.ndarray
        Frequencies of the metric integrals, Hz.
    psds : sequence of numpy.ndarray
        Road input PSD matrix of each road on ``f`` (``(nfreq, n_road, n_road)``, m²/Hz).
    band : tuple of float
        Hz.
    coherence : str or None
        Coherence model name (None: the configuration's).
    leg_law : str, optional
        The rectifier legs' law of the fixed points (default ``"relay"``).

    Returns
    -------
    dict
        ``(road index, column)`` -> ``(n_design,)`` array, the columns being ``metrics``
        then :func:`statistical_columns`.
    """
    values = np.asarray(values, dtype=float)
    nd = values.shape[0]
    extra = statistical_columns(config)
    build_batch(config, keys, values)  # every design's values checked (and errors keyed) as in the linear sweep
    configs = [with_overrides(config, [f"{k}={float(v)!r}" for k, v in zip(keys, row)]) for row in values]
    models = [build_model(cfg) for cfg in configs]
    wanted = list(dict.fromkeys([*metrics, *(("harvested_power", "road_power") if "efficiency" in metrics else ())]))
    coh = coherence_model(config.road, coherence)
    out: dict[tuple[int, str], np.ndarray] = {}
    for j, (road, psd) in enumerate(zip(roads, psds)):
        cols = {c: np.full(nd, np.nan) for c in (*metrics, *extra)}
        cols[STATLIN_CONVERGED][:] = 0.0
        spectrum = road_spectrum(config.road, road.road_class)
        speed = kmh_to_ms(road.speed_kmh, "metrics.roads.speed_kmh")
        points, ok = [], []
        for d, (cfg, model) in enumerate(zip(configs, models)):
            try:
                points.append(fixed_point(model, spectrum, coh, speed, band=cfg.analysis.band, leg_law=leg_law))
            except ModelError:  # a flagged row: NaN metrics, statlin_converged = 0
                continue
            ok.append(d)
        if ok:
            sel = np.array(ok)
            res = road_metrics(equivalent_batch(build_batch(config, keys, values[sel]),
                                                [fp.equivalent for fp in points]), f, [psd], wanted, band)[0]
            mean_flow = np.array([sum(fp.motor_means()[1].values()) for fp in points])
            harvested = res["harvested_power"] + mean_flow if "harvested_power" in res else None
            for m in metrics:
                if m == "harvested_power":
                    cols[m][sel] = harvested
                elif m == "efficiency":
                    road_power = res["road_power"]
                    cols[m][sel] = np.where(road_power > 0, harvested / np.where(road_power > 0, road_power, 1.0),
                                            0.0)
                else:
                    cols[m][sel] = res[m]
            for c, n in zip(extra, config.network.all_nodes):
                cols[c][sel] = [fp.mean_pressure[n] for fp in points]
            cols[STATLIN_CONVERGED][sel] = 1.0
            cols[STATLIN_ITERATIONS][sel] = [fp.iterations for fp in points]
        for c, a in cols.items():
            out[(j, c)] = a
    return out
