"""Trade-off plots: harvested power against a design variable and against ride comfort.

PNG files (matplotlib, Agg backend) written atomically, from
:class:`~hiirs.energy.tradeoff.TradeoffResult`.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from hiirs.energy.tradeoff import TradeoffResult
from hiirs.output.plotting import new_figure, save_figure
from hiirs.outputs import unit_of
from hiirs.road.speed import ms_to_kmh

__all__ = ["plot_power_vs_load", "plot_power_vs_comfort"]


_LABELS = {"load_resistance": "load resistance $R_e$ (Ω)",
           "displacement": "motor displacement $D$ (cm³/rev)",
           "accumulator_pressure_scale": "accumulator mean pressure scale (–)"}


def _xvals(r: TradeoffResult) -> np.ndarray:
    return r.values * 1e6 if r.parameter == "displacement" else r.values


def plot_power_vs_load(result: TradeoffResult, path) -> None:
    """PNG: harvested power against the swept variable, the optimum marked.

    Parameters
    ----------
    result : TradeoffResult
        Usually a ``load_resistance`` sweep.
    path : str or os.PathLike
        Output file, written atomically.
    """
    fig = new_figure((6, 4))
    ax = fig.add_subplot(1, 1, 1)
    x = _xvals(result)
    ax.plot(x, result.harvested, "o-", label="harvested power")
    v, p = result.optimum
    vx = v * 1e6 if result.parameter == "displacement" else v
    ax.plot([vx], [p], "r*", ms=14, label=f"optimum {vx:.3g}: {p:.3g} W")
    if result.parameter == "load_resistance":
        ax.set_xscale("log")
    ax.set_xlabel(_LABELS.get(result.parameter, result.parameter))
    ax.set_ylabel("mean harvested power (W)")
    ax.set_title(f"{ms_to_kmh(result.speed):.0f} km/h, band {result.band[0]:g}–{result.band[1]:g} Hz")
    ax.grid(True, alpha=0.3)
    ax.legend()
    fig.tight_layout()
    save_figure(fig, path)


def plot_power_vs_comfort(results: Sequence[TradeoffResult], path) -> None:
    """PNG: harvested power against RMS heave and roll acceleration, one curve per sweep.

    Parameters
    ----------
    results : sequence of TradeoffResult
    path : str or os.PathLike
        Output file, written atomically.
    """
    fig = new_figure((10, 4))
    axes = [fig.add_subplot(1, 2, k + 1) for k in range(2)]
    for r in results:
        for ax, rms in zip(axes, (r.heave_acc_rms, r.roll_acc_rms)):
            ax.plot(rms, r.harvested, "o-", label=r.parameter)
            ax.annotate(f"{_xvals(r)[0]:.3g}", (rms[0], r.harvested[0]), fontsize=7)
            ax.annotate(f"{_xvals(r)[-1]:.3g}", (rms[-1], r.harvested[-1]), fontsize=7)
    for ax, name in zip(axes, ("heave_acc_rms", "roll_acc_rms")):
        ax.set_xlabel(f"{name} ({unit_of(name)})")
    for ax in axes:
        ax.set_ylabel("mean harvested power (W)")
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
