"""Linear resistance: damping / check valve (paper Eq. 21) and piston leakage (Eq. 3)."""

from __future__ import annotations

from dataclasses import dataclass
from typing import ClassVar

import numpy as np

from hiirs.elements import ball
from hiirs.elements.base import law_options, linear_equivalent, resistance_transfer
from hiirs.elements.declaration import (ElementType, Field, no_singular_points,
                                        validate_fields)
from hiirs.laws.valves import resistance_law

__all__ = ["Resistance", "Leakage", "of_conductance"]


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

    TYPE: ClassVar[ElementType] = ElementType(
        "resistance", "series",
        (Field("resistance", "Pa*s/m**3", "positive", "linear pressure-loss coefficient R", False),),
        "valves", False, True, symbol="orifice")

    resistance: float

    def __post_init__(self) -> None:
        validate_fields(self)

    #: the matrix is entire in ``s``: no singular points
    singular_points = no_singular_points
    #: a linear law: its own statistical equivalent
    statistical_equivalent = linear_equivalent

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
        return resistance_transfer(s, self.resistance)

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """``q = Δp / R``, a linear conductance (the same law linear or not).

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
        hiirs.laws.LinearLaw
        """
        opts = law_options(options)
        return resistance_law(self, opts.linear, opts.pressure)

    def ball_transfer(self, s):
        """The transfer matrix ``[[1, -R], [0, 1]]`` as complex balls.

        Parameters
        ----------
        s : flint.acb
            A ball of Laplace variables in rad/s (unused: frequency independent).

        Returns
        -------
        tuple of flint.acb
            ``(T11, T12, T21, T22)``, exact.
        """
        fl = ball.flint()
        ball.require_scalar(self.TYPE.name, self.resistance)
        return fl.acb(1), fl.acb(-ball.exact(self.resistance)), fl.acb(0), fl.acb(1)


@dataclass(frozen=True)
class Leakage(Resistance):
    """Piston leakage between the two chambers of a cylinder (paper Eq. 3, ``q = ΔP / R_l``).

    The same law as :class:`Resistance`; a type of its own so that its dissipation is
    reported as leakage and a design study can reach it through its cylinder.

    Parameters
    ----------
    resistance : float
        Leakage resistance R_l in Pa·s/m³.
    """

    TYPE: ClassVar[ElementType] = ElementType(
        "leakage", "series",
        (Field("resistance", "Pa*s/m**3", "positive", "piston leakage resistance R_l", False),),
        "leakage", False, True, symbol="leak")


def of_conductance(conductance: float) -> Resistance:
    """The linear resistance of small-signal conductance ``conductance`` (m³/(s·Pa)).

    The statistical stand-in of a nonlinear two-terminal law (its equivalent conductance).

    Parameters
    ----------
    conductance : float
        ``g > 0``; a vanishing one gives the largest finite resistance.

    Returns
    -------
    Resistance
        ``R = 1/g``.
    """
    return Resistance(1.0 / max(float(conductance), 1e-300))
