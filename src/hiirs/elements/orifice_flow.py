"""What the two orifice-law elements share: the bypass orifice and the relief valve.

Both are a flow ``q(Δp)`` of :func:`hiirs.laws.orifice.orifice_flow` with the element's own
parameters (:meth:`OrificeFlow.orifice_parameters`); from it follow the flow, the small-signal
conductance, the transfer matrix at the operating point, the time-domain law and the
statistical equivalent. Each element declares its fields and parameters in its own class.
"""

from __future__ import annotations

from abc import ABC, abstractmethod

import numpy as np

from hiirs.elements.base import law_options, operating_point_transfer
from hiirs.elements.declaration import no_singular_points
from hiirs.elements.resistance import of_conductance
from hiirs.laws.equivalent import OneWayEquivalent
from hiirs.laws.orifice import gaussian_orifice_resistance, orifice_flow, orifice_law

__all__ = ["OrificeFlow"]


class OrificeFlow(ABC):
    """The behaviour of an element whose flow is an orifice law (a mixin of element dataclasses).

    A subclass gives :meth:`orifice_parameters`, :meth:`switch` (where its law switches
    direction, over what width, and its reverse leakage) and :meth:`open_area`; it has the
    fields ``operating_pressure_drop``, ``discharge_coefficient`` and ``fluid``.
    """

    #: the matrix is the same at every ``s``: no singular points
    singular_points = no_singular_points

    @abstractmethod
    def orifice_parameters(self) -> tuple:
        """Its law as :func:`hiirs.laws.orifice.orifice_flow`'s parameters.

        Returns
        -------
        tuple
            :data:`hiirs.laws.orifice.ORIFICE_PARAMETERS`.
        """

    @abstractmethod
    def switch(self) -> tuple[float, float, float]:
        """Where its law switches direction, over what width, and its reverse conductance.

        Returns
        -------
        tuple of float
            ``(p_switch, width, g_reverse)``: Pa, Pa, m³/(s·Pa).
        """

    @abstractmethod
    def open_area(self) -> float:
        """The orifice's area when fully open, m².

        Returns
        -------
        float
        """

    def flow(self, pressure_drop: np.ndarray) -> np.ndarray:
        """Flow ``q(Δp)`` from inlet to outlet in m³/s.

        Parameters
        ----------
        pressure_drop : array_like
            ``Δp = P_in − P_out`` in Pa.

        Returns
        -------
        numpy.ndarray
        """
        return self.flow_and_conductance(pressure_drop)[0]

    def conductance(self, pressure_drop: np.ndarray) -> np.ndarray:
        """Small-signal conductance ``dq/dΔp`` in m³/(s·Pa).

        Parameters
        ----------
        pressure_drop : array_like
            ``Δp`` in Pa.

        Returns
        -------
        numpy.ndarray
        """
        return self.flow_and_conductance(pressure_drop)[1]

    def flow_and_conductance(self, pressure_drop: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """:meth:`flow` and :meth:`conductance` at once.

        Parameters
        ----------
        pressure_drop : array_like
            ``Δp`` in Pa.

        Returns
        -------
        q, g : numpy.ndarray
        """
        return orifice_flow(pressure_drop, *self.orifice_parameters())

    #: the law linearised at ``Δp̄``: ``[[1, −1/g], [0, 1]]``
    transfer = operating_point_transfer

    def time_domain_law(self, options: object = None, name: str = "") -> object:
        """The orifice law ``q(Δp)``, or its linearisation at ``Δp̄`` (``options.linear``).

        Parameters
        ----------
        options : hiirs.laws.LawOptions, optional
            Linear (default) or nonlinear laws.
        name : str
            The element's name in its network (unused).

        Returns
        -------
        hiirs.laws.LinearLaw or hiirs.laws.orifice.OrificeLaw
        """
        return orifice_law(self, law_options(options).linear)

    def statistical_equivalent(self) -> OneWayEquivalent:
        """Its flow law under a Gaussian pressure drop, for the statistical linearisation.

        Returns
        -------
        hiirs.laws.equivalent.OneWayEquivalent
            The law switching at :meth:`switch`; the fully open orifice's resistance
            ``ρ/(C_d A)² σ √(2/π)`` seen by a Gaussian flow; a linear resistance of a given
            conductance as its stand-in.
        """
        p_switch, width, reverse = self.switch()
        return OneWayEquivalent(self, self.flow, self.conductance, float(p_switch), float(width), float(reverse),
                                float(self.conductance(self.operating_pressure_drop)), self._open_resistance,
                                of_conductance)

    def _open_resistance(self, sigma: float) -> float:
        """``E[h'(|q|)]`` of the fully open orifice, ``h(q) = ρ q²/(2 (C_d A)²)``, for a Gaussian flow."""
        return gaussian_orifice_resistance(self.fluid.density, self.discharge_coefficient * self.open_area(), sigma)
