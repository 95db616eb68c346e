"""One-way valve with cracking pressure, reverse leakage and a regularised switch.

The valve passes flow from inlet to outlet once the pressure drop ``Δp = P_in − P_out``
exceeds the cracking pressure ``p_c``; in the reverse direction only its leakage
conductance ``g_r`` conducts. With ``x = Δp − p_c`` and the smooth ramp

``ρ_ε(x) = (x + sqrt(x² + p_reg²)) / 2``       (``→ max(x, 0)`` as ``p_reg → 0``)

the flow is

* ``law = "linear"``:  ``q = ρ_ε(x) / R + g_r Δp``;
* ``law = "orifice"``: ``q = C_d A sqrt(2 ρ_ε(x) / ρ) + g_r Δp``.

``p_reg`` (Pa) is the width of the regularisation: the switch happens over a few
``p_reg`` about ``p_c``; the flow differs from the ideal (non-smooth) law by at most
``p_reg / (2R)`` (linear) or ``C_d A sqrt(p_reg / ρ)`` (orifice), both reached at ``x = 0``.

The linear frequency-domain model sees the valve as its linearisation about the
operating pressure drop ``Δp̄`` (field ``operating_pressure_drop``): a resistance
``1/g`` with the small-signal conductance ``g = dq/dΔp (Δp̄)``,
``T = [[1, −1/g], [0, 1]]``. A valve held wide open (``Δp̄ − p_c ≫ p_reg``, linear
law) gives ``g = 1/R + g_r``.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements.base import law_options, operating_point_transfer
from hiirs.elements.declaration import ElementType, Field, no_singular_points, validate_fields
from hiirs.elements.fluid import Fluid
from hiirs.errors import ConfigError
from hiirs.laws.equivalent import OneWayEquivalent
from hiirs.laws.orifice import gaussian_orifice_resistance
from hiirs.laws.valves import check_valve_law

__all__ = ["CheckValve"]


@dataclass(frozen=True)
class CheckValve:
    """A one-way valve (series element), linearised about its operating pressure drop.

    Parameters
    ----------
    law : {"linear", "orifice"}
        Open-direction law (see the module docstring).
    resistance : float
        Open resistance R of the linear law in Pa·s/m³.
    discharge_coefficient : float
        C_d of the orifice law, in (0, 1].
    orifice_area : float
        Open flow area A of the orifice law in m².
    cracking_pressure : float
        p_c ≥ 0 in Pa.
    reverse_conductance : float
        Leakage conductance g_r ≥ 0 in m³/(s·Pa).
    regularisation : float
        Width p_reg > 0 of the smoothed switch in Pa.
    operating_pressure_drop : float
        Δp̄ ≥ 0 in Pa: the operating point of the linear model.
    fluid : Fluid
        The oil (its density enters the orifice law).
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "check_valve", "series",
        (Field("law", None, "linear|orifice", "open-direction law: linear q = (Δp − p_c)/R or orifice", False),
         Field("resistance", "Pa*s/m**3", "positive", "open resistance R of the linear law", False),
         Field("discharge_coefficient", "dimensionless", "fraction", "C_d of the orifice law", False),
         Field("orifice_area", "m**2", "positive", "open flow area A of the orifice law", False),
         Field("cracking_pressure", "Pa", "nonnegative", "cracking pressure p_c", False),
         Field("reverse_conductance", "m**3/(s*Pa)", "nonnegative", "reverse leakage conductance g_r", False),
         Field("regularisation", "Pa", "positive", "width p_reg of the smoothed switch", False),
         Field("operating_pressure_drop", "Pa", "nonnegative", "Δp̄ the linear model is taken about", True)),
        "valves", True, True, one_way=True, symbol="check")

    law: str
    resistance: float
    discharge_coefficient: float
    orifice_area: float
    cracking_pressure: float
    reverse_conductance: float
    regularisation: float
    operating_pressure_drop: float
    fluid: Fluid

    def __post_init__(self) -> None:
        validate_fields(self)
        if not isinstance(self.fluid, Fluid):
            raise ConfigError("check_valve.fluid", self.fluid, "a hiirs.elements.Fluid")

    #: the matrix is the same at every ``s``: no singular points
    singular_points = no_singular_points

    def flow(self, pressure_drop: np.ndarray) -> np.ndarray:
        """Flow ``q(Δp)`` from inlet to outlet in m³/s (the regularised law).

        Parameters
        ----------
        pressure_drop : array_like
            ``Δp = P_in − P_out`` in Pa (broadcasts with array fields).

        Returns
        -------
        numpy.ndarray
            m³/s, the broadcast shape.
        """
        dp = np.asarray(pressure_drop, dtype=np.float64)
        return self._flow(dp, *self._opening(dp))

    def conductance(self, pressure_drop: np.ndarray) -> np.ndarray:
        """Small-signal conductance ``dq/dΔp`` in m³/(s·Pa).

        Parameters
        ----------
        pressure_drop : array_like
            ``Δp`` in Pa.

        Returns
        -------
        numpy.ndarray
            Positive, the broadcast shape.
        """
        dp = np.asarray(pressure_drop, dtype=np.float64)
        return self._conductance(*self._opening(dp))

    def flow_and_conductance(self, pressure_drop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`flow` and :meth:`conductance` at once (their common terms computed once).

        Parameters
        ----------
        pressure_drop : array_like
            ``Δp`` in Pa.

        Returns
        -------
        q, g : numpy.ndarray
            m³/s and m³/(s·Pa), the broadcast shape.
        """
        dp = np.asarray(pressure_drop, dtype=np.float64)
        x, root = self._opening(dp)
        return self._flow(dp, x, root), self._conductance(x, root)

    def _opening(self, dp: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """``x = Δp − p_c`` and ``√(x² + p_reg²)``: the smoothed switch's ramp is ``(x + √…)/2``."""
        x = dp - self.cracking_pressure
        return x, np.hypot(x, self.regularisation)

    def _flow(self, dp: np.ndarray, x: np.ndarray, root: np.ndarray) -> np.ndarray:
        twice_ramp = x + root
        if self.law == "linear":
            opened = twice_ramp * (0.5 / self.resistance)
        else:               # C_d A sqrt(2 ramp/ρ)
            opened = np.sqrt(twice_ramp) * (self.discharge_coefficient * self.orifice_area
                                            / np.sqrt(self.fluid.density))
        return opened + self.reverse_conductance * dp

    def _conductance(self, x: np.ndarray, root: np.ndarray) -> np.ndarray:
        d_ramp = 0.5 * (1.0 + x / root)
        if self.law == "linear":
            opened = d_ramp / self.resistance
        else:
            ramp = 0.5 * (x + root)
            k = self.discharge_coefficient * self.orifice_area * np.sqrt(2.0 / self.fluid.density)
            opened = k * d_ramp / (2.0 * np.sqrt(ramp))
        return opened + self.reverse_conductance

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """The regularised one-way law ``q(Δp)``, or its linearisation at ``Δp̄`` (``options.linear``).

        The law object lives in :mod:`hiirs.laws.valves`; this method is where the element
        chooses it (the function ``hiirs.elements.time_domain_law`` asks it).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws, charge pressure, line model.
        name : str
            The element's name in its network (for messages).

        Returns
        -------
        hiirs.laws.LinearLaw or hiirs.laws.valves.CheckValveLaw
        """
        opts = law_options(options)
        return check_valve_law(self, opts.linear, opts.pressure)

    #: the law linearised at ``Δp̄``: ``[[1, −1/g], [0, 1]]``
    transfer = operating_point_transfer

    def statistical_equivalent(self) -> OneWayEquivalent:
        """Its one-way law under a Gaussian input, for the statistical linearisation.

        Returns
        -------
        hiirs.laws.equivalent.OneWayEquivalent
            The regularised law (:meth:`flow`, :meth:`conductance`), the open valve's
            resistance seen by a Gaussian flow (``R`` for the linear law,
            ``ρ/(C_d A)² σ √(2/π)`` for the orifice law) and the linear-law valve of a
            given small-signal conductance at ``Δp̄``.
        """
        return OneWayEquivalent(self, self.flow, self.conductance, self.cracking_pressure, self.regularisation,
                                self.reverse_conductance, self.conductance(self.operating_pressure_drop),
                                self._open_resistance, self._linear_valve)

    def _open_resistance(self, sigma: float) -> float:
        """``E[h'(|q|)]`` of the open valve for a Gaussian flow of standard deviation ``sigma`` (m³/s)."""
        if self.law == "linear":
            return float(self.resistance)
        return gaussian_orifice_resistance(self.fluid.density, self.discharge_coefficient * self.orifice_area, sigma)

    def _linear_valve(self, conductance: float) -> CheckValve:
        """A linear-law valve whose small-signal conductance at its operating point is ``conductance``."""
        unit = dataclasses.replace(self, law="linear", resistance=1.0)
        opened = float(unit.conductance(self.operating_pressure_drop)) - float(self.reverse_conductance)
        extra = max(float(conductance) - float(self.reverse_conductance), 1e-300)
        return dataclasses.replace(unit, resistance=opened / extra)
