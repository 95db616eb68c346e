"""The results of the time-domain energy balance: the record of a run and its balance.

:class:`EnergyRecord` holds the cumulative energies (integrated with the states) and the
stored energies at the output times of a simulation; :meth:`EnergyRecord.balance` forms
:class:`TimeEnergyBalance` over a window (see :mod:`hiirs.simulation.energy`).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hiirs.elements.declaration import ENERGY_CATEGORIES
from hiirs.errors import ModelError

__all__ = ["EnergyRecord", "TimeEnergyBalance", "DISSIPATION_ORDER", "STORAGE_CATEGORIES"]

#: dissipation categories in the order of :attr:`hiirs.energy.PowerResult.categories`
#: (the elements' categories but the motors' hydraulic losses, which are split into three)
DISSIPATION_ORDER = ("tyre_damping", "suspension_damping",
                     *(c for c in ENERGY_CATEGORIES if c != "motor_hydraulic"),
                     "motor_losses", "internal_resistance", "load_resistance")
#: what is stored
STORAGE_CATEGORIES = ("kinetic", "springs", "tyres", "oil", "gas", "lines", "motor_shaft")


def _group(names, values) -> tuple[dict, dict]:
    by_cat: dict = {}
    by_source: dict = {}
    for (cat, src), val in zip(names, values):
        by_cat[cat] = by_cat.get(cat, 0.0) + float(val)
        by_source.setdefault(src, {})
        by_source[src][cat] = by_source[src].get(cat, 0.0) + float(val)
    return by_cat, by_source


def _frozen(d: dict) -> Mapping:
    return MappingProxyType({k: MappingProxyType(v) if isinstance(v, dict) else v for k, v in d.items()})


@dataclass(frozen=True, eq=False)
class TimeEnergyBalance:
    """The energy balance of a simulation over a window, in J.

    Parameters
    ----------
    start, stop : float
        The window in s.
    road_work : float
        ``∫ Σ ξ̇_j F_j dt``, the work the road does on the tyres.
    road_work_by_tyre : Mapping[str, float]
        By road input.
    dissipated : Mapping[str, float]
        By category, as :attr:`hiirs.energy.PowerResult.categories` (``tyre_damping``,
        ``suspension_damping``, ``pipelines``, ``valves``, ``leakage``,
        ``accumulator_valves``, ``motor_losses``, ``internal_resistance``,
        ``load_resistance``: the electrical energy in the load).
    dissipated_by_element : Mapping[str, Mapping[str, float]]
        Element (or tyre, ``suspension``) -> category -> J.
    stored_change : Mapping[str, float]
        Change of stored energy by category (``kinetic``, ``springs``, ``tyres``, ``oil``,
        ``gas``, ``lines``, ``motor_shaft``).
    stored_change_by_element : Mapping[str, Mapping[str, float]]
        Source (element, node, tyre) -> category -> J.
    """

    start: float
    stop: float
    road_work: float
    road_work_by_tyre: Mapping[str, float]
    dissipated: Mapping[str, float]
    dissipated_by_element: Mapping[str, Mapping[str, float]]
    stored_change: Mapping[str, float]
    stored_change_by_element: Mapping[str, Mapping[str, float]]

    @property
    def total_dissipated(self) -> float:
        """Sum of :attr:`dissipated`, J."""
        return float(sum(self.dissipated.values()))

    @property
    def total_stored_change(self) -> float:
        """Sum of :attr:`stored_change`, J."""
        return float(sum(self.stored_change.values()))

    @property
    def residual(self) -> float:
        """``road_work − total_dissipated − total_stored_change``, J."""
        return self.road_work - self.total_dissipated - self.total_stored_change

    @property
    def relative_residual(self) -> float:
        """``|residual|`` over the energy the run moved: the larger of ``|road_work|`` and the
        elements' dissipated and stored energies, each counted by its magnitude.

        On a road the two are nearly equal. At rest, or on a road that does almost no work,
        the road work alone measures nothing: a balance closed to 1e-14 J read as 8e293.
        """
        moved = sum(abs(v) for by in (self.dissipated_by_element, self.stored_change_by_element)
                    for m in by.values() for v in m.values())
        return abs(self.residual) / max(abs(self.road_work), moved, np.finfo(float).tiny)

    @property
    def mean_power(self) -> Mapping[str, float]:
        """Mean dissipated power by category over the window, W."""
        span = self.stop - self.start
        return MappingProxyType({k: v / span for k, v in self.dissipated.items()})

    def to_dict(self) -> dict:
        """Plain JSON-serialisable dictionary (J, W, s).

        Returns
        -------
        dict
        """
        nested = lambda m: {k: dict(v) for k, v in m.items()}  # noqa: E731
        return {"window_s": [self.start, self.stop], "road_work_j": self.road_work,
                "road_work_by_tyre_j": dict(self.road_work_by_tyre),
                "dissipated_j": dict(self.dissipated), "dissipated_by_element_j": nested(self.dissipated_by_element),
                "stored_change_j": dict(self.stored_change),
                "stored_change_by_element_j": nested(self.stored_change_by_element),
                "total_dissipated_j": self.total_dissipated, "total_stored_change_j": self.total_stored_change,
                "mean_power_w": dict(self.mean_power), "residual_j": self.residual,
                "relative_residual": self.relative_residual}


@dataclass(frozen=True, eq=False)
class EnergyRecord:
    """Cumulative energies and stored energies at the output times (read-only arrays).

    Parameters
    ----------
    t : numpy.ndarray
        ``(nt,)`` output times, s.
    rate_names : tuple of (str, str)
        ``(category, source)`` of each column of ``cumulative``.
    cumulative : numpy.ndarray
        ``(nt, n_rates)`` J integrated from the start of the run.
    stored_names : tuple of (str, str)
        ``(category, source)`` of each column of ``stored``.
    stored : numpy.ndarray
        ``(nt, n_stored)`` J relative to the operating point.
    """

    t: np.ndarray
    rate_names: tuple[tuple[str, str], ...]
    cumulative: np.ndarray
    stored_names: tuple[tuple[str, str], ...]
    stored: np.ndarray

    def _index(self, time: float | None, default: int) -> int:
        if time is None:
            return default % self.t.size
        k = int(np.argmin(np.abs(self.t - time)))
        if not np.isclose(self.t[k], time, rtol=0, atol=1e-9 * max(1.0, abs(time))):
            raise ModelError(f"energy balance: time {time!r} s is not an output time "
                             f"(outputs from {self.t[0]:g} to {self.t[-1]:g} s)")
        return k

    def balance(self, start: float | None = None, stop: float | None = None) -> TimeEnergyBalance:
        """The balance between two output times (default: the first and the last).

        Parameters
        ----------
        start, stop : float, optional
            Output times in s.

        Returns
        -------
        TimeEnergyBalance
        """
        a, b = self._index(start, 0), self._index(stop, -1)
        work = self.cumulative[b] - self.cumulative[a]
        road = [(n, w) for n, w in zip(self.rate_names, work) if n[0] == "road_work"]
        diss = [(n, w) for n, w in zip(self.rate_names, work) if n[0] != "road_work"]
        by_cat, by_el = _group([n for n, _ in diss], [w for _, w in diss])
        ordered = {k: by_cat[k] for k in DISSIPATION_ORDER if k in by_cat}
        ordered.update({k: v for k, v in by_cat.items() if k not in ordered})
        st_cat, st_el = _group(self.stored_names, self.stored[b] - self.stored[a])
        return TimeEnergyBalance(float(self.t[a]), float(self.t[b]), float(sum(w for _, w in road)),
                                 MappingProxyType({n[1]: float(w) for n, w in road}),
                                 MappingProxyType(ordered), _frozen(by_el), MappingProxyType(st_cat), _frozen(st_el))
