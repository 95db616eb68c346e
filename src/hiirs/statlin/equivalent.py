"""Equivalent linear elements under a Gaussian input: the mean output and the equivalent gain.

The maths are the plain functions of :mod:`hiirs.laws.gaussian` (re-exported here); what a
nonlinear element is under a Gaussian input its class declares
(:func:`hiirs.elements.statistical_equivalent`, :mod:`hiirs.laws.equivalent`).
:func:`valve_equivalent` and :func:`leg_equivalent` ask a one-way element's declaration.
"""

from __future__ import annotations

from hiirs.elements import statistical_equivalent
from hiirs.laws.gaussian import GAS_ORDER, Equivalent, gas_equivalent, gaussian_expectation, ramp_equivalent, \
    stick_fraction

__all__ = ["Equivalent", "ramp_equivalent", "valve_equivalent", "leg_equivalent", "stick_fraction",
           "gas_equivalent", "gaussian_expectation", "GAS_ORDER"]


def valve_equivalent(valve, mu: float, sigma: float) -> Equivalent:
    """Mean flow and equivalent conductance of a one-way valve (its regularised law).

    Parameters
    ----------
    valve : object
        A one-way element (its ``statistical_equivalent`` a
        :class:`~hiirs.laws.equivalent.OneWayEquivalent`), scalar fields.
    mu, sigma : float
        Mean and standard deviation of the pressure drop ``Δp = P_in − P_out``, Pa.

    Returns
    -------
    Equivalent
        ``E[q(Δp)]`` in m³/s and ``E[dq/dΔp]`` in m³/(s·Pa).
    """
    return statistical_equivalent(valve).mean(mu, sigma)


def leg_equivalent(valve, sigma: float, jump: float, *, crossing_rate: float = 0.0,
                   trapped_compliance: float = 0.0, stick: float = 0.0) -> Equivalent:
    """Mean flow and equivalent valve conductance of a rectifier leg of two alike valves.

    Parameters
    ----------
    valve : object
        The leg's valves (a one-way element).
    sigma : float
        Standard deviation of the flow from the chamber into the leg's node, m³/s (> 0).
    jump : float
        ``J = p_hi − p_lo + 2 p_c``, Pa.
    crossing_rate, trapped_compliance, stick : float
        As :func:`hiirs.laws.gaussian.leg_equivalent`.

    Returns
    -------
    Equivalent
        Mean flow through each valve (m³/s) and the conductance of each valve (m³/(s·Pa)).
    """
    return statistical_equivalent(valve).leg(sigma, jump, crossing_rate=crossing_rate,
                                             trapped_compliance=trapped_compliance, stick=stick)
