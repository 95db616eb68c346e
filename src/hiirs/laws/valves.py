"""Time-domain laws of the resistive elements: resistance, leakage and the check valve.

``Resistance`` and ``Leakage``: ``q = Δp / R`` (linear, no state). ``CheckValve``: the
regularised one-way law of :class:`hiirs.elements.CheckValve` (``q(Δp)``, no state);
linearised about ``Δp̄`` it is the resistance ``1/g(Δp̄)`` of the element's
``transfer(s)``.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hiirs.errors import ModelError
from hiirs.laws.base import LinearLaw, StateLimit, batch_column, readonly

__all__ = ["CheckValveLaw", "conductance_law", "resistance_law", "check_valve_law"]


def conductance_law(conductance: float, category: str = "valves") -> LinearLaw:
    """A linear conductance between two terminals, ``q = g (p_in − p_out)``.

    Parameters
    ----------
    conductance : float
        ``g`` in m³/(s·Pa).
    category : str
        Energy category of its dissipation ``g Δp²``.

    Returns
    -------
    LinearLaw
        Without states.
    """
    g = float(conductance)
    return LinearLaw(np.zeros((0, 0)), np.zeros((0, 2)), np.zeros((2, 0)),
                     g * np.array([[1.0, -1.0], [-1.0, 1.0]]), np.zeros(2), np.zeros(0), category=category)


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
class CheckValveLaw:
    """The regularised one-way law ``q(Δp)`` of a :class:`~hiirs.elements.CheckValve`.

    Parameters
    ----------
    valve : CheckValve
        The element (scalar fields).
    """

    valve: object

    is_linear = False
    n_terminals = 2
    n_states = 0
    limits: tuple[StateLimit, ...] = ()
    dissipation_categories = ("valves",)
    storage_category = ""

    @property
    def scale(self) -> np.ndarray:
        """No states."""
        return readonly(np.zeros(0))

    @property
    def capacitance(self) -> np.ndarray:
        """No volume: zeros."""
        return readonly(np.zeros(2))

    @property
    def p0(self) -> np.ndarray:
        """Operating point ``[Δp̄, 0]``."""
        return readonly([float(self.valve.operating_pressure_drop), 0.0])

    @property
    def x0(self) -> np.ndarray:
        """No states."""
        return readonly(np.zeros(0))

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Flows ``[q, −q]`` for terminal pressures ``p``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, ...)`` inlet and outlet pressure, Pa.
        x : numpy.ndarray
            Empty, ``(0, ...)``.

        Returns
        -------
        q, xdot : numpy.ndarray
            ``(2, ...)`` and ``(0, ...)``.
        """
        q = self.valve.flow(np.asarray(p[0], dtype=np.float64) - p[1])
        return np.stack([q, -q]), np.zeros((0,) + q.shape)

    @property
    def batch_key(self) -> tuple:
        """Laws with equal keys are evaluated together (:meth:`batched`)."""
        return (type(self).__name__, self.valve.law)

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
        return CheckValveBatch(tuple(law.valve for law in laws))

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``∂q/∂p = g [[1, −1], [−1, 1]]`` with ``g = dq/dΔp``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, ...)`` Pa.
        x : numpy.ndarray
            ``(0, ...)``, no states.

        Returns
        -------
        tuple of numpy.ndarray
            ``(2, 2, ...)``, ``(2, 0, ...)``, ``(0, 2, ...)``, ``(0, 0, ...)``.
        """
        return valve_blocks(self.valve.conductance(p[0] - p[1]))


    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``[Δp q(Δp)]`` in W: the valve stores nothing.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, ...)`` inlet and outlet pressure, Pa.
        x : numpy.ndarray
            Empty.

        Returns
        -------
        numpy.ndarray
            ``(1, ...)``.
        """
        dp = np.asarray(p[0], dtype=np.float64) - p[1]
        return (dp * self.valve.flow(dp))[None]

    def stored_energy(self, p: np.ndarray, x: np.ndarray, reference: float = 0.0) -> np.ndarray:
        """Zero: no volume, no state.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, ...)`` Pa.
        x : numpy.ndarray
            Empty.
        reference : float
            Unused.

        Returns
        -------
        numpy.ndarray
            ``p.shape[1:]``.
        """
        return np.zeros(np.shape(p)[1:])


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
    if any(np.ndim(getattr(element, f.name)) for f in type(element).TYPE.fields if f.unit is not None):
        raise ModelError("a time-domain law needs scalar element fields (no design axis)")
    if linear:
        return conductance_law(float(element.conductance(element.operating_pressure_drop)),
                           type(element).TYPE.energy_category)
    return CheckValveLaw(element)


def valve_blocks(g: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The Jacobian blocks of a stateless two-terminal law of conductance ``g``.

    Parameters
    ----------
    g : array_like
        ``dq/dΔp`` in m³/(s·Pa), any shape ``...``.

    Returns
    -------
    tuple of numpy.ndarray
        ``g [[1, −1], [−1, 1]]`` of shape ``(2, 2, ...)`` and the empty state blocks.
    """
    g = np.asarray(g, dtype=np.float64)
    return (np.multiply.outer(_INCIDENCE, g), np.zeros((2, 0) + g.shape), np.zeros((0, 2) + g.shape),
            np.zeros((0, 0) + g.shape))


_INCIDENCE = np.array([[1.0, -1.0], [-1.0, 1.0]])


def _terminal_flows(q: np.ndarray) -> np.ndarray:
    """``[q, −q]``: the flow in at the inlet and out at the outlet, ``(2, ...)``."""
    flows = np.empty((2,) + q.shape)
    flows[0] = q
    np.negative(q, out=flows[1])
    return flows


class CheckValveBatch:
    """Several check valves of one law as one element with array fields.

    The simulator's right-hand side and Jacobian call :meth:`evaluate` and :meth:`jacobian`
    once for all of them instead of once per valve (each call costs microseconds of Python,
    the arithmetic nanoseconds).

    Parameters
    ----------
    valves : tuple of CheckValve
        Scalar fields, the same ``law``.
    """

    def __init__(self, valves: tuple) -> None:
        if len({v.law for v in valves}) != 1:
            raise ModelError("a check-valve batch needs valves of one law")
        numeric = [f.name for f in type(valves[0]).TYPE.fields if f.unit is not None]
        # the fields as a column, to broadcast against (k, m) samples; a field equal in
        # every valve stays a scalar (the arithmetic on it is then Python's, not numpy's)
        self._column = replace(valves[0], **{n: batch_column([float(getattr(v, n)) for v in valves])
                                             for n in numeric})

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Terminal flows of every valve at ``m`` samples (:meth:`CheckValveLaw.evaluate` stacked).

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, m)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, m)``, no states.

        Returns
        -------
        q, xdot : numpy.ndarray
            ``(2, k, m)`` and ``(0, k, m)``.
        """
        return _terminal_flows(self._column.flow(p[0] - p[1])), x

    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """:meth:`CheckValveLaw.dissipation` of every valve, ``Δp q(Δp)`` in W.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, ...)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, ...)``, no states.

        Returns
        -------
        numpy.ndarray
            ``(1, k, ...)``.
        """
        dp = np.asarray(p[0], dtype=np.float64) - p[1]
        return (dp * self._column.flow(dp))[None]

    def terms(self, p: np.ndarray, x: np.ndarray) -> tuple:
        """:meth:`evaluate` and :meth:`jacobian` at once (the law's common terms computed once).

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, m)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, m)``, no states.

        Returns
        -------
        q, xdot, blocks
            As :meth:`evaluate`, then the four blocks of :meth:`jacobian`.
        """
        q, g = self._column.flow_and_conductance(p[0] - p[1])
        return _terminal_flows(q), x, valve_blocks(g)

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """:meth:`CheckValveLaw.jacobian` of every valve.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, ...)`` Pa.
        x : numpy.ndarray
            ``(0, k, ...)``, no states.

        Returns
        -------
        tuple of numpy.ndarray
            ``(2, 2, k, ...)`` and the empty state blocks.
        """
        return valve_blocks(self._column.conductance(p[0] - p[1]))
