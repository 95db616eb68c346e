"""Global search of the unstated parameters against modal targets (e.g. Table 3).

Differential evolution (``scipy.optimize.differential_evolution``, vectorised) over the
parameters' plausible ranges, in the fit's coordinates (log scale for the quantities that
span decades), each generation's whole population evaluated at once by the batched modal
sweep (:func:`hiirs.sweep.modal_batch.modal_sweep`); then the best set is polished by
the bounded least-squares fit (:func:`hiirs.calibration.calibrate`). The cost is the
fit's, ``1/2 sum r^2`` of relative residuals; the answer to "does any plausible set meet
the target?" is whether the best set found has every residual within a stated tolerance.
A design whose mode count is flagged by the sweep gets the rejected residual on every
value, so that it cannot win.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import differential_evolution

from hiirs.output.provenance import unit_text
from hiirs.calibration.fit import REJECTED_RESIDUAL, CalibrationResult, calibrate
from hiirs.calibration.parameters import Parameter, parameter_overrides
from hiirs.calibration.targets import Target
from hiirs.config import Config, with_overrides
from hiirs.errors import ConfigError

__all__ = ["GlobalSearchResult", "global_search"]


@dataclass(frozen=True)
class GlobalSearchResult:
    """Outcome of :func:`global_search`.

    Attributes
    ----------
    target : str
    parameters : tuple of Parameter
    values : tuple of float
        The best set found (SI), after polishing.
    labels : tuple of str
    target_values, model_values, residuals : tuple of float
    cost : float
        ``1/2 sum r^2`` at the best set.
    tolerance : float
        Largest accepted ``|residual|``.
    meets : bool
        Whether every residual of the best set is within the tolerance.
    n_designs : int
        Designs evaluated by the batched sweeps (the polish's evaluations not included).
    n_generations : int
    n_flagged : int
        Designs whose mode count was flagged (penalised).
    seconds : float
    message : str
        The optimiser's message.
    polish : CalibrationResult or None
        The least-squares polish from the best design of the search.
    """

    target: str
    parameters: tuple[Parameter, ...]
    values: tuple[float, ...]
    labels: tuple[str, ...]
    target_values: tuple[float, ...]
    model_values: tuple
    residuals: tuple[float, ...]
    cost: float
    tolerance: float
    meets: bool
    n_designs: int
    n_generations: int
    n_flagged: int
    seconds: float
    message: str
    polish: CalibrationResult | None

    @property
    def overrides(self) -> list[str]:
        """``key=value`` assignments that apply the best set."""
        return parameter_overrides(self.parameters, self.values)

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return {
            "target": self.target, "method": "differential evolution + least-squares polish",
            "parameters": [{"name": p.name, "keys": list(p.keys), "unit": unit_text(p.unit), "range": [p.low, p.high],
                            "value": v} for p, v in zip(self.parameters, self.values)],
            "residuals": [{"quantity": l, "target": t, "model": m, "residual": r}
                          for l, t, m, r in zip(self.labels, self.target_values, self.model_values,
                                                self.residuals)],
            "cost": self.cost, "tolerance": self.tolerance, "meets_target": self.meets,
            "n_designs": self.n_designs, "n_generations": self.n_generations,
            "n_flagged": self.n_flagged, "seconds": self.seconds, "message": self.message,
        }


def _evaluate(target: Target, res) -> tuple[np.ndarray, np.ndarray]:
    """Model values and residuals (:meth:`Target.residuals_of`) of every design of a :class:`ModalSweep`.

    Returns ``(n_design, n_value)`` arrays; a flagged design's residuals are all
    :data:`~hiirs.calibration.fit.REJECTED_RESIDUAL`.
    """
    models = np.column_stack([res.metric(f"{label}_{q}") for label, q in target.modal])
    r = np.array([target.residuals_of(row) for row in models])
    r[~res.certified] = REJECTED_RESIDUAL
    return models, r


def global_search(target: Target, params: tuple[Parameter, ...], base: Config, *,
                  tolerance: float, popsize: int, generations: int, seed: int,
                  polish_evaluations: int, progress: Callable[[int], None] | None = None) -> GlobalSearchResult:
    """Search the parameters' plausible ranges for the set that best meets a modal target.

    Parameters
    ----------
    target : Target
        A modal target (:attr:`Target.modal` not empty: Table 3, or a JSON file with
        ``modes`` only).
    params : tuple of Parameter
        The parameters searched, each over its range.
    base : Config
        The configuration whose other values are kept.
    tolerance : float
        Largest ``|residual|`` (relative) that counts as meeting the target, > 0.
    popsize : int
        Population per parameter (scipy's ``popsize``), at least 2.
    generations : int
        Generations at most (scipy's ``maxiter``), at least 1.
    seed : int
        Seed of the optimiser.
    polish_evaluations : int
        Evaluations of the least-squares polish (0: none).
    progress : callable, optional
        Called with the number of designs evaluated, after each generation and each
        evaluation of the polish.

    Returns
    -------
    GlobalSearchResult

    Raises
    ------
    ConfigError
        For a target with non-modal values, no parameters or invalid options.
    """
    from hiirs.sweep.modal_batch import modal_sweep

    if not target.modal:
        raise ConfigError("--target", target.name, "a modal target (table3, or a JSON file with 'modes' "
                          "only) for the global search")
    if not params:
        raise ConfigError("--params", "", "at least one parameter")
    for name, v, lo in (("--popsize", popsize, 2), ("--generations", generations, 1),
                        ("--polish-evaluations", polish_evaluations, 0), ("--seed", seed, 0)):
        if isinstance(v, bool) or not isinstance(v, int) or v < lo:
            raise ConfigError(name, v, f"an integer >= {lo}")
    if not (isinstance(tolerance, (int, float)) and math.isfinite(tolerance) and tolerance > 0):
        raise ConfigError("--tolerance", tolerance, "a positive number")
    if target.check is not None:
        target.check(base)
    t0 = time.perf_counter()
    lo = np.array([p.to_unit(p.low) for p in params])
    hi = np.array([p.to_unit(p.high) for p in params])
    keys = [k for p in params for k in p.keys]
    repeat = [len(p.keys) for p in params]
    seen: list[tuple[float, np.ndarray, np.ndarray, np.ndarray]] = []
    flagged = [0]

    def si(u: np.ndarray) -> np.ndarray:
        x = lo + np.asarray(u).T * (hi - lo)                    # (S, n_param)
        return np.array([[p.from_unit(float(v)) for p, v in zip(params, row)] for row in x])

    def cost(u: np.ndarray) -> np.ndarray:
        vals = si(u)
        res = modal_sweep(base, keys, np.repeat(vals, repeat, axis=1))
        flagged[0] += int(res.stats["flagged"])
        models, r = _evaluate(target, res)
        c = 0.5 * np.sum(r * r, axis=1)
        for k in range(c.size):
            seen.append((float(c[k]), vals[k], models[k], r[k]))
        if progress is not None:
            progress(c.size)
        return c

    sol = differential_evolution(cost, [(0.0, 1.0)] * len(params), popsize=popsize, maxiter=generations,
                                 seed=seed, vectorized=True, updating="deferred", polish=False,
                                 init="latinhypercube", tol=1e-8)
    best_cost, best, model, r = min(seen, key=lambda e: e[0])
    n_designs = len(seen)
    polished = None
    values = tuple(float(v) for v in best)
    model_values = tuple(None if not math.isfinite(m) else float(m) for m in model)
    residuals = tuple(float(x) for x in r)
    if polish_evaluations >= 2:
        start = with_overrides(base, parameter_overrides(params, values))
        polished = calibrate(target, tuple(params), start, max_evaluations=polish_evaluations, progress=progress)
        if polished.cost < best_cost:
            best_cost, values = polished.cost, polished.values
            model_values, residuals = polished.model_values, polished.residuals
    meets = bool(max(abs(x) for x in residuals) <= tolerance)
    return GlobalSearchResult(
        target.name, tuple(params), tuple(values), target.labels, target.values, model_values,
        residuals, float(best_cost), float(tolerance), meets, n_designs, int(sol.nit), flagged[0],
        time.perf_counter() - t0, str(sol.message), polished)
