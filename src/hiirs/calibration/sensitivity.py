"""One-at-a-time sensitivity of the headline results to each unstated parameter.

Each parameter of :data:`~hiirs.calibration.parameters.PARAMETERS` is set to the low and
the high end of its plausible range, the others staying at the configuration's values,
and the headline results are recomputed: bounce and roll mode frequency and damping ratio
(certified modal analysis), the reductions of the RMS heave (bounce) and roll acceleration
against the traditional suspension (``heave_acc_rms_reduction``, ``roll_acc_rms_reduction``
on the road of the paper's quoted reductions, Class B at 72 km/h) and the
``harvested_power`` on the paper's Table 7 road at its highest speed (Class C, 108 km/h);
roads and speeds come from :mod:`hiirs.paperdata`, names from :mod:`hiirs.outputs`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs import defaults, paperdata
from hiirs.output.provenance import unit_text
from hiirs.calibration.parameters import PARAMETERS, Parameter, parameter_overrides
from hiirs.config import Config, build_system, build_traditional, with_overrides
from hiirs.modal.labels import base_label
from hiirs.numerics.grid import FrequencyGrid
from hiirs.output.plotting import figure_png, subplots
from hiirs.road.speed import kmh_to_ms

__all__ = ["METRICS", "MODE_METRICS", "headline_metrics", "SensitivityResult", "sensitivity", "tornado_figure",
           "tornado_png"]

#: name -> (label, unit)
METRICS = {
    "bounce_frequency_hz": ("bounce frequency", "Hz"),
    "bounce_damping_ratio": ("bounce damping ratio", "1"),
    "roll_frequency_hz": ("roll frequency", "Hz"),
    "roll_damping_ratio": ("roll damping ratio", "1"),
    "heave_acc_rms_reduction": ("RMS bounce reduction vs traditional, B 72 km/h", "1"),
    "roll_acc_rms_reduction": ("RMS roll reduction vs traditional, B 72 km/h", "1"),
    "harvested_power": ("harvested power, C 108 km/h", "W"),
}

#: the metrics of a mode (``None`` when the mode is not found)
MODE_METRICS = frozenset({"bounce_frequency_hz", "bounce_damping_ratio", "roll_frequency_hz",
                          "roll_damping_ratio"})


def headline_metrics(cfg: Config, *, n_freq: int | None = None, traditional_rms=None) -> dict[str, float]:
    """The headline results of a configuration (see the module docstring).

    Parameters
    ----------
    cfg : Config
    n_freq : int, optional
        Log-spaced frequencies over the analysis band for the random responses; default
        ``hiirs.defaults`` ``calibration.metric_points``.
    traditional_rms : (float, float), optional
        RMS heave and roll acceleration of the traditional car (Class B, 72 km/h), to
        reuse when only hydraulic parameters change.

    Returns
    -------
    dict
        Keys of :data:`METRICS`; ``None`` for a mode that is not found (overdamped, or no
        mode of that label).
    """
    from hiirs.analysis.random_response import road_response
    from hiirs.energy import road_mean_power
    from hiirs.modal.solver import modal_analysis
    from hiirs.road.settings import coherence_model, road_spectrum

    system = build_system(cfg)
    out: dict[str, float | None] = {k: None for k in METRICS}
    for m in modal_analysis(system, real_interval=None).modes:
        label = base_label(m.label)      # a repeated label: its lowest-frequency mode
        if label in ("bounce", "roll") and out[f"{label}_frequency_hz"] is None:
            out[f"{label}_frequency_hz"] = float(m.frequency_hz)
            out[f"{label}_damping_ratio"] = float(m.damping_ratio)
    band = cfg.analysis.band
    f = FrequencyGrid.from_band(band, defaults.get("calibration.metric_points") if n_freq is None else n_freq)
    coh = coherence_model(cfg.road)
    spec_b = road_spectrum(cfg.road, paperdata.TABLE6_ROAD_CLASS)
    u = kmh_to_ms(paperdata.REDUCTION_TEXT_SPEED_KMH)
    rh = road_response(system, spec_b, coh, u, f, band=band)
    if traditional_rms is None:
        rt = road_response(build_traditional(cfg), spec_b, coh, u, f, band=band)
        traditional_rms = (rt.heave_acc_rms, rt.roll_acc_rms)
    out["heave_acc_rms_reduction"] = 1.0 - rh.heave_acc_rms / traditional_rms[0]
    out["roll_acc_rms_reduction"] = 1.0 - rh.roll_acc_rms / traditional_rms[1]
    out["harvested_power"] = road_mean_power(
        system, road_spectrum(cfg.road, paperdata.TABLE7_ROAD_CLASS), coh,
        kmh_to_ms(paperdata.TABLE7_SPEEDS_KMH[-1]), f).total_harvested
    return out


@dataclass(frozen=True)
class SensitivityResult:
    """Headline metrics at the base configuration and at each parameter's range ends.

    Attributes
    ----------
    base : dict
    parameters : tuple of Parameter
    low, high : tuple of dict
        Metrics with each parameter at ``low`` / ``high`` of its range.
    """

    base: dict
    parameters: tuple[Parameter, ...]
    low: tuple[dict, ...]
    high: tuple[dict, ...]

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return {"base": self.base,
                "parameters": [{"name": p.name, "unit": unit_text(p.unit), "low": p.low, "high": p.high,
                                "metrics_low": lo, "metrics_high": hi, "reason": p.reason}
                               for p, lo, hi in zip(self.parameters, self.low, self.high)]}

    def _repr_html_(self) -> str:
        """The base value of every metric with its unit, and the tornado chart."""
        from hiirs.output import html

        rows = [(label, self.base[k], unit) for k, (label, unit) in METRICS.items()]
        return html.block("SensitivityResult", html.table(rows, header=("metric", "base", "unit"),
                                                          caption=f"{len(self.parameters)} parameters"),
                          html.figure(tornado_figure(self), "tornado chart"))


def sensitivity(base: Config, *, parameters: tuple[Parameter, ...] = PARAMETERS,
                n_freq: int | None = None) -> SensitivityResult:
    """Vary each parameter over its plausible range, one at a time.

    Parameters
    ----------
    base : Config
        The configuration varied.
    parameters : tuple of Parameter
    n_freq : int, optional
        As for :func:`headline_metrics`.

    Returns
    -------
    SensitivityResult
    """
    base_metrics = headline_metrics(base, n_freq=n_freq)
    lows, highs = [], []
    for p in parameters:
        row = []
        for v in (p.low, p.high):
            cfg = with_overrides(base, parameter_overrides((p,), (v,)))
            row.append(headline_metrics(cfg, n_freq=n_freq))
        lows.append(row[0])
        highs.append(row[1])
    return SensitivityResult(base_metrics, tuple(parameters), tuple(lows), tuple(highs))


def _unit(unit: str) -> str:
    return "[1]" if unit in ("", "1") else f"[{unit}]"


def tornado_figure(result: SensitivityResult):
    """Tornado chart: change of each metric from its base value at each parameter's range ends.

    One panel per metric of :data:`METRICS`, its x axis labelled with the metric's unit;
    the parameters are sorted by their largest effect. A panel of a mode metric
    (:data:`MODE_METRICS`) says that a missing bar is a mode not found; no other panel
    does. Drawn without pyplot (:func:`hiirs.output.plotting.subplots`).

    Parameters
    ----------
    result : SensitivityResult
        Base, low-end and high-end metrics of every parameter.

    Returns
    -------
    matplotlib.figure.Figure
    """
    keys = list(METRICS)
    fig, axes = subplots(len(keys), 1, figsize=(8, 2.1 * len(keys)), squeeze=False)
    names = [p.name for p in result.parameters]
    y = np.arange(len(names))
    for ax, k in zip(axes[:, 0], keys):
        b = np.nan if result.base[k] is None else result.base[k]
        lo = np.array([np.nan if d[k] is None else d[k] for d in result.low], dtype=float) - b
        hi = np.array([np.nan if d[k] is None else d[k] for d in result.high], dtype=float) - b
        order = np.argsort(-np.nan_to_num(np.maximum(abs(lo), abs(hi))))
        ax.barh(y, lo[order], color="tab:blue", label="at low end")
        ax.barh(y, hi[order], color="tab:orange", alpha=0.7, label="at high end")
        ax.set_yticks(y, [names[i] for i in order], fontsize=7)
        ax.axvline(0, color="k", lw=0.8)
        label, unit = METRICS[k]
        shown = "not found" if result.base[k] is None else f"{b:.4g}" + ("" if unit in ("", "1") else f" {unit}")
        note = "; missing bar: mode not found" if k in MODE_METRICS else ""
        ax.set_title(f"{label} (base {shown}{note})", fontsize=9)
        ax.set_xlabel(f"change of {label} from base {_unit(unit)}", fontsize=8)
        ax.invert_yaxis()
        ax.tick_params(axis="x", labelsize=7)
    axes[0, 0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return fig


def tornado_png(result: SensitivityResult) -> bytes:
    """The tornado chart of :func:`tornado_figure` as PNG.

    Parameters
    ----------
    result : SensitivityResult
        Base, low-end and high-end metrics of every parameter.

    Returns
    -------
    bytes
        PNG image, one panel per metric (a mode that was not found gives no bar).
    """
    return figure_png(tornado_figure(result))
