"""The regularised orifice law, gated or not: the flow law of orifices and relief valves.

An orifice of gain ``k = C_d A √(2/ρ)`` with a laminar branch below the transition
pressure ``p_t`` passes

``q = G(Δp) k Δp / (Δp² + p_t²)^{1/4} + g_r Δp``,

``g_r`` a parallel leakage conductance. Ungated, ``G = 1``: a fixed orifice. Gated,
``G = u(Δp) = [ρ(Δp − p_c) − ρ(Δp − p_f)] / (p_f − p_c)``, ``ρ(x) = w ln(1 + e^{x/w})``
the smooth ramp of width ``w``: an area opening linearly from ``p_c`` to ``p_f`` (a relief
valve). :func:`orifice_flow` gives ``q`` and ``dq/dΔp`` from the seven parameters of
:data:`ORIFICE_PARAMETERS`; an element using it declares them in its method
``orifice_parameters()``, and its law is :class:`OrificeLaw` (a
:class:`~hiirs.laws.memoryless.FlowLaw` whose batch carries the parameters, so that the
compiled kernels of :mod:`hiirs.laws.kernels` evaluate it term by term as here).
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiirs.laws.base import LinearLaw
from hiirs.laws.memoryless import FlowBatch, FlowLaw, flow_law

__all__ = ["ORIFICE_PARAMETERS", "OrificeBatch", "OrificeLaw", "orifice_flow", "orifice_law",
           "gaussian_orifice_resistance"]

#: the law's parameters, in the order of :func:`orifice_flow` (``gated`` 1.0 or 0.0)
ORIFICE_PARAMETERS = ("gated", "cracking_pressure", "full_open_pressure", "width", "gain", "transition_pressure",
                      "leakage_conductance")


def gaussian_orifice_resistance(density: float, cd_area: float, sigma: float) -> float:
    """``E[h'(|q|)]`` of a fully open orifice, ``h(q) = ρ q²/(2 (C_d A)²)``, for a Gaussian flow.

    ``ρ/(C_d A)² σ √(2/π)``: the resistance the statistical linearisation sees.

    Parameters
    ----------
    density : float
        ``ρ`` in kg/m³.
    cd_area : float
        ``C_d A`` in m².
    sigma : float
        Standard deviation of the flow, m³/s.

    Returns
    -------
    float
        Pa·s/m³.
    """
    return float(density) / float(cd_area) ** 2 * sigma * math.sqrt(2.0 / math.pi)


def _ramp(x: np.ndarray, width) -> tuple[np.ndarray, np.ndarray]:
    """``w ln(1 + e^{x/w})`` and its slope (the logistic function), without overflow."""
    z = x / width
    e = np.exp(-np.abs(z))
    return width * (np.maximum(z, 0.0) + np.log1p(e)), np.where(z >= 0.0, 1.0 / (1.0 + e), e / (1.0 + e))


def orifice_flow(dp, gated, cracking_pressure, full_open_pressure, width, gain, transition_pressure,
                 leakage) -> tuple[np.ndarray, np.ndarray]:
    """Flow and conductance of the regularised orifice (the module docstring).

    Parameters
    ----------
    dp : array_like
        ``Δp`` in Pa.
    gated : float
        1.0: the opening ``u(Δp)``; 0.0: always open (the next three are then unused).
    cracking_pressure, full_open_pressure, width : float or array_like
        ``p_c``, ``p_f > p_c`` and ``w`` in Pa.
    gain : float or array_like
        ``k`` in m³/(s·Pa^½).
    transition_pressure : float or array_like
        ``p_t`` in Pa.
    leakage : float or array_like
        ``g_r`` in m³/(s·Pa).

    Returns
    -------
    q, g : numpy.ndarray
        m³/s and m³/(s·Pa), the broadcast shape.
    """
    dp = np.asarray(dp, dtype=np.float64)
    d2 = dp * dp
    s2 = d2 + transition_pressure ** 2
    quarter = np.sqrt(np.sqrt(s2))
    orifice = gain * dp / quarter
    d_orifice = gain * (0.5 * d2 + transition_pressure ** 2) / (s2 * quarter)
    if np.all(np.asarray(gated) == 0.0):
        return orifice + leakage * dp, d_orifice + leakage
    span = full_open_pressure - cracking_pressure
    ramp1, slope1 = _ramp(dp - cracking_pressure, width)
    ramp2, slope2 = _ramp(dp - full_open_pressure, width)
    opening, d_opening = (ramp1 - ramp2) / span, (slope1 - slope2) / span
    return opening * orifice + leakage * dp, d_opening * orifice + opening * d_orifice + leakage


@dataclass(frozen=True, eq=False)
class OrificeLaw(FlowLaw):
    """:class:`~hiirs.laws.memoryless.FlowLaw` of an element whose flow is :func:`orifice_flow`.

    Parameters
    ----------
    element : object
        With ``orifice_parameters()`` (:data:`ORIFICE_PARAMETERS`) and the methods of a
        flow law's element.
    """

    @staticmethod
    def batched(laws: tuple) -> OrificeBatch:
        """One evaluation for several orifice laws of one ``batch_key``.

        Parameters
        ----------
        laws : tuple of OrificeLaw

        Returns
        -------
        OrificeBatch
        """
        return OrificeBatch(tuple(law.element for law in laws))


class OrificeBatch(FlowBatch):
    """A :class:`~hiirs.laws.memoryless.FlowBatch` with its laws' orifice parameters.

    Parameters
    ----------
    elements : tuple
        As :class:`~hiirs.laws.memoryless.FlowBatch`.
    """

    def __init__(self, elements: tuple) -> None:
        super().__init__(elements)
        #: ``(7, k)`` the :data:`ORIFICE_PARAMETERS` of each law
        self.parameters = np.array([[float(v) for v in e.orifice_parameters()] for e in elements]).T


def orifice_law(element: object, linear: bool) -> LinearLaw | OrificeLaw:
    """The element's orifice law, or its linearisation at ``Δp̄`` (``linear``).

    Parameters
    ----------
    element : object
        An element whose flow is :func:`orifice_flow` of its ``orifice_parameters()``.
    linear : bool
        True: the conductance at ``operating_pressure_drop``, acting on deviations.

    Returns
    -------
    LinearLaw or OrificeLaw
    """
    return flow_law(element, linear, OrificeLaw)
