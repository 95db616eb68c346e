"""Seeded synthesis of random road profiles and time series from one-sided PSDs.

Both generators use the *sum of harmonics with random phases* (spectral
representation) evaluated by one inverse real FFT.  For a record of N samples
with spacing d, harmonic k has frequency f_k = k / (N d) and spacing
df = 1 / (N d).  For a vector process with one-sided PSD matrix S_k = S(f_k) a
factor F_k with F_k F_k^H = S_k is computed (Cholesky for the 2x2 road
coherence matrix, eigen-decomposition for a general positive semidefinite
matrix), independent uniform phases phi_k,m in [0, 2 pi) are drawn for each of
the m components, xi_k = exp(i phi_k), and the record is

    z_j = Re sum_k C_k e^{2 pi i k j / N},   C_k = sqrt(2 df) conj(F_k) xi_k,

so that E[conj(C_j) C_k] = 2 df S_jk with S_jk = lim (2/T) E[conj(Z_j) Z_k]
(the convention of ``scipy.signal.csd``).  The amplitudes are deterministic:
for a scalar process (and for the left track of the two-track model, whose
Cholesky factor has a single entry) the sample variance of a realisation is
exactly sum_k S(f_k) df (discrete Parseval); for the other components the
variance and the cross-covariances equal sum_k S_jk(f_k) df in expectation,
with a scatter that shrinks as the number of harmonics grows.  The realisation
is periodic with period N d.  Randomness comes only from
``numpy.random.default_rng(seed)``.
"""

from __future__ import annotations

import dataclasses

import os
from dataclasses import dataclass
from pathlib import Path

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs.errors import ConfigError, ModelError
from hiirs.output.files import check_input_path
from hiirs.road.coherence import CoherenceModel
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.spectra import check_band

__all__ = ["RoadProfile", "synthesize_two_track", "synthesize_from_psd", "sample_count"]

#: Tolerance on length/dx (and duration/dt) being an integer.
_INTEGER_RATIO_RTOL = 1e-9


def _readonly(a: ArrayLike) -> NDArray[np.float64]:
    arr = np.array(a, dtype=np.float64, copy=True)
    arr.setflags(write=False)
    return arr


@dataclass(frozen=True)
class RoadProfile:
    """Two-track road elevation profile sampled along the travelled distance.

    Parameters
    ----------
    x : array_like, shape (nx,)
        Strictly increasing distances along the road, m.
    left : array_like, shape (nx,)
        Elevation of the left wheel track, m.
    right : array_like, shape (nx,)
        Elevation of the right wheel track, m.

    Notes
    -----
    The arrays are copied and made read-only on construction.
    """

    x: NDArray[np.float64]
    left: NDArray[np.float64]
    right: NDArray[np.float64]

    def __post_init__(self) -> None:
        x, left, right = _readonly(self.x), _readonly(self.left), _readonly(self.right)
        if x.ndim != 1 or left.shape != x.shape or right.shape != x.shape:
            raise ModelError(
                f"x, left and right must be 1-D of equal length, got {x.shape}, {left.shape}, {right.shape}"
            )
        if not (np.all(np.isfinite(x)) and np.all(np.isfinite(left)) and np.all(np.isfinite(right))):
            raise ModelError("road profile arrays must be finite")
        if x.size > 1 and np.any(np.diff(x) <= 0.0):
            raise ModelError("road profile x must be strictly increasing")
        for fld, value in zip(dataclasses.fields(self), (x, left, right)):
            object.__setattr__(self, fld.name, value)

    def to_csv(self, path: str | os.PathLike[str], *, rows_per_block: int = 65536) -> Path:
        """Write the profile as CSV (columns ``x [m]``, ``left [m]``, ``right [m]``), atomically.

        Rows are formatted and written in blocks (bounded memory); the provenance of
        the current command comes first as ``#`` comment lines. The file is written
        through :func:`hiirs.output.atomic_open` (a temporary file renamed into place).

        Parameters
        ----------
        path : str or os.PathLike
            Destination file (``-``: standard output).
        rows_per_block : int
            Rows formatted at once.

        Returns
        -------
        pathlib.Path
            The path written.
        """
        from hiirs.output import atomic_open, column, current

        prov = current()
        with atomic_open(path, "w") as fh:
            if prov is not None:
                fh.write(prov.csv_comment())
            fh.write(",".join(column(f.name, "m") for f in dataclasses.fields(self)) + "\n")
            for a in range(0, self.x.size, rows_per_block):
                data = np.column_stack((self.x[a:a + rows_per_block], self.left[a:a + rows_per_block],
                                        self.right[a:a + rows_per_block]))
                np.savetxt(fh, data, delimiter=",", fmt="%.17g")
        return Path(path)

    @classmethod
    def from_csv(cls, path: str | os.PathLike[str]) -> RoadProfile:
        """Read a profile written by :meth:`to_csv`.

        Parameters
        ----------
        path : str or os.PathLike
            CSV file: ``#`` comment lines, a header of three columns, then rows.

        Returns
        -------
        RoadProfile
            The profile (read-only arrays).
        """
        check_input_path(path, "path")              # a FIFO or a device would block or never end
        try:
            with open(path, encoding="utf-8") as fh:
                line = fh.readline()
                while line.startswith("#"):
                    line = fh.readline()
                data = np.loadtxt(fh, delimiter=",", ndmin=2, comments="#")
        except (ValueError, UnicodeDecodeError) as exc:
            raise ConfigError("path", str(path), f"a road profile CSV of numbers ({exc})") from None
        if data.shape[1] != 3:
            raise ModelError(f"{path}: expected 3 columns, got {data.shape[1]}")
        return cls(x=data[:, 0], left=data[:, 1], right=data[:, 2])


def sample_count(key: str, total: float, step: float, step_key: str | None = None) -> int:
    """The number of steps in a record: ``total / step``, a whole number of at least 4.

    Parameters
    ----------
    key : str
        The option or field of ``total``, for the error.
    total, step : float
        Record length and sample step (the same unit).
    step_key : str, optional
        The option or field of ``step``, named in the error (else "the sample step").

    Returns
    -------
    int
        The number of steps.

    Raises
    ------
    ConfigError
        Naming ``key`` when ``total`` is not such a multiple of ``step``.
    """
    ratio = total / step
    n = int(round(ratio))
    if n < 4 or abs(ratio - n) > _INTEGER_RATIO_RTOL * ratio:
        of = "the sample step" if step_key is None else f"{step_key} ="
        raise ConfigError(key, total, f"an integer multiple (>= 4) of {of} {step!r}")
    return n


def _check_rng_seed(seed: object) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or int(seed) < 0:
        raise ConfigError("seed", seed, "a non-negative integer")
    return int(seed)


def _harmonic_sum(
    factor: NDArray[np.complex128], k: NDArray[np.intp], n: int, rng: np.random.Generator
) -> NDArray[np.float64]:
    """Sum of harmonics k with amplitude matrices ``factor`` (nk, m, m).

    ``factor[i]`` already contains sqrt(2 S df) scaling; returns (n, m).
    """
    nk, m, _ = factor.shape
    phases = np.exp(2j * np.pi * rng.random((nk, m)))
    # Complex amplitude per component: conj(F) xi, so that the cross-spectrum
    # of the record follows S_jk = E[conj(Z_j) Z_k] (see module docstring).
    c = np.einsum("kab,kb->ka", factor.conj(), phases)
    spec = np.zeros((n // 2 + 1, m), dtype=np.complex128)
    spec[k] = 0.5 * n * c
    return np.fft.irfft(spec, n=n, axis=0)


def synthesize_two_track(
    spectrum: RoadSpectrum,
    coherence: CoherenceModel,
    length: float,
    dx: float,
    *,
    seed: int,
    n_band: tuple[float, float],
) -> RoadProfile:
    """Random two-track road profile with a given spectrum and left/right coherence.

    Parameters
    ----------
    spectrum : RoadSpectrum
        One-sided spatial PSD of each track (m^3).
    coherence : CoherenceModel
        Real coherence gamma(n) between the tracks (|gamma| <= 1).
    length : float
        Profile length in m; must be an integer multiple N >= 4 of ``dx``.
        The realisation is periodic with this period.
    dx : float
        Sample spacing in m (> 0).
    seed : int
        Seed for ``numpy.random.default_rng`` (non-negative integer).
    n_band : tuple of float
        (n_lo, n_hi) spatial band in cycles/m: harmonics k/length with
        n_lo <= k/length <= n_hi and k/length < 1/(2 dx) (strictly below the
        Nyquist frequency) are synthesised; at least one must exist.

    Returns
    -------
    RoadProfile
        x = dx * arange(N) (m), left and right elevations (m), read-only.

    Raises
    ------
    ConfigError
        For non-positive length/dx, a non-integer length/dx, a bad seed or an
        empty/invalid band.
    ModelError
        If the coherence model returns values outside [-1, 1].

    Notes
    -----
    Per harmonic the 2x2 coherence matrix [[1, g], [g, 1]] is factored by
    Cholesky, L = [[1, 0], [g, sqrt(1 - g^2)]], and the amplitude of harmonic
    k is sqrt(2 S_q(n_k) dn) with dn = 1/length.  The variance of the left
    track is exactly sum_k S_q(n_k) dn, that of the right track equals it in
    expectation; the expected realised magnitude-squared coherence is g(n)^2.
    """
    length = check_positive_finite("road.length", length)
    dx = check_positive_finite("road.dx", dx)
    seed = _check_rng_seed(seed)
    n_lo, n_hi = check_band("road.n_band", n_band)
    n = sample_count("road.length", length, dx)
    dn = 1.0 / (n * dx)
    k_all = np.arange(1, (n - 1) // 2 + 1)  # strictly below Nyquist
    n_k = k_all * dn
    sel = (n_k >= n_lo) & (n_k <= n_hi)
    if not np.any(sel):
        raise ConfigError("road.n_band", n_band, f"a band containing a harmonic k/length < Nyquist {1 / (2 * dx)!r}")
    k = k_all[sel]
    nk = n_k[sel]
    g = np.asarray(coherence.coherence(nk), dtype=np.float64)
    if g.shape != nk.shape or not np.all(np.abs(g) <= 1.0):
        raise ModelError("coherence model must return values in [-1, 1] of the shape of n")
    amp = np.sqrt(2.0 * spectrum.spatial_psd(nk) * dn)
    factor = np.zeros((nk.size, 2, 2), dtype=np.complex128)
    factor[:, 0, 0] = amp
    factor[:, 1, 0] = amp * g
    factor[:, 1, 1] = amp * np.sqrt(np.clip(1.0 - g * g, 0.0, 1.0))
    rng = np.random.default_rng(seed)
    z = _harmonic_sum(factor, k, n, rng)
    return RoadProfile(x=dx * np.arange(n), left=z[:, 0], right=z[:, 1])


def synthesize_from_psd(
    f: ArrayLike, psd_matrix: ArrayLike, duration: float, dt: float, seed: int
) -> tuple[NDArray[np.float64], NDArray[np.float64]]:
    """Random (vector) time series with a prescribed one-sided PSD (matrix).

    Parameters
    ----------
    f : array_like, shape (nfreq,)
        Strictly increasing frequencies in Hz, >= 0, on which the PSD is given.
    psd_matrix : array_like, shape (nfreq,) or (nfreq, m, m)
        One-sided PSD per Hz (unit^2/Hz); a matrix must be Hermitian positive
        semidefinite at each frequency, with S_jk = lim (2/T) E[conj(Z_j) Z_k]
        (the convention of ``scipy.signal.csd(z_j, z_k)``).
    duration : float
        Record length T in s; an integer multiple N >= 4 of ``dt``.
    dt : float
        Sample interval in s (> 0).
    seed : int
        Seed for ``numpy.random.default_rng`` (non-negative integer).

    Returns
    -------
    t : ndarray of float64, shape (N,)
        Times dt * arange(N), s (read-only).
    z : ndarray of float64, shape (N,) or (N, m)
        Realisation (read-only); shape (N,) for a scalar PSD.

    Raises
    ------
    ConfigError
        For bad duration, dt or seed.
    ModelError
        For inconsistent shapes, non-finite values, a non-increasing grid, or
        a PSD matrix that is not Hermitian positive semidefinite (eigenvalues
        below -1e-10 times the largest).

    Notes
    -----
    Harmonics f_k = k/T, 1 <= k < N/2 (strictly below Nyquist), with
    f[0] <= f_k <= f[-1] are used; the PSD is linearly interpolated (entry by
    entry) onto them and is zero outside [f[0], f[-1]].  Each matrix is
    factored as V diag(sqrt(max(lambda, 0))) (eigen-decomposition, valid for
    singular matrices).  The sample variance of component j equals
    sum_k S_jj(f_k) / T in expectation, exactly for a scalar PSD.
    """
    duration = check_positive_finite("duration", duration)
    dt = check_positive_finite("dt", dt)
    seed = _check_rng_seed(seed)
    f_arr = np.asarray(f, dtype=np.float64)
    s_arr = np.asarray(psd_matrix)
    scalar = s_arr.ndim == 1
    s_arr = s_arr.astype(np.complex128).reshape(s_arr.shape[0], 1, 1) if scalar else s_arr.astype(np.complex128)
    if f_arr.ndim != 1 or f_arr.size < 2:
        raise ModelError(f"f must be one-dimensional with >= 2 points, got shape {f_arr.shape}")
    if s_arr.ndim != 3 or s_arr.shape[0] != f_arr.size or s_arr.shape[1] != s_arr.shape[2]:
        raise ModelError(f"psd_matrix must be (nfreq,) or (nfreq, m, m) with nfreq={f_arr.size}, got {np.shape(psd_matrix)}")
    if not (np.all(np.isfinite(f_arr)) and np.all(np.isfinite(s_arr))):
        raise ModelError("f and psd_matrix must be finite")
    if np.any(np.diff(f_arr) <= 0.0) or f_arr[0] < 0.0:
        raise ModelError("f must be strictly increasing and >= 0")
    if not np.allclose(s_arr, np.conj(np.swapaxes(s_arr, 1, 2)), rtol=1e-10, atol=0.0):
        raise ModelError("psd_matrix is not Hermitian")
    n = sample_count("duration", duration, dt)
    df = 1.0 / (n * dt)
    k_all = np.arange(1, (n - 1) // 2 + 1)
    f_k = k_all * df
    sel = (f_k >= f_arr[0]) & (f_k <= f_arr[-1])
    m = s_arr.shape[1]
    t = _readonly(dt * np.arange(n))
    if not np.any(sel):
        z = np.zeros((n, m))
    else:
        k = k_all[sel]
        fk = f_k[sel]
        flat = s_arr.reshape(f_arr.size, m * m)
        interp = np.empty((fk.size, m * m), dtype=np.complex128)
        for col in range(m * m):  # loop over matrix entries, not frequencies
            interp[:, col] = np.interp(fk, f_arr, flat[:, col].real) + 1j * np.interp(fk, f_arr, flat[:, col].imag)
        s_k = interp.reshape(fk.size, m, m)
        s_k = 0.5 * (s_k + np.conj(np.swapaxes(s_k, 1, 2)))
        lam, vec = np.linalg.eigh(s_k)
        lam_max = np.max(np.abs(lam), axis=1, keepdims=True)
        if np.any(lam < -1e-10 * lam_max):
            raise ModelError("psd_matrix is not positive semidefinite")
        root = vec * np.sqrt(np.clip(lam, 0.0, None))[:, None, :]
        factor = np.sqrt(2.0 * df) * root
        rng = np.random.default_rng(seed)
        z = _harmonic_sum(factor, k, n, rng)
    z_out = _readonly(z[:, 0] if scalar else z)
    return t, z_out
