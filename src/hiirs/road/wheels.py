"""Seeded time-domain road input of any number of wheels (a full vehicle's four).

Wheel ``i`` stands at ``(x_i, y_i)`` on the body (x forward, y left), as in
:func:`hiirs.road.tracks.track_psd_matrix`. Wheels with the same lateral position ``y``
(to :data:`SAME_TRACK_ATOL`) run in one *lateral track* and see the same road; a wheel
``x_front − x_i`` behind the foremost wheel meets it ``τ_i = (x_front − x_i) / u`` later.

**Representation.** One elevation series per distinct lateral track is synthesised at
the foremost axle, in time at the step ``dt``, by
:func:`hiirs.road.synthesis.synthesize_from_psd` from the lateral-track PSD matrix
(:func:`~hiirs.road.tracks.track_psd_matrix` of the tracks at one common ``x``: the
road spectrum ``S_D(f)`` on the diagonal, ``γ(f/u; |y_a − y_b|) S_D(f)`` between
tracks), given exactly on the harmonics ``f_k = k / T`` of the record so that no
interpolation enters. That record is a sum of harmonics ``k / T`` strictly below the
Nyquist frequency, periodic with period ``T = N dt``: a trigonometric polynomial known
at every time, not only on the grid. Each wheel's series is that polynomial evaluated
at ``t − τ_i``:

* when ``τ_i / dt`` is a whole number ``m`` (to 1e-9 relative), by the circular shift
  of the samples by ``m`` — then ``wheel_i[n] = track[n − m]`` holds bit for bit;
* otherwise by the phase shift ``exp(−j 2π f_k τ_i)`` of the record's harmonics (one
  real FFT and its inverse), exact to rounding (about 1e-16 of the record's amplitude).

So a rear wheel's series is the front wheel's exactly delayed, ``rear(t) = front(t −
L/u)`` (the record is periodic: the rear wheel's first ``L/u`` seconds are the front
wheel's last), never a statistically similar copy. The spatial profile of track ``a`` is
``q_a(s) = z_a(s / u)`` (period ``u T``). The PSD matrix of the wheel series is
:func:`~hiirs.road.tracks.track_psd_matrix` of the wheel positions on the synthesised
harmonics; see :func:`synthesize_wheel_tracks`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import NDArray

from hiirs.errors import ConfigError
from hiirs.road.coherence import CoherenceModel
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.road.synthesis import synthesize_from_psd
from hiirs.road.tracks import track_psd_matrix
from hiirs.spectra import check_band

__all__ = ["SAME_TRACK_ATOL", "WheelTracks", "lateral_tracks", "synthesize_wheel_tracks"]

#: Wheels whose lateral positions differ by at most this (m) run in the same track.
SAME_TRACK_ATOL = 1e-9
#: Tolerance on duration / dt and on τ_i / dt being whole numbers (relative).
_WHOLE_RTOL = 1e-9


def _readonly(a: NDArray) -> NDArray:
    arr = np.array(a, copy=True)
    arr.setflags(write=False)
    return arr


def _check_positions(positions: object) -> NDArray[np.float64]:
    try:
        pos = np.array(positions, dtype=np.float64)
    except (TypeError, ValueError):
        raise ConfigError("positions", positions, "a sequence of (x, y) wheel positions in m") from None
    if pos.ndim != 2 or pos.shape[1] != 2 or pos.shape[0] == 0:
        raise ConfigError("positions", positions, "at least one (x, y) wheel position in m, shape (r, 2)")
    if not np.all(np.isfinite(pos)):
        raise ConfigError("positions", positions, "finite (x, y) wheel positions in m")
    return pos


def lateral_tracks(positions: Sequence[tuple[float, float]]) -> tuple[NDArray[np.float64], NDArray[np.intp]]:
    """The distinct lateral tracks of the wheels and the track of each wheel.

    Parameters
    ----------
    positions : sequence of (float, float)
        ``(x, y)`` of each wheel in m (at least one, finite).

    Returns
    -------
    track_y : numpy.ndarray
        ``(m,)`` lateral positions of the distinct tracks in m, in order of first
        appearance among the wheels (read-only).
    track_of : numpy.ndarray
        ``(r,)`` index into ``track_y`` of each wheel's track (read-only); wheels whose
        ``y`` differ by at most :data:`SAME_TRACK_ATOL` share a track.

    Raises
    ------
    ConfigError
        ``key="positions"`` for no wheels, a wrong shape or non-finite positions.
    """
    pos = _check_positions(positions)
    track_y: list[float] = []
    track_of = np.empty(pos.shape[0], dtype=np.intp)
    for i, y in enumerate(pos[:, 1]):
        match = [a for a, ya in enumerate(track_y) if abs(y - ya) <= SAME_TRACK_ATOL]
        if match:
            track_of[i] = match[0]
        else:
            track_of[i] = len(track_y)
            track_y.append(float(y))
    return _readonly(np.asarray(track_y, dtype=np.float64)), _readonly(track_of)


@dataclass(frozen=True)
class WheelTracks:
    """Road elevation under each wheel, sampled in time (read-only arrays).

    Parameters
    ----------
    t : numpy.ndarray
        ``(N,)`` times ``dt * arange(N)`` in s.
    dt : float
        Sample interval in s.
    elevation : numpy.ndarray
        ``(N, r)`` road elevation under wheel ``i`` in column ``i``, m.
    positions : numpy.ndarray
        ``(r, 2)`` wheel positions ``(x, y)`` in m.
    speed : float
        Vehicle speed in m/s.
    seed : int
        Seed of ``numpy.random.default_rng`` that produced the record.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz of the synthesised harmonics.
    delays : numpy.ndarray
        ``(r,)`` ``τ_i = (x_front − x_i) / u`` in s.
    track_y : numpy.ndarray
        ``(m,)`` lateral positions of the distinct tracks in m.
    track_of : numpy.ndarray
        ``(r,)`` index into ``track_y`` of each wheel's track.
    track_elevation : numpy.ndarray
        ``(N, m)`` elevation of each track at the foremost axle (``τ = 0``), m.
    """

    t: NDArray[np.float64]
    dt: float
    elevation: NDArray[np.float64]
    positions: NDArray[np.float64]
    speed: float
    seed: int
    band: tuple[float, float]
    delays: NDArray[np.float64]
    track_y: NDArray[np.float64]
    track_of: NDArray[np.intp]
    track_elevation: NDArray[np.float64]

    def __post_init__(self) -> None:
        for fld in dataclasses.fields(self):
            value = getattr(self, fld.name)
            if isinstance(value, np.ndarray):
                object.__setattr__(self, fld.name, _readonly(value))

    @property
    def duration(self) -> float:
        """Record length ``T = N dt`` in s (the period of the realisation)."""
        return self.t.size * self.dt


def _whole_number(ratio: float) -> int | None:
    m = int(round(ratio))
    return m if abs(ratio - m) <= _WHOLE_RTOL * max(abs(ratio), 1.0) else None


def _delayed(z: NDArray[np.float64], tau: float, dt: float) -> NDArray[np.float64]:
    """The trigonometric polynomial sampled in ``z`` (harmonics below Nyquist) at ``t − τ``."""
    m = _whole_number(tau / dt)
    if m is not None:
        return np.roll(z, m)
    n = z.size
    spec = np.fft.rfft(z)
    f = np.fft.rfftfreq(n, dt)
    return np.fft.irfft(spec * np.exp(-2j * math.pi * f * tau), n=n)


def synthesize_wheel_tracks(
    spectrum: RoadSpectrum,
    coherence: CoherenceModel,
    positions: Sequence[tuple[float, float]],
    speed: float,
    duration: float,
    dt: float,
    seed: int,
    *,
    band: tuple[float, float],
) -> WheelTracks:
    """Seeded road elevation under every wheel: one road per lateral track, exactly delayed.

    Parameters
    ----------
    spectrum : RoadSpectrum
        Road-roughness spectrum, the same for every track.
    coherence : CoherenceModel
        Lateral coherence of the road, evaluated for each distance between tracks (see
        :func:`hiirs.road.tracks.coherence_at_distance`).
    positions : sequence of (float, float)
        ``(x, y)`` of each wheel on the body in m (x forward, y left); at least one.
    speed : float
        Vehicle speed ``u`` in m/s (> 0).
    duration : float
        Record length ``T`` in s: a whole number ``N >= 4`` of steps ``dt``; the
        realisation is periodic with this period.
    dt : float
        Sample interval in s (> 0). The delays ``τ_i`` need not be whole steps.
    seed : int
        Seed of ``numpy.random.default_rng`` (non-negative integer): the same seed gives
        the same record.
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz, ``0 < f_lo < f_hi``: the harmonics ``k / T`` in the band
        and strictly below the Nyquist frequency ``1 / (2 dt)`` are synthesised (at least
        two must exist).

    Returns
    -------
    WheelTracks
        Times, the elevation under each wheel (column ``i`` for ``positions[i]``), the
        positions, speed, seed, band, delays and the per-track records.

    Raises
    ------
    ConfigError
        ``key="positions"`` for no wheels, a wrong shape or non-finite positions;
        ``"speed"``, ``"duration"``, ``"dt"``, ``"seed"`` or ``"band"`` for bad values
        (a duration that is not a whole number of steps or too short for two harmonics in
        the band, a band above the Nyquist frequency).
    ModelError
        If the coherence model returns values outside [-1, 1] or a lateral-track
        matrix that is not positive semi-definite.

    Notes
    -----
    The cross-spectral density of wheels ``j`` and ``k`` (``scipy.signal.csd``
    convention) is ``γ(f/u; |y_j − y_k|) S_D(f) exp(−j 2π f (τ_k − τ_j))`` on the
    harmonics, i.e. :func:`hiirs.road.tracks.track_psd_matrix`: the delay is exact, the
    lateral coherence is that of the synthesis (its realised value scatters about the
    model as for :func:`~hiirs.road.synthesis.synthesize_from_psd`).
    """
    pos = _check_positions(positions)
    u = check_positive_finite("speed", speed)
    duration = check_positive_finite("duration", duration)
    dt = check_positive_finite("dt", dt)
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or int(seed) < 0:
        raise ConfigError("seed", seed, "a non-negative integer")
    f_lo, f_hi = check_band("band", band)
    n = _whole_number(duration / dt)
    if n is None or n < 4:
        raise ConfigError("duration", duration, f"a whole number (>= 4) of sample steps dt = {dt!r}")
    k = np.arange(1, (n - 1) // 2 + 1)
    f_k = k / (n * dt)
    f_k = f_k[(f_k >= f_lo) & (f_k <= f_hi)]
    if f_k.size < 2:   # a band above the step's Nyquist frequency, else a record too short for the band
        if 0.5 / dt <= f_lo:
            raise ConfigError("band", band, f"a band holding >= 2 harmonics k/T below Nyquist {0.5 / dt!r} Hz")
        raise ConfigError("duration", duration, f"a record whose harmonics k/T put >= 2 in the band "
                                                f"{f_lo:g}-{f_hi:g} Hz below Nyquist {0.5 / dt:g} Hz "
                                                f"(at least {2.0 / min(f_hi, 0.5 / dt):.3g} s)")
    track_y, track_of = lateral_tracks(pos)
    s_tracks = track_psd_matrix(spectrum, coherence, [(0.0, y) for y in track_y], u, f_k)
    t, z_tracks = synthesize_from_psd(f_k, s_tracks, n * dt, dt, int(seed))
    delays = (pos[:, 0].max() - pos[:, 0]) / u
    elevation = np.column_stack([_delayed(z_tracks[:, track_of[i]], delays[i], dt)
                                 for i in range(pos.shape[0])])
    return WheelTracks(t=t, dt=dt, elevation=elevation, positions=pos, speed=u, seed=int(seed),
                       band=(f_lo, f_hi), delays=delays, track_y=track_y, track_of=track_of,
                       track_elevation=z_tracks)
