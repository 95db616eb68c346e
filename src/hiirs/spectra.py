"""Random-response building blocks: response PSDs, band RMS and peak frequency.

Conventions: frequency is the first axis of every array; PSDs are one-sided
per Hz; cross-spectra follow S_jk = lim (2/T) E[conj(Z_j) Z_k].  With outputs
Y_i = sum_j H_ij Z_j this gives the paper's Eq. (55),
S_i = sum_jk conj(H_ij) S_jk H_ik = H_i^* S H_i^T.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.errors import ModelError
from hiirs.numerics.grid import FrequencyGrid, as_grid, check_band

__all__ = ["response_psd", "band_integral", "band_rms", "peak_frequency", "check_band"]

#: Relative tolerance on the imaginary part (and on negative rounding) of a
#: quadratic form, relative to sum_jk |H_ij| |S_jk| |H_ik|.
QUADRATIC_FORM_RTOL = 1e-10


def response_psd(H: ArrayLike, S: ArrayLike) -> NDArray[np.float64]:
    """Auto-PSD of each output driven by correlated inputs (Eq. 55).

    S_i(f) = sum_jk conj(H_ij(f)) S_jk(f) H_ik(f).

    Parameters
    ----------
    H : array_like, shape (nfreq, nout, nin)
        Transfer functions from each input (for the road: nin = 2, left and
        right elevation) to each output, complex.
    S : array_like, shape (nfreq, nin, nin)
        One-sided input PSD matrix per Hz, Hermitian positive semidefinite at
        every frequency (e.g. :func:`hiirs.road.coherence.input_psd_matrix`).

    Returns
    -------
    ndarray of float64, shape (nfreq, nout)
        One-sided output PSD per Hz, in (output unit)^2/Hz.

    Raises
    ------
    ModelError
        For inconsistent shapes, non-finite values, or if the quadratic form
        has an imaginary part or a negative real part larger than
        ``QUADRATIC_FORM_RTOL`` times sum_jk |H_ij||S_jk||H_ik| (i.e. S is not
        Hermitian positive semidefinite).

    Notes
    -----
    For a Hermitian S the form is real; the imaginary part is rounding only and
    is dropped after the check above.  Negative real parts within the same
    tolerance (cancellation, e.g. fully coherent inputs with H_i1 = -H_i2) are
    set to 0.  Evaluated with one plain ``numpy.einsum`` over all frequencies
    (no Python loop).
    """
    h = np.asarray(H, dtype=np.complex128)
    s = np.asarray(S, dtype=np.complex128)
    if h.ndim != 3:
        raise ModelError(f"H must have shape (nfreq, nout, nin), got {h.shape}")
    if s.ndim != 3 or s.shape[1] != s.shape[2]:
        raise ModelError(f"S must have shape (nfreq, nin, nin), got {s.shape}")
    if s.shape[0] != h.shape[0] or s.shape[1] != h.shape[2]:
        raise ModelError(f"H of shape {h.shape} and S of shape {s.shape} are inconsistent")
    if not (np.all(np.isfinite(h)) and np.all(np.isfinite(s))):
        raise ModelError("H and S must be finite")
    form = np.einsum("foj,fjk,fok->fo", h.conj(), s, h)
    habs = np.abs(h)
    scale = np.einsum("foj,fjk,fok->fo", habs, np.abs(s), habs)
    tol = QUADRATIC_FORM_RTOL * scale
    if np.any(np.abs(form.imag) > tol):
        raise ModelError("H^* S H^T has a non-negligible imaginary part: S is not Hermitian")
    out = form.real.copy()
    if np.any(out < -tol):
        raise ModelError("H^* S H^T is negative: S is not positive semidefinite")
    np.maximum(out, 0.0, out=out)
    return out


def _check_grid(f: ArrayLike, psd: ArrayLike, band: tuple[float, float]):
    grid = as_grid(f)
    p_arr = np.asarray(psd, dtype=np.float64)
    if p_arr.ndim not in (1, 2) or p_arr.shape[0] != grid.n:
        raise ModelError(f"psd must have shape (nfreq,) or (nfreq, nout) with nfreq={grid.n}, got {p_arr.shape}")
    if not np.all(np.isfinite(p_arr)):
        raise ModelError("psd must be finite")
    return grid, p_arr, grid.check(band)


def _band_samples(grid: FrequencyGrid, p: NDArray[np.float64], band: tuple[float, float]) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Trapezoid widths and the density at the grid points strictly inside the band plus its
    linearly interpolated edges (:meth:`FrequencyGrid.band_rule`)."""
    inner, j, t, d = grid.band_rule(band)
    p2 = p.reshape(grid.n, -1)
    edges = p2[j] * (1.0 - t)[:, None] + p2[j + 1] * t[:, None]
    pb = np.concatenate((edges[:1], p2[inner], edges[1:]), axis=0)
    return d, pb


def band_integral(f: ArrayLike, density: ArrayLike, band: tuple[float, float]) -> NDArray[np.float64]:
    """Integral over a frequency band of a density (a PSD, a power density), any sign.

    Trapezoidal rule on the grid points strictly inside the band plus the two band
    edges, where the density is linearly interpolated (the rule of :func:`band_rms`).

    Parameters
    ----------
    f : FrequencyGrid or array_like, shape (nfreq,)
        The frequency grid (strictly increasing frequencies in Hz).
    density : array_like, shape (nfreq,) or (nfreq, nout)
        Values per Hz (e.g. W/Hz), finite; negative values allowed.
    band : tuple of float
        (f_lo, f_hi) in Hz with f[0] <= f_lo < f_hi <= f[-1].

    Returns
    -------
    ndarray of float64, shape () or (nout,)
        The integral, in the density's unit times Hz.

    Raises
    ------
    ModelError
        For inconsistent shapes.
    ConfigError
        For a bad grid (:class:`~hiirs.numerics.grid.FrequencyGrid`) or a band outside it.
    """
    grid, p_arr, band = _check_grid(f, density, band)
    d, pb = _band_samples(grid, p_arr, band)
    # numpy.trapezoid's arithmetic, with the widths computed once per grid and band
    return (d[:, None] * (pb[1:] + pb[:-1]) / 2.0).sum(0).reshape(p_arr.shape[1:])


def band_rms(f: ArrayLike, psd: ArrayLike, band: tuple[float, float]) -> NDArray[np.float64]:
    """RMS value over a frequency band of a one-sided PSD.

    rms = sqrt( integral_{f_lo}^{f_hi} psd(f) df ), trapezoidal rule.

    Parameters
    ----------
    f : FrequencyGrid or array_like, shape (nfreq,)
        The frequency grid (strictly increasing frequencies in Hz).
    psd : array_like, shape (nfreq,) or (nfreq, nout)
        One-sided PSD per Hz, >= 0 (unit^2/Hz).
    band : tuple of float
        (f_lo, f_hi) in Hz with f[0] <= f_lo < f_hi <= f[-1].

    Returns
    -------
    ndarray of float64, shape () or (nout,)
        RMS in the unit of the signal.

    Raises
    ------
    ModelError
        For inconsistent shapes or negative PSD values.
    ConfigError
        For a bad grid or a band outside it.

    Notes
    -----
    The integral is restricted exactly to the band: the PSD is linearly
    interpolated at f_lo and f_hi, and the trapezoidal rule is applied to those
    two points plus the grid points strictly between them.  The error is that
    of the trapezoidal rule on the given grid; supply a grid fine enough for
    the resonances of interest (log spacing suits power-law spectra).
    """
    if np.any(np.asarray(psd) < 0.0):
        raise ModelError("psd must be >= 0")
    return np.sqrt(band_integral(f, psd, band))


def peak_frequency(f: ArrayLike, psd: ArrayLike, band: tuple[float, float]) -> NDArray[np.float64]:
    """Frequency of the PSD maximum within a band, refined by a parabola in log-log.

    Parameters
    ----------
    f : FrequencyGrid or array_like, shape (nfreq,)
        The frequency grid (strictly increasing frequencies in Hz).
    psd : array_like, shape (nfreq,) or (nfreq, nout)
        PSD values (any unit), >= 0.
    band : tuple of float
        (f_lo, f_hi) in Hz with 0 < f_lo, f[0] <= f_lo < f_hi <= f[-1]; only grid points
        with f_lo <= f <= f_hi are searched and must number at least one.

    Returns
    -------
    ndarray of float64, shape () or (nout,)
        Peak frequency in Hz.

    Raises
    ------
    ModelError
        For inconsistent shapes, a grid without a point in the band, or
        f_lo <= 0.

    Notes
    -----
    Let k be the grid point of largest PSD in the band.  If k has neighbours
    k-1 and k+1 in the band and all three PSD values are > 0, a parabola is
    fitted through (ln f, ln psd) at k-1, k, k+1 and its vertex is returned
    (clipped to [f_{k-1}, f_{k+1}]); this is exact for a log-normal-shaped
    peak and accurate to second order for resonance peaks.  Otherwise
    (maximum on the band edge, or zero values) f_k itself is returned.
    """
    grid, p_arr, (lo, hi) = _check_grid(f, psd, band)
    f_arr = grid.f
    if lo <= 0.0:
        raise ModelError(f"peak_frequency needs f_lo > 0 (log-frequency refinement), got band {band!r}")
    idx = np.flatnonzero((f_arr >= lo) & (f_arr <= hi))
    if idx.size == 0:
        raise ModelError(f"no grid point inside band {band!r}")
    p2 = p_arr.reshape(f_arr.size, -1)
    sub = p2[idx]
    k_local = np.argmax(sub, axis=0)  # (nout,)
    k = idx[k_local]
    result = f_arr[k].copy()
    interior = (k_local > 0) & (k_local < idx.size - 1)
    cols = np.arange(p2.shape[1])
    km = np.where(interior, k - 1, k)
    kp = np.where(interior, k + 1, k)
    y0, y1, y2 = p2[km, cols], p2[k, cols], p2[kp, cols]
    positive = interior & (y0 > 0.0) & (y1 > 0.0) & (y2 > 0.0)
    if np.any(positive):
        xs0 = np.log(f_arr[km[positive]])
        xs1 = np.log(f_arr[k[positive]])
        xs2 = np.log(f_arr[kp[positive]])
        l0, l1, l2 = np.log(y0[positive]), np.log(y1[positive]), np.log(y2[positive])
        # Vertex of the parabola through three (possibly unequally spaced) points.
        d01 = (l1 - l0) / (xs1 - xs0)
        d12 = (l2 - l1) / (xs2 - xs1)
        curv = (d12 - d01) / (xs2 - xs0)
        with np.errstate(divide="ignore", invalid="ignore"):
            xv = 0.5 * (xs0 + xs1) - d01 / (2.0 * curv)
        ok = curv < 0.0
        xv = np.where(ok, np.clip(xv, xs0, xs2), xs1)
        result[positive] = np.exp(xv)
    return result.reshape(p_arr.shape[1:])
