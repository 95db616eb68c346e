"""Road input PSD matrix of any number of wheels: lateral coherence and longitudinal delay.

Wheel ``i`` stands at ``(x_i, y_i)`` on the body (x forward, y left). Every wheel on the
same lateral position runs in the same track; wheels on tracks ``d = |y_i − y_j|`` apart
see elevations of coherence ``γ(n; d)`` (the road's coherence model evaluated for that
track distance); a wheel ``x_front − x_i`` behind the foremost one meets the same road
``τ_i = (x_front − x_i) / u`` later. With ``S_D(f) = S_q(f/u)/u`` (one-sided per Hz),

``S_jk(f) = γ(f/u; |y_j − y_k|) · S_D(f) · exp(−j 2π f (τ_k − τ_j))``,

the convention of :func:`hiirs.spectra.response_psd` (``S_y = Σ conj(H_j) S_jk H_k``):
the cross-spectrum of a front and a rear wheel in one track has the phase ``−ω L / u``.
The matrix is Hermitian positive semi-definite at every frequency for a positive
semi-definite lateral coherence.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import fields, replace

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.errors import ModelError
from hiirs.road.coherence import CoherenceModel, assemble_psd_matrix
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite

__all__ = ["track_psd_matrix", "coherence_at_distance", "wheel_positions_psd"]


def coherence_at_distance(model: CoherenceModel, distance: float, n: NDArray) -> NDArray:
    """Coherence of two tracks ``distance`` apart (1 for one track).

    Parameters
    ----------
    model : CoherenceModel
        The road's coherence model; a model with a ``track`` field is re-evaluated for
        ``distance`` (the isotropic road), one without uses its own law.
    distance : float
        Lateral distance of the tracks in m (>= 0).
    n : numpy.ndarray
        Spatial frequencies in cycles/m.

    Returns
    -------
    numpy.ndarray
        Shape of ``n``, real, in [-1, 1].
    """
    if distance == 0.0:
        return np.ones_like(n, dtype=np.float64)
    names = {f.name for f in fields(model)} if hasattr(model, "__dataclass_fields__") else set()
    m = replace(model, track=float(distance)) if "track" in names else model
    gamma = np.asarray(m.coherence(n), dtype=np.float64)
    if gamma.shape != n.shape or not np.all(np.abs(gamma) <= 1.0):
        raise ModelError("coherence model returned values of the wrong shape or outside [-1, 1]")
    return gamma


def track_psd_matrix(spectrum: RoadSpectrum, coherence: CoherenceModel,
                     positions: Sequence[tuple[float, float]], speed: float,
                     f: ArrayLike) -> NDArray[np.complex128]:
    """One-sided road input PSD matrix of ``r`` wheels, shape ``(nfreq, r, r)``.

    Parameters
    ----------
    spectrum : RoadSpectrum
        Road-roughness spectrum (the same for every track).
    coherence : CoherenceModel
        Lateral coherence model of the road.
    positions : sequence of (float, float)
        ``(x, y)`` of each wheel in m, in the order of the model's road inputs.
    speed : float
        Vehicle speed in m/s (> 0).
    f : array_like, shape (nfreq,)
        Frequencies in Hz, finite and > 0.

    Returns
    -------
    numpy.ndarray
        complex128, Hermitian at every frequency, m²/Hz.
    """
    u = check_positive_finite("speed", speed)
    f_arr = np.asarray(f, dtype=np.float64)
    if f_arr.ndim != 1:
        raise ModelError(f"f must be one-dimensional (nfreq,), got shape {f_arr.shape}")
    pos = np.asarray(positions, dtype=np.float64)
    if pos.ndim != 2 or pos.shape[1] != 2 or pos.shape[0] == 0 or not np.all(np.isfinite(pos)):
        raise ModelError(f"positions: shape {pos.shape}, expected finite (r, 2) wheel positions")
    n = f_arr / u
    r = pos.shape[0]
    gamma = {(j, k): coherence_at_distance(coherence, abs(pos[j, 1] - pos[k, 1]), n)
             for j in range(r) for k in range(j + 1, r)}
    return assemble_psd_matrix(spectrum.temporal_psd(f_arr, u), f_arr, gamma,
                               (pos[:, 0].max() - pos[:, 0]) / u)


def wheel_positions_psd(mechanics, spectrum: RoadSpectrum, coherence: CoherenceModel, speed: float,
                        f: ArrayLike) -> NDArray[np.complex128]:
    """The road input PSD matrix of a vehicle, from where its wheels meet the road.

    Parameters
    ----------
    mechanics : MechanicalModel
        Its ``wheel_positions`` (one per road input) place the wheels.
    spectrum : RoadSpectrum
        Road-roughness spectrum (the same for every track).
    coherence : CoherenceModel
        Lateral coherence model of the road.
    speed : float
        Vehicle speed in m/s (> 0).
    f : array_like, shape (nfreq,)
        Frequencies in Hz.

    Returns
    -------
    numpy.ndarray
        ``(nfreq, r, r)``, complex128, Hermitian; for the half car (wheels at ``y = ±b``,
        ``x = 0``) the two-track matrix of :func:`hiirs.road.coherence.input_psd_matrix`
        with the track ``2b``.
    """
    return track_psd_matrix(spectrum, coherence, mechanics.wheel_positions, speed, f)
