"""Figures written as PNG files (Agg backend, atomic writes)."""

from __future__ import annotations

import io
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from hiirs.io import atomic_write_bytes  # noqa: E402

__all__ = ["save_figure", "plot_frf", "figure_png"]


def figure_png(fig) -> bytes:
    """Render a figure to PNG bytes (fixed metadata, so equal figures give equal bytes) and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure to render at 110 dpi (closed afterwards).

    Returns
    -------
    bytes
        The PNG file content.
    """
    buf = io.BytesIO()
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    plt.close(fig)
    return buf.getvalue()


def save_figure(fig, path: str | os.PathLike) -> None:
    """Write a figure as PNG atomically and close it.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure to render (closed afterwards).
    path : str or path-like
        PNG file to write (parent folders are created).
    """
    atomic_write_bytes(path, figure_png(fig))


def plot_frf(response, path: str | os.PathLike, *, kind: str = "displacement",
             outputs: tuple[str, ...] | None = None, title: str = "") -> None:
    """Plot magnitudes of DOF transfer functions from each road input.

    Parameters
    ----------
    response : FrequencyResponse
    path : path-like
        PNG file to write.
    kind : {"displacement", "velocity", "acceleration"}
    outputs : tuple of str, optional
        DOF names; all when omitted.
    title : str
    """
    names = outputs or response.dof_names
    f = response.frequency_hz
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 2.2 * len(names)), sharex=True,
                             squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        h = response.dof(name, kind)
        for j, road in enumerate(response.road_names):
            ax.loglog(f, np.abs(h[:, j]), label=f"from {road} road")
        unit = "rad/m" if name == "theta" else "m/m"
        ax.set_ylabel(f"|{name}| [{unit}·s^-{ {'displacement': 0, 'velocity': 1, 'acceleration': 2}[kind]}]"
                      if kind != "displacement" else f"|{name}| [{unit}]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("frequency [Hz]")
    if title:
        axes[0, 0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)
