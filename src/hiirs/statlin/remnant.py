"""The rectifier legs' switching remnant: the part of the relay force a gain cannot carry.

Statistical linearisation replaces each rectifier leg's node pressure
``p_n = p̄ + (J/2) sgn(q) + h(q)`` by its best linear part in the chamber flow ``q``
(:func:`hiirs.laws.gaussian.leg_equivalent`): ``p̄ + R_leg q``. For the relay part the
linear part holds only ``2/π`` of its variance: ``(J/2)² · 2/π`` of ``(J/2)²``. The rest,
the remnant ``e = (J/2) sgn(q) − J q/(σ_q √(2π))``, is the square wave's switching
content, uncorrelated with ``q`` at the same instant (that is how the gain is chosen) and
spread over the odd harmonics of the reversals. The circuit feels it: it is a pressure
source in series with each leg's valves, which shakes the struts and with them the body
and the chamber flows. (Booton's remnant of a describing function; here for random
input.)

Its spectrum comes from the Gaussian flows with no further assumption. For a Gaussian
pair ``q_k, q_l`` of correlation coefficient ``ρ_kl(τ)`` (arcsine law, Van Vleck)

``E[sgn q_k(t) sgn q_l(t+τ)] = (2/π) arcsin ρ_kl(τ)``, ``E[sgn q_k(t) q_l(t+τ)] = √(2/π) σ_l ρ_kl(τ)``,

so ``R_e,kl(τ) = (J_k/2)(J_l/2)(2/π) (arcsin ρ_kl(τ) − ρ_kl(τ))``. The correlation functions of
the flows are formed from their cross-spectral matrix on a uniform frequency grid by
FFT; the remnant's cross-spectra are its Fourier transform, read back on the analysis
grid. The remnant is taken as independent of the road (Booton's assumption: it is
uncorrelated with ``q`` at zero lag by construction). Its response adds to the road's; it
raises the flows' σ, which in turn sets the remnant: the two are iterated to a fixed
point inside each step of the statistical linearisation.

A unit remnant ``e`` of a leg whose valves have the conductance ``g`` each (node ``n``,
high side ``h``, low side ``l``) injects ``2 g e`` into ``n`` and draws ``g e`` from ``h`` and
from ``l``; the leg's flow is then ``g (2 p_n − p_h − p_l) − 2 g e``.
"""

from __future__ import annotations

import numpy as np

from hiirs.errors import ModelError
from hiirs.numerics.grid import hz_to_s
from hiirs.spectra import band_integral

__all__ = ["REMNANT_RESOLUTION", "injection_response", "cross_psd", "transformed_spectra", "relay_remnant",
           "RemnantLoop"]

#: frequency step of the uniform grid the correlation functions are formed on, Hz
REMNANT_RESOLUTION = 0.05
#: the uniform grid reaches this multiple of the band's top (room for the harmonics)
_REACH = 2.0


def injection_response(system, f: np.ndarray, injections: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Response of the coupled system to flows injected at the network's nodes.

    Parameters
    ----------
    system : CoupledSystem
        One design with a network.
    f : numpy.ndarray
        Frequencies, Hz, ``(nfreq,)``.
    injections : numpy.ndarray
        ``(N, m)``: flow into each node (``network.all_nodes``) per unit of each of ``m`` sources.

    Returns
    -------
    displacement : numpy.ndarray
        ``(nfreq, n_dof, m)``.
    pressure : numpy.ndarray
        ``(nfreq, N, m)``: every node pressure.
    """
    s = hz_to_s(f)
    a = system.augmented_matrix(s)                         # [[B₀, Wᵀ E], [−s Eᵀ W, Y]] [y; p] = [F; i]
    n = system.mechanics.n_dof
    rhs = np.zeros(a.shape[:-1] + (injections.shape[1],), dtype=np.complex128)
    rhs[:, n:, :] = injections
    x = np.linalg.solve(a, rhs)
    return x[:, :n, :], x[:, n:, :]


def cross_psd(h: np.ndarray, s_in: np.ndarray) -> np.ndarray:
    """Cross-spectral matrix ``S_il = Σ_jk conj(H_ij) S_jk H_lk`` (the convention of
    :func:`hiirs.spectra.response_psd`).

    Parameters
    ----------
    h : numpy.ndarray
        ``(nfreq, n_out, n_in)`` transfer functions.
    s_in : numpy.ndarray
        ``(nfreq, n_in, n_in)`` input cross-spectra.

    Returns
    -------
    numpy.ndarray
        ``(nfreq, n_out, n_out)``.
    """
    return np.einsum("fij,fjk,flk->fil", np.conj(h), s_in, h)


def _uniform(band: tuple[float, float]) -> np.ndarray:
    top = _REACH * band[1]
    n = int(2 ** np.ceil(np.log2(2.0 * top / REMNANT_RESOLUTION)))
    return np.arange(n // 2 + 1) * (2.0 * top / n)


def _interp(x_new: np.ndarray, x: np.ndarray, y: np.ndarray, inside: tuple[float, float]) -> np.ndarray:
    """Complex linear interpolation along the first axis, zero outside ``inside``."""
    flat = y.reshape(y.shape[0], -1)
    out = np.empty((x_new.size, flat.shape[1]), dtype=np.complex128)
    for k in range(flat.shape[1]):
        out[:, k] = np.interp(x_new, x, flat[:, k].real) + 1j * np.interp(x_new, x, flat[:, k].imag)
    out[(x_new < inside[0]) | (x_new > inside[1])] = 0.0
    return out.reshape((x_new.size,) + y.shape[1:])


def transformed_spectra(f: np.ndarray, s_q: np.ndarray, band: tuple[float, float], covariance) -> np.ndarray:
    """Cross-spectra of memoryless functions of Gaussian flows, from the flows' cross-spectra.

    The flows' correlation functions ``R_kl(τ) = E[q_k(t) q_l(t+τ)]`` are formed by FFT on a
    uniform grid (:data:`REMNANT_RESOLUTION`, to twice the band's top); ``covariance(ρ, σ)``
    maps their correlation coefficients ``ρ_kl(τ)`` and the σ of each flow to the transformed
    processes' covariance functions, whose Fourier transform is read back on ``f``.

    Parameters
    ----------
    f : numpy.ndarray
        Analysis grid, Hz.
    s_q : numpy.ndarray
        ``(nfreq, L, L)``: the flows' cross-spectral matrix on ``f`` (one-sided, per Hz).
    band : tuple of float
        The band the flows are counted in, Hz.
    covariance : callable
        ``(ρ, σ) -> (n_lag, ...)``, ``ρ`` of shape ``(n_lag, L, L)`` and ``σ`` of shape ``(L,)``
        (``(n_lag, L, L)`` for pairs of processes; any trailing shape is carried through).

    Returns
    -------
    numpy.ndarray
        ``(nfreq, ...)``: the transformed processes' cross-spectra on ``f``, per Hz (the
        trailing shape of ``covariance``'s result).

    Raises
    ------
    ModelError
        If a flow has no variance in the band.
    """
    fu = _uniform(band)
    df = fu[1] - fu[0]
    su = _interp(fu, f, s_q, band)
    n = 2 * (fu.size - 1)
    full = np.zeros((n,) + su.shape[1:], dtype=np.complex128)
    full[:fu.size] = su
    r = (np.fft.ifft(full, axis=0) * n).real * df         # R_kl(τ) = E[q_k(t) q_l(t+τ)], τ = m/(n df)
    sd = np.sqrt(np.maximum(np.diagonal(r[0]), 0.0))
    if np.any(sd <= 0.0):
        raise ModelError("rectifier legs: a leg's flow has no variance in the band")
    rho = np.clip(r / (sd[:, None] * sd[None, :]), -1.0, 1.0)
    re = covariance(rho, sd)
    se = 2.0 * np.fft.rfft(re, axis=0) / (n * df)                   # the real covariances' one-sided transform
    return _interp(f, fu, se, (f[0], f[-1]))


def relay_remnant(f: np.ndarray, s_q: np.ndarray, jumps: np.ndarray, band: tuple[float, float]) -> np.ndarray:
    """Cross-spectral matrix of the legs' relay remnants (the module docstring).

    Parameters
    ----------
    f : numpy.ndarray
        Analysis grid, Hz.
    s_q : numpy.ndarray
        ``(nfreq, L, L)``: the legs' flows' cross-spectral matrix on ``f`` (one-sided, per Hz).
    jumps : numpy.ndarray
        ``(L,)``: each leg's ``J``, Pa.
    band : tuple of float
        The band the flows are counted in, Hz.

    Returns
    -------
    numpy.ndarray
        ``(nfreq, L, L)``, Pa²/Hz.
    """
    half = 0.5 * np.asarray(jumps, dtype=np.float64)      # the relay's height J/2
    return transformed_spectra(f, s_q, band,
                               lambda rho, sd: np.outer(half, half) * (2.0 / np.pi) * (np.arcsin(rho) - rho))


class RemnantLoop:
    """The remnant's response in one equivalent circuit, and its fixed point with the flows.

    Parameters
    ----------
    system : CoupledSystem
        The equivalent (linear) system.
    circuit : hiirs.statlin.mean.MeanCircuit
    conductances : sequence of float
        Each leg's valve conductance ``g`` (order of ``circuit.legs``).
    f : numpy.ndarray
        Analysis grid, Hz.
    band : tuple of float
    """

    def __init__(self, system, circuit, conductances, f: np.ndarray, band: tuple[float, float]):
        net = system.network
        n_leg = len(circuit.legs)
        inj = np.zeros((len(net.all_nodes), n_leg))
        self._ends = []
        for k, ((node, a, b), g) in enumerate(zip(circuit.legs, conductances)):
            hi, lo = circuit.valves[a][3], circuit.valves[b][2]
            inj[node, k] += 2.0 * g
            inj[hi, k] -= g
            inj[lo, k] -= g
            self._ends.append((node, hi, lo, g))
        self.f, self.band = f, band
        self.displacement, self.pressure = injection_response(system, f, inj)
        q = np.stack([g * (2.0 * self.pressure[:, n] - self.pressure[:, h] - self.pressure[:, lo])
                      for n, h, lo, g in self._ends], axis=1)
        q[:, np.arange(n_leg), np.arange(n_leg)] -= 2.0 * np.asarray(conductances)
        self.flow = q                                       # (nfreq, L, L): leg flows per unit remnant

    def solve(self, s_road: np.ndarray, jumps: np.ndarray, *, tol: float = 1e-5,
              max_iter: int = 50) -> tuple[np.ndarray, np.ndarray]:
        """The remnant spectrum consistent with the flows it drives.

        Parameters
        ----------
        s_road : numpy.ndarray
            ``(nfreq, L, L)``: the legs' flows' cross-spectra driven by the road.
        jumps : numpy.ndarray
            ``(L,)``, Pa.
        tol : float
            Convergence: largest relative change of a leg flow's variance over the band.
        max_iter : int
            Iterations allowed.

        Returns
        -------
        s_e : numpy.ndarray
            ``(nfreq, L, L)``: the remnant's cross-spectra.
        s_q : numpy.ndarray
            ``(nfreq, L, L)``: the flows' total cross-spectra.
        """
        s_q, var = s_road, None
        for _ in range(max_iter):
            s_e = relay_remnant(self.f, s_q, jumps, self.band)
            s_q = s_road + cross_psd(self.flow, s_e)
            new = np.asarray(band_integral(self.f, np.real(np.diagonal(s_q, axis1=1, axis2=2)), self.band))
            if var is not None and np.max(np.abs(new - var) / var) <= tol:
                return s_e, s_q
            var = new
        raise ModelError(f"rectifier leg remnant: the flows' variance did not settle in {max_iter} iterations")
