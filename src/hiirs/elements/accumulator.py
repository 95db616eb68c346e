"""Gas accumulator behind its valve (paper Eqs. 22–27) and a lumped fluid compliance."""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements import ball
from hiirs.numerics.arrays import as_s
from hiirs.elements.base import law_options, linear_equivalent
from hiirs.elements.declaration import (ElementType, Field, SingularPoint, no_singular_points,
                                        validate_fields)
from hiirs.errors import ConfigError, ModelError
from hiirs.laws.equivalent import GasEquivalent
from hiirs.laws.storage import accumulator_law, compliance_law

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

    TYPE: ClassVar[ElementType] = ElementType(
        "accumulator", "shunt",
        (Field("precharge_pressure", "Pa", "positive", "gas pre-charge pressure p_p (absolute)", False),
         Field("precharge_volume", "m**3", "positive", "gas volume at pre-charge V_p", False),
         Field("mean_pressure", "Pa", "positive", "mean working pressure P̄ (Eq. 22)", True),
         Field("polytropic_index", "dimensionless", "positive", "polytropic index γ", False),
         Field("valve_resistance", "Pa*s/m**3", "nonnegative", "linear resistance of its valve", False)),
        "accumulator_valves", False, False, gas_storage=True, symbol="gas_accumulator")

    precharge_pressure: float
    precharge_volume: float
    mean_pressure: float
    polytropic_index: float
    valve_resistance: float

    def __post_init__(self) -> None:
        validate_fields(self)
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

    def singular_points(self, s_min: float) -> tuple[SingularPoint, ...]:
        """The pole ``-1/(RC)`` of the admittance when it lies on ``[s_min, 0)``.

        Parameters
        ----------
        s_min : float
            Most negative point of interest (< 0).

        Returns
        -------
        tuple of SingularPoint
            Empty without a valve (R = 0), for a pole below ``s_min`` or for array
            parameters (a design axis).
        """
        pole = self.pole
        if np.ndim(pole) or not (math.isfinite(pole) and s_min <= pole < 0):
            return ()
        return (SingularPoint(float(pole), "accumulator pole", ""),)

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

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """The polytropic gas behind its valve, oil volume as the state (or its linearisation).

        The law object lives in :mod:`hiirs.laws.storage`; this method is where the element
        chooses it (the function ``hiirs.elements.time_domain_law`` asks it).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws, charge pressure, line model.
        name : str
            The element's name in its network (for messages).

        Returns
        -------
        hiirs.laws.LinearLaw or hiirs.laws.storage.GasAccumulatorLaw
        """
        opts = law_options(options)
        return accumulator_law(self, opts.linear, opts.pressure, name or self.TYPE.name)

    def statistical_equivalent(self) -> GasEquivalent:
        """Its polytropic gas under a Gaussian pressure, for the statistical linearisation.

        Returns
        -------
        hiirs.laws.equivalent.GasEquivalent
            The charge, γ, the valve and the capacitance, and the accumulator of a given
            compliance (its ``mean_pressure`` moved to ``√(p_p V_p/(γ C))``).
        """
        return GasEquivalent(self, self.precharge_pressure, self.precharge_volume, self.polytropic_index,
                             self.valve_resistance, self.capacitance, self._of_compliance)

    def _of_compliance(self, compliance: float, name: str = "") -> Accumulator:
        """The accumulator whose linear capacitance ``p_p V_p/(γ P̄²)`` is ``compliance``.

        Raises
        ------
        ModelError
            When that needs ``P̄`` below the pre-charge: a compliance larger than the gas at
            its full pre-charge volume has, i.e. the accumulator emptied of oil, which the
            polytropic law of a Gaussian gas pressure does not represent.
        """
        p_eff = math.sqrt(float(self.precharge_pressure * self.precharge_volume)
                          / (float(self.polytropic_index) * float(compliance)))
        try:
            return dataclasses.replace(self, mean_pressure=p_eff)
        except ConfigError:
            raise ModelError(f"accumulator {name!r}: equivalent compliance {float(compliance):.4g} m^3/Pa exceeds "
                             f"that of its gas at the pre-charge {float(self.precharge_pressure):.6g} Pa (the "
                             "accumulator runs empty of oil; the Gaussian gas model does not hold)") from None

    def ball_admittance(self, s):
        """The admittance ``s C / (1 + s R C)`` on a complex ball (rigorous enclosure).

        ``C = p_p V_p / (γ P̄²)`` is formed in ball arithmetic from the fields.

        Parameters
        ----------
        s : flint.acb
            A ball of Laplace variables in rad/s.

        Returns
        -------
        flint.acb
            Contains the admittance at every point of ``s``.
        """
        ball.require_scalar("accumulator", self.precharge_pressure, self.precharge_volume,
                            self.mean_pressure, self.polytropic_index, self.valve_resistance)
        c = (ball.exact(self.precharge_pressure) * ball.exact(self.precharge_volume)
             / (ball.exact(self.polytropic_index) * ball.exact(self.mean_pressure) ** 2))
        return s * c / (1 + s * (ball.exact(self.valve_resistance) * c))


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

    TYPE: ClassVar[ElementType] = ElementType(
        "compliance", "shunt",
        (Field("volume", "m**3", "positive", "fluid volume V", False),
         Field("bulk_modulus", "Pa", "positive", "effective bulk modulus β", False)),
        "compliances", False, False, symbol="capacity")

    volume: float
    bulk_modulus: float

    def __post_init__(self) -> None:
        validate_fields(self)

    #: the matrix is entire in ``s``: no singular points
    singular_points = no_singular_points
    #: a linear law: its own statistical equivalent
    statistical_equivalent = linear_equivalent

    def admittance(self, s: np.ndarray) -> np.ndarray:
        """Shunt admittance ``s V / β`` in m³/(Pa·s), shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        return as_s(s) * (self.volume / self.bulk_modulus)

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """A capacitance ``V/β`` at the node (linear, no state).

        The law object lives in :mod:`hiirs.laws.storage`; this method is where the element
        chooses it (the function ``hiirs.elements.time_domain_law`` asks it).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws, charge pressure, line model.
        name : str
            The element's name in its network (for messages).

        Returns
        -------
        hiirs.laws.LinearLaw
        """
        opts = law_options(options)
        return compliance_law(self, opts.linear, opts.pressure, name or self.TYPE.name)

    def ball_admittance(self, s):
        """The admittance ``s V / β`` on a complex ball (rigorous enclosure).

        Parameters
        ----------
        s : flint.acb
            A ball of Laplace variables in rad/s.

        Returns
        -------
        flint.acb
            Contains the admittance at every point of ``s``.
        """
        ball.require_scalar("compliance", self.volume, self.bulk_modulus)
        return s * (ball.exact(self.volume) / ball.exact(self.bulk_modulus))
