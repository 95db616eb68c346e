"""The frequency-domain model's response to the same road realisation, as time series.

A periodic record ``ξ(t)`` of period ``T = N dt`` is the sum of its harmonics
``Ξ_k e^{jω_k t}`` (``ω_k = 2π k / T``, the real FFT of the samples). The steady-state
response of the linear model is ``Σ_k H(jω_k) Ξ_k e^{jω_k t}`` with ``H`` from
:func:`hiirs.system.response.frequency_response`; :func:`periodic_response` evaluates it
at the record's sample times. A simulation with the linear laws must reproduce it once
its start-up transient has decayed (:func:`relative_rms_error`).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.system.coupled import CoupledSystem
from hiirs.system.response import frequency_response
from hiirs.numerics.grid import hz_to_s
from hiirs.laws.base import readonly

__all__ = ["PeriodicResponse", "periodic_response", "relative_rms_error"]


@dataclass(frozen=True, eq=False)
class PeriodicResponse:
    """Steady-state periodic response at ``t = k dt`` over one period (read-only arrays).

    Parameters
    ----------
    t : numpy.ndarray
        ``(N,)`` s.
    acceleration : numpy.ndarray
        ``(N, n_dof)``.
    node_pressure : numpy.ndarray
        ``(N, n_node)`` Pa.
    branch_flow : numpy.ndarray
        ``(N, n_branch)`` inlet flow, m³/s.
    """

    t: np.ndarray
    acceleration: np.ndarray
    node_pressure: np.ndarray
    branch_flow: np.ndarray


def periodic_response(system: CoupledSystem, elevation: np.ndarray, dt: float) -> PeriodicResponse:
    """The frequency model's steady response to a periodic record, sampled like the record.

    Parameters
    ----------
    system : CoupledSystem
        One design.
    elevation : array_like
        ``(N, r)`` road samples, one period, columns in ``road_names`` order.
    dt : float
        Sample interval in s.

    Returns
    -------
    PeriodicResponse
    """
    z = np.asarray(elevation, dtype=np.float64)
    n = z.shape[0]
    spec = np.fft.rfft(z, axis=0)                     # (nf, r)
    k = np.flatnonzero(np.any(np.abs(spec) > 1e-14 * np.abs(spec).max(), axis=1))
    k = k[k > 0]
    s = hz_to_s(k) / (n * dt)                         # s at the harmonics k / (n dt)
    fr = frequency_response(system, s)

    def series(h: np.ndarray) -> np.ndarray:          # h: (nf_used, m, r)
        out = np.zeros((spec.shape[0], h.shape[1]), dtype=np.complex128)
        out[k] = np.einsum("fmr,fr->fm", h, spec[k])
        return np.fft.irfft(out, n=n, axis=0)

    acc = series(fr.displacement * (s ** 2)[:, None, None])
    return PeriodicResponse(readonly(dt * np.arange(n)), readonly(acc), readonly(series(fr.node_pressure)),
                            readonly(series(fr.branch_inlet_flow)))


def relative_rms_error(simulated: np.ndarray, reference: np.ndarray, remove_mean: bool = True) -> float:
    """``RMS(simulated − reference) / RMS(reference)``.

    Parameters
    ----------
    simulated, reference : array_like
        The same shape (samples first).
    remove_mean : bool
        Remove each signal's mean over the window first (a constant offset is the
        neutral mode of the conserved oil volume, which the frequency model does not
        carry).

    Returns
    -------
    float
    """
    a = np.asarray(simulated, dtype=np.float64)
    b = np.asarray(reference, dtype=np.float64)
    if remove_mean:
        a = a - a.mean(axis=0)
        b = b - b.mean(axis=0)
    return float(np.sqrt(np.mean((a - b) ** 2)) / np.sqrt(np.mean(b ** 2)))
