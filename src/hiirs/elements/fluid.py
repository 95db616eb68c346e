"""Hydraulic fluid properties."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements.base import check_positive

__all__ = ["Fluid"]


@dataclass(frozen=True)
class Fluid:
    """Mean properties of the hydraulic oil.

    Parameters
    ----------
    density : float
        Mean density ρ in kg/m³.
    dynamic_viscosity : float
        Mean dynamic viscosity μ in Pa·s (zero gives the lossless line).
    bulk_modulus : float
        Mean bulk modulus β in Pa.
    """

    density: float
    dynamic_viscosity: float
    bulk_modulus: float

    def __post_init__(self) -> None:
        check_positive("fluid", "density", self.density)
        check_positive("fluid", "dynamic_viscosity", self.dynamic_viscosity, allow_zero=True)
        check_positive("fluid", "bulk_modulus", self.bulk_modulus)

    @property
    def kinematic_viscosity(self) -> float:
        """ν = μ/ρ in m²/s."""
        return self.dynamic_viscosity / self.density

    @property
    def sound_speed(self) -> float:
        """a₀ = sqrt(β/ρ) in m/s, the speed of sound in the unbounded fluid."""
        return np.sqrt(self.bulk_modulus / self.density)
