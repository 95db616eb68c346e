"""The root-locus figure: eigenvalues in the s plane and natural frequencies along the parameter.

Drawn on a figure of its own (:func:`hiirs.output.plotting.new_figure`, no pyplot state);
matplotlib is imported only here.
"""

from __future__ import annotations

import os

import numpy as np

from hiirs.output.plotting import new_figure, save_figure

__all__ = ["plot_root_locus"]


def plot_root_locus(locus, path: str | os.PathLike, *, title: str = "") -> None:
    """Write the root locus as a PNG: ``s`` plane (left) and ``f_n`` against the parameter (right).

    Points are coloured by their label at each step; each track is joined by a grey
    line; crossings are circled and label changes marked with a triangle; steps that are
    not certified are marked with a red cross.

    Parameters
    ----------
    locus : RootLocus
        The result of :func:`hiirs.modal.locus.root_locus`.
    path : str or path-like
        PNG file to write (atomically).
    title : str, optional
        Figure title; default the parameter's key.
    """
    fig = new_figure((11.0, 4.8))
    ax_s, ax_f = fig.subplots(1, 2)
    ev, f = locus.eigenvalues, locus.frequency_hz
    x = locus.values
    names = sorted({lab for row in locus.labels for lab in row if lab})
    colours = {lab: f"C{i % 10}" for i, lab in enumerate(names)}
    for j in range(locus.n_tracks):
        ax_s.plot(ev[:, j].real, ev[:, j].imag, "-", color="0.75", lw=0.8, zorder=1)
        ax_f.plot(x, f[:, j], "-", color="0.75", lw=0.8, zorder=1)
    for lab in names:
        mask = np.array([[row[j] == lab for j in range(locus.n_tracks)] for row in locus.labels])
        kk, jj = np.nonzero(mask)
        ax_s.scatter(ev[kk, jj].real, ev[kk, jj].imag, s=12, color=colours[lab], label=lab, zorder=2)
        ax_f.scatter(x[kk], f[kk, jj], s=12, color=colours[lab], label=lab, zorder=2)
    for n, (k, i, j) in enumerate(locus.crossings):
        for t in (i, j):
            ax_s.scatter(ev[k, t].real, ev[k, t].imag, s=70, facecolors="none", edgecolors="k", zorder=3,
                         label="crossing" if n == 0 and t == i else None)
            ax_f.scatter(x[k], f[k, t], s=70, facecolors="none", edgecolors="k", zorder=3)
    for n, (k, t, _, _) in enumerate(locus.label_changes):
        ax_s.scatter(ev[k, t].real, ev[k, t].imag, s=60, marker="^", color="k", zorder=4,
                     label="label change" if n == 0 else None)
        ax_f.scatter(x[k], f[k, t], s=60, marker="^", color="k", zorder=4)
    bad = np.flatnonzero(~locus.certified)
    for n, k in enumerate(bad):
        ax_f.axvline(x[k], color="r", lw=0.8, ls=":", label="not certified" if n == 0 else None)
    ax_s.annotate("start", (ev[0, 0].real, ev[0, 0].imag), fontsize=7) if locus.n_tracks else None
    ax_s.set_xlabel("Re s [1/s]")
    ax_s.set_ylabel("Im s [rad/s]")
    ax_s.grid(True, alpha=0.3)
    ax_s.legend(fontsize=7, loc="best")
    ax_f.set_xlabel(f"{locus.key} [{locus.unit}]")
    ax_f.set_ylabel("natural frequency [Hz]")
    ax_f.grid(True, alpha=0.3)
    ax_f.legend(fontsize=7, loc="best")
    fig.suptitle(title or f"root locus over {locus.key}", fontsize=10)
    fig.tight_layout()
    save_figure(fig, path)
