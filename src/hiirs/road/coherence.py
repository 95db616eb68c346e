"""Left/right wheel-track coherence models and the 2x2 road input PSD matrix.

A coherence model here returns the **real coherence function**

    gamma(n) = S_X(n) / S_D(n),

the ratio of the cross-spectrum of the two track elevations to their common
auto-spectrum, as a function of the spatial frequency n (cycles/m).  It is
*not* the magnitude-squared coherence that ``scipy.signal.coherence`` estimates;
that one equals gamma(n)**2.

The cross-spectral convention used throughout hiirs is
S_jk(f) = lim (2/T) E[conj(Z_j(f)) Z_k(f)] (one-sided, per Hz), which is the
convention of ``scipy.signal.csd(z_j, z_k)``.  For real gamma it is immaterial.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from numpy.typing import ArrayLike, NDArray
from scipy import special

from hiirs.errors import ConfigError, ModelError
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite

__all__ = [
    "assemble_psd_matrix",
    "CoherenceModel",
    "IsotropicCoherence",
    "FullyCoherent",
    "Independent",
    "input_psd_matrix",
]

#: Largest waviness accepted by :class:`IsotropicCoherence`.  Beyond it
#: K_w(x) overflows double precision at the small arguments where the
#: closed form is still evaluated (w in the paper is 1 to 1.25).
MAX_ISOTROPIC_WAVINESS = 10.0


@runtime_checkable
class CoherenceModel(Protocol):
    """Anything with ``coherence(n) -> ndarray`` (real, same shape as ``n``)."""

    def coherence(self, n: ArrayLike) -> NDArray[np.float64]:  # pragma: no cover - protocol
        """Real coherence gamma(n) in [-1, 1] at spatial frequencies ``n`` (cycles/m).

        Parameters
        ----------
        n : array_like of float
            Spatial frequencies in cycles/m, any shape.

        Returns
        -------
        numpy.ndarray of float64
            Same shape as ``n``.
        """
        ...


def _as_spatial_frequency(n: ArrayLike) -> NDArray[np.float64]:
    arr = np.asarray(n, dtype=np.float64)
    if not np.all(np.isfinite(arr)) or np.any(arr < 0.0):
        raise ConfigError("n", n, "finite spatial frequencies >= 0 in cycles/m")
    return arr


@dataclass(frozen=True)
class IsotropicCoherence:
    """Coherence of two parallel tracks on an isotropic road (paper Eq. 54 / Eq. 53).

    gamma(n) = (2 / Gamma(w)) (x/2)^w K_w(x),   x = 2 pi L n,

    with K_w the modified Bessel function of the second kind (the paper's
    "J_w") and Gamma the gamma function.  Dividing the paper's Eq. (54),
    S_X = (1/u) 2 c (pi L / n)^w K_w(2 pi L n) / Gamma(w), by Eq. (53),
    S_D = (1/u) c n^(-2w), gives exactly this expression.  Since
    K_w(x) ~ Gamma(w)/2 (2/x)^w for x -> 0, gamma(0) = 1, and gamma decays like
    2^(1/2-w) sqrt(pi) x^(w-1/2) e^(-x) / Gamma(w) for large x.  For w = 1,
    gamma(n) = x K_1(x).

    Parameters
    ----------
    track : float
        Lateral distance L between the two wheel tracks, m (> 0).
    waviness : float
        Waviness w of the road spectrum, 0 < w <= 10 (dimensionless).

    Notes
    -----
    Evaluation is stable for every n >= 0: where the deviation of gamma from 1
    is below double precision (x below ~1e-10 for w >= 1, smaller for w < 1),
    1 is returned; above x = 1000, where gamma underflows, 0 is returned;
    elsewhere gamma is computed in log space from
    ``scipy.special.kve`` so that neither overflow at small x nor underflow at
    large x produces NaN or warnings.
    """

    track: float
    waviness: float

    def __post_init__(self) -> None:
        object.__setattr__(self, "track", check_positive_finite("road.track", self.track))
        w = check_positive_finite("road.waviness", self.waviness)
        if w > MAX_ISOTROPIC_WAVINESS:
            raise ConfigError("road.waviness", self.waviness, f"0 < w <= {MAX_ISOTROPIC_WAVINESS}")
        object.__setattr__(self, "waviness", w)

    def coherence(self, n: ArrayLike) -> NDArray[np.float64]:
        """Real coherence gamma(n) of the left/right track elevations.

        Parameters
        ----------
        n : array_like, shape (...)
            Spatial frequencies in cycles/m, finite and >= 0.

        Returns
        -------
        ndarray of float64, shape (...)
            gamma(n) in (0, 1]; same shape as ``n``.
        """
        n_arr = _as_spatial_frequency(n)
        w = self.waviness
        with np.errstate(over="ignore"):  # x = inf for n near float max -> gamma = 0
            x = 2.0 * math.pi * self.track * n_arr
        # Below x_one the relative deviation 1 - gamma is < 1e-18: leading
        # terms are Gamma(1-w)/Gamma(1+w) (x/2)^(2w) for w < 1,
        # (x/2)^2 ln(2/x) for w = 1 and (x/2)^2 / (w - 1) for w > 1.
        x_one = 2.0 * (1e-20) ** (1.0 / min(2.0 * w, 2.0))
        out = np.ones_like(x)
        # Above x = 1000, gamma < 1e-400 underflows to 0 for every w <= 10.
        out[x > 1000.0] = 0.0
        mask = (x > x_one) & (x <= 1000.0)
        if np.any(mask):
            xm = x[mask]
            log_gamma = (
                math.log(2.0)
                - special.gammaln(w)
                + w * np.log(0.5 * xm)
                + np.log(special.kve(w, xm))
                - xm
            )
            out[mask] = np.exp(log_gamma)
        # Clip rounding excursions above 1 near x_one.
        np.minimum(out, 1.0, out=out)
        return out


@dataclass(frozen=True)
class FullyCoherent:
    """Identical left and right tracks: gamma(n) = 1 for all n."""

    def coherence(self, n: ArrayLike) -> NDArray[np.float64]:
        """Return ones.

        Parameters
        ----------
        n : array_like, shape (...)
            Spatial frequencies in cycles/m, finite and >= 0.

        Returns
        -------
        ndarray of float64, shape (...)
            All ones, same shape as ``n``.
        """
        return np.ones_like(_as_spatial_frequency(n))


@dataclass(frozen=True)
class Independent:
    """Statistically independent tracks: gamma(n) = 0 for all n."""

    def coherence(self, n: ArrayLike) -> NDArray[np.float64]:
        """Return zeros.

        Parameters
        ----------
        n : array_like, shape (...)
            Spatial frequencies in cycles/m, finite and >= 0.

        Returns
        -------
        ndarray of float64, shape (...)
            All zeros, same shape as ``n``.
        """
        return np.zeros_like(_as_spatial_frequency(n))


def input_psd_matrix(
    spectrum: RoadSpectrum, coherence: CoherenceModel, speed: float, f: ArrayLike
) -> NDArray[np.complex128]:
    """2x2 one-sided PSD matrix of the left/right road elevations (Eq. 52).

    S(f) = [[S_D, S_X], [S_X, S_D]],  S_D = S_q(f/u)/u,  S_X = gamma(f/u) S_D.

    Parameters
    ----------
    spectrum : RoadSpectrum
        Road-roughness spectrum (same for both tracks).
    coherence : CoherenceModel
        Left/right coherence model, evaluated at n = f/u.
    speed : float
        Vehicle speed u in m/s (> 0).
    f : array_like, shape (nfreq,)
        Temporal frequencies in Hz, finite and > 0.

    Returns
    -------
    ndarray of complex128, shape (nfreq, 2, 2)
        One-sided PSD matrix per Hz in m^2/Hz; index 0 is the left track,
        1 the right track.  Hermitian (here real symmetric) at every f.

    Raises
    ------
    ConfigError
        For bad speed or frequencies.
    ModelError
        If ``f`` is not one-dimensional or the coherence model returns values
        of the wrong shape or outside [-1, 1].
    """
    u = check_positive_finite("speed", speed)
    f_arr = np.asarray(f, dtype=np.float64)
    if f_arr.ndim != 1:
        raise ModelError(f"f must be one-dimensional (nfreq,), got shape {f_arr.shape}")
    s_d = spectrum.temporal_psd(f_arr, u)
    gamma = np.asarray(coherence.coherence(f_arr / u), dtype=np.float64)
    if gamma.shape != f_arr.shape:
        raise ModelError(f"coherence model returned shape {gamma.shape}, expected {f_arr.shape}")
    if not np.all(np.abs(gamma) <= 1.0):
        raise ModelError("coherence model returned values outside [-1, 1]")
    return assemble_psd_matrix(s_d, f_arr, {(0, 1): gamma}, np.zeros(2))


def assemble_psd_matrix(s_d: NDArray, f: NDArray, gamma: dict, delays: NDArray) -> NDArray[np.complex128]:
    """``S_jk = γ_jk S_D exp(−j 2π f (τ_k − τ_j))``, the one assembly of a road PSD matrix.

    Parameters
    ----------
    s_d : numpy.ndarray
        Track PSD ``S_D(f)``, ``(nfreq,)``, m²/Hz.
    f : numpy.ndarray
        Frequencies in Hz, ``(nfreq,)``.
    gamma : dict
        ``(j, k) -> γ_jk(f)`` for ``j < k`` (``(nfreq,)`` each); the diagonal is 1.
    delays : numpy.ndarray
        ``τ_i`` in s, ``(r,)``.

    Returns
    -------
    numpy.ndarray
        ``(nfreq, r, r)``, complex128, Hermitian.
    """
    r = len(delays)
    out = np.empty((f.size, r, r), dtype=np.complex128)
    for j in range(r):
        out[:, j, j] = s_d
        for k in range(j + 1, r):
            val = gamma[(j, k)] * s_d
            if delays[k] != delays[j]:
                val = val * np.exp(-2j * np.pi * f * (delays[k] - delays[j]))
            out[:, j, k] = val
            out[:, k, j] = np.conj(val)
    return out
