"""The comfort–energy front drawn from its document (:func:`hiirs.optimise.front.front_document`),
so that ``hiirs optimise`` and the report's section draw the same figure from the same numbers."""

from __future__ import annotations

import numpy as np

from hiirs.output.plotting import subplots

__all__ = ["plot_front"]


def _series(doc: dict, road: str, key: str):
    comfort, power = doc["objectives"]["comfort"], doc["objectives"]["power"]
    pts = doc["points"]
    x = np.array([p["metrics"][comfort][road][key] for p in pts], dtype=float)
    y = np.array([p["metrics"][power][road][key] for p in pts], dtype=float)
    return x, y


def _panel(ax, doc: dict, road: str) -> None:
    comfort, power = doc["objectives"]["comfort"], doc["objectives"]["power"]
    ok = np.array([p["verified"] for p in doc["points"]], dtype=bool)
    xs, ys = _series(doc, road, "surrogate")
    xm, ym = _series(doc, road, "simulated_mean")
    xe, ye = _series(doc, road, "simulated_ci95")
    ax.plot(xs, ys, "o", mfc="none", color="0.45", label="front, surrogate")
    for sel, colour, text in ((ok, "tab:blue", "simulated, verified"), (~ok, "tab:red", "simulated, marked")):
        if sel.any():
            ax.errorbar(xm[sel], ym[sel], xerr=xe[sel], yerr=ye[sel], fmt="s", ms=4, color=colour, capsize=2,
                        label=f"{text} (95 %)")
    base = doc["base"]["metrics"]
    ax.errorbar([base[comfort][road]["simulated_mean"]], [base[power][road]["simulated_mean"]],
                xerr=[base[comfort][road]["simulated_ci95"]], yerr=[base[power][road]["simulated_ci95"]],
                fmt="*", ms=11, color="k", label=f"{doc['configuration']}, simulated")
    trad = doc["references"]["traditional"][road][comfort]
    ax.axvline(trad, color="tab:green", ls="--", label="traditional car")
    for name, ref in doc["references"].items():
        if name != "traditional":
            ax.plot([ref[road][comfort]], [ref[road][power]], "D", color="tab:purple",
                    label=f"{name.replace('_', ' ')} prediction")
    ax.set_xlabel(f"{comfort} ({doc['units'][comfort]})")
    ax.set_ylabel(f"{power} ({doc['units'][power]})")
    ax.set_title(road.replace("_", " "))
    ax.grid(True, alpha=0.3)


def plot_front(doc: dict):
    """One panel per road: the front by the surrogate and by simulation, the base design and the references.

    Parameters
    ----------
    doc : dict
        :func:`hiirs.optimise.front.front_document`.

    Returns
    -------
    matplotlib.figure.Figure
    """
    roads = doc["roads"]
    fig, axes = subplots(1, len(roads), figsize=(5.2 * len(roads), 4.2), squeeze=False)
    for ax, road in zip(axes[0], roads):
        _panel(ax, doc, road)
    axes[0][0].legend(fontsize=7, loc="best")
    fig.tight_layout()
    return fig
