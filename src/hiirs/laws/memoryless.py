"""The time-domain law of a memoryless two-terminal element: ``q = f(Δp)``, no state.

Any series element that gives its own flow law as methods ``flow(Δp)``,
``conductance(Δp)`` (``dq/dΔp``) and ``flow_and_conductance(Δp)``, and states the pressure
drop its linear model is taken about (field ``operating_pressure_drop``), has the law
:class:`FlowLaw`: terminal flows ``[q, −q]`` with ``Δp = p_in − p_out``, dissipation
``Δp q(Δp)`` under the element type's energy category, nothing stored. Linearised
(``linear``) it is the conductance ``g = f'(Δp̄)`` of the element's ``transfer(s)``.

The check valve's law (:class:`hiirs.laws.valves.CheckValveLaw`) is such a law, and
:func:`conductance_law` (a linear conductance) and :func:`valve_blocks` (the Jacobian blocks
``g [[1, −1], [−1, 1]]``) serve every stateless two-terminal law.

Laws of one element type (and equal choice fields) are evaluated together by
:class:`FlowBatch`: the element with every numeric field a column. A plain ``FlowLaw``
has no compiled kernel (its flow is the element's Python): asked for the compiled engine,
a simulation takes the numpy path and records why (``Simulation.fallback``). Its orifice
form, :class:`hiirs.laws.orifice.OrificeLaw`, has one.
"""

from __future__ import annotations

from dataclasses import dataclass, replace

import numpy as np

from hiirs.errors import ModelError
from hiirs.laws.base import LinearLaw, StateLimit, batch_column, readonly

__all__ = ["FlowLaw", "FlowBatch", "flow_law", "conductance_law", "valve_blocks"]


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
    q = np.asarray(q, dtype=np.float64)
    flows = np.empty((2,) + q.shape)
    flows[0] = q
    np.negative(q, out=flows[1, ...])      # the Ellipsis keeps a view when q is a scalar
    return flows


def _numeric(element: object) -> list[str]:
    return [f.name for f in type(element).TYPE.fields if f.unit is not None]


def _choices(element: object) -> tuple:
    return tuple(getattr(element, f.name) for f in type(element).TYPE.fields if f.unit is None)


@dataclass(frozen=True, eq=False)
class FlowLaw:
    """The stateless law ``q(Δp)`` of an element that gives its own ``flow`` and ``conductance``.

    Parameters
    ----------
    element : object
        The element (scalar fields).
    """

    element: object

    is_linear = False
    n_terminals = 2
    n_states = 0
    limits: tuple[StateLimit, ...] = ()
    storage_category = ""

    @property
    def dissipation_categories(self) -> tuple[str, ...]:
        """The element type's energy category."""
        return (type(self.element).TYPE.energy_category,)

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
        return readonly([float(self.element.operating_pressure_drop), 0.0])

    @property
    def x0(self) -> np.ndarray:
        """No states."""
        return readonly(np.zeros(0))

    @property
    def batch_key(self) -> tuple:
        """Laws with equal keys are evaluated together (:meth:`batched`)."""
        return (type(self).__name__, type(self.element).TYPE.name, _choices(self.element))

    @staticmethod
    def batched(laws: tuple) -> FlowBatch:
        """One evaluation for several laws of one :attr:`batch_key`.

        Parameters
        ----------
        laws : tuple of FlowLaw

        Returns
        -------
        FlowBatch
        """
        return FlowBatch(tuple(law.element for law in laws))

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
        q = self.element.flow(np.asarray(p[0], dtype=np.float64) - p[1])
        return _terminal_flows(q), np.zeros((0,) + np.shape(q))

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """``∂q/∂p = g [[1, −1], [−1, 1]]`` with ``g = dq/dΔp``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, ...)`` Pa.
        x : numpy.ndarray
            ``(0, ...)``.

        Returns
        -------
        tuple of numpy.ndarray
        """
        return valve_blocks(self.element.conductance(np.asarray(p[0], dtype=np.float64) - p[1]))

    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``[Δp q(Δp)]`` in W: the element stores nothing.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, ...)`` Pa.
        x : numpy.ndarray
            Empty.

        Returns
        -------
        numpy.ndarray
            ``(1, ...)``.
        """
        dp = np.asarray(p[0], dtype=np.float64) - p[1]
        return (dp * self.element.flow(dp))[None]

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
        """
        return np.zeros(np.shape(p)[1:])


class FlowBatch:
    """Several :class:`FlowLaw` of one element type as one element with column fields.

    Parameters
    ----------
    elements : tuple
        Scalar fields, the same type and choice fields.
    """

    def __init__(self, elements: tuple) -> None:
        if len({(type(e), _choices(e)) for e in elements}) != 1:
            raise ModelError("a flow-law batch needs elements of one type and equal choice fields")
        self._column = replace(elements[0], **{n: batch_column([float(getattr(e, n)) for e in elements])
                                               for n in _numeric(elements[0])})

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Terminal flows at ``(2, k, m)`` pressures; ``x`` ``(0, k, m)`` passes through.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, ...)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, ...)``, no states.
        """
        return _terminal_flows(self._column.flow(p[0] - p[1])), x

    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``Δp q(Δp)`` of every law, ``(1, k, ...)`` W.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, ...)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, ...)``, no states.
        """
        dp = np.asarray(p[0], dtype=np.float64) - p[1]
        return (dp * self._column.flow(dp))[None]

    def terms(self, p: np.ndarray, x: np.ndarray) -> tuple:
        """:meth:`evaluate` and :meth:`jacobian` at once.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, ...)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, ...)``, no states.
        """
        q, g = self._column.flow_and_conductance(p[0] - p[1])
        return _terminal_flows(q), x, valve_blocks(g)

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """The blocks ``g [[1, −1], [−1, 1]]`` of every law, ``(2, 2, k, ...)``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(2, k, ...)`` inlet and outlet pressures, Pa.
        x : numpy.ndarray
            ``(0, k, ...)``, no states.
        """
        return valve_blocks(self._column.conductance(p[0] - p[1]))


def flow_law(element: object, linear: bool, kind: type | None = None) -> LinearLaw | FlowLaw:
    """The element's flow law, or its linearisation at ``Δp̄`` (``linear``, acting on deviations).

    Parameters
    ----------
    element : object
        An element with ``flow``, ``conductance``, ``flow_and_conductance`` and
        ``operating_pressure_drop`` (scalar fields).
    linear : bool
        True: the conductance ``f'(Δp̄)``.
    kind : type, optional
        The :class:`FlowLaw` subclass of the nonlinear law (its batch, its compiled kernel);
        default :class:`FlowLaw`.

    Returns
    -------
    LinearLaw or FlowLaw

    Raises
    ------
    ModelError
        For array fields (a design axis).
    """
    if any(np.ndim(getattr(element, n)) for n in _numeric(element)):
        raise ModelError("a time-domain law needs scalar element fields (no design axis)")
    if linear:
        return conductance_law(float(element.conductance(element.operating_pressure_drop)),
                               type(element).TYPE.energy_category)
    return (FlowLaw if kind is None else kind)(element)
