"""One-at-a-time sensitivity of the headline results to each unstated parameter.

Each parameter of :data:`~hiirs.calibration.parameters.PARAMETERS` is set to the low and
the high end of its plausible range, the others staying at the configuration's values,
and the headline results are recomputed: bounce and roll frequency and damping ratio
(certified modal analysis), the RMS bounce and roll acceleration reductions against the
traditional suspension (Class B, 72 km/h) and the harvested power (Class C, 108 km/h).
"""

from __future__ import annotations

from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np

from hiirs.calibration.parameters import PARAMETERS, Parameter, parameter_overrides
from hiirs.config import Config, build_system, build_traditional, with_overrides
from hiirs.plotting import figure_png

__all__ = ["METRICS", "headline_metrics", "SensitivityResult", "sensitivity", "tornado_png"]

#: name -> (label, unit)
METRICS = {
    "bounce_frequency_hz": ("bounce frequency", "Hz"),
    "bounce_damping_ratio": ("bounce damping ratio", "1"),
    "roll_frequency_hz": ("roll frequency", "Hz"),
    "roll_damping_ratio": ("roll damping ratio", "1"),
    "bounce_rms_reduction": ("RMS bounce reduction vs traditional, B 72 km/h", "1"),
    "roll_rms_reduction": ("RMS roll reduction vs traditional, B 72 km/h", "1"),
    "power_c108_w": ("harvested power, C 108 km/h", "W"),
}


def headline_metrics(cfg: Config, *, n_freq: int = 1500, traditional_rms=None) -> dict[str, float]:
    """The headline results of a configuration (see the module docstring).

    Parameters
    ----------
    cfg : Config
    n_freq : int
        Log-spaced frequencies over the analysis band for the random responses.
    traditional_rms : (float, float), optional
        RMS bounce and roll acceleration of the traditional car (Class B, 72 km/h), to
        reuse when only hydraulic parameters change.

    Returns
    -------
    dict
        Keys of :data:`METRICS`; ``None`` for a mode that is not found (overdamped, or no
        mode of that label).
    """
    from hiirs.analysis.random_response import road_response
    from hiirs.energy import road_mean_power
    from hiirs.modal.analysis import modal_analysis
    from hiirs.road.settings import coherence_model, road_spectrum

    system = build_system(cfg)
    out: dict[str, float | None] = {k: None for k in METRICS}
    for m in modal_analysis(system, real_interval=None).modes:
        if m.label in ("bounce", "roll") and out[f"{m.label}_frequency_hz"] is None:
            out[f"{m.label}_frequency_hz"] = float(m.frequency_hz)
            out[f"{m.label}_damping_ratio"] = float(m.damping_ratio)
    band = cfg.analysis.band
    f = np.geomspace(band[0], band[1], n_freq)
    coh = coherence_model(cfg.road)
    spec_b = road_spectrum(cfg.road, "B")
    rh = road_response(system, spec_b, coh, 72 / 3.6, f, band=band)
    if traditional_rms is None:
        rt = road_response(build_traditional(cfg), spec_b, coh, 72 / 3.6, f, band=band)
        traditional_rms = (rt.bounce_rms, rt.roll_rms)
    out["bounce_rms_reduction"] = 1.0 - rh.bounce_rms / traditional_rms[0]
    out["roll_rms_reduction"] = 1.0 - rh.roll_rms / traditional_rms[1]
    out["power_c108_w"] = road_mean_power(system, road_spectrum(cfg.road, "C"), coh, 108 / 3.6,
                                          band=band, n_freq=n_freq).total_harvested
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
                "parameters": [{"name": p.name, "unit": p.unit, "low": p.low, "high": p.high,
                                "metrics_low": lo, "metrics_high": hi, "reason": p.reason}
                               for p, lo, hi in zip(self.parameters, self.low, self.high)]}


def sensitivity(base: Config, *, parameters: tuple[Parameter, ...] = PARAMETERS,
                n_freq: int = 1500) -> SensitivityResult:
    """Vary each parameter over its plausible range, one at a time.

    Parameters
    ----------
    base : Config
        The configuration varied.
    parameters : tuple of Parameter
    n_freq : int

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


def tornado_png(result: SensitivityResult) -> bytes:
    """Tornado chart: change of each metric (relative to base) at each parameter's range ends.

    Parameters
    ----------
    result : SensitivityResult
        Base, low-end and high-end metrics of every parameter.

    Returns
    -------
    bytes
        PNG image, one panel per metric (a mode that was not found gives no bar).
    """
    keys = list(METRICS)
    fig, axes = plt.subplots(len(keys), 1, figsize=(8, 2.0 * len(keys)))
    names = [p.name for p in result.parameters]
    y = np.arange(len(names))
    for ax, k in zip(axes, keys):
        b = np.nan if result.base[k] is None else result.base[k]
        lo = np.array([np.nan if d[k] is None else d[k] for d in result.low]) - b
        hi = np.array([np.nan if d[k] is None else d[k] for d in result.high]) - b
        order = np.argsort(-np.nan_to_num(np.maximum(abs(lo), abs(hi))))
        ax.barh(y, lo[order], color="tab:blue", label="at low end")
        ax.barh(y, hi[order], color="tab:orange", alpha=0.7, label="at high end")
        ax.set_yticks(y, [names[i] for i in order], fontsize=7)
        ax.axvline(0, color="k", lw=0.8)
        label, unit = METRICS[k]
        ax.set_title(f"{label} (base {b:.4g} {unit if unit != '1' else ''}; missing bar: mode not found)",
                     fontsize=9)
        ax.invert_yaxis()
        ax.tick_params(axis="x", labelsize=7)
    axes[0].legend(fontsize=7, loc="lower right")
    fig.tight_layout()
    return figure_png(fig)
