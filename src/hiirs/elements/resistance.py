"""Linear resistance: damping / check valve (paper Eq. 21) and piston leakage (Eq. 3)."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements.base import _stack2, as_s, check_positive

__all__ = ["Resistance"]


@dataclass(frozen=True)
class Resistance:
    """A linear hydraulic resistance of negligible volume, ``ΔP = R Q``.

    Used for check valves and damping valves (paper Eq. 21) and for the piston leakage
    between the two chambers of a cylinder (Eq. 3, ``q = ΔP / R_l``).

    Parameters
    ----------
    resistance : float
        Linear pressure-loss coefficient R in Pa·s/m³.
    """

    resistance: float

    def __post_init__(self) -> None:
        check_positive("resistance", "resistance", self.resistance)

    def transfer(self, s: np.ndarray) -> np.ndarray:
        """Transfer matrix ``[[1, -R], [0, 1]]``.

        Parameters
        ----------
        s : array_like
            Complex frequencies in rad/s, any shape.

        Returns
        -------
        numpy.ndarray
            Shape ``s.shape + (2, 2)``, complex128.
        """
        s = as_s(s)
        one = np.ones(s.shape)
        return _stack2(one, -self.resistance * one, 0.0 * one, one)
