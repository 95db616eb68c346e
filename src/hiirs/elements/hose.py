"""Line or hose compliance: the oil of a hose and the give of its wall, a capacitance at a node.

A hose of length ``L`` and inner diameter ``D`` holds ``V = π D² L / 4`` of oil. Under a
pressure rise its oil compresses (``1/β_oil``, the circuit's fluid) and its wall expands:
a thin wall of thickness ``t`` and modulus ``E`` adds ``D/(E t)`` (the hoop strain of the
thin-walled tube, as the paper's Eq. 13 for the lines), and a reinforced rubber hose's
stated volumetric expansion ``κ`` (``dV/(V dp)``, 1/Pa: a datasheet's expansion per
metre and per bar, divided by the bore area ``π D²/4`` and by 10⁵ Pa) adds ``κ``:

``1/β_eff = 1/β_oil + D/(E t) + κ``,   ``C = V/β_eff``,

a shunt admittance ``Y(s) = s C``. Set ``κ = 0`` for a thin-walled tube; for a hose known
only by its datasheet, give its reinforcement's ``E`` and ``t`` or any wall stiff enough
(``D/(E t) ≪ κ``).

A compliance at a node whose chamber sits behind closed check valves is in parallel with
that chamber's oil: it lowers the closed-chamber stiffness ``A²/C_total``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements import ball
from hiirs.elements.base import law_options, linear_equivalent
from hiirs.elements.declaration import ElementType, Field, no_singular_points, validate_fields
from hiirs.elements.fluid import Fluid
from hiirs.errors import ConfigError
from hiirs.laws.storage import compliance_law
from hiirs.numerics.arrays import as_s

__all__ = ["HoseCompliance"]


@dataclass(frozen=True)
class HoseCompliance:
    """The compliance ``C = V/β_eff`` of a hose at a node (shunt element).

    Parameters
    ----------
    length : float
        Hose length L in m.
    inner_diameter : float
        Bore D in m.
    wall_thickness : float
        Wall thickness t in m.
    wall_modulus : float
        Young's modulus E of the wall in Pa.
    expansion_coefficient : float
        Stated volumetric expansion κ ≥ 0 in 1/Pa (added to the wall's ``D/(E t)``).
    fluid : Fluid
        The oil (its bulk modulus).
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "hose_compliance", "shunt",
        (Field("length", "m", "positive", "hose length L", False),
         Field("inner_diameter", "m", "positive", "bore D", False),
         Field("wall_thickness", "m", "positive", "wall thickness t", False),
         Field("wall_modulus", "Pa", "positive", "Young's modulus E of the wall", False),
         Field("expansion_coefficient", "1/Pa", "nonnegative", "stated volumetric expansion κ = dV/(V dp)", False)),
        "compliances", True, False, symbol="capacity")

    length: float
    inner_diameter: float
    wall_thickness: float
    wall_modulus: float
    expansion_coefficient: float
    fluid: Fluid

    def __post_init__(self) -> None:
        validate_fields(self)
        if not isinstance(self.fluid, Fluid):
            raise ConfigError("hose_compliance.fluid", self.fluid, "a hiirs.elements.Fluid")

    #: the matrix is entire in ``s``: no singular points
    singular_points = no_singular_points
    #: a linear law: its own statistical equivalent
    statistical_equivalent = linear_equivalent

    @property
    def volume(self):
        """Oil volume ``π D² L / 4`` in m³."""
        return 0.25 * np.pi * self.inner_diameter ** 2 * self.length

    @property
    def bulk_modulus(self):
        """Effective bulk modulus ``β_eff`` in Pa: ``1/β_eff = 1/β_oil + D/(E t) + κ``."""
        return 1.0 / (1.0 / self.fluid.bulk_modulus + self.inner_diameter / (self.wall_modulus * self.wall_thickness)
                      + self.expansion_coefficient)

    @property
    def capacitance(self):
        """``C = V/β_eff`` in m³/Pa."""
        return self.volume / self.bulk_modulus

    def admittance(self, s: np.ndarray) -> np.ndarray:
        """Shunt admittance ``s C`` in m³/(Pa·s), shape ``s.shape``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        """
        return as_s(s) * self.capacitance

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """A capacitance ``V/β_eff`` at the node (linear, no state).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws.
        name : str
            The element's name in its network.

        Returns
        -------
        hiirs.laws.LinearLaw
        """
        opts = law_options(options)
        return compliance_law(self, opts.linear, opts.pressure, name or self.TYPE.name)

    def ball_admittance(self, s):
        """The admittance ``s C`` on a complex ball (rigorous enclosure of ``C`` from the fields).

        Parameters
        ----------
        s : flint.acb
            A ball of Laplace variables in rad/s.

        Returns
        -------
        flint.acb
        """
        ball.require_scalar("hose_compliance", self.length, self.inner_diameter, self.wall_thickness,
                            self.wall_modulus, self.expansion_coefficient)
        fl = ball.flint()
        d = ball.exact(self.inner_diameter)
        inv_beta = (1 / ball.exact(self.fluid.bulk_modulus) + d / (ball.exact(self.wall_modulus)
                                                                  * ball.exact(self.wall_thickness))
                    + ball.exact(self.expansion_coefficient))
        return s * (fl.arb.pi() * d ** 2 * ball.exact(self.length) / 4 * inv_beta)
