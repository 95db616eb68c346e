"""Road-roughness power spectral densities (paper section 3.2.2, Eqs. 44-51).

The road elevation q(x) along one wheel track is a stationary random process
in the travelled distance x.  Its **one-sided** spatial power spectral density
is written (Eq. 49 of the paper, ISO 8608 notation)

    S_q(n) = G_d(n0) (n / n0)^(-2 w) = c n^(-2 w),      c = G_d(n0) n0^(2 w),

with n the spatial frequency in cycles/m, n0 the reference spatial frequency,
G_d(n0) the roughness coefficient in m^3 (= m^2 / (cycle/m)) and w the
(dimensionless) waviness.  For w = 1, c = G_d(n0) n0^2 in m.

Driving at constant speed u (m/s) maps n to the temporal frequency f = u n
(Eq. 44) and the one-sided PSD per Hz becomes S(f) = S_q(f / u) / u (Eq. 48),
which for w = 1 is S(f) = c u / f^2 (Eq. 51).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.errors import ConfigError

__all__ = ["RoadSpectrum", "check_positive_finite"]


def check_positive_finite(key: str, value: object) -> float:
    """Return ``value`` as a float after checking that it is finite and > 0.

    Parameters
    ----------
    key : str
        Dotted name of the field, used in the error message.
    value : object
        Candidate value (a real scalar).

    Returns
    -------
    float
        The validated value.

    Raises
    ------
    ConfigError
        If ``value`` is not a real number, not finite or not strictly positive.
    """
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ConfigError(key, value, "a finite real number > 0")
    v = float(value)
    if not math.isfinite(v) or v <= 0.0:
        raise ConfigError(key, value, "a finite real number > 0")
    return v


def _as_positive_frequency_array(key: str, values: ArrayLike) -> NDArray[np.float64]:
    """Convert to a float64 array and check every entry is finite and > 0."""
    arr = np.asarray(values, dtype=np.float64)
    if not np.all(np.isfinite(arr)) or np.any(arr <= 0.0):
        raise ConfigError(key, values, "finite frequencies > 0 (the PSD is singular at 0)")
    return arr


@dataclass(frozen=True)
class RoadSpectrum:
    """Power-law road-roughness spectrum S_q(n) = G_d(n0) (n/n0)^(-2w).

    All PSDs returned are **one-sided**: the variance of the elevation is the
    integral over positive frequencies only.

    Parameters
    ----------
    coefficient : float
        G_d(n0), one-sided spatial PSD at the reference spatial frequency, in
        m^3 (i.e. m^2 per cycle/m).  ISO 8608 class A is 16e-6 m^3.
    waviness : float
        Waviness w (dimensionless, > 0); the PSD falls as n^(-2w).  The paper
        uses w = 1 (range 1-1.25); ISO 8608 writes the exponent as 2w = 2.
    reference_spatial_frequency : float
        n0 in cycles/m (ISO 8608: 0.1 m^-1).

    Notes
    -----
    The paper's coefficient c of Eq. (49), S_q(n) = c n^(-2w), is related by
    c = G_d(n0) n0^(2w) (unit m^(3-2w)); for w = 1, c = G_d(n0) n0^2 in m, so
    ISO class B (64e-6 m^3) gives c = 64e-8 m as in the paper's Table 4.
    See :attr:`paper_coefficient`.
    """

    coefficient: float
    waviness: float
    reference_spatial_frequency: float

    #: ISO 8608 class letters in order of increasing roughness.
    ISO8608_CLASSES: ClassVar[str] = "ABCDEFGH"

    def __post_init__(self) -> None:
        object.__setattr__(self, "coefficient", check_positive_finite("road.coefficient", self.coefficient))
        object.__setattr__(self, "waviness", check_positive_finite("road.waviness", self.waviness))
        object.__setattr__(
            self,
            "reference_spatial_frequency",
            check_positive_finite("road.reference_spatial_frequency", self.reference_spatial_frequency),
        )

    @classmethod
    def iso8608(cls, road_class: str, waviness: float = 1.0) -> RoadSpectrum:
        """Road spectrum of an ISO 8608 class (geometric mean of the class).

        Parameters
        ----------
        road_class : str
            One of ``"A"`` ... ``"H"`` (case sensitive).  Class k (A: k = 0)
            has G_d(n0) = 16e-6 * 4^k m^3 at n0 = 0.1 cycles/m.
        waviness : float, optional
            Waviness w; default 1.0 (ISO 8608 exponent 2w = 2).

        Returns
        -------
        RoadSpectrum
            Spectrum with one-sided spatial PSD G_d(n0) (n/n0)^(-2w), m^3.

        Raises
        ------
        ConfigError
            ``key="road.class"`` for an unknown class; ``"road.waviness"`` for a
            bad waviness.
        """
        if not isinstance(road_class, str) or len(road_class) != 1 or road_class not in cls.ISO8608_CLASSES:
            raise ConfigError("road.class", road_class, "one of A..H")
        k = cls.ISO8608_CLASSES.index(road_class)
        return cls(coefficient=16e-6 * 4.0**k, waviness=waviness, reference_spatial_frequency=0.1)

    @classmethod
    def from_paper_coefficient(
        cls, c: float, waviness: float, reference_spatial_frequency: float
    ) -> RoadSpectrum:
        """Build from the paper's c of S_q(n) = c n^(-2w) (Eq. 49).

        Parameters
        ----------
        c : float
            Coefficient c in m^(3-2w) (m for w = 1; e.g. 64e-8 for class B).
        waviness : float
            Waviness w (> 0).
        reference_spatial_frequency : float
            n0 in cycles/m at which G_d(n0) = c n0^(-2w) is stored.

        Returns
        -------
        RoadSpectrum
            The same one-sided spectrum expressed through G_d(n0).
        """
        c = check_positive_finite("road.c", c)
        w = check_positive_finite("road.waviness", waviness)
        n0 = check_positive_finite("road.reference_spatial_frequency", reference_spatial_frequency)
        return cls(coefficient=c * n0 ** (-2.0 * w), waviness=w, reference_spatial_frequency=n0)

    @property
    def paper_coefficient(self) -> float:
        """c = G_d(n0) n0^(2w) of Eq. (49), unit m^(3-2w) (m for w = 1)."""
        return self.coefficient * self.reference_spatial_frequency ** (2.0 * self.waviness)

    def spatial_psd(self, n: ArrayLike) -> NDArray[np.float64]:
        """One-sided spatial PSD S_q(n) of the elevation.

        Parameters
        ----------
        n : array_like, shape (...)
            Spatial frequencies in cycles/m, finite and > 0.

        Returns
        -------
        ndarray of float64, shape (...)
            One-sided PSD in m^3 = m^2 / (cycle/m); same shape as ``n``.

        Raises
        ------
        ConfigError
            ``key="n"`` if any frequency is <= 0 or not finite.
        """
        n_arr = _as_positive_frequency_array("n", n)
        return self.coefficient * (n_arr / self.reference_spatial_frequency) ** (-2.0 * self.waviness)

    def temporal_psd(self, f: ArrayLike, speed: float) -> NDArray[np.float64]:
        """One-sided temporal PSD per Hz seen by a wheel at constant speed (Eq. 48).

        S(f) = S_q(f / u) / u.

        Parameters
        ----------
        f : array_like, shape (...)
            Temporal frequencies in Hz, finite and > 0.
        speed : float
            Vehicle speed u in m/s (> 0).

        Returns
        -------
        ndarray of float64, shape (...)
            One-sided PSD of the elevation in m^2/Hz; same shape as ``f``.

        Raises
        ------
        ConfigError
            ``key="f"`` for bad frequencies, ``key="speed"`` for a bad speed.
        """
        u = check_positive_finite("speed", speed)
        f_arr = _as_positive_frequency_array("f", f)
        return self.spatial_psd(f_arr / u) / u
