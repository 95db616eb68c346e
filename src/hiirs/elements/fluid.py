"""Hydraulic fluid properties."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements.declaration import Field, check_bound, frozen_value


__all__ = ["Fluid", "FLUID_FIELDS"]

#: The fluid's fields, declared once (configuration table ``[fluid]``).
FLUID_FIELDS = (
    Field("density", "kg/m**3", "positive", "mean density ρ", False),
    Field("dynamic_viscosity", "Pa*s", "nonnegative", "mean dynamic viscosity μ (0: lossless)", False),
    Field("bulk_modulus", "Pa", "positive", "mean bulk modulus β", False),
)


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
        for f in FLUID_FIELDS:
            key = f"fluid.{f.name}"
            value = frozen_value(getattr(self, f.name), key)
            check_bound(key, np.asarray(value), f.bound)
            object.__setattr__(self, f.name, value)

    @property
    def kinematic_viscosity(self) -> float:
        """ν = μ/ρ in m²/s."""
        return self.dynamic_viscosity / self.density

    @property
    def sound_speed(self) -> float:
        """a₀ = sqrt(β/ρ) in m/s, the speed of sound in the unbounded fluid."""
        return np.sqrt(self.bulk_modulus / self.density)
