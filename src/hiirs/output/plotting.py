"""Figures written as PNG files (atomic writes), made without pyplot's global state.

Figures are :class:`matplotlib.figure.Figure` objects drawn on their own Agg canvas
(:func:`new_figure`, :func:`subplots`): importing or using this module never selects a
matplotlib backend, so a notebook's or an application's backend is left alone.
"""

from __future__ import annotations

import io
import os
import sys

import numpy as np
from matplotlib.backends.backend_agg import FigureCanvasAgg
from matplotlib.figure import Figure
from matplotlib.layout_engine import PlaceHolderLayoutEngine

from hiirs.output.files import atomic_write_bytes

__all__ = ["new_figure", "subplots", "save_figure", "plot_frf", "figure_png"]


def new_figure(figsize: tuple[float, float]) -> Figure:
    """An empty figure on its own Agg canvas (not registered with pyplot).

    Parameters
    ----------
    figsize : tuple of float
        Width and height in inches.

    Returns
    -------
    matplotlib.figure.Figure
    """
    fig = Figure(figsize=figsize)
    FigureCanvasAgg(fig)
    return fig


def subplots(nrows: int = 1, ncols: int = 1, *, figsize: tuple[float, float],
             sharex: bool = False, sharey: bool = False, squeeze: bool = True):
    """A figure and a grid of axes, as :func:`matplotlib.pyplot.subplots` without pyplot.

    Parameters
    ----------
    nrows, ncols : int
        Grid shape.
    figsize : tuple of float
        Width and height in inches.
    sharex, sharey : bool
        Share the x (y) axis between the axes.
    squeeze : bool
        As in :meth:`matplotlib.figure.Figure.subplots` (``False``: always a 2-D array).

    Returns
    -------
    fig : matplotlib.figure.Figure
    axes : matplotlib.axes.Axes or numpy.ndarray of Axes
    """
    fig = new_figure(figsize)
    axes = fig.subplots(nrows, ncols, sharex=sharex, sharey=sharey, squeeze=squeeze)
    return fig, axes


def _release(fig) -> None:
    """Forget a figure that pyplot manages (figures of :func:`new_figure` have no manager)."""
    if getattr(fig.canvas, "manager", None) is not None and "matplotlib.pyplot" in sys.modules:
        sys.modules["matplotlib.pyplot"].close(fig)


def _single_draw(fig) -> None:
    """Drop the placeholder that ``Figure.tight_layout`` leaves as the figure's layout engine.

    With any layout engine set, ``savefig`` draws the whole figure once more before the draw
    it writes (every tick and label laid out twice); the placeholder lays out nothing, and
    the file is the same without it.
    """
    if isinstance(fig.get_layout_engine(), PlaceHolderLayoutEngine):
        fig.set_layout_engine(None)


def figure_png(fig) -> bytes:
    """Render a figure to PNG bytes (fixed metadata, so equal figures give equal bytes).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure to render at 110 dpi; a figure that pyplot manages is closed afterwards.

    Returns
    -------
    bytes
        The PNG file content.
    """
    buf = io.BytesIO()
    _single_draw(fig)
    fig.savefig(buf, format="png", dpi=110, metadata={"Software": None})
    _release(fig)
    return buf.getvalue()


def save_figure(fig, path: str | os.PathLike) -> None:
    """Write a figure as PNG atomically.

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Figure to render (a figure that pyplot manages is closed afterwards).
    path : str or path-like
        PNG file to write (parent folders are created).
    """
    atomic_write_bytes(path, figure_png(fig))


_POWER_OF_S = {"displacement": 0, "velocity": 1, "acceleration": 2}


def plot_frf(response, path: str | os.PathLike, *, kind: str = "displacement",
             outputs: tuple[str, ...] | None = None, title: str = "",
             rotations: tuple[str, ...] = ()) -> None:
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
    rotations : tuple of str
        Names of the DOFs that are rotations (labelled in rad/m; the others in m/m),
        e.g. those of the model's ``roll`` and ``pitch`` roles.
    """
    names = outputs or response.dof_names
    f = response.frequency_hz
    fig, axes = subplots(len(names), 1, figsize=(7, 2.2 * len(names)), sharex=True, squeeze=False)
    for ax, name in zip(axes[:, 0], names):
        h = response.dof(name, kind)
        for j, road in enumerate(response.road_names):
            ax.loglog(f, np.abs(h[:, j]), label=f"from {road} road")
        unit = "rad/m" if name in rotations else "m/m"
        ax.set_ylabel(f"|{name}| [{unit}·s^-{ _POWER_OF_S[kind]}]"
                      if kind != "displacement" else f"|{name}| [{unit}]")
        ax.grid(True, which="both", alpha=0.3)
        ax.legend(fontsize=8)
    axes[-1, 0].set_xlabel("frequency [Hz]")
    if title:
        axes[0, 0].set_title(title)
    fig.tight_layout()
    save_figure(fig, path)


def __getattr__(name: str):
    # ``from hiirs.output.plotting import plt`` (older figure modules): pyplot itself, imported on
    # demand; importing it does not select a backend. New code uses :func:`subplots`.
    if name == "plt":
        import matplotlib.pyplot

        return matplotlib.pyplot
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")
