"""Energy balance of the vehicle: road input against every dissipation, per frequency.

For a linear, passive model with symmetric mass and stiffness matrices the time-averaged
power the road puts in equals the power dissipated in all resistive elements, at every
frequency (each harmonic is balanced on its own) and therefore for every band. Two partial
balances hold as well: the mechanics (road input = tyre damping + suspension damping +
power into the cylinders) and the circuit (power into the ports = power absorbed by the
series elements + power drawn by the shunts, Tellegen's theorem).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.energy.band import DEFAULT_BAND, band_integral, check_band, readonly
from hiirs.energy.power import PowerSpectra

__all__ = ["EnergyBalance", "energy_balance"]


@dataclass(frozen=True, eq=False)
class EnergyBalance:
    """Power balance densities (W/Hz) and band means (W).

    Attributes
    ----------
    f : numpy.ndarray
        ``(nfreq,)`` in Hz.
    input_density : numpy.ndarray
        Road input summed over the tyres, ``(nfreq,) + D`` (``D`` the design axis, ``()``
        for one design).
    dissipated_density : numpy.ndarray
        Every dissipation summed (load and internal resistance included), ``(nfreq,) + D``.
    mechanical_residual, hydraulic_residual : numpy.ndarray
        ``(nfreq,) + D``: road input − tyre damping − suspension damping − port power, and
        port power − branch power − shunt power.
    band : tuple of float
    total_input, total_dissipated : float or numpy.ndarray
        Band integrals in W (shape ``D``).
    """

    f: np.ndarray
    input_density: np.ndarray
    dissipated_density: np.ndarray
    mechanical_residual: np.ndarray
    hydraulic_residual: np.ndarray
    band: tuple[float, float]
    total_input: float
    total_dissipated: float

    @property
    def relative_error(self) -> np.ndarray:
        """``|input − dissipated| / max(|input|, tiny)`` at every frequency, ``(nfreq,) + D``."""
        scale = np.maximum(np.abs(self.input_density), np.finfo(float).tiny)
        return np.abs(self.input_density - self.dissipated_density) / scale

    @property
    def integrated_relative_error(self) -> float:
        """``|total_input − total_dissipated| / |total_input|`` (shape ``D``)."""
        return _total(np.abs(np.asarray(self.total_input) - self.total_dissipated)
                      / np.maximum(np.abs(self.total_input), np.finfo(float).tiny))


def energy_balance(spectra: PowerSpectra, band: tuple[float, float] = DEFAULT_BAND) -> EnergyBalance:
    """Check the power balance of :class:`PowerSpectra` per frequency and over ``band``.

    Parameters
    ----------
    spectra : PowerSpectra
    band : tuple of float
        ``(f_lo, f_hi)`` in Hz, inside the grid of ``spectra``.

    Returns
    -------
    EnergyBalance
    """
    band = check_band(band)
    sp = spectra
    inp = sp.road_input.sum(axis=-1)
    dis = sp.dissipated()
    port = sp.hydraulic_input.sum(axis=-1)
    mech = inp - sp.tyre_damping.sum(axis=-1) - sp.suspension_damping - port
    hyd = port - sp.branch.sum(axis=-1) - sp.shunt.sum(axis=-1)
    return EnergyBalance(
        f=readonly(sp.f), input_density=readonly(inp), dissipated_density=readonly(dis),
        mechanical_residual=readonly(mech), hydraulic_residual=readonly(hyd), band=band,
        total_input=_total(band_integral(sp.f, inp, band)),
        total_dissipated=_total(band_integral(sp.f, dis, band)))


def _total(v):
    a = np.asarray(v, dtype=float)
    return float(a) if a.ndim == 0 else readonly(a)
