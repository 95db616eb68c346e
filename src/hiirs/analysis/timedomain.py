"""Time-domain cross-check of the spectral road response (traditional suspension).

A seeded two-track road profile with the same spectrum and left/right coherence is
synthesised (:func:`hiirs.road.synthesize_two_track`), restricted to the spatial band
``[f_lo/u, f_hi/u]`` so that its temporal content is exactly the RMS band; it is
read as a time series at speed ``u`` (``t = x / u``) and fed to the state-space
model of the mechanics, ``ẋ = A x + B ξ`` with ``x = [y, ẏ − M⁻¹ C_r ξ]``, integrated
by :func:`scipy.signal.lsim` (matrix-exponential discretisation, linear
interpolation of the input between samples).  This path shares no code with the
FRF evaluation of :mod:`hiirs.system`.

Body accelerations are the derivative of the velocity outputs: with the velocity
rows ``C_v`` of the output matrix, ``ÿ = C_v ẋ = C_v A x + C_v B ξ`` (valid when the
feed-through ``D_v = M⁻¹ C_r`` vanishes, i.e. undamped tyres, as in the paper
preset; otherwise a ``D_v ξ̇`` term would be needed and :class:`ModelError` is
raised).

The synthetic road is periodic with period ``T = length / u``; the simulation
starts ``warmup`` seconds before the evaluated period (with the tail of the
periodic record, so the input is continuous) and the RMS is taken over the last
full period only, where the response is periodic once the start-up transient has
decayed.
Its expected mean square is the sum of the response PSD at the harmonics times
``1/T``, which approaches the spectral band integral as ``T`` grows.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiirs.analysis.random_response import road_response
from hiirs.errors import ModelError
from hiirs.road.coherence import CoherenceModel
from hiirs.road.spectrum import RoadSpectrum, check_positive_finite
from hiirs.road.synthesis import synthesize_two_track
from hiirs.system import CoupledSystem

__all__ = ["TimeDomainCheck", "time_domain_rms", "expected_periodic_rms"]


@dataclass(frozen=True)
class TimeDomainCheck:
    """Long-record RMS of body accelerations from a time integration.

    Attributes
    ----------
    speed : float
        m/s.
    duration : float
        Length of the evaluated (last) period, s.
    dt : float
        Sample interval, s.
    band : tuple of float
        Band (Hz) of the synthetic road.
    heave_acc_rms, roll_acc_rms : float
        RMS body bounce (m/s²) and roll (rad/s²) acceleration over the last period.
    road_rms_left, road_rms_right : float
        RMS of the two synthetic tracks, m.
    seed : int
    """

    speed: float
    duration: float
    dt: float
    band: tuple[float, float]
    heave_acc_rms: float
    roll_acc_rms: float
    road_rms_left: float
    road_rms_right: float
    seed: int


def time_domain_rms(system: CoupledSystem, road_spectrum: RoadSpectrum,
                    coherence: CoherenceModel, speed: float, *, band: tuple[float, float],
                    duration: float = 400.0, dt: float = 2e-3, seed: int = 0,
                    warmup: float = 10.0) -> TimeDomainCheck:
    """Integrate a purely mechanical car over a synthetic road; RMS body accelerations.

    Parameters
    ----------
    system : CoupledSystem
        A system without hydraulic network (the traditional car).
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track (as for
        :func:`hiirs.analysis.random_response.road_response`).
    coherence : CoherenceModel
        Left/right coherence γ(n) of the two synthetic tracks.
    speed : float
        m/s (> 0).
    band : tuple of float
        (f_lo, f_hi) in Hz; the road contains harmonics in this band only.
    duration : float
        Period of the synthetic road in time, s; ``duration / dt`` must be an integer.
    dt : float
        Sample interval, s (resolve the band: ``dt`` ≤ 1/(20 f_hi) is advisable).
    seed : int
        Seed of the road synthesis.
    warmup : float
        Seconds simulated before the evaluated period (the tail of the periodic
        record), long enough for the start-up transient to decay (default 10 s,
        many times the slowest time constant of a passenger-car suspension).

    Returns
    -------
    TimeDomainCheck
    """
    if system.network is not None:
        raise ModelError("the time-domain check integrates the mechanics only; "
                         "give a system without hydraulic network")
    u = check_positive_finite("speed", speed)
    duration = check_positive_finite("duration", duration)
    dt = check_positive_finite("dt", dt)
    if not (math.isfinite(warmup) and 0.0 <= warmup <= duration):
        raise ModelError(f"warmup: got {warmup!r}, expected 0 <= warmup <= duration")
    lo, hi = float(band[0]), float(band[1])
    mech = system.mechanics
    ss = mech.state_space()
    n = mech.n_dof
    c_v, d_v = ss.c[n:], ss.d[n:]
    if np.any(d_v != 0.0):
        raise ModelError("velocity outputs have a road feed-through (damped tyres); "
                         "the acceleration would need the road velocity")
    road = synthesize_two_track(road_spectrum, coherence, length=duration * u, dx=dt * u,
                                seed=seed, n_band=(lo / u, hi / u))
    xi = np.column_stack((road.left, road.right))
    n_per = xi.shape[0]
    n_warm = int(math.ceil(warmup / dt))
    u_all = np.vstack((xi[n_per - n_warm:], xi)) if n_warm else xi
    t_all = dt * np.arange(u_all.shape[0])
    ib, it = mech.role_index("heave"), mech.role_index("roll")
    rows = c_v[[ib, it]]
    c_acc = rows @ ss.a
    d_acc = rows @ ss.b
    from scipy import signal                     # a slow import, for this check alone

    sys_acc = signal.StateSpace(ss.a, ss.b, c_acc, d_acc)
    _, yout, _ = signal.lsim(sys_acc, u_all, t_all)
    last = np.asarray(yout)[-n_per:]
    rms = np.sqrt(np.mean(last**2, axis=0))
    return TimeDomainCheck(speed=u, duration=duration, dt=dt, band=(lo, hi),
                           heave_acc_rms=float(rms[0]), roll_acc_rms=float(rms[1]),
                           road_rms_left=float(np.sqrt(np.mean(road.left**2))),
                           road_rms_right=float(np.sqrt(np.mean(road.right**2))), seed=int(seed))


def expected_periodic_rms(system: CoupledSystem, road_spectrum: RoadSpectrum,
                          coherence: CoherenceModel, speed: float, *, band: tuple[float, float],
                          duration: float) -> tuple[float, float]:
    """Mean-square sum over the harmonics k/duration in the band (bounce, roll RMS).

    The expectation of :func:`time_domain_rms` for a record of period ``duration``:
    ``sqrt(sum_k S_i(f_k) / duration)`` with ``S_i`` the response PSD (Eq. 55).

    Parameters
    ----------
    system : CoupledSystem
        The car.
    road_spectrum : RoadSpectrum
        Roughness spectrum of each track.
    coherence : CoherenceModel
        Left/right coherence γ(n).
    speed : float
        Vehicle speed in m/s (> 0).
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz; the harmonics ``k / duration`` inside it (edges
        included) are summed. At least one harmonic must lie in the band.
    duration : float
        Period of the record in s.

    Returns
    -------
    heave_acc_rms, roll_acc_rms : float
        Expected RMS body bounce (m/s²) and roll (rad/s²) acceleration.
    """
    u = check_positive_finite("speed", speed)
    lo, hi = float(band[0]), float(band[1])
    k = np.arange(math.ceil(lo * duration - 1e-9), math.floor(hi * duration + 1e-9) + 1)
    fk = k / duration
    fk = fk[(fk >= lo) & (fk <= hi)]
    resp = road_response(system, road_spectrum, coherence, u, fk, band=(fk[0], fk[-1]),
                         peak_band=(fk[0], fk[-1]))
    return (math.sqrt(float(np.sum(resp.psd["heave_acc"])) / duration),
            math.sqrt(float(np.sum(resp.psd["roll_acc"])) / duration))
