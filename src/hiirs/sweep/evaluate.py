"""Every metric of many designs: road metrics in bounded blocks, modal metrics per design.

Road metrics are computed in blocks of about ``block_points`` frequency × design points
(each block one :class:`~hiirs.sweep.batch.DesignBatch`, a single array computation), so
memory stays bounded whatever the number of designs. Modal metrics come from
:func:`hiirs.sweep.modal_batch.modal_sweep` (continuation from certified neighbours,
batched over designs), with a ``modal_certified`` column; :func:`modal_metrics_loop`
is the per-design :func:`hiirs.modal.solver.modal_analysis` it is checked against.
"""

from __future__ import annotations

from collections.abc import Mapping
from types import MappingProxyType

import numpy as np

from hiirs.config import Config
from hiirs.numerics.grid import FrequencyGrid
from hiirs.config.vehicle import vehicle_mechanics
from hiirs.modal.labels import base_label
from hiirs.road.tracks import wheel_positions_psd
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.sweep.batch import build_batch
from hiirs.sweep.designs import design_system
from hiirs.sweep.metrics import MODAL_CERTIFIED, is_modal
from hiirs.sweep.road_metrics import road_metrics
from hiirs.sweep.spec import RoadCase

__all__ = ["DEFAULT_BLOCK_POINTS", "evaluate_designs", "modal_metrics", "modal_metrics_loop", "design_system",
           "road_input_psds"]

#: Frequency × design points evaluated together (bounds the working memory).
DEFAULT_BLOCK_POINTS = 4096


def road_input_psds(config: Config, roads, coherence: str | None, f: np.ndarray) -> tuple[np.ndarray, ...]:
    """The road input PSD matrix of each road case.

    Parameters
    ----------
    config : Config
        Its ``road`` settings (waviness, track, default coherence).
    roads : sequence of RoadCase
    coherence : str or None
        Coherence model name (None: the configuration's).
    f : numpy.ndarray
        Frequencies in Hz.

    Returns
    -------
    tuple of numpy.ndarray
        ``(nfreq, r, r)`` each (``r`` road inputs), m²/Hz.
    """
    coh = coherence_model(config.road, coherence)
    mech = vehicle_mechanics(config.vehicle)
    return tuple(wheel_positions_psd(mech, road_spectrum(config.road, r.road_class), coh,
                                     kmh_to_ms(r.speed_kmh, "metrics.roads.speed_kmh"), f) for r in roads)


def modal_metrics(config: Config, keys, values, metrics) -> Mapping[str, np.ndarray]:
    """Modal metrics of every design at once (:func:`hiirs.sweep.modal_batch.modal_sweep`).

    Parameters
    ----------
    config : Config
    keys : sequence of str
    values : array_like, shape (n_design, len(keys))
    metrics : sequence of str
        Names of :data:`hiirs.sweep.metrics.MODAL_METRICS`.

    Returns
    -------
    Mapping
        Metric -> ``(n_design,)`` read-only array (NaN where a design has no mode of
        that label, e.g. overdamped), then ``modal_certified`` (1.0 or 0.0).
    """
    from hiirs.sweep.modal_batch import modal_sweep

    values = np.asarray(values, dtype=float)
    res = modal_sweep(config, keys, values)
    out = {m: res.metric(m) for m in metrics}
    out[MODAL_CERTIFIED] = res.certified.astype(float)
    for a in out.values():
        a.setflags(write=False)
    return MappingProxyType(out)


def modal_metrics_loop(config: Config, keys, values, metrics) -> Mapping[str, np.ndarray]:
    """Modal metrics of each design, one :func:`~hiirs.modal.solver.modal_analysis` each.

    Parameters
    ----------
    config : Config
    keys : sequence of str
    values : array_like, shape (n_design, len(keys))
    metrics : sequence of str
        Names of :data:`hiirs.sweep.metrics.MODAL_METRICS`.

    Returns
    -------
    Mapping
        Metric -> ``(n_design,)`` read-only array; a mode that is not found (e.g.
        overdamped) gives NaN.
    """
    from hiirs.modal.solver import modal_analysis

    values = np.asarray(values, dtype=float)
    out = {m: np.full(values.shape[0], np.nan) for m in metrics}
    for d, row in enumerate(values):
        res = modal_analysis(design_system(config, keys, row), real_interval=None)
        by_label = {}
        for mode in sorted(res.modes, key=lambda m: m.frequency_hz):
            by_label.setdefault(mode.label, mode)
            by_label.setdefault(base_label(mode.label), mode)     # a repeated label: its lowest mode
        for m in metrics:
            label, _, what = m.partition("_")
            mode = by_label.get(label)
            if mode is not None:
                out[m][d] = mode.frequency_hz if what == "frequency_hz" else mode.damping_ratio
    for a in out.values():
        a.setflags(write=False)
    return MappingProxyType(out)


def _column(metric: str, road: RoadCase, n_roads: int) -> str:
    return metric if n_roads == 1 else f"{metric}@{road.label}"


def evaluate_designs(config: Config, keys, values, metrics, roads: tuple[RoadCase, ...], *,
                     n_freq: int, band: tuple[float, float], coherence: str | None = None,
                     block_points: int = DEFAULT_BLOCK_POINTS,
                     linearisation: str = "linear", simulation=None,
                     leg_law: str = "relay") -> Mapping[str, np.ndarray]:
    """Every metric column of every design.

    Parameters
    ----------
    config : Config
        Base configuration.
    keys : sequence of str
        Swept keys.
    values : array_like, shape (n_design, len(keys))
        SI values.
    metrics : sequence of str
        Road and modal metric names.
    roads : tuple of RoadCase
        Roads of the road metrics.
    n_freq : int
        Log-spaced frequencies over ``band``.
    band : tuple of float
        RMS and power band, Hz.
    coherence : str, optional
        Coherence model name (default the configuration's).
    block_points : int, optional
        Frequency × design points evaluated together.
    linearisation : str, optional
        ``"linear"`` (default) or ``"statistical"``: the road metrics of each design at
        its statistical fixed point on each road (:mod:`hiirs.sweep.statistical`), with
        the mean pressures and ``statlin_converged`` / ``statlin_iterations`` after them;
        or ``"simulation"``: the campaign columns of :mod:`hiirs.sweep.simulated`.
    simulation : RunSettings, optional
        How each run is simulated (``linearisation = "simulation"``).
    leg_law : str, optional
        The rectifier legs' law of the statistical fixed points (default ``"relay"``;
        :data:`hiirs.statlin.leg_laws.CIRCUIT_LEG_LAWS`).

    Returns
    -------
    Mapping
        Column name -> ``(n_design,)`` read-only array; road metrics are named as in
        :meth:`hiirs.sweep.spec.SweepSpec.metric_columns` (``<metric>@<road>`` with
        several roads), then the modal metrics.
    """
    values = np.asarray(values, dtype=float)
    if linearisation == "simulation":
        from hiirs.sweep.simulated import simulated_metrics

        return simulated_metrics(config, keys, values, metrics, roads, band, simulation)
    nd = values.shape[0]
    rm = [m for m in metrics if not is_modal(m)]
    mm = [m for m in metrics if is_modal(m)]
    cols: dict[str, np.ndarray] = {}
    if rm and linearisation == "statistical":
        from hiirs.sweep.statistical import statistical_columns, statistical_metrics

        f = FrequencyGrid.from_band(band, n_freq).f
        found = statistical_metrics(config, keys, values, rm, roads, f, road_input_psds(config, roads, coherence, f),
                                    band, coherence=coherence, leg_law=leg_law)
        rm = [*rm, *statistical_columns(config)]
        for (j, m), a in found.items():
            cols[_column(m, roads[j], len(roads))] = a
    elif rm:
        f = FrequencyGrid.from_band(band, n_freq).f
        psds = road_input_psds(config, roads, coherence, f)
        for m in rm:
            for r in roads:
                cols[_column(m, r, len(roads))] = np.empty(nd)
        per = max(1, int(block_points) // f.size)
        for start in range(0, nd, per):
            sl = slice(start, min(nd, start + per))
            batch = build_batch(config, keys, values[sl])
            for r, res in zip(roads, road_metrics(batch, f, psds, rm, band)):
                for m in rm:
                    cols[_column(m, r, len(roads))][sl] = res[m]
    if mm:
        cols.update(modal_metrics(config, keys, values, mm))
    order = [_column(m, r, len(roads)) for m in rm for r in roads] + mm + ([MODAL_CERTIFIED] if mm else [])
    out = {}
    for c in order:
        a = cols[c]
        a.setflags(write=False)
        out[c] = a
    return MappingProxyType(out)
