"""Time-domain laws of the resistive elements: resistance, leakage and the check valve.

``Resistance`` and ``Leakage``: ``q = Δp / R`` (linear, no state). ``CheckValve``: the
regularised one-way law of :class:`hiirs.elements.CheckValve` (``q(Δp)``, no state);
linearised about ``Δp̄`` it is the resistance ``1/g(Δp̄)`` of the element's
``transfer(s)``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.errors import ModelError
from hiirs.laws.base import LinearLaw
from hiirs.laws.memoryless import FlowBatch, FlowLaw, conductance_law, flow_law

__all__ = ["CheckValveLaw", "conductance_law", "resistance_law", "check_valve_law"]


def resistance_law(element: object, linear: bool, pressure: float | None) -> LinearLaw:
    """``q = Δp / R`` for a ``resistance`` or ``leakage`` element.

    Parameters
    ----------
    element : Resistance or Leakage
        The element (scalar ``resistance``).
    linear : bool
        Unused: the law is linear.
    pressure : float or None
        Unused.

    Returns
    -------
    LinearLaw
    """
    if np.ndim(element.resistance):
        raise ModelError("a time-domain law needs scalar element fields (no design axis)")
    return conductance_law(1.0 / element.resistance, type(element).TYPE.energy_category)


@dataclass(frozen=True, eq=False)
class CheckValveLaw(FlowLaw):
    """The regularised one-way law ``q(Δp)`` of a :class:`~hiirs.elements.CheckValve`: a
    :class:`~hiirs.laws.memoryless.FlowLaw` whose batch is a :class:`CheckValveBatch`.

    Parameters
    ----------
    element : CheckValve
        The element (scalar fields).
    """

    @staticmethod
    def batched(laws: tuple) -> CheckValveBatch:
        """One evaluation for several check valves of the same law.

        Parameters
        ----------
        laws : tuple of CheckValveLaw
            Same :attr:`batch_key`.

        Returns
        -------
        CheckValveBatch
        """
        return CheckValveBatch(tuple(law.element for law in laws))


def check_valve_law(element: object, linear: bool, pressure: float | None) -> LinearLaw | CheckValveLaw:
    """The check valve's law: its linearisation at ``Δp̄`` (``linear``) or the one-way law.

    Parameters
    ----------
    element : CheckValve
        Scalar fields.
    linear : bool
        True: the conductance at the operating point (acting on deviations).
    pressure : float or None
        Unused.

    Returns
    -------
    LinearLaw or CheckValveLaw
    """
    return flow_law(element, linear, CheckValveLaw)


class CheckValveBatch(FlowBatch):
    """Several check valves of one law as one element with array fields (a
    :class:`~hiirs.laws.memoryless.FlowBatch`; the compiled engine packs it for its valve kernel).

    The simulator's right-hand side and Jacobian call :meth:`evaluate` and :meth:`jacobian`
    once for all of them instead of once per valve (each call costs microseconds of Python,
    the arithmetic nanoseconds).

    Parameters
    ----------
    elements : tuple of CheckValve
        Scalar fields, the same ``law``.
    """
