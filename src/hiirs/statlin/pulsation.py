"""The rectifier legs' pulsation, and the resistance it adds to each leg.

A rectifier leg sends ``q⁺ = (q + |q|)/2`` of its chamber flow ``q`` to the high side and
draws ``q⁻ = (|q| − q)/2`` from the low side. The equivalent circuit carries the linear
part ``± q/2`` of both; the rest, the pulsation ``r = (|q| − E|q|)/2``, is pumped by every
leg from the low side to the high side at once. It raises the high side's pressure and
lowers the low side's in step with the magnitude of the legs' flows.

While a leg conducts, its node sits at the high side's pressure (``q > 0``) or the low
side's (``q < 0``), so the sides' fluctuations reach it as ``(δp_hi + δp_lo)/2 +
(δp_hi − δp_lo) sgn(q)/2``. The circuit has the first term (the node is joined to both
sides). The second is a product; with ``δp_hi − δp_lo`` driven by the pulsation it is
correlated with the leg's own flow, ``E[(δp_hi − δp_lo) sgn(q_j) q_j] = 2 E[(δp_hi − δp_lo)
r_j]``, because ``|q_j| = 2 r_j + E|q_j|``. Its best linear part in ``q_j`` is a resistance in
series with the leg:

``ΔR_j = E[(δp_hi − δp_lo) r_j] / σ_j² = Σ_k ∫ Re(Z_jk conj(S_r,kj)) df / σ_j²``

with ``Z_jk`` the pressure difference across leg ``j``'s sides per unit pulsation of leg
``k`` (a flow source from the low to the high side, solved in the equivalent circuit) and
``S_r`` the pulsations' cross-spectra. For Gaussian flows of correlation coefficient
``ρ_kl(τ)`` (the arcsine law)

``Cov(|q_k(t)|, |q_l(t + τ)|) = (2 σ_k σ_l/π) (ρ arcsin ρ + √(1 − ρ²) − 1)``,

and ``r`` has a quarter of that. Pumping raises the high side when the legs' flows are
large, so ``ΔR`` is positive: the relay's height follows the flow's magnitude, which the
relay at the mean pressures leaves out.
"""

from __future__ import annotations

import numpy as np

from hiirs.numerics.grid import hz_to_s
from hiirs.spectra import band_integral
from hiirs.statlin.fluctuation import leg_flows
from hiirs.statlin.remnant import cross_psd, injection_response, transformed_spectra
from hiirs.system.response import frequency_response

__all__ = ["abs_covariance", "pulsation_spectra", "leg_flow_spectra", "pumping_response",
           "pulsation_resistance"]


def abs_covariance(rho: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """``Cov(|q_k|, |q_l|)`` of zero-mean Gaussian flows of correlation ``ρ_kl`` and σ ``sd``.

    Parameters
    ----------
    rho : numpy.ndarray
        ``(..., L, L)`` correlation coefficients in [−1, 1].
    sd : numpy.ndarray
        ``(L,)`` standard deviations.

    Returns
    -------
    numpy.ndarray
        ``(..., L, L)``: ``(2 σ_k σ_l/π)(ρ arcsin ρ + √(1 − ρ²) − 1)``.
    """
    return np.outer(sd, sd) * (2.0 / np.pi) * (rho * np.arcsin(rho) + np.sqrt(1.0 - rho ** 2) - 1.0)


def pulsation_spectra(f: np.ndarray, s_q: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    """Cross-spectra of the legs' pulsations ``r_k = (|q_k| − E|q_k|)/2`` (Gaussian flows).

    Parameters
    ----------
    f : numpy.ndarray
        Analysis grid, Hz.
    s_q : numpy.ndarray
        ``(nfreq, L, L)``: the legs' flows' cross-spectra on ``f`` (one-sided, per Hz).
    band : tuple of float
        The band the flows are counted in, Hz.

    Returns
    -------
    numpy.ndarray
        ``(nfreq, L, L)``, (m³/s)²/Hz.
    """
    return transformed_spectra(f, s_q, band, lambda rho, sd: 0.25 * abs_covariance(rho, sd))


def leg_flow_spectra(system, circuit, f: np.ndarray, psd: np.ndarray, resp=None) -> np.ndarray:
    """The rectifier legs' chamber flows' cross-spectra in an equivalent circuit under the road.

    Parameters
    ----------
    system : CoupledSystem
        The equivalent (linear) system.
    circuit : hiirs.statlin.mean.MeanCircuit
    f : numpy.ndarray
        Analysis grid, Hz.
    psd : numpy.ndarray
        ``(nfreq, r, r)``: the road input PSD matrix on ``f``.
    resp : hiirs.system.FrequencyResponse, optional
        ``system``'s response on ``f``, when the caller has it (computed here otherwise).

    Returns
    -------
    numpy.ndarray
        ``(nfreq, L, L)``, (m³/s)²/Hz, in the order of ``circuit.legs``.
    """
    resp = frequency_response(system, hz_to_s(f)) if resp is None else resp
    return cross_psd(np.stack(leg_flows(resp, circuit), axis=1), psd)


def pumping_response(system, circuit, f: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """The equivalent circuit's response to a unit pulsation of each leg: a flow out of its low
    side into its high side.

    Parameters
    ----------
    system : CoupledSystem
        The equivalent (linear) system.
    circuit : hiirs.statlin.mean.MeanCircuit
    f : numpy.ndarray
        Frequencies, Hz.

    Returns
    -------
    displacement : numpy.ndarray
        ``(nfreq, n_dof, L)``.
    pressure : numpy.ndarray
        ``(nfreq, N, L)``: every node pressure (``network.all_nodes``).
    """
    inj = np.zeros((len(system.network.all_nodes), len(circuit.legs)))
    for k, (_, a, b) in enumerate(circuit.legs):
        inj[circuit.valves[a][3], k] += 1.0              # into the high side
        inj[circuit.valves[b][2], k] -= 1.0              # out of the low side
    return injection_response(system, f, inj)


def pulsation_resistance(system, circuit, f: np.ndarray, psd: np.ndarray, band: tuple[float, float],
                         resp=None) -> np.ndarray:
    """Each rectifier leg's resistance ``ΔR`` from the pulsation (the module docstring).

    Parameters
    ----------
    system : CoupledSystem
        The equivalent (linear) system.
    circuit : hiirs.statlin.mean.MeanCircuit
    f : numpy.ndarray
        Analysis grid, Hz.
    psd : numpy.ndarray
        ``(nfreq, r, r)``: the road input PSD matrix on ``f``.
    band : tuple of float
        Hz.
    resp : hiirs.system.FrequencyResponse, optional
        ``system``'s response on ``f``, when the caller has it (computed here otherwise).

    Returns
    -------
    numpy.ndarray
        ``(L,)``, Pa·s/m³, in the order of ``circuit.legs`` (empty without legs).
    """
    if not circuit.legs:
        return np.zeros(0)
    s_q = leg_flow_spectra(system, circuit, f, psd, resp)
    s_r = pulsation_spectra(f, s_q, band)
    _, pressure = pumping_response(system, circuit, f)
    var = np.asarray(band_integral(f, np.real(np.diagonal(s_q, axis1=1, axis2=2)), band), dtype=np.float64)
    out = np.empty(len(circuit.legs))
    for j, (_, a, b) in enumerate(circuit.legs):
        z = pressure[:, circuit.valves[a][3], :] - pressure[:, circuit.valves[b][2], :]
        out[j] = float(band_integral(f, np.real(np.einsum("fk,fk->f", z, np.conj(s_r[:, :, j]))), band)) / var[j]
    return out
