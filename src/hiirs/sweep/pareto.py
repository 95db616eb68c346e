"""Pareto fronts of two objectives and their plot."""

from __future__ import annotations

import numpy as np

__all__ = ["pareto_mask", "plot_fronts"]


def pareto_mask(a, b, *, maximise_b: bool = False) -> np.ndarray:
    """Non-dominated rows for minimising ``a`` and minimising (or maximising) ``b``.

    A row is dominated when another row is at least as good in both objectives and
    strictly better in one. Identical rows do not dominate each other. Rows with a
    NaN objective are never on the front. ``O(n log n)``.

    Parameters
    ----------
    a, b : array_like, shape (n,)
    maximise_b : bool

    Returns
    -------
    ndarray of bool, shape (n,)
    """
    a = np.asarray(a, dtype=float)
    b = np.asarray(b, dtype=float)
    if maximise_b:
        b = -b
    n = a.size
    mask = np.zeros(n, dtype=bool)
    ok = np.flatnonzero(np.isfinite(a) & np.isfinite(b))
    if ok.size == 0:
        return mask
    order = ok[np.lexsort((b[ok], a[ok]))]
    best = np.inf
    k = 0
    while k < order.size:
        # a group of identical points
        j = k
        while j + 1 < order.size and a[order[j + 1]] == a[order[k]] and b[order[j + 1]] == b[order[k]]:
            j += 1
        bk = b[order[k]]
        if bk < best:
            mask[order[k:j + 1]] = True
            best = bk
        k = j + 1
    return mask


def plot_fronts(panels, path) -> None:
    """Scatter plots with the non-dominated points highlighted, one panel per front.

    Parameters
    ----------
    panels : sequence of (x, y, mask, xlabel, ylabel)
    path : path-like
        PNG file (written atomically).
    """
    import matplotlib.pyplot as plt

    from hiirs.output.plotting import save_figure

    fig, axes = plt.subplots(1, len(panels), figsize=(5.2 * len(panels), 4.2), squeeze=False)
    for ax, (x, y, mask, xl, yl) in zip(axes[0], panels):
        x = np.asarray(x, dtype=float)
        y = np.asarray(y, dtype=float)
        ax.scatter(x[~mask], y[~mask], s=6, c="0.7", label="designs", rasterized=True)
        order = np.argsort(x[mask])
        ax.plot(x[mask][order], y[mask][order], "o-", ms=3.5, c="tab:red", lw=1,
                label=f"Pareto front ({int(mask.sum())})")
        ax.set_xlabel(xl)
        ax.set_ylabel(yl)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
    fig.tight_layout()
    save_figure(fig, path)
