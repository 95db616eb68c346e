"""The frequency band of the energy analyses: its default, its grid and band integrals.

Every mean power of :mod:`hiirs.energy` is the integral of a density (W/Hz) over a band
``(f_lo, f_hi)`` in Hz, computed with the trapezoidal rule of
:func:`hiirs.spectra.band_integral` (the one band integral of hiirs) on a log-spaced grid
whose ends are the band edges (:func:`log_grid`).
"""

from __future__ import annotations

import numpy as np

from hiirs import spectra
from hiirs.errors import ConfigError

__all__ = ["DEFAULT_BAND", "check_band", "band_integral", "log_grid"]

#: Default frequency band in Hz (the paper's range of validity, section 3.2.2).
DEFAULT_BAND = (0.5, 50.0)


def readonly(a) -> np.ndarray:
    """A read-only copy of ``a`` as an array (internal helper of the energy modules)."""
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


def check_band(band) -> tuple[float, float]:
    """A validated band ``(f_lo, f_hi)`` in Hz (:func:`hiirs.spectra.check_band` keyed ``band``).

    Parameters
    ----------
    band : sequence of two numbers
        ``(f_lo, f_hi)`` in Hz with ``0 < f_lo < f_hi``, both finite.

    Returns
    -------
    tuple of float
        ``(f_lo, f_hi)``.
    """
    return spectra.check_band("band", band)


def band_integral(f: np.ndarray, y: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    """Integral over ``band`` of densities of any trailing shape (:func:`hiirs.spectra.band_integral`).

    Parameters
    ----------
    f : numpy.ndarray
        Increasing frequencies in Hz, ``(nfreq,)``, covering ``band``.
    y : numpy.ndarray
        Densities, ``(nfreq,) + T`` for any trailing shape ``T`` (a design axis, one
        entry per element …), in unit/Hz.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz (validated by :func:`check_band` beforehand).

    Returns
    -------
    numpy.ndarray
        Shape ``T``, in unit: the trapezoidal rule of :func:`hiirs.spectra.band_integral`
        (grid points inside the band plus the linearly interpolated edges).

    Raises
    ------
    ModelError
        If the band is not inside the grid.
    """
    y = np.asarray(y)
    return spectra.band_integral(f, y.reshape(y.shape[0], -1), band).reshape(y.shape[1:])


def log_grid(band: tuple[float, float], n_freq: int) -> np.ndarray:
    """``n_freq`` log-spaced frequencies in Hz spanning ``band`` exactly, ``(n_freq,)``.

    Parameters
    ----------
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz, ``0 < f_lo < f_hi``.
    n_freq : int
        Number of points (an integer >= 2).

    Returns
    -------
    numpy.ndarray, shape (n_freq,)
        Geometric grid whose first and last entries are exactly ``f_lo`` and ``f_hi``.

    Raises
    ------
    ConfigError
        For an invalid band or ``n_freq``.
    """
    lo, hi = check_band(band)
    if int(n_freq) != n_freq or n_freq < 2:
        raise ConfigError("n_freq", n_freq, "an integer >= 2")
    f = np.geomspace(lo, hi, int(n_freq))
    f[0], f[-1] = lo, hi
    return f
