"""An element's statistical equivalent: what the statistical linearisation needs of it.

Every element class declares its own in its method ``statistical_equivalent()``
(:func:`hiirs.elements.statistical_equivalent` asks it); :mod:`hiirs.statlin` knows no
element type, only these three kinds of equivalent:

* :class:`LinearEquivalent`: a linear element is its own equivalent; the mean problem takes
  its DC admittance, the fluctuation problem the element itself;
* :class:`OneWayEquivalent`: a series element whose flow is a memoryless function of its
  pressure drop switching at a cracking pressure (a check valve): its mean flow and
  equivalent conductance under a Gaussian pressure drop
  (:func:`~hiirs.laws.gaussian.flow_equivalent`) or, in a rectifier leg, under its
  chamber's Gaussian flow (:func:`~hiirs.laws.gaussian.leg_equivalent`), and the linear
  element of a given conductance that stands for it in the fluctuation problem;
* :class:`GasEquivalent`: a shunt storing oil against a polytropic gas charge (an
  accumulator): its mean gas volume and equivalent compliance under a Gaussian gas
  pressure (:func:`~hiirs.laws.gaussian.gas_equivalent`), and the linear element of a
  given compliance.

``nonlinear`` tells the two apart from the linear one; a nonlinear series equivalent has
the interface of :class:`OneWayEquivalent`, a nonlinear shunt that of
:class:`GasEquivalent`. The element constructs its equivalent from its fields (the maths
are the plain functions of :mod:`hiirs.laws.gaussian`), so that the per-type knowledge
stays in the class.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass, field
from typing import ClassVar

from hiirs.laws.gaussian import Equivalent, flow_equivalent, gas_equivalent, leg_equivalent

__all__ = ["LinearEquivalent", "OneWayEquivalent", "GasEquivalent"]


@dataclass(frozen=True)
class LinearEquivalent:
    """A linear element: its own statistical equivalent.

    Parameters
    ----------
    element : object
        The element (its ``transfer`` / ``admittance`` is used as it is).
    """

    element: object
    nonlinear: ClassVar[bool] = False


@dataclass(frozen=True)
class OneWayEquivalent:
    """A one-way valve's flow law as the statistical linearisation sees it.

    Two equivalents are equal when their elements are (alike valves).

    Parameters
    ----------
    element : object
        The element.
    flow, conductance : callable
        ``q(Δp)`` in m³/s and ``dq/dΔp`` in m³/(s·Pa), on arrays of ``Δp``.
    cracking_pressure : float
        ``p_c``, Pa: where the law switches.
    regularisation : float
        The width of the switch, Pa (> 0).
    reverse_conductance : float
        ``g_r``, m³/(s·Pa): the closed valve's conductance.
    operating_conductance : float
        The small-signal conductance of the linear model (at its operating point), m³/(s·Pa).
    open_resistance : callable
        ``σ`` -> the open valve's resistance above cracking seen by a Gaussian flow of
        standard deviation ``σ`` (m³/s), Pa·s/m³.
    linearised : callable
        Conductance (m³/(s·Pa)) -> the linear element of that small-signal conductance.
    """

    element: object
    flow: Callable = field(compare=False)
    conductance: Callable = field(compare=False)
    cracking_pressure: float = field(compare=False)
    regularisation: float = field(compare=False)
    reverse_conductance: float = field(compare=False)
    operating_conductance: float = field(compare=False)
    open_resistance: Callable[[float], float] = field(compare=False)
    linearised: Callable[[float], object] = field(compare=False)
    nonlinear: ClassVar[bool] = True

    def mean(self, mu: float, sigma: float) -> Equivalent:
        """Mean flow and equivalent conductance under a Gaussian pressure drop ``N(μ, σ²)``.

        Parameters
        ----------
        mu, sigma : float
            Pa.

        Returns
        -------
        Equivalent
            m³/s and m³/(s·Pa).
        """
        return flow_equivalent(self.flow, self.conductance, mu, sigma, kink=self.cracking_pressure,
                               width=self.regularisation)

    def leg(self, sigma: float, jump: float, *, crossing_rate: float = 0.0, trapped_compliance: float = 0.0,
            stick: float = 0.0) -> Equivalent:
        """Mean flow and conductance of each valve of a rectifier leg (:func:`~hiirs.laws.gaussian.leg_equivalent`).

        Parameters
        ----------
        sigma : float
            Standard deviation of the chamber's flow into the leg's node, m³/s.
        jump : float
            ``J = p_hi − p_lo + 2 p_c``, Pa.
        crossing_rate, trapped_compliance, stick : float
            As :func:`~hiirs.laws.gaussian.leg_equivalent`.

        Returns
        -------
        Equivalent
        """
        return leg_equivalent(self.open_resistance, sigma, jump, crossing_rate=crossing_rate,
                              trapped_compliance=trapped_compliance, stick=stick)

    def linear(self, conductance: float) -> object:
        """The linear element that stands for the valve in the fluctuation problem.

        Parameters
        ----------
        conductance : float
            Its small-signal conductance, m³/(s·Pa).

        Returns
        -------
        object
            An element of the valve's type.
        """
        return self.linearised(conductance)


@dataclass(frozen=True)
class GasEquivalent:
    """A gas-charged store as the statistical linearisation sees it.

    Parameters
    ----------
    element : object
        The element.
    precharge_pressure, precharge_volume : float
        The gas charge: ``p_p`` (Pa) filling ``V_p`` (m³).
    polytropic_index : float
        γ.
    valve_resistance : float
        Its valve, Pa·s/m³ (the gas pressure is the node's behind ``1/(1 + s R C)``).
    capacitance : float
        ``C`` of the linear element, m³/Pa.
    linearised : callable
        ``(compliance, name)`` -> the linear element of that compliance (raises
        :class:`~hiirs.errors.ModelError` where the gas model does not reach it).
    """

    element: object
    precharge_pressure: float = field(compare=False)
    precharge_volume: float = field(compare=False)
    polytropic_index: float = field(compare=False)
    valve_resistance: float = field(compare=False)
    capacitance: float = field(compare=False)
    linearised: Callable[[float, str], object] = field(compare=False)
    nonlinear: ClassVar[bool] = True

    def charged_volume(self, charge_pressure: float) -> float:
        """Gas volume when filled isothermally to the charge.

        Parameters
        ----------
        charge_pressure : float
            Pa.

        Returns
        -------
        float
            ``p_p V_p / p̄``, m³.
        """
        return float(self.precharge_pressure * self.precharge_volume / charge_pressure)

    def mean(self, mu: float, sigma: float, charge_pressure: float, name: str = "") -> Equivalent:
        """Mean gas volume and equivalent compliance under a Gaussian gas pressure ``N(μ, σ²)``.

        Parameters
        ----------
        mu, sigma : float
            Pa.
        charge_pressure : float
            The circuit's charge, Pa.
        name : str
            For messages.

        Returns
        -------
        Equivalent
            m³ and m³/Pa.
        """
        return gas_equivalent(mu, sigma, charge_pressure=charge_pressure,
                              gas_volume=self.charged_volume(charge_pressure),
                              polytropic_index=float(self.polytropic_index), name=name)

    def linear(self, compliance: float, name: str = "") -> object:
        """The linear element that stands for the store in the fluctuation problem.

        Parameters
        ----------
        compliance : float
            Its compliance, m³/Pa.
        name : str
            For messages.

        Returns
        -------
        object
            An element of the store's type.

        Raises
        ------
        hiirs.errors.ModelError
            Where the gas model does not reach that compliance.
        """
        return self.linearised(compliance, name)
