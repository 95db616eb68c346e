"""NSGA-II over a search specification's parameters, on the statistical linearisation.

The designs live in the unit cube of the parameters (each range mapped as a sweep maps it,
:func:`hiirs.sweep.designs.unit_to_values`, log ranges log-spaced). Each generation's
population is evaluated at once by :func:`hiirs.sweep.evaluate.evaluate_designs` with
``linearisation = "statistical"``, the sweep's own evaluation; the objectives are the
comfort metric (minimised) and the power metric (maximised) on the objective road, the
constraints ``value / limit − 1 ≤ 0`` for every constraint on every road. A design whose
fixed point fails (NaN metrics) is infeasible. pymoo's NSGA-II (Deb et al. 2002) is the
search: non-dominated sorting with crowding distance, simulated binary crossover and
polynomial mutation; a seed fixes the run. Every design evaluated is kept, in order.
"""

from __future__ import annotations

import time
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np
from pymoo.algorithms.moo.nsga2 import NSGA2
from pymoo.core.problem import Problem
from pymoo.optimize import minimize

from hiirs.optimise.spec import OptimiseSpec, column
from hiirs.sweep.designs import unit_to_values
from hiirs.sweep.evaluate import evaluate_designs

__all__ = ["SearchResult", "surrogate_columns", "objectives", "run_search"]

#: objective and constraint value of a design without a fixed point (never chosen)
_FAILED = 1e30


@dataclass(frozen=True, eq=False)
class SearchResult:
    """Every design the search evaluated.

    Attributes
    ----------
    values : numpy.ndarray
        ``(n, n_parameters)`` SI values, in the order evaluated.
    generation : numpy.ndarray
        ``(n,)`` the generation of each (0: the initial population).
    columns : Mapping
        Column -> ``(n,)`` the surrogate's metrics (as a statistical sweep's columns).
    comfort, power : numpy.ndarray
        ``(n,)`` the objectives on the objective road.
    violation : numpy.ndarray
        ``(n,)`` the largest ``value / limit − 1`` over the constraints (≤ 0: feasible;
        inf without a fixed point).
    wall_time : float
        Seconds of the search.
    """

    values: np.ndarray
    generation: np.ndarray
    columns: Mapping
    comfort: np.ndarray
    power: np.ndarray
    violation: np.ndarray
    wall_time: float

    @property
    def feasible(self) -> np.ndarray:
        """``(n,)`` bool: the constraints hold and the fixed point exists."""
        return self.violation <= 0.0


def surrogate_columns(spec: OptimiseSpec, values: np.ndarray) -> Mapping:
    """The search's metric columns of designs, at their statistical fixed points.

    Parameters
    ----------
    spec : OptimiseSpec
    values : numpy.ndarray
        ``(n, n_parameters)`` SI values.

    Returns
    -------
    Mapping
        Column -> ``(n,)`` array.
    """
    s = spec.search
    return evaluate_designs(s.config, s.keys, values, s.metrics, s.roads, n_freq=s.n_freq, band=s.band,
                            coherence=s.coherence, linearisation="statistical", leg_law=s.leg_law)


def objectives(spec: OptimiseSpec, cols: Mapping) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Comfort, power and the largest constraint violation of each design.

    Parameters
    ----------
    spec : OptimiseSpec
    cols : Mapping
        Columns of :func:`surrogate_columns` or of the verification's campaign (``<metric>_mean``).

    Returns
    -------
    tuple of numpy.ndarray
        ``(n,)`` each; the violation is inf where a value is NaN.
    """
    comfort = np.asarray(cols[column(spec.search, spec.comfort, spec.road)], dtype=float)
    power = np.asarray(cols[column(spec.search, spec.power, spec.road)], dtype=float)
    parts = [np.zeros(comfort.size)]
    for c in spec.constraints:
        for road in spec.search.roads:
            parts.append(np.asarray(cols[column(spec.search, c.metric, road)], dtype=float) / c.limit - 1.0)
    worst = np.max(np.column_stack(parts), axis=1)
    bad = ~(np.isfinite(comfort) & np.isfinite(power) & np.isfinite(worst))
    return comfort, power, np.where(bad, np.inf, worst)


class _Problem(Problem):
    """The search as pymoo sees it: unit-cube variables, two objectives, one constraint."""

    def __init__(self, spec: OptimiseSpec, archive: list, on_evaluated: Callable[[int], None] | None) -> None:
        super().__init__(n_var=len(spec.search.parameters), n_obj=2, n_ieq_constr=1, xl=0.0, xu=1.0)
        self.spec, self.archive, self.on_evaluated = spec, archive, on_evaluated

    def _evaluate(self, x, out, *args, **kwargs):
        u = np.clip(np.atleast_2d(np.asarray(x, dtype=float)), 0.0, 1.0)
        values = np.column_stack([unit_to_values(p, u[:, j]) for j, p in enumerate(self.spec.search.parameters)])
        cols = surrogate_columns(self.spec, values)
        comfort, power, violation = objectives(self.spec, cols)
        self.archive.append((values, cols, comfort, power, violation))
        bad = ~np.isfinite(violation)
        out["F"] = np.column_stack([np.where(bad, _FAILED, comfort), np.where(bad, _FAILED, -power)])
        out["G"] = np.where(bad, _FAILED, violation)[:, None]
        if self.on_evaluated is not None:
            self.on_evaluated(values.shape[0])


def _result(archive: list, wall: float) -> SearchResult:
    gen = np.concatenate([np.full(a[0].shape[0], k) for k, a in enumerate(archive)])
    names = list(archive[0][1])
    cols = {}
    for c in names:
        a = np.concatenate([np.asarray(entry[1][c], dtype=float) for entry in archive])
        a.setflags(write=False)
        cols[c] = a
    return SearchResult(np.concatenate([a[0] for a in archive]), gen, MappingProxyType(cols),
                        *(np.concatenate([a[k] for a in archive]) for k in (2, 3, 4)), wall)


def run_search(spec: OptimiseSpec, *, on_evaluated: Callable[[int], None] | None = None) -> SearchResult:
    """Run NSGA-II on the surrogate.

    Parameters
    ----------
    spec : OptimiseSpec
    on_evaluated : callable, optional
        Called with the number of designs after each evaluated batch (progress).

    Returns
    -------
    SearchResult
        ``spec.population × (spec.generations + 1)`` designs at most (fewer where pymoo
        removes duplicates).
    """
    archive: list = []
    t0 = time.perf_counter()
    minimize(_Problem(spec, archive, on_evaluated), NSGA2(pop_size=spec.population, eliminate_duplicates=True),
             ("n_gen", spec.generations + 1), seed=spec.seed, verbose=False)
    return _result(archive, time.perf_counter() - t0)
