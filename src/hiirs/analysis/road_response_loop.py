"""A slow reference of :func:`hiirs.analysis.road_response.road_response`: one frequency at a time.

Every frequency gets its own FRF evaluation, its own input matrix (from the scalar
formulas ``S_D = S_q(f/u)/u`` and ``S_X = γ(f/u) S_D``) and explicit quadratic forms
``conj(h) @ S @ h``; the band integrals are plain trapezoidal sums over the grid points
in the band plus linearly interpolated edges. Meant for tests and benchmarks only.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs import defaults, outputs
from hiirs.analysis.road_response import HEAVE_WEIGHTING, ROLL_WEIGHTING, RoadResponse, finish_response
from hiirs.analysis.road_transfer import output_names, output_transfers
from hiirs.numerics.grid import FrequencyGrid, resolve_grid
from hiirs.spectra import check_band
from hiirs.comfort.iso2631 import weighting_magnitude
from hiirs.errors import ModelError
from hiirs.road.coherence import CoherenceModel
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.system import CoupledSystem, frequency_response

__all__ = ["road_response_loop"]


def _input_matrix(road_spectrum: RoadSpectrum, coherence: CoherenceModel, fk: float, u: float,
                  n_road: int) -> NDArray:
    sd = float(road_spectrum.spatial_psd(fk / u)) / u
    if n_road == 1:
        return np.array([[sd]])
    if n_road != 2:
        raise ModelError(f"the reference loop takes one or two road inputs, the model has {n_road}")
    g = float(coherence.coherence(np.array(fk / u)))
    return np.array([[sd, g * sd], [g * sd, sd]])


def _integral(f: NDArray, p: NDArray, band: tuple[float, float]) -> float:
    lo, hi = band
    total = 0.0
    for a in range(f.size - 1):
        fa, fb = f[a], f[a + 1]
        x0, x1 = max(fa, lo), min(fb, hi)
        if x1 <= x0:
            continue
        p0 = p[a] + (p[a + 1] - p[a]) * (x0 - fa) / (fb - fa)
        p1 = p[a] + (p[a + 1] - p[a]) * (x1 - fa) / (fb - fa)
        total += 0.5 * (p0 + p1) * (x1 - x0)
    return total


def _peak(f: NDArray, p: NDArray, peak_band: tuple[float, float]) -> tuple[float, bool]:
    inside = [k for k in range(f.size) if peak_band[0] <= f[k] <= peak_band[1]]
    kb = max(inside, key=lambda k: p[k])
    interior = inside[0] < kb < inside[-1]
    if interior and min(p[kb - 1], p[kb], p[kb + 1]) > 0.0:
        x = np.log(f[kb - 1:kb + 2])
        y = np.log(p[kb - 1:kb + 2])
        a2, a1, _ = np.polyfit(x, y, 2)
        return (math.exp(min(max(-a1 / (2 * a2), x[0]), x[2])) if a2 < 0 else f[kb]), interior
    return f[kb], interior


def road_response_loop(system: CoupledSystem, road_spectrum: RoadSpectrum,
                       coherence: CoherenceModel, speed: float, grid: FrequencyGrid | ArrayLike | None = None, *,
                       band: tuple[float, float] | None = None, peak_band: tuple[float, float] | None = None,
                       nodes: Sequence[str] = (), branches: Sequence[str] = (),
                       strokes: Mapping[str, float] | None = None) -> RoadResponse:
    """Slow reference of :func:`~hiirs.analysis.road_response.road_response`.

    Parameters
    ----------
    system : CoupledSystem
        The car (a :class:`~hiirs.analysis.road_transfer.RoadTransfer` is not accepted here).
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track.
    coherence : CoherenceModel
        Left/right coherence γ(n).
    speed : float
        Vehicle speed in m/s (> 0).
    grid : FrequencyGrid or array_like, optional
        The frequency grid (Hz) covering ``band`` and ``peak_band``; default as for
        :func:`~hiirs.analysis.road_response.road_response`.
    band : tuple of float, optional
        RMS band ``(f_lo, f_hi)`` in Hz; default the grid's band.
    peak_band : tuple of float, optional
        Band of the "natural frequency" search, Hz (default ``hiirs.defaults``
        ``road.peak_band``).
    nodes, branches : sequence of str, optional
        Network node pressures / branch inlet flows to add as outputs.
    strokes : mapping of str to float, optional
        Full stroke in m per cylinder name, for ``stroke_usage``.

    Returns
    -------
    RoadResponse
        Same fields as :func:`~hiirs.analysis.road_response.road_response`.
    """
    u = check_positive_finite("speed", speed)
    peak_band = check_band("peak_band", defaults.get("road.peak_band") if peak_band is None else peak_band)
    grid, band = resolve_grid(grid, band, cover=(peak_band,))
    peak_band = grid.check(peak_band, "peak_band")
    f_arr = grid.f
    names = output_names(system, tuple(nodes), tuple(branches))
    nr = len(system.mechanics.road_names)
    rows = []
    for k, fk in enumerate(f_arr):
        resp = frequency_response(system, grid.s[k:k + 1])
        hk = output_transfers(system, resp, names)[0]
        s2 = _input_matrix(road_spectrum, coherence, fk, u, nr)
        rows.append([float(np.real(np.conj(hk[o]) @ s2 @ hk[o])) for o in range(hk.shape[0])])
    psd = np.maximum(np.array(rows), 0.0)
    rms = np.array([math.sqrt(_integral(f_arr, psd[:, o], band)) for o in range(psd.shape[1])])
    weights = {"heave_acc": HEAVE_WEIGHTING, "roll_acc": ROLL_WEIGHTING}
    peaks, wrms = {}, {}
    for name in ("heave_acc", "roll_acc"):
        if name not in names:
            continue
        p = psd[:, names.index(name)]
        peaks[name] = _peak(f_arr, p, peak_band)
        w2 = np.array([float(weighting_magnitude(fk, weights[name])) ** 2 for fk in f_arr])
        wrms[name] = math.sqrt(_integral(f_arr, w2 * p, band))
    cylinders = tuple(c.name for c in system.mechanics.cylinders)
    return finish_response(f_arr, u, band, peak_band, road_spectrum.coefficient, names,
                           tuple(outputs.unit_of(n) for n in names), psd, rms, peaks, wrms,
                           cylinders, strokes)
