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
``k`` (a flow source from the low to the high side, solved in the equivalent circuit with
every leg's valves closed, :func:`pumping_response`) and
``S_r`` the pulsations' cross-spectra. For Gaussian flows of correlation coefficient
``ρ_kl(τ)`` (the arcsine law)

``Cov(|q_k(t)|, |q_l(t + τ)|) = (2 σ_k σ_l/π) (ρ arcsin ρ + √(1 − ρ²) − 1)``,

and ``r`` has a quarter of that. Pumping raises the high side when the legs' flows are
large, so ``ΔR`` is positive: the relay's height follows the flow's magnitude, which the
relay at the mean pressures leaves out.

**The legs together.** ``ΔR_j`` is the best linear part of ``f_j = (δp_hi − δp_lo) sgn(q_j)/2``
in leg ``j``'s own flow. Its best linear part in all the legs' flows at once is ``K q`` with
``K = M C⁺``: ``M_jk = E[f_j q_k]``, ``C_jk = E[q_j q_k]`` (the flows' covariance over the band,
inverted on the directions that carry at least :data:`FLOW_DIRECTIONS` of the largest
variance: the struts' motions, not the chambers' compressibility). ``M_jj = ΔR_j σ_j²``. For
``k ≠ j`` the moment needs three jointly Gaussian variables, ``x = q_l(t)/σ_l``,
``y = q_j(t+τ)/σ_j``, ``w = q_k(t+τ)/σ_k``: with ``w`` regressed on ``x`` and ``y``
(``w = α y + β x + ε``),

``E[(|x| − E|x|) sgn(y) w] = α (2/π)(ρ arcsin ρ + √(1 − ρ²) − 1) + β (2/π)(arcsin ρ + ρ√(1 − ρ²) − ρ)``,

``ρ = ρ_xy`` (:func:`joint_moment`). The legs' flows are the struts' motions, so the joint
projection differs from the legs' own ones where the struts move differently: in heave and
roll. The difference ``K − diag(ΔR)`` is a pressure in each leg proportional to the legs'
flows; with each leg's flow that of its chamber, ``q = W ẏ`` (``W``'s rows of the legs'
chambers), it acts on the struts as the damping matrix ``Wᵀ (K − diag ΔR) W``
(:func:`strut_damping`), which the equivalent system adds to its mechanics: the same
pressures fed back through the circuit's own response to a pressure in each leg, with the
leg's flow taken as its chambers' (docs/statistical-linearisation.md, Section 8).

**The accumulators.** The same pumping drives each accumulator's gas: its variance from the
pulsation (:func:`gas_pulsation_variance`) is added to the σ the circuit gives it, and the
law takes the gas pressure as log-normal (:attr:`hiirs.statlin.mean.MeanCircuit.gas_pressures`),
since that σ is a fifth of the small low-pressure accumulator's mean, where a Gaussian
pressure reaches zero. The gas law's convexity then raises that side's mean pressure.
"""

from __future__ import annotations

import numpy as np

from hiirs.numerics.grid import hz_to_s
from hiirs.spectra import band_integral
from hiirs.statlin.fluctuation import closed_legs, leg_flows, pressure_columns
from hiirs.statlin.remnant import cross_psd, injection_response, transformed_spectra
from hiirs.system.response import frequency_response

__all__ = ["FLOW_DIRECTIONS", "abs_covariance", "joint_moment", "pulsation_spectra", "leg_flow_spectra",
           "pumping_response", "pulsation_gains", "gas_pulsation_variance", "strut_damping"]

#: the legs' flows' covariance is inverted on the directions carrying at least this
#: fraction of its largest eigenvalue (:func:`pulsation_gains`)
FLOW_DIRECTIONS = 1e-3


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


def _moment_weights(rho_xy: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """``(P, Q)`` with ``E[(|x| − E|x|) sgn(y) w] = ρ_yw P + ρ_xw Q``: ``P = (A − ρ B)/(1 − ρ²)``,
    ``Q = (B − ρ A)/(1 − ρ²)`` (``ρ = ρ_xy``); ``P = 1 − 2/π``, ``Q = 0`` where ``|ρ| = 1``."""
    rxy = np.clip(np.asarray(rho_xy, dtype=np.float64), -1.0, 1.0)
    den = 1.0 - rxy ** 2
    root, angle = np.sqrt(den), np.arcsin(rxy)
    a = (2.0 / np.pi) * (rxy * angle + root - 1.0)
    b = (2.0 / np.pi) * (angle + rxy * root - rxy)
    regular = den > 1e-9
    d = np.where(regular, den, 1.0)
    return np.where(regular, (a - rxy * b) / d, 1.0 - 2.0 / np.pi), np.where(regular, (b - rxy * a) / d, 0.0)


def joint_moment(rho_xy, rho_xw, rho_yw):
    """``E[(|x| − E|x|) sgn(y) w]`` of three standard jointly Gaussian variables.

    Parameters
    ----------
    rho_xy, rho_xw, rho_yw : array_like
        Their correlation coefficients (broadcast together).

    Returns
    -------
    numpy.ndarray
        ``α A + β B`` of the module docstring; ``ρ_yw (1 − 2/π)`` where ``|ρ_xy| = 1``
        (``x = ±y``), its limit.
    """
    p, q = _moment_weights(rho_xy)
    return np.asarray(rho_yw, dtype=np.float64) * p + np.asarray(rho_xw, dtype=np.float64) * q


def _mutual_covariance(rho: np.ndarray, sd: np.ndarray) -> np.ndarray:
    """``Cov(r_l(t), sgn(q_j(t+τ)) q_k(t+τ))`` as ``(n_lag, l, j, k)``: ``0.5 σ_l σ_k`` times
    :func:`joint_moment` of ``ρ_lj(τ)``, ``ρ_lk(τ)``, ``ρ_jk(0)``, its weights formed once per
    ``(l, j)``."""
    p, q = _moment_weights(rho)
    half = 0.5 * sd[None, :, None]
    p, q = half * p, half * q                                          # (n_lag, l, j)
    zero_lag = rho[0] * sd[None, :]                                    # σ_k ρ_jk(0), (j, k)
    lagged = rho * sd[None, None, :]                                   # σ_k ρ_lk(τ), (n_lag, l, k)
    return p[:, :, :, None] * zero_lag[None, None, :, :] + q[:, :, :, None] * lagged[:, :, None, :]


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
    """The response to a unit pulsation of each leg, a flow out of its low side into its high
    side, with every leg's valves closed.

    A pumped flow leaves the high side through the motor and the accumulators only. In the
    equivalent circuit each leg joins its chamber to both sides at once, by its valves'
    conductances, so that the pumped flow would return to the low side through every leg. In
    the device a leg's valves pass one way, and a conducting leg's flow is its piston's, not
    the side's pressure's: the sides' pressures drive no flow back through the legs. The
    legs are therefore closed here (their valves at the reverse conductance,
    :func:`hiirs.statlin.fluctuation.closed_legs`).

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
    return injection_response(closed_legs(system, circuit, range(len(circuit.legs))), f, inj)


def pulsation_gains(system, circuit, f: np.ndarray, psd: np.ndarray, band: tuple[float, float],
                    resp=None, pumping: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
    """Each rectifier leg's resistance ``ΔR`` from the pulsation, and the legs' joint gain ``K``
    (the module docstring).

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
    pumping : numpy.ndarray, optional
        :func:`pumping_response`'s node pressures of ``system`` on ``f``, when the caller has
        them (computed here otherwise).

    Returns
    -------
    resistance : numpy.ndarray
        ``(L,)``, Pa·s/m³, in the order of ``circuit.legs`` (empty without legs).
    gain : numpy.ndarray
        ``(L, L)``, Pa·s/m³: ``K``, whose diagonal is not ``resistance``.
    """
    n_leg = len(circuit.legs)
    if not n_leg:
        return np.zeros(0), np.zeros((0, 0))
    s_q = leg_flow_spectra(system, circuit, f, psd, resp)
    s_3 = transformed_spectra(f, s_q, band, _mutual_covariance)          # (nfreq, l, j, k)
    pressure = pumping_response(system, circuit, f)[1] if pumping is None else pumping
    z = np.stack([pressure[:, circuit.valves[a][3], :] - pressure[:, circuit.valves[b][2], :]
                  for _, a, b in circuit.legs], axis=1)                   # (nfreq, j, l)
    density = 0.5 * np.real(np.einsum("fjl,fljk->fjk", z, np.conj(s_3)))
    moment = np.asarray(band_integral(f, density.reshape(f.size, -1), band), dtype=np.float64).reshape(n_leg, n_leg)
    cov = np.asarray(band_integral(f, np.real(s_q).reshape(f.size, -1), band), dtype=np.float64).reshape(n_leg, n_leg)
    resistance = np.diagonal(moment) / np.diagonal(cov)
    w, v = np.linalg.eigh(0.5 * (cov + cov.T))
    kept = w > FLOW_DIRECTIONS * w.max()
    inverse = (v[:, kept] / w[kept]) @ v[:, kept].T
    return resistance, moment @ inverse


def gas_pulsation_variance(system, circuit, f: np.ndarray, psd: np.ndarray, band: tuple[float, float],
                           resp=None, pumping: np.ndarray | None = None) -> np.ndarray:
    """The variance of each accumulator's gas pressure that the legs' pulsation drives.

    The legs' pulsations ``r_k`` (:func:`pulsation_spectra`), pumped from the low side into
    the high side with every leg's valves closed (:func:`pumping_response`), reach each
    accumulator's gas through its valve resistance
    (:func:`hiirs.statlin.fluctuation.pressure_columns`). The equivalent circuit carries only
    the legs' linear part: on ``physical_hiirs`` the simulated low side fluctuates 4.6 times
    as much as that circuit says (docs/statistical-linearisation.md, Section 8).

    Parameters
    ----------
    system : CoupledSystem
        The equivalent system of the fixed point's last iterate (its legs closed here for
        the pumping).
    circuit : hiirs.statlin.mean.MeanCircuit
    f : numpy.ndarray
        The grid of the σ integrals, Hz.
    psd : numpy.ndarray
        ``(nfreq, r, r)``: the wheels' road PSD matrix there.
    band : tuple of float
        The integrals' band, Hz.
    resp : hiirs.system.FrequencyResponse, optional
        The legs' flows come from it when given (else from a response computed here).
    pumping : numpy.ndarray, optional
        The pumped pressures, as for :func:`pulsation_gains`: the two share one solve.

    Returns
    -------
    numpy.ndarray
        ``(n_acc,)`` Pa², in the order of ``circuit.accumulators`` (zeros without legs).
    """
    n_acc = len(circuit.accumulators)
    if not circuit.legs or not n_acc:
        return np.zeros(n_acc)
    s_r = pulsation_spectra(f, leg_flow_spectra(system, circuit, f, psd, resp), band)
    pressure = pumping_response(system, circuit, f)[1] if pumping is None else pumping
    cols = np.stack(pressure_columns(system, circuit, pressure, hz_to_s(f))[len(circuit.valves):], axis=1)
    density = np.real(np.einsum("fal,flk,fak->fa", cols, s_r, np.conj(cols)))
    return np.maximum(np.asarray(band_integral(f, density, band), dtype=np.float64), 0.0)


def strut_damping(system, circuit, gain: np.ndarray) -> np.ndarray:
    """The damping matrix on the mechanics' DOFs of a pressure ``gain @ q`` in the legs.

    Parameters
    ----------
    system : CoupledSystem
        One design.
    circuit : hiirs.statlin.mean.MeanCircuit
        Each leg's chambers in ``circuit.leg_ports``.
    gain : numpy.ndarray
        ``(L, L)``, Pa·s/m³: each leg's pressure per unit flow of each leg.

    Returns
    -------
    numpy.ndarray
        ``(n_dof, n_dof)``, N·s/m: ``Wᵀ gain W``, each row of ``W`` the sum of the leg's
        chambers' rows of :attr:`~hiirs.system.CoupledSystem.displacement_map` (the leg's
        flow is its chambers', ``W ẏ``; the pressure pushes back on their pistons; a leg
        that reaches no chamber has a zero row).
    """
    ports = list(system.network.ports)
    rows = system.displacement_map
    w = np.stack([sum((rows[ports.index(p)] for p in names), np.zeros(rows.shape[-1]))
                  for names in circuit.leg_ports])
    return w.T @ np.asarray(gain, dtype=np.float64) @ w
