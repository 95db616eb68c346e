"""ISO 2631-1:1997 frequency weightings from the filter formulas of Annex A.

Each weighting is the product of four analogue filters in p = j 2 pi f
(ISO 2631-1:1997 Annex A, identical parameters in ISO 8041):

* band-limiting high-pass  H_h = 1 / (1 + sqrt(2) w1/p + (w1/p)^2)
* band-limiting low-pass   H_l = 1 / (1 + sqrt(2) p/w2 + (p/w2)^2)
* a-v transition           H_t = (1 + p/w3) / (1 + p/(Q4 w4) + (p/w4)^2)
* upward step              H_s = (1 + p/(Q5 w5) + (p/w5)^2)
                                 / (1 + p/(Q6 w6) + (p/w6)^2) * (w5/w6)^2

with w_i = 2 pi f_i.  An infinite f_i removes the corresponding term
(f3 = inf: H_t = 1 / (1 + p/(Q4 w4) + (p/w4)^2); f3 = f4 = inf: H_t = 1;
f5 = f6 = inf: H_s = 1).  Parameters (Table A.1 of ISO 2631-1:1997):

====  =====  =====  =====  =====  ====  ======  ====  ====  ====
name  f1     f2     f3     f4     Q4    f5      Q5    f6    Q6
====  =====  =====  =====  =====  ====  ======  ====  ====  ====
Wk    0.4    100    12.5   12.5   0.63  2.37    0.91  3.35  0.91
Wd    0.4    100    2.0    2.0    0.63  inf     -     inf   -
Wf    0.08   0.63   inf    0.25   0.86  0.0625  0.80  0.10  0.80
Wc    0.4    100    8.0    8.0    0.63  inf     -     inf   -
We    0.4    100    1.0    1.0    0.63  inf     -     inf   -
Wj    0.4    100    inf    inf    -     3.75    0.91  5.32  0.91
====  =====  =====  =====  =====  ====  ======  ====  ====  ====

All frequencies in Hz.  Wk: vertical (z) seat acceleration; Wd: horizontal
(x, y); We: rotational acceleration on the seat surface (rad/s^2; roll, pitch
and yaw: rx, ry, rz); Wc: seat-back x; Wf: motion sickness; Wj: vertical head
vibration, recumbent.  The weightings return the factor applied to the
acceleration (or angular acceleration) spectrum; the multiplying factors k
(ISO 2631-1 clauses 7.2.3 and 8.2.3) and the vibration total value of several
axes are in :mod:`hiirs.comfort.vtv`, which uses these weightings.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.errors import ConfigError, ModelError
from hiirs.spectra import band_rms
from hiirs.numerics.grid import FrequencyGrid, hz_to_s

__all__ = ["WeightingParameters", "WEIGHTINGS", "weighting", "weighting_magnitude", "weighted_rms"]

_INF = math.inf


@dataclass(frozen=True)
class WeightingParameters:
    """Annex A parameters of one ISO 2631-1 weighting (frequencies in Hz).

    Parameters
    ----------
    f1, f2 : float
        High-pass and low-pass band-limiting corner frequencies, Hz
        (Butterworth, Q1 = Q2 = 1/sqrt(2)).
    f3, f4 : float
        a-v transition frequencies, Hz (``inf`` removes the term).
    q4 : float
        Quality factor of the a-v transition.
    f5, f6 : float
        Upward-step frequencies, Hz (``inf`` for no step).
    q5, q6 : float
        Quality factors of the upward step.
    """

    f1: float
    f2: float
    f3: float
    f4: float
    q4: float
    f5: float
    q5: float
    f6: float
    q6: float


#: ISO 2631-1:1997 Table A.1.
WEIGHTINGS: dict[str, WeightingParameters] = {
    "Wk": WeightingParameters(0.4, 100.0, 12.5, 12.5, 0.63, 2.37, 0.91, 3.35, 0.91),
    "Wd": WeightingParameters(0.4, 100.0, 2.0, 2.0, 0.63, _INF, 1.0, _INF, 1.0),
    "Wf": WeightingParameters(0.08, 0.63, _INF, 0.25, 0.86, 0.0625, 0.80, 0.10, 0.80),
    "Wc": WeightingParameters(0.4, 100.0, 8.0, 8.0, 0.63, _INF, 1.0, _INF, 1.0),
    "We": WeightingParameters(0.4, 100.0, 1.0, 1.0, 0.63, _INF, 1.0, _INF, 1.0),
    "Wj": WeightingParameters(0.4, 100.0, _INF, _INF, 1.0, 3.75, 0.91, 5.32, 0.91),
}


def _parameters(name: str) -> WeightingParameters:
    if not isinstance(name, str) or name not in WEIGHTINGS:
        raise ConfigError("comfort.weighting", name, "one of " + ", ".join(sorted(WEIGHTINGS)))
    return WEIGHTINGS[name]


def weighting(f: ArrayLike, name: str) -> NDArray[np.complex128]:
    """Complex frequency response H(j 2 pi f) of an ISO 2631-1 weighting.

    Parameters
    ----------
    f : array_like, shape (...)
        Frequencies in Hz, finite and >= 0 (H = 0 at f = 0).
    name : str
        ``"Wk"``, ``"Wd"``, ``"We"``, ``"Wc"``, ``"Wf"`` or ``"Wj"``.

    Returns
    -------
    ndarray of complex128, shape (...)
        Dimensionless weighting factor (output per input acceleration),
        same shape as ``f``.

    Raises
    ------
    ConfigError
        ``key="comfort.weighting"`` for an unknown name, ``key="f"`` for bad
        frequencies.
    """
    prm = _parameters(name)
    f_arr = np.asarray(f, dtype=np.float64)
    if not np.all(np.isfinite(f_arr)) or np.any(f_arr < 0.0):
        raise ConfigError("f", f, "finite frequencies >= 0 in Hz")
    p = hz_to_s(f_arr)
    w1, w2 = 2 * math.pi * prm.f1, 2 * math.pi * prm.f2
    # High-pass written in p to stay finite at f = 0: p^2 / (p^2 + sqrt2 w1 p + w1^2).
    h = p**2 / (p**2 + math.sqrt(2.0) * w1 * p + w1**2)
    h = h / (1.0 + math.sqrt(2.0) * p / w2 + (p / w2) ** 2)
    if math.isfinite(prm.f4):
        w4 = 2 * math.pi * prm.f4
        num = 1.0 + p / (2 * math.pi * prm.f3) if math.isfinite(prm.f3) else 1.0
        h = h * num / (1.0 + p / (prm.q4 * w4) + (p / w4) ** 2)
    if math.isfinite(prm.f5):
        w5, w6 = 2 * math.pi * prm.f5, 2 * math.pi * prm.f6
        h = h * (1.0 + p / (prm.q5 * w5) + (p / w5) ** 2) / (1.0 + p / (prm.q6 * w6) + (p / w6) ** 2) * (w5 / w6) ** 2
    return np.asarray(h, dtype=np.complex128)


def weighting_magnitude(f: ArrayLike, name: str) -> NDArray[np.float64]:
    """Magnitude |H(j 2 pi f)| of an ISO 2631-1 weighting.

    Parameters
    ----------
    f : array_like, shape (...)
        Frequencies in Hz, finite and >= 0.
    name : str
        Weighting name, see :func:`weighting`.

    Returns
    -------
    ndarray of float64, shape (...)
        Dimensionless weighting factor (ISO 2631-1 Tables 3/4 list 1000 times
        this value at the one-third-octave centre frequencies).
    """
    return np.abs(weighting(f, name))


def weighted_rms(f: ArrayLike, psd: ArrayLike, name: str, band: tuple[float, float]) -> NDArray[np.float64]:
    """Frequency-weighted RMS acceleration from a one-sided acceleration PSD.

    a_w = sqrt( integral_band |W(f)|^2 psd(f) df ), trapezoidal rule as in
    :func:`hiirs.spectra.band_rms` (band edges interpolated linearly in the
    weighted PSD).

    Parameters
    ----------
    f : FrequencyGrid or array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz, >= 0.
    psd : array_like, shape (nfreq,) or (nfreq, nout)
        One-sided acceleration PSD per Hz ((m/s^2)^2/Hz, or (rad/s^2)^2/Hz for
        We).
    name : str
        Weighting name, see :func:`weighting`.
    band : tuple of float
        (f_lo, f_hi) in Hz inside the grid; ISO 2631-1 uses 0.5-80 Hz for
        comfort/health (0.1-0.5 Hz for Wf).  No default is assumed.

    Returns
    -------
    ndarray of float64, shape () or (nout,)
        Weighted RMS in m/s^2 (rad/s^2 for We).

    Raises
    ------
    ModelError
        For inconsistent shapes or a band outside the grid.
    """
    grid = f if isinstance(f, FrequencyGrid) else None
    f_arr = np.asarray(f.f if grid is not None else f, dtype=np.float64)
    p_arr = np.asarray(psd, dtype=np.float64)
    if f_arr.ndim != 1 or p_arr.ndim not in (1, 2) or p_arr.shape[0] != f_arr.shape[0]:
        raise ModelError(f"f of shape {f_arr.shape} and psd of shape {p_arr.shape} are inconsistent")
    w2 = weighting_magnitude(f_arr, name) ** 2
    wpsd = p_arr * (w2 if p_arr.ndim == 1 else w2[:, None])
    return band_rms(f_arr if grid is None else grid, wpsd, band)
