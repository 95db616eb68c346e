"""Seeded time traces of motor flow, current and harvested power (paper Figure 10, Eq. 60).

Method: the road inputs are synthesised first, with their PSD matrix (the coherence
between the tracks included), by :func:`hiirs.road.synthesize_from_psd` (sum of harmonics
``f_k = k/T`` with random phases, one inverse FFT); the record is then transformed by an
FFT, multiplied harmonic by harmonic by the transfer functions of
:func:`hiirs.energy.motor_response` and transformed back. Because the synthesised road is
exactly periodic with period ``T``, this is the exact periodic steady state (no transient,
no window). The paper's Eq. (60), ``A = sqrt(G Δf)``, is the amplitude of one harmonic of
this sum (the factor 2 of a one-sided PSD included: ``A_k = sqrt(2 G(f_k) Δf)`` is the peak
amplitude, ``sqrt(G Δf)`` its RMS).

The time average of ``R_e I²`` over the record equals ``R_e Σ_k S_I(f_k) Δf`` in
expectation, a Riemann sum of the exact mean :func:`hiirs.energy.mean_power`.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs import defaults
from hiirs.energy.motor import motor_response
from hiirs.energy.band import readonly
from hiirs.numerics.grid import hz_to_s
from hiirs.spectra import check_band
from hiirs.errors import ConfigError
from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import frequency_response

__all__ = ["PowerTrace", "power_trace"]


@dataclass(frozen=True, eq=False)
class PowerTrace:
    """One realisation of the motor outputs.

    Attributes
    ----------
    t : numpy.ndarray
        Times in s, ``(N,)``.
    road : numpy.ndarray
        Road displacements in m, ``(N, n_road)``, in the order of the system's ``road_names``.
    flow : numpy.ndarray
        Motor inlet flow ``Q_M`` in m³/s, ``(N, n_motor)``.
    current : numpy.ndarray
        Current I in A, ``(N, n_motor)``.
    power : numpy.ndarray
        Instantaneous harvested power ``R_e I²`` in W, ``(N, n_motor)``.
    motor_names : tuple of str
    band : tuple of float
        Harmonics synthesised, Hz.
    seed : int
    """

    t: np.ndarray
    road: np.ndarray
    flow: np.ndarray
    current: np.ndarray
    power: np.ndarray
    motor_names: tuple[str, ...]
    band: tuple[float, float]
    seed: int

    @property
    def mean_power(self) -> np.ndarray:
        """Time average of ``R_e I²`` per motor in W, ``(n_motor,)``."""
        return self.power.mean(axis=0)

    @property
    def total_power(self) -> np.ndarray:
        """Instantaneous power summed over the motors in W, ``(N,)``."""
        return self.power.sum(axis=1)


def power_trace(system: CoupledSystem, spectrum, coherence, speed: float, *, duration: float,
                dt: float, seed: int, band: tuple[float, float] | None = None) -> PowerTrace:
    """Synthesise a road record and the resulting motor flow, current and power.

    Parameters
    ----------
    system : CoupledSystem
        With at least one MotorGenerator branch.
    spectrum : hiirs.road.RoadSpectrum
    coherence : coherence model with ``.coherence(n)``
    speed : float
        Vehicle speed in m/s.
    duration : float
        Record length T in s (an integer multiple of ``dt``).
    dt : float
        Sample interval in s; ``1/(2 dt)`` must exceed ``band[1]``.
    seed : int
        Seed of ``numpy.random.default_rng``.
    band : tuple of float, optional
        Harmonics ``f_lo <= k/T <= f_hi`` are synthesised (Hz); default ``hiirs.defaults``
        ``frequency.band``.

    Returns
    -------
    PowerTrace
    """
    from hiirs.road import synthesize_from_psd
    from hiirs.road.tracks import wheel_positions_psd

    lo, hi = check_band("band", defaults.get("frequency.band") if band is None else band)
    if not (dt > 0 and duration > 0):
        raise ConfigError("dt", dt, "positive dt and duration in s")
    if hi >= 0.5 / dt:
        raise ConfigError("dt", dt, f"a sample interval with Nyquist frequency above {hi} Hz")
    n = int(round(duration / dt))
    df = 1.0 / (n * dt)
    k_all = np.arange(1, (n - 1) // 2 + 1)
    fk_all = k_all * df
    sel = (fk_all >= lo) & (fk_all <= hi)
    if np.count_nonzero(sel) < 2:
        raise ConfigError("duration", duration, f"a record long enough for harmonics in {band}")
    k, fk = k_all[sel], fk_all[sel]
    psd = wheel_positions_psd(system.mechanics, spectrum, coherence, speed, fk)
    t, road = synthesize_from_psd(fk, psd, duration, dt, seed)
    mr = motor_response(system, frequency_response(system, hz_to_s(fk)))
    z = np.fft.rfft(road, axis=0)  # (n//2+1, n_road)

    def apply(h: np.ndarray) -> np.ndarray:  # h (nk, n_motor, n_road)
        spec = np.zeros((n // 2 + 1, h.shape[1]), dtype=np.complex128)
        spec[k] = np.einsum("kmj,kj->km", h, z[k])
        return np.fft.irfft(spec, n=n, axis=0)

    flow = apply(mr.flow)
    current = apply(mr.current)
    power = current ** 2 * mr.load_resistance[None, :]
    return PowerTrace(t=readonly(t), road=readonly(road), flow=readonly(flow),
                      current=readonly(current), power=readonly(power),
                      motor_names=mr.names, band=(lo, hi), seed=int(seed))
