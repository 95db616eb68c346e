"""PNG equivalents of the paper's Figures 7-9 (body acceleration PSDs on random roads).

* Figure 7: HIIRS bounce and roll acceleration PSD, Class B, 36 / 72 / 108 km/h.
* Figure 8: the same on Class C.
* Figure 9: HIIRS vs traditional suspension, Class B, 36 / 72 / 108 km/h.

PSDs are one-sided per Hz ((m/s²)²/Hz and (rad/s²)²/Hz), on log-log axes over the
configured RMS band.  One FRF evaluation per car serves every speed.
"""

from __future__ import annotations

import os
from collections.abc import Sequence
from pathlib import Path

import matplotlib.pyplot as plt

from hiirs import defaults
from hiirs.analysis.random_response import kmh_to_ms, road_response, road_transfer
from hiirs.numerics.grid import FrequencyGrid, as_grid, union_band
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.config import build_system, build_traditional
from hiirs.output.plotting import save_figure

__all__ = ["plot_speed_psd", "plot_comparison_psd", "write_road_figures"]

_SPEEDS = (36.0, 72.0, 108.0)
_LABELS = (("heave_acc", "bounce acceleration PSD [(m/s²)²/Hz]"),
           ("roll_acc", "roll acceleration PSD [(rad/s²)²/Hz]"))


def _road_grid(cfg, f) -> FrequencyGrid:
    """The grid given, or the report's road grid over the analysis band and the peak band."""
    if f is not None:
        return as_grid(f)
    span = union_band(cfg.analysis.band, defaults.get("road.peak_band"))
    return FrequencyGrid.from_band(span, defaults.get("road.figure_points"))


def plot_speed_psd(cfg, road_class: str, path: str | os.PathLike, *,
                   speeds_kmh: Sequence[float] = _SPEEDS, f=None, title: str | None = None) -> Path:
    """HIIRS bounce / roll acceleration PSD at several speeds on one road (Figures 7, 8).

    Parameters
    ----------
    cfg : Config
    road_class : str
        ISO 8608 class.
    path : path-like
        PNG to write (atomically).
    speeds_kmh : sequence of float
    f : array_like, optional
        Frequency grid in Hz (default: 2000 log-spaced points over the band).
    title : str, optional

    Returns
    -------
    pathlib.Path
    """
    grid = _road_grid(cfg, f)
    f_arr = grid.f
    spectrum = road_spectrum(cfg.road, road_class)
    coh = coherence_model(cfg.road)
    tr = road_transfer(build_system(cfg), grid)
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    for v in speeds_kmh:
        r = road_response(tr, spectrum, coh, kmh_to_ms(v), band=cfg.analysis.band)
        for ax, (name, _) in zip(axes, _LABELS):
            ax.loglog(f_arr, r.psd[name], label=f"{v:g} km/h (RMS {r.rms[name]:.3g})")
    for ax, (_, label) in zip(axes, _LABELS):
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    fig.suptitle(title or f"HIIRS car, Class {road_class} road")
    fig.tight_layout()
    save_figure(fig, path)
    return Path(path)


def plot_comparison_psd(cfg, path: str | os.PathLike, *, road_class: str = "B",
                        speeds_kmh: Sequence[float] = _SPEEDS, f=None) -> Path:
    """HIIRS vs traditional bounce / roll acceleration PSD (Figure 9).

    Solid lines: HIIRS; dashed: traditional; one colour per speed.

    Parameters
    ----------
    cfg : Config
        Configuration of both cars, the road and the RMS band.
    path : str or path-like
        PNG to write (atomically).
    road_class : str, optional
        ISO 8608 class (default ``"B"``).
    speeds_kmh : sequence of float, optional
        Speeds in km/h (default 36, 72, 108).
    f : array_like, optional
        Frequency grid in Hz (default: 2000 log-spaced points over the band).

    Returns
    -------
    pathlib.Path
        ``path``.
    """
    grid = _road_grid(cfg, f)
    f_arr = grid.f
    spectrum = road_spectrum(cfg.road, road_class)
    coh = coherence_model(cfg.road)
    trs = {"HIIRS": road_transfer(build_system(cfg), grid),
           "traditional": road_transfer(build_traditional(cfg), grid)}
    fig, axes = plt.subplots(1, 2, figsize=(10, 4))
    colours = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, v in enumerate(speeds_kmh):
        for susp, style in (("HIIRS", "-"), ("traditional", "--")):
            r = road_response(trs[susp], spectrum, coh, kmh_to_ms(v), band=cfg.analysis.band)
            for ax, (name, _) in zip(axes, _LABELS):
                ax.loglog(f_arr, r.psd[name], style, color=colours[i % len(colours)],
                          label=f"{susp} {v:g} km/h")
    for ax, (_, label) in zip(axes, _LABELS):
        ax.set_xlabel("frequency [Hz]")
        ax.set_ylabel(label)
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=7)
    fig.suptitle(f"HIIRS vs traditional suspension, Class {road_class} road")
    fig.tight_layout()
    save_figure(fig, path)
    return Path(path)


def write_road_figures(cfg, out_dir: str | os.PathLike, *, f=None) -> dict[str, Path]:
    """Write ``figure7.png``, ``figure8.png`` and ``figure9.png`` into ``out_dir``.

    Parameters
    ----------
    cfg : Config
        Configuration of both cars, the road and the RMS band.
    out_dir : str or path-like
        Folder (created if missing).
    f : array_like, optional
        Frequency grid in Hz for all three figures (default: 2000 log-spaced points
        over the band).

    Returns
    -------
    dict of str to pathlib.Path
        ``{"figure7": ..., "figure8": ..., "figure9": ...}``, the files written.
    """
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    return {
        "figure7": plot_speed_psd(cfg, "B", out / "figure7.png", f=f,
                                  title="Figure 7: HIIRS car, Class B road"),
        "figure8": plot_speed_psd(cfg, "C", out / "figure8.png", f=f,
                                  title="Figure 8: HIIRS car, Class C road"),
        "figure9": plot_comparison_psd(cfg, out / "figure9.png", road_class="B", f=f),
    }
