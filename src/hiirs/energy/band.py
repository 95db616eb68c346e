"""Band integrals of the energy analyses.

Every mean power of :mod:`hiirs.energy` is the integral of a density (W/Hz) over a band
``(f_lo, f_hi)`` in Hz, computed with the trapezoidal rule of
:func:`hiirs.spectra.band_integral` (the one band integral of hiirs) on a
:class:`~hiirs.numerics.grid.FrequencyGrid` (by default the log grid of
``hiirs.defaults`` ``frequency.points`` points over ``frequency.band``).
"""

from __future__ import annotations

import numpy as np

from hiirs import spectra

__all__ = ["band_integral"]

def readonly(a) -> np.ndarray:
    """A read-only copy of ``a`` as an array (internal helper of the energy modules)."""
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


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
        ``(f_lo, f_hi)`` in Hz (validated by :func:`hiirs.spectra.check_band` beforehand).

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
