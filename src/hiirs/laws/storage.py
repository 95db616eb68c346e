"""Time-domain laws of the shunts: the gas accumulator behind its valve, the compliance.

**Accumulator.** The oil volume ``V`` in the accumulator is the state. The gas, charged
to ``p_p`` in ``V_p``, reaches the operating pressure ``p̄`` slowly (isothermally): it
then occupies ``V̄_g = p_p V_p / p̄`` and the oil ``V̄ = V_p − V̄_g``. About that state it
compresses polytropically,

``p_g(V) = p̄ (V̄_g / (V_p − V))^γ``,    ``V̇ = q = (p − p_g(V)) / R_v``,

so that ``dp_g/dV = γ p̄ / V̄_g = 1/C`` with ``C = p_p V_p / (γ p̄²)``: linearised, the shunt
admittance is ``s C / (1 + s R_v C)``, the element's ``admittance(s)``. (Charging
polytropically from the pre-charge, ``p V^γ = p_p V_p^γ``, would give
``C = V_p (p_p/p̄)^{1/γ} / (γ p̄)``, which is the frequency model's only for γ = 1.)
The accumulator *empties* when ``V`` reaches 0 (the node pressure has fallen to the
gas pressure with no oil left) and *bottoms* when the gas volume ``V_p − V`` falls to
``BOTTOM_FRACTION · V_p``; the simulator stops with a :class:`~hiirs.errors.ModelError`
naming the element.

The linear law uses the same state with ``p_g = (V − V̄)/C`` (pressures are deviations).

**Compliance.** ``Y = s V/β``: a capacitance ``V/β`` added to its node, no state.
"""

from __future__ import annotations

from dataclasses import dataclass, fields, replace
from functools import cached_property

import numpy as np

from hiirs.errors import ModelError
from hiirs.laws.base import LinearLaw, StateLimit, batch_column, readonly

__all__ = ["GasAccumulatorLaw", "accumulator_law", "compliance_law", "BOTTOM_FRACTION"]

#: gas volume (fraction of V_p) at which an accumulator counts as bottomed
BOTTOM_FRACTION = 1e-3


def _scalar(element: object) -> None:
    if any(np.ndim(getattr(element, f.name)) for f in type(element).TYPE.fields if f.unit is not None):
        raise ModelError("a time-domain law needs scalar element fields (no design axis)")


@dataclass(frozen=True, eq=False)
class GasAccumulatorLaw:
    """Polytropic gas accumulator behind a linear valve (state: the oil volume).

    Parameters
    ----------
    pressure : float
        Operating pressure ``p̄`` (absolute), Pa, at least the pre-charge.
    precharge_pressure, precharge_volume, polytropic_index, valve_resistance : float
        The element's ``p_p`` (Pa), ``V_p`` (m³), γ and ``R_v`` (Pa·s/m³, > 0).
    name : str
        For error messages.
    """

    pressure: float
    precharge_pressure: float
    precharge_volume: float
    polytropic_index: float
    valve_resistance: float
    name: str

    is_linear = False
    n_terminals = 1
    n_states = 1
    dissipation_categories = ("accumulator_valves",)
    storage_category = "gas"

    @property
    def scale(self) -> np.ndarray:
        """Typical oil volume change, m³."""
        return readonly([1e-5])

    @cached_property
    def gas_volume(self) -> float:
        """``V̄_g = p_p V_p / p̄`` in m³."""
        return self.precharge_pressure * self.precharge_volume / self.pressure

    @property
    def capacitance(self) -> np.ndarray:
        """No volume at the node itself (the gas is behind the valve)."""
        return readonly(np.zeros(1))

    @property
    def p0(self) -> np.ndarray:
        """``[p̄]``."""
        return readonly([self.pressure])

    @property
    def x0(self) -> np.ndarray:
        """``[V̄]``, the oil volume at the operating point."""
        return readonly([self.precharge_volume - self.gas_volume])

    @property
    def limits(self) -> tuple[StateLimit, ...]:
        """Empty at ``V = 0``, bottomed at ``V = (1 − BOTTOM_FRACTION) V_p``."""
        return (StateLimit(0, 0.0, (1.0 - BOTTOM_FRACTION) * self.precharge_volume,
                           f"accumulator {self.name!r} emptied (no oil left)",
                           f"accumulator {self.name!r} bottomed (gas volume below "
                           f"{BOTTOM_FRACTION:g} of its pre-charge volume)"),)

    def gas_pressure(self, volume: np.ndarray) -> np.ndarray:
        """``p_g(V)`` in Pa.

        Parameters
        ----------
        volume : array_like
            Oil volume in m³.

        Returns
        -------
        numpy.ndarray
        """
        return self._gas(np.asarray(volume, dtype=np.float64))[1]

    def _gas(self, volume: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The gas volume ``V_p − V`` and its pressure."""
        gas = self.precharge_volume - volume
        return gas, self.pressure * (self.gas_volume / gas) ** self.polytropic_index

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Drawn flow and ``V̇``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(1, ...)`` node pressure, Pa (absolute).
        x : numpy.ndarray
            ``(1, ...)`` oil volume, m³ (the trailing shape of ``p``).

        Returns
        -------
        q, xdot : numpy.ndarray
            ``(1, ...)`` each.
        """
        q = ((np.asarray(p[0], dtype=np.float64) - self.gas_pressure(x[0])) / self.valve_resistance)[None]
        return q, q.copy()

    @property
    def batch_key(self) -> tuple:
        """Every gas accumulator evaluates together (:meth:`batched`)."""
        return ("gas_accumulator",)

    @staticmethod
    def batched(laws: tuple) -> GasAccumulatorLaw:
        """Several accumulators as one law whose fields are ``(k, 1)`` columns (a field
        equal in every accumulator stays a float: :func:`~hiirs.laws.base.batch_column`).

        Its :meth:`evaluate` takes ``(1, k, m)`` pressures and volumes: the fields
        broadcast against the ``k`` accumulators and the ``m`` samples.

        Parameters
        ----------
        laws : tuple of GasAccumulatorLaw

        Returns
        -------
        GasAccumulatorLaw
        """
        numeric = [f.name for f in fields(laws[0]) if f.name != "name"]
        return replace(laws[0], name=", ".join(law.name for law in laws),
                       **{n: batch_column([float(getattr(law, n)) for law in laws]) for n in numeric})

    def terms(self, p: np.ndarray, x: np.ndarray) -> tuple:
        """:meth:`evaluate` and :meth:`jacobian` at once (the gas pressure computed once).

        Parameters
        ----------
        p : numpy.ndarray
            ``(1, ...)`` node pressure, Pa (absolute).
        x : numpy.ndarray
            ``(1, ...)`` oil volume, m³.

        Returns
        -------
        q, xdot, blocks
            As :meth:`evaluate`, then the four blocks of :meth:`jacobian`.
        """
        gas, pg = self._gas(np.asarray(x[0], dtype=np.float64))
        q = ((np.asarray(p[0], dtype=np.float64) - pg) / self.valve_resistance)[None]
        return q, q.copy(), self._blocks(gas, pg)

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
        """Derivatives of the drawn flow and ``V̇``.

        Parameters
        ----------
        p : numpy.ndarray
            ``(1, ...)`` Pa.
        x : numpy.ndarray
            ``(1, ...)`` m³ (the trailing shape of ``p``).

        Returns
        -------
        tuple of numpy.ndarray
            ``(1, 1, ...)`` each.
        """
        return self._blocks(*self._gas(np.asarray(x[0], dtype=np.float64)))

    def _blocks(self, gas: np.ndarray, pg: np.ndarray) -> tuple:
        """The four Jacobian blocks from the gas volume and pressure: ``∂q/∂p = 1/R_v`` (in
        the shape of the samples), ``∂q/∂V = −γ p_g/(R_v (V_p − V))``; ``V̇ = q``."""
        g = 1.0 / self.valve_resistance
        slope = self.polytropic_index * pg / gas
        dq_dp = np.empty((1, 1) + slope.shape)
        dq_dp[...] = g
        dq_dx = (-g * slope)[None, None]
        return dq_dp, dq_dx, dq_dp, dq_dx


    def gas_work(self, volume: np.ndarray) -> np.ndarray:
        """Work done on the gas from the operating point, ``∫_V̄^V p_g dV`` in J.

        ``p̄ V̄_g ((V̄_g/G)^(γ−1) − 1)/(γ − 1)`` with ``G = V_p − V`` (``p̄ V̄_g ln(V̄_g/G)``
        for γ = 1): the polytropic work.

        Parameters
        ----------
        volume : array_like
            Oil volume in m³.

        Returns
        -------
        numpy.ndarray
        """
        log_ratio = -np.log1p(-(np.asarray(volume, dtype=np.float64) - self.x0[0]) / self.gas_volume)
        g1 = self.polytropic_index - 1.0
        scale = self.pressure * self.gas_volume
        return scale * (np.expm1(g1 * log_ratio) / g1 if g1 != 0.0 else log_ratio)

    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        """``[(p − p_g)² / R_v]`` in W: the valve.

        Parameters
        ----------
        p : numpy.ndarray
            ``(1, ...)`` node pressure, Pa.
        x : numpy.ndarray
            ``(1, ...)`` oil volume, m³.

        Returns
        -------
        numpy.ndarray
            ``(1, ...)``.
        """
        drop = np.asarray(p[0], dtype=np.float64) - self.gas_pressure(x[0])
        return (drop ** 2 / self.valve_resistance)[None]

    def stored_energy(self, p: np.ndarray, x: np.ndarray, reference: float) -> np.ndarray:
        """Gas work less the work of ``reference`` on the oil drawn: ``W_gas(V) − p_ref (V − V̄)`` in J.

        Parameters
        ----------
        p : numpy.ndarray
            ``(1, ...)`` Pa (unused).
        x : numpy.ndarray
            ``(1, ...)`` oil volume, m³.
        reference : float
            ``p_ref`` in Pa.

        Returns
        -------
        numpy.ndarray
            ``x.shape[1:]``.
        """
        v = np.asarray(x[0], dtype=np.float64)
        return self.gas_work(v) - reference * (v - self.x0[0])


def accumulator_law(element: object, linear: bool, pressure: float | None, name: str = ""):
    """The accumulator's law: linearised about its mean pressure, or the polytropic gas law.

    Parameters
    ----------
    element : Accumulator
        Scalar fields, ``valve_resistance > 0``.
    linear : bool
        True: ``p_g = (V − V̄)/C`` about ``mean_pressure`` (deviations).
    pressure : float or None
        Operating pressure of the nonlinear law (``None``: the element's ``mean_pressure``).
    name : str
        Element name for messages (default: its type's name).

    Returns
    -------
    LinearLaw or GasAccumulatorLaw

    Raises
    ------
    ModelError
        For a valve of zero resistance (the gas pressure would be algebraic), or an
        operating pressure below the pre-charge (the accumulator would be empty).
    """
    _scalar(element)
    name = name or type(element).TYPE.name
    if not element.valve_resistance > 0:
        raise ModelError(f"accumulator {name!r}: the time-domain law needs a valve resistance > 0")
    p_bar = float(element.mean_pressure if (linear or pressure is None) else pressure)
    if p_bar < element.precharge_pressure:
        raise ModelError(f"accumulator {name!r}: operating pressure {p_bar!r} Pa below its pre-charge "
                         f"{element.precharge_pressure!r} Pa: it would start empty")
    law = GasAccumulatorLaw(p_bar, float(element.precharge_pressure), float(element.precharge_volume),
                            float(element.polytropic_index), float(element.valve_resistance), name)
    if not linear:
        return law
    c = element.capacitance
    g = 1.0 / element.valve_resistance
    return LinearLaw([[-g / c]], [[g]], [[-g / c]], [[g]], [0.0], law.x0, scale=[1e-5],
                     category=type(element).TYPE.energy_category, storage=[[1.0 / c]], storage_category="gas")


def compliance_law(element: object, linear: bool, pressure: float | None, name: str = "") -> LinearLaw:
    """A capacitance ``V/β`` at the node.

    Parameters
    ----------
    element : Compliance
        Scalar fields.
    linear : bool
        Unused (the law is linear).
    pressure : float or None
        Unused.
    name : str
        Unused.

    Returns
    -------
    LinearLaw
    """
    _scalar(element)
    return LinearLaw(np.zeros((0, 0)), np.zeros((0, 1)), np.zeros((1, 0)), [[0.0]],
                     [element.volume / element.bulk_modulus], np.zeros(0),
                     category=type(element).TYPE.energy_category)
