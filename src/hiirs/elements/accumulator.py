"""Gas accumulator behind its valve (paper Eqs. 22–27) and a lumped fluid compliance."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements.base import as_s, check_positive
from hiirs.errors import ConfigError

__all__ = ["Accumulator", "Compliance"]


@dataclass(frozen=True)
class Accumulator:
    """A gas-charged accumulator joined to a node through a valve (a tee, Eq. 27).

    Charged with gas at ``precharge_pressure`` filling ``precharge_volume`` and working
    about ``mean_pressure``, the gas occupies ``V̄ = p_p V_p / P̄`` and has the capacitance
    ``C = V̄ / (γ P̄) = p_p V_p / (γ P̄²)`` (the inverse of the paper's Eq. 22 impedance).
    In series with the valve ``R`` the shunt admittance is

    ``Y(s) = 1 / (R + 1/(s C)) = s C / (1 + s R C)``,

    with a pole at ``s = -1/(R C)`` on the negative real axis.

    Parameters
    ----------
    precharge_pressure : float
        Gas pre-charge pressure p_p in Pa (absolute, as the mean pressure).
    precharge_volume : float
        Gas volume at pre-charge V_p in m³.
    mean_pressure : float
        Mean working pressure P̄ in Pa; must not be below the pre-charge.
    polytropic_index : float
        γ (1.4 for adiabatic nitrogen, 1.0 isothermal).
    valve_resistance : float
        Linear resistance of the accumulator valve in Pa·s/m³ (zero allowed).
    """

    precharge_pressure: float
    precharge_volume: float
    mean_pressure: float
    polytropic_index: float
    valve_resistance: float

    def __post_init__(self) -> None:
        check_positive("accumulator", "precharge_pressure", self.precharge_pressure)
        check_positive("accumulator", "precharge_volume", self.precharge_volume)
        check_positive("accumulator", "mean_pressure", self.mean_pressure)
        check_positive("accumulator", "polytropic_index", self.polytropic_index)
        check_positive("accumulator", "valve_resistance", self.valve_resistance,
                       allow_zero=True)
        low = np.asarray(self.mean_pressure) < np.asarray(self.precharge_pressure)
        if np.any(low):
            raise ConfigError("accumulator.mean_pressure", self.mean_pressure,
                              f"at least the pre-charge pressure {self.precharge_pressure!r} Pa")

    @property
    def capacitance(self) -> float:
        """Hydraulic capacitance C = p_p V_p / (γ P̄²) in m³/Pa."""
        return (self.precharge_pressure * self.precharge_volume
                / (self.polytropic_index * self.mean_pressure ** 2))

    @property
    def pole(self) -> float:
        """The real pole ``-1/(R C)`` of the admittance in rad/s (``-inf`` when R = 0)."""
        rc = np.asarray(self.valve_resistance * self.capacitance, dtype=np.float64)
        out = np.where(rc == 0, -np.inf, -1.0 / np.where(rc == 0, 1.0, rc))
        return float(out) if out.ndim == 0 else out

    def admittance(self, s: np.ndarray) -> np.ndarray:
        """Shunt admittance ``s C / (1 + s R C)`` in m³/(Pa·s), shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        s = as_s(s)
        c = self.capacitance
        return s * c / (1.0 + s * (self.valve_resistance * c))


@dataclass(frozen=True)
class Compliance:
    """A lumped fluid volume at a node (chamber or hose compliance), ``Y(s) = s V / β``.

    Parameters
    ----------
    volume : float
        Fluid volume in m³.
    bulk_modulus : float
        Effective bulk modulus in Pa.
    """

    volume: float
    bulk_modulus: float

    def __post_init__(self) -> None:
        check_positive("compliance", "volume", self.volume)
        check_positive("compliance", "bulk_modulus", self.bulk_modulus)

    def admittance(self, s: np.ndarray) -> np.ndarray:
        """Shunt admittance ``s V / β`` in m³/(Pa·s), shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        return as_s(s) * (self.volume / self.bulk_modulus)
