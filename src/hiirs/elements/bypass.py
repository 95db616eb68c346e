"""Fixed bypass orifice: a turbulent orifice regularised by a laminar branch about ``Δp = 0``.

A sharp-edged orifice of flow area ``A`` and discharge coefficient ``C_d`` passes
``Q = C_d A √(2|Δp|/ρ) sign(Δp)`` in either direction. Its conductance ``dQ/dΔp`` is
infinite at ``Δp = 0``; at low flow the orifice is laminar. With the transition pressure
``p_t`` the law is

``q = k Δp / (Δp² + p_t²)^{1/4}``,   ``k = C_d A √(2/ρ)``:

laminar, ``q = (k/√p_t) Δp``, for ``|Δp| ≪ p_t``; turbulent, ``q = k √|Δp| sign(Δp)
(1 − p_t²/(4Δp²) + …)``, for ``|Δp| ≫ p_t`` (within 1 % of the turbulent law above
``|Δp| = 5 p_t``). It is smooth and odd; its conductance

``g(Δp) = k (Δp²/2 + p_t²) / (Δp² + p_t²)^{5/4}``

is finite everywhere, ``k/√p_t`` at zero. The linear frequency-domain model takes it at
its operating pressure drop ``Δp̄`` (field ``operating_pressure_drop``, zero by default
in a circuit at rest): a resistance ``1/g(Δp̄)``.

Placed between any two nodes (across a rectifier leg, between the two chambers of a
cylinder) it lets oil pass while the check valves are closed: the closed chamber is then
no longer stiff.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements.declaration import ElementType, Field, validate_fields
from hiirs.elements.fluid import Fluid
from hiirs.elements.orifice_flow import OrificeFlow
from hiirs.errors import ConfigError

__all__ = ["BypassOrifice"]


@dataclass(frozen=True)
class BypassOrifice(OrificeFlow):
    """A fixed two-way orifice between two nodes (series element), linearised at ``Δp̄``.

    Parameters
    ----------
    discharge_coefficient : float
        C_d in (0, 1].
    area : float
        Flow area A in m².
    transition_pressure : float
        p_t > 0 in Pa: where the laminar branch joins the turbulent law.
    operating_pressure_drop : float
        Δp̄ ≥ 0 in Pa: the operating point of the linear model.
    fluid : Fluid
        The oil (its density).
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "bypass_orifice", "series",
        (Field("discharge_coefficient", "dimensionless", "fraction", "C_d of the orifice", False),
         Field("area", "m**2", "positive", "flow area A", False),
         Field("transition_pressure", "Pa", "positive", "laminar-turbulent transition pressure p_t", False),
         Field("operating_pressure_drop", "Pa", "nonnegative", "Δp̄ the linear model is taken about", True)),
        "valves", True, True, symbol="orifice")

    discharge_coefficient: float
    area: float
    transition_pressure: float
    operating_pressure_drop: float
    fluid: Fluid

    def __post_init__(self) -> None:
        validate_fields(self)
        if not isinstance(self.fluid, Fluid):
            raise ConfigError("bypass_orifice.fluid", self.fluid, "a hiirs.elements.Fluid")

    @property
    def _k(self):
        """``C_d A √(2/ρ)``, m³/(s·Pa^½)."""
        return self.discharge_coefficient * self.area * np.sqrt(2.0 / self.fluid.density)

    def orifice_parameters(self) -> tuple:
        """Its law as :func:`hiirs.laws.orifice.orifice_flow`'s parameters: ungated, gain ``k``, ``p_t``, no leakage.

        Returns
        -------
        tuple
            :data:`hiirs.laws.orifice.ORIFICE_PARAMETERS`.
        """
        return (0.0, 0.0, 1.0, 1.0, self._k, self.transition_pressure, 0.0)

    def switch(self) -> tuple[float, float, float]:
        """The law switches direction at ``Δp = 0`` over the width ``p_t``; no reverse leakage of its own.

        Returns
        -------
        tuple of float
            ``(0, p_t, 0)``.
        """
        return 0.0, float(self.transition_pressure), 0.0

    def open_area(self) -> float:
        """The orifice's area, m².

        Returns
        -------
        float
        """
        return float(self.area)
