"""Figure 6 equivalent: the characteristic determinant over the complex ``s`` plane.

The paper plots its objective ``|det(A(s) - sI)|`` over ``(Re s, Im s)`` to see roughly
where the four roots are. Here the colour is ``log10 |det A(s)|`` of the scaled augmented
matrix (:class:`hiirs.modal.SystemMatrices`, shifted so that its median over the map is
zero) or of ``det B(s)`` for a system without network; the certified eigenvalues are
marked and numbered (a key gives their labels), the singular points on the real axis shown
as crosses.
"""

from __future__ import annotations

import os

import numpy as np

from hiirs.modal.solver import modal_analysis
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.modal.result import ModalAnalysis
from hiirs.numerics.grid import rad_to_hz
from hiirs.output.plotting import save_figure, subplots

__all__ = ["plot_determinant_map", "determinant_map"]


def determinant_map(system, region: Rectangle = DEFAULT_MODAL_REGION, *, points: int = 240
                    ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """``log10 |det|`` on a ``points x points`` grid over ``region``.

    Parameters
    ----------
    system : CoupledSystem
        With or without a network (the scaled augmented determinant of
        :class:`~hiirs.modal.evaluator.SystemMatrices`).
    region : Rectangle, optional
        Area of the complex plane in rad/s (default the modal region).
    points : int, optional
        Grid points per axis (default 240).

    Returns
    -------
    re, im : numpy.ndarray, shape (points,)
    logdet : numpy.ndarray, shape (points, points)
        Indexed ``[im, re]``; median shifted to 0; NaN where not finite.
    """
    mats = SystemMatrices(system)
    re = np.linspace(region.re_min, region.re_max, points)
    im = np.linspace(region.im_min, region.im_max, points)
    s = (re[None, :] + 1j * im[:, None]).ravel()
    ld = mats.log_det(s).real.reshape(points, points) / np.log(10.0)
    ld = np.where(np.isfinite(ld), ld, np.nan)
    ld = ld - np.nanmedian(ld)
    return re, im, ld


def plot_determinant_map(system, path: str | os.PathLike, region: Rectangle = DEFAULT_MODAL_REGION, *,
                         analysis: ModalAnalysis | None = None, points: int = 240, title: str = "") -> ModalAnalysis:
    """Write the determinant map with the found roots marked as a PNG.

    Parameters
    ----------
    system : CoupledSystem
    path : path-like
        PNG file to write (atomically).
    region : Rectangle, optional
        Area plotted (default the modal region).
    analysis : ModalAnalysis, optional
        Roots to mark; computed with :func:`modal_analysis` over ``region`` if omitted.
    points : int, optional
        Grid points per axis (default 240).
    title : str, optional

    Returns
    -------
    ModalAnalysis
        The analysis whose roots are marked.
    """
    if analysis is None:
        analysis = modal_analysis(system, region, real_interval=(region.re_min, 0.0) if region.re_min < 0 else None)
    re, im, ld = determinant_map(system, region, points=points)
    fig, ax = subplots(figsize=(7.5, 5.5))
    lo, hi = np.nanpercentile(ld, [1, 99])
    mesh = ax.pcolormesh(re, rad_to_hz(im), ld, shading="auto", cmap="viridis", vmin=lo, vmax=hi)
    fig.colorbar(mesh, ax=ax, label="log10 |det| (scaled, median 0)")
    # each root numbered at its marker, the numbers explained in a key
    key = []
    for k, m in enumerate(analysis.modes):
        x, y = m.eigenvalue.real, rad_to_hz(m.eigenvalue.imag)
        ax.plot(x, y, "o", mfc="none", mec="red", ms=10, mew=2)
        ax.annotate(str(k + 1), (x, y), textcoords="offset points", xytext=(-22, 14 + 12 * (k % 2)),
                    color="white", fontsize=8, fontweight="bold",
                    arrowprops={"arrowstyle": "-", "color": "white", "lw": 0.6})
        key.append(f"{k + 1}  {m.label}: {m.eigenvalue.real:.2f}{m.eigenvalue.imag:+.2f}i")
    for m in analysis.hydraulic_modes:
        ax.plot(m.eigenvalue.real, rad_to_hz(m.eigenvalue.imag), "s", mfc="none", mec="orange", ms=9, mew=2)
    if key:
        ax.text(0.02, 0.97, "\n".join(key), transform=ax.transAxes, va="top", color="white", fontsize=8,
                bbox={"facecolor": "black", "alpha": 0.35, "linewidth": 0})
    sp = [p.s for p in analysis.singular_points if region.re_min <= p.s <= region.re_max]
    if sp:
        ax.plot(sp, np.full(len(sp), rad_to_hz(region.im_min)), "x", color="white", ms=7,
                label="singular points (real axis)")
        ax.legend(loc="upper right", fontsize=8)
    ax.set_xlabel("Re s [1/s]")
    ax.set_ylabel("Im s / 2π [Hz]")
    c = analysis.certificate
    ax.set_title(title or f"det map: {c.found} of {c.expected} roots, certificate "
                          f"{'holds' if c.holds else 'DOES NOT HOLD'}")
    save_figure(fig, path)
    return analysis
