"""Response of a car to a random road (paper section 3.2.2, Eqs. 48-55).

Conventions
-----------
* Every PSD is **one-sided per Hz**: the variance of a signal is the integral of its
  PSD over positive frequencies only. For the paper's two-track road the input matrix
  is ``S(f) = [[S_D, S_X], [S_X, S_D]]`` with ``S_D = S_q(f/u)/u`` (Eq. 48) and
  ``S_X = γ(f/u) S_D`` (Eqs. 52-54, :mod:`hiirs.road.coherence`); a one-input model
  takes ``[[S_D]]``; any other ``r × r`` matrix goes to :func:`road_response_from_psd`.
* An output with transfer functions ``H_i`` from the road inputs has the PSD
  ``S_i = H_i^* S H_i^T`` (Eq. 55, :func:`hiirs.spectra.response_psd`).
* RMS values integrate the PSD over ``band`` (trapezoidal rule, band edges
  interpolated; :func:`hiirs.spectra.band_rms`). The band is an explicit argument:
  the paper does not state it; the configuration's ``analysis.band`` is what the
  callers in hiirs pass.

Outputs and statistics carry the catalogue's names (:mod:`hiirs.outputs`): the outputs
of :mod:`hiirs.analysis.road_transfer` (``heave_acc``, ``roll_acc``, ``travel[<strut>]``,
``tyre_load[<strut>]``, ``pressure[<node>]``, ``flow[<branch>]``) and

* ``heave_acc_peak_hz``, ``roll_acc_peak_hz``: frequency of the maximum of the
  acceleration PSD inside ``peak_band`` (default ``hiirs.defaults`` ``road.peak_band``, 0.5-4 Hz: the body
  modes, below the wheel hop), refined by a log-log parabola
  (:func:`hiirs.spectra.peak_frequency`); the "natural frequency" of the paper's
  Tables 5-6. If the maximum lies on an edge of the band ``*_peak_interior`` is False
  and the value is the edge frequency.
* ``heave_acc_rms_wk`` (ISO 2631-1 ``Wk``) and ``roll_acc_rms_we`` (``We``) over the
  same band, at the centre of gravity.
* ``stroke_usage[<strut>]`` = ``3 σ_travel / (stroke / 2)`` for the cylinders whose
  stroke is given.

A model without roll gives NaN roll statistics.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.analysis.road_result import RoadResponse, finish_response
from hiirs import defaults
from hiirs.analysis.road_transfer import RoadTransfer, road_transfer
from hiirs.numerics.grid import FrequencyGrid, as_grid, resolve_grid
from hiirs.spectra import check_band
from hiirs.comfort.iso2631 import weighted_rms
from hiirs.errors import ModelError
from hiirs.road.coherence import CoherenceModel
from hiirs.road.tracks import track_psd_matrix
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.spectra import band_rms, peak_frequency, response_psd
from hiirs.system import CoupledSystem

__all__ = ["BYTES_PER_POINT", "HEAVE_WEIGHTING", "ROLL_WEIGHTING", "RoadResponse", "road_response",
           "road_response_from_psd", "road_input_psd", "finish_response"]

#: the working memory of a road response per frequency point of one design, bytes (an upper
#: estimate for the memory guards: about 2.6 kB were measured on the paper car, 2026-12-25)
BYTES_PER_POINT = 16.0 * 400

#: ISO 2631-1 weightings applied to body heave and roll acceleration.
HEAVE_WEIGHTING = "Wk"
ROLL_WEIGHTING = "We"


def _peak_interior(f: NDArray, psd: NDArray, peak_band: tuple[float, float]) -> NDArray[np.bool_]:
    """True where the grid maximum within peak_band is not its first or last grid point."""
    idx = np.flatnonzero((f >= peak_band[0]) & (f <= peak_band[1]))
    k = np.argmax(psd[idx], axis=0)
    return (k > 0) & (k < idx.size - 1)


def road_input_psd(road_spectrum: RoadSpectrum, coherence: CoherenceModel, speed: float,
                   f: ArrayLike, wheel_positions) -> NDArray[np.complex128]:
    """The road input PSD matrix of wheels at ``wheel_positions`` (any number of them).

    Parameters
    ----------
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track.
    coherence : CoherenceModel
        Lateral coherence model.
    speed : float
        Vehicle speed in m/s (> 0).
    f : array_like
        Frequencies in Hz, ``(nfreq,)``.
    wheel_positions : sequence of (float, float)
        ``(x, y)`` of each wheel (``MechanicalModel.wheel_positions``).

    Returns
    -------
    numpy.ndarray
        ``(nfreq, r, r)``, one-sided, m²/Hz (:func:`hiirs.road.tracks.track_psd_matrix`:
        lateral coherence by track distance, exact wheelbase delay).
    """
    return track_psd_matrix(road_spectrum, coherence, wheel_positions, speed, f)


def road_response_from_psd(transfer: RoadTransfer, input_psd: ArrayLike, *, speed: float,
                           band: tuple[float, float] | None = None,
                           peak_band: tuple[float, float] | None = None,
                           strokes: Mapping[str, float] | None = None,
                           road_coefficient: float = math.nan) -> RoadResponse:
    """PSDs and statistics of every output for a given road input PSD matrix (Eq. 55).

    Parameters
    ----------
    transfer : RoadTransfer
        From :func:`road_transfer`.
    input_psd : array_like
        ``(nfreq, r, r)`` one-sided road input PSD matrix per Hz (m²/Hz), Hermitian
        positive semidefinite, ``r`` the number of road inputs.
    speed : float
        Vehicle speed in m/s (> 0), recorded in the result.
    band : tuple of float, optional
        RMS band in Hz; default the band of the transfer's grid.
    peak_band : tuple of float, optional
        Band of the "natural frequency" search, Hz (default ``hiirs.defaults``
        ``road.peak_band``).
    strokes : mapping of str to float, optional
        Full stroke in m per cylinder, for ``stroke_usage``.
    road_coefficient : float, optional
        G_d(n0) to record (m³).

    Returns
    -------
    RoadResponse
    """
    u = check_positive_finite("speed", speed)
    grid = transfer.grid
    band = grid.check(band)
    peak_band = grid.check(defaults.get("road.peak_band") if peak_band is None else peak_band, "peak_band")
    f_arr = grid.f
    psd = response_psd(transfer.h, input_psd)  # (nfreq, nout)
    rms = band_rms(grid, psd, band)
    acc = [n for n in ("heave_acc", "roll_acc") if n in transfer.names]
    cols = psd[:, [transfer.index(n) for n in acc]]
    pk = peak_frequency(grid, cols, peak_band)
    inside = _peak_interior(f_arr, cols, peak_band)
    weights = {"heave_acc": HEAVE_WEIGHTING, "roll_acc": ROLL_WEIGHTING}
    peaks = {n: (pk[k], inside[k]) for k, n in enumerate(acc)}
    wrms = {n: weighted_rms(grid, cols[:, k], weights[n], band) for k, n in enumerate(acc)}
    return finish_response(f_arr, u, band, peak_band, road_coefficient, transfer.names,
                           transfer.units, psd, rms, peaks, wrms, transfer.cylinders, strokes)


def road_response(system: CoupledSystem | RoadTransfer, road_spectrum: RoadSpectrum,
                  coherence: CoherenceModel, speed: float, grid: FrequencyGrid | ArrayLike | None = None, *,
                  band: tuple[float, float] | None = None, peak_band: tuple[float, float] | None = None,
                  nodes: Sequence[str] = (), branches: Sequence[str] = (),
                  strokes: Mapping[str, float] | None = None) -> RoadResponse:
    """PSDs and RMS values of the response to a random road (Eq. 55).

    Parameters
    ----------
    system : CoupledSystem or RoadTransfer
        The car, or transfer functions already evaluated by :func:`road_transfer`
        (then ``grid`` must be omitted or equal to its grid, and ``nodes`` /
        ``branches`` are those of the transfer).
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track.
    coherence : CoherenceModel
        Left/right coherence γ(n) (two road inputs).
    speed : float
        Vehicle speed in m/s (> 0).
    grid : FrequencyGrid or array_like, optional
        The frequency grid (Hz) covering ``band`` and ``peak_band``; log spacing with
        >= 2000 points over 0.5-50 Hz resolves the body and wheel resonances to well below
        0.1 %. Default (with a system): the log grid of ``hiirs.defaults``
        ``frequency.points`` points spanning ``band`` and ``peak_band``.
    band : tuple of float, optional
        RMS band in Hz (the configuration's ``analysis.band``); default the grid's band
        (without a grid, ``hiirs.defaults`` ``frequency.band``).
    peak_band : tuple of float, optional
        Band of the "natural frequency" search, Hz (default ``hiirs.defaults``
        ``road.peak_band``).
    nodes, branches : sequence of str
        Network node pressures / branch inlet flows to add (only with a system).
    strokes : mapping of str to float, optional
        Full stroke in m per cylinder name, for ``stroke_usage``.

    Returns
    -------
    RoadResponse
    """
    u = check_positive_finite("speed", speed)
    peak_band = check_band("peak_band", defaults.get("road.peak_band") if peak_band is None else peak_band)
    if isinstance(system, RoadTransfer):
        tr = system
        if grid is not None and as_grid(grid) != tr.grid:
            raise ModelError("grid differs from the grid of the given RoadTransfer")
        if nodes or branches:
            raise ModelError("nodes/branches must be chosen in road_transfer when a RoadTransfer is given")
    else:
        grid, band = resolve_grid(grid, band, cover=(peak_band,))
        grid.check(peak_band, "peak_band")
        tr = road_transfer(system, grid, nodes=nodes, branches=branches)
    s_in = road_input_psd(road_spectrum, coherence, u, tr.f, tr.wheel_positions)
    return road_response_from_psd(tr, s_in, speed=u, band=band, peak_band=peak_band,
                                  strokes=strokes, road_coefficient=road_spectrum.coefficient)
