"""Pressure-relief valve: closed below its cracking pressure, opening linearly up to full open.

A direct-acting relief valve from an inlet node to an outlet node opens when the pressure
drop ``Δp = P_in − P_out`` exceeds its cracking pressure ``p_c``; its flow area grows
linearly with the pressure above cracking (the pressure gain ``A/(p_f − p_c)``, m²/Pa)
until it is fully open, area ``A``, at ``p_f``. With the smooth ramp
``ρ(x) = p_reg ln(1 + e^{x/p_reg})`` (``→ max(x, 0)``; off by at most ``p_reg ln 2``, at
``x = 0``, and by ``p_reg e^{−|x|/p_reg}`` away from it) the opening fraction is

``u(Δp) = [ρ(Δp − p_c) − ρ(Δp − p_f)] / (p_f − p_c)``    (→ clip((Δp − p_c)/(p_f − p_c), 0, 1)),

and the flow, through the opened area as an orifice with the laminar branch of
:mod:`hiirs.elements.bypass` (transition at ``p_reg``), plus the seat's leakage ``g_r``:

``q = u(Δp) k Δp / (Δp² + p_reg²)^{1/4} + g_r Δp``,   ``k = C_d A √(2/ρ)``.

Closed (``Δp < p_c`` by many ``p_reg``: the opening is ``e^{−(p_c − Δp)/p_reg}`` small) it
passes its leakage only; full open it is a fixed orifice. Its linear (small-signal) model at the operating pressure drop ``Δp̄``
is the law's conductance there, ``g = dq/dΔp(Δp̄)`` (about ``g_r`` when closed).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements.declaration import ElementType, Field, validate_fields
from hiirs.elements.fluid import Fluid
from hiirs.elements.orifice_flow import OrificeFlow
from hiirs.errors import ConfigError

__all__ = ["ReliefValve"]


@dataclass(frozen=True)
class ReliefValve(OrificeFlow):
    """A one-way pressure-relief valve (series element), linearised at ``Δp̄``.

    Parameters
    ----------
    discharge_coefficient : float
        C_d in (0, 1].
    orifice_area : float
        Full-open flow area A in m².
    cracking_pressure : float
        p_c ≥ 0 in Pa.
    full_open_pressure : float
        p_f > p_c in Pa: the pressure drop at which it is fully open.
    reverse_conductance : float
        Seat leakage conductance g_r ≥ 0 in m³/(s·Pa) (both directions).
    regularisation : float
        p_reg > 0 in Pa: width of the smoothed corners and the laminar transition.
    operating_pressure_drop : float
        Δp̄ ≥ 0 in Pa: the operating point of the linear model.
    fluid : Fluid
        The oil (its density).
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "relief_valve", "series",
        (Field("discharge_coefficient", "dimensionless", "fraction", "C_d of the opened area", False),
         Field("orifice_area", "m**2", "positive", "full-open flow area A", False),
         Field("cracking_pressure", "Pa", "nonnegative", "cracking pressure p_c", False),
         Field("full_open_pressure", "Pa", "positive", "pressure drop p_f > p_c where it is fully open", False),
         Field("reverse_conductance", "m**3/(s*Pa)", "nonnegative", "seat leakage conductance g_r", False),
         Field("regularisation", "Pa", "positive", "width p_reg of the smoothed corners", False),
         Field("operating_pressure_drop", "Pa", "nonnegative", "Δp̄ the linear model is taken about", True)),
        "valves", True, True, one_way=True, symbol="check")

    discharge_coefficient: float
    orifice_area: float
    cracking_pressure: float
    full_open_pressure: float
    reverse_conductance: float
    regularisation: float
    operating_pressure_drop: float
    fluid: Fluid

    def __post_init__(self) -> None:
        validate_fields(self)
        if not isinstance(self.fluid, Fluid):
            raise ConfigError("relief_valve.fluid", self.fluid, "a hiirs.elements.Fluid")
        if np.any(np.asarray(self.full_open_pressure) <= np.asarray(self.cracking_pressure)):
            raise ConfigError("relief_valve.full_open_pressure", self.full_open_pressure,
                              f"more than the cracking pressure {self.cracking_pressure!r} Pa")

    def orifice_parameters(self) -> tuple:
        """Its law as :func:`hiirs.laws.orifice.orifice_flow`'s parameters: gated from ``p_c`` to
        ``p_f`` over ``p_reg``, gain ``k``, transition ``p_reg``, leakage ``g_r``.

        Returns
        -------
        tuple
            :data:`hiirs.laws.orifice.ORIFICE_PARAMETERS`.
        """
        gain = self.discharge_coefficient * self.orifice_area * np.sqrt(2.0 / self.fluid.density)
        return (1.0, self.cracking_pressure, self.full_open_pressure, self.regularisation, gain, self.regularisation,
                self.reverse_conductance)

    def switch(self) -> tuple[float, float, float]:
        """The law opens at ``p_c`` over ``p_reg`` and leaks ``g_r`` closed.

        Returns
        -------
        tuple of float
            ``(p_c, p_reg, g_r)``.
        """
        return float(self.cracking_pressure), float(self.regularisation), float(self.reverse_conductance)

    def open_area(self) -> float:
        """The fully open valve's area, m².

        Returns
        -------
        float
        """
        return float(self.orifice_area)
