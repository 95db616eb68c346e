"""Bounded least-squares fit of parameters to a target, with parameter uncertainty."""

from __future__ import annotations

import math
import tomllib
from collections.abc import Callable
from dataclasses import dataclass

import numpy as np
from scipy.optimize import least_squares

from hiirs.output.provenance import unit_text
from hiirs.calibration.parameters import Parameter, parameter_overrides
from hiirs.calibration.targets import Target
from hiirs.config import Config, with_overrides
from hiirs.config.units import to_si
from hiirs.errors import ConfigError, HiirsError

__all__ = ["CalibrationResult", "calibrate"]

#: residual vector entry given to a parameter set the model rejects
REJECTED_RESIDUAL = 10.0


@dataclass(frozen=True)
class CalibrationResult:
    """Outcome of :func:`calibrate`.

    Attributes
    ----------
    target : str
    parameters : tuple of Parameter
    initial, values : tuple of float
        Start and fitted values (SI).
    stderr : tuple of float
        One-sigma uncertainty of each fitted value from the Jacobian at the optimum
        (``σ² (JᵀJ)⁻¹``, ``σ²`` = residual sum of squares / (m − p)); NaN when the
        problem is not identifiable (m ≤ p or singular JᵀJ).
    at_bound : tuple of bool
        Whether each value ended on its range limit.
    labels : tuple of str
    target_values, model_values, residuals, initial_residuals : tuple of float
    cost : float
        ``½ Σ r²`` at the optimum.
    success : bool
    message : str
    n_evaluations : int
    """

    target: str
    parameters: tuple[Parameter, ...]
    initial: tuple[float, ...]
    values: tuple[float, ...]
    stderr: tuple[float, ...]
    at_bound: tuple[bool, ...]
    labels: tuple[str, ...]
    target_values: tuple[float, ...]
    model_values: tuple
    residuals: tuple[float, ...]
    initial_residuals: tuple[float, ...]
    cost: float
    success: bool
    message: str
    n_evaluations: int

    @property
    def overrides(self) -> list[str]:
        """``key=value`` assignments that apply the fitted values."""
        return parameter_overrides(self.parameters, self.values)

    def to_dict(self) -> dict:
        """JSON-ready dictionary."""
        return {
            "target": self.target,
            "parameters": [{"name": p.name, "keys": list(p.keys), "unit": unit_text(p.unit),
                            "range": [p.low, p.high], "initial": a, "value": v, "stderr": e,
                            "at_bound": b}
                           for p, a, v, e, b in zip(self.parameters, self.initial, self.values,
                                                    self.stderr, self.at_bound)],
            "residuals": [{"quantity": l, "target": t, "model": m, "residual": r, "initial_residual": r0}
                          for l, t, m, r, r0 in zip(self.labels, self.target_values, self.model_values,
                                                    self.residuals, self.initial_residuals)],
            "cost": self.cost, "success": self.success, "message": self.message,
            "n_evaluations": self.n_evaluations,
        }

    def to_dataframe(self):
        """The fitted parameters as a table (needs ``pip install hiirs[io]``).

        Returns
        -------
        pandas.DataFrame
            Index ``parameter``; columns ``unit``, ``low``, ``high``, ``initial``,
            ``value``, ``stderr`` (SI) and ``at_bound``.
        """
        from hiirs.output.frames import require

        pd = require("pandas", "CalibrationResult.to_dataframe()")
        return pd.DataFrame({"unit": [unit_text(p.unit) for p in self.parameters],
                             "low": [p.low for p in self.parameters],
                             "high": [p.high for p in self.parameters], "initial": list(self.initial),
                             "value": list(self.values), "stderr": list(self.stderr),
                             "at_bound": list(self.at_bound)},
                            index=pd.Index([p.name for p in self.parameters], name="parameter"))

    def _repr_html_(self) -> str:
        """Fitted parameters with their uncertainty, and the residual of each target quantity."""
        from hiirs.output import html

        params = html.table([(p.name, v, e, unit_text(p.unit), b) for p, v, e, b in
                             zip(self.parameters, self.values, self.stderr, self.at_bound)],
                            header=("parameter", "value", "stderr", "unit", "at bound"), caption="fitted values")
        res = html.table(list(zip(self.labels, self.target_values, self.model_values, self.residuals)),
                         header=("quantity", "target", "model", "residual"),
                         caption=f"target {self.target}: cost {html.number(self.cost)}, "
                                 f"{self.n_evaluations} evaluations, {'converged' if self.success else 'not converged'}")
        return html.block("CalibrationResult", params, res)


def current_value(cfg: Config, p: Parameter) -> float:
    """The value of ``p`` in the configuration (its first key), in SI."""
    node = tomllib.loads(cfg.toml)
    for part in p.keys[0].split("."):
        node = node[part]
    return to_si(p.keys[0], node, p.unit)


def _stderr(sol, span, params, vals, at_bound) -> list[float]:
    """One-sigma uncertainties of the free parameters (NaN for those on a range limit)."""
    free = [k for k, b in enumerate(at_bound) if not b]
    out = [math.nan] * len(params)
    m = len(sol.fun)
    if not free or m <= len(free):
        return out
    jac = (sol.jac / span)[:, free]  # d r / d x for the free parameters
    jtj = jac.T @ jac
    if not np.all(np.isfinite(jtj)) or np.linalg.cond(jtj) > 1e12:
        return out
    sigma2 = float(sol.fun @ sol.fun) / (m - len(free))
    cov = sigma2 * np.linalg.inv(jtj)
    for j, k in enumerate(free):
        sd = math.sqrt(max(cov[j, j], 0.0))
        out[k] = vals[k] * sd if params[k].scale == "log" else sd  # delta method for log
    return out


def calibrate(target: Target, params: tuple[Parameter, ...], base: Config, *,
              max_evaluations: int = 60, progress: Callable[[int], None] | None = None) -> CalibrationResult:
    """Fit ``params`` (within their ranges) so that the model matches ``target``.

    Parameters
    ----------
    target : Target
    params : tuple of Parameter
    base : Config
        The configuration whose parameters are adjusted (its values are the start).
    max_evaluations : int
        Model evaluations at most, a hard cap (the finite-difference Jacobian's
        evaluations included); at the cap the best point evaluated is returned.
    progress : callable, optional
        Called with 1 after each model evaluation.

    Returns
    -------
    CalibrationResult
    """
    if not params:
        raise ConfigError("--params", "", "at least one parameter")
    if max_evaluations < 2:
        raise ConfigError("--max-evaluations", max_evaluations, "at least 2")
    x0, lo, hi = [], [], []
    for p in params:
        v = current_value(base, p)
        v = min(max(v, p.low), p.high)
        x0.append(p.to_unit(v))
        lo.append(p.to_unit(p.low))
        hi.append(p.to_unit(p.high))
    x0, lo, hi = np.array(x0), np.array(lo), np.array(hi)
    span = hi - lo
    if target.check is not None:
        target.check(base)
    seen: list[tuple] = []  # (cost, x, model, residuals) of every evaluation

    def values_of(x):
        return [p.from_unit(float(xi)) for p, xi in zip(params, x)]

    def resid(x):
        if len(seen) >= max_evaluations:
            raise _Budget()
        try:
            cfg = with_overrides(base, parameter_overrides(params, values_of(x)))
            model = tuple(target.compute(cfg))
            r = target.residuals_of(model)
        except HiirsError:
            model, r = (None,) * len(target.values), np.full(len(target.values), REJECTED_RESIDUAL)
        seen.append((0.5 * float(r @ r), np.array(x, dtype=float), model, r))
        if progress is not None:
            progress(1)
        return r

    # work in coordinates scaled to [0, 1] so that one step size suits every parameter
    def scaled(u):
        return resid(lo + u * span)

    u0 = (x0 - lo) / span
    r0 = scaled(u0)
    try:
        sol = least_squares(scaled, u0, bounds=(np.zeros_like(u0), np.ones_like(u0)), method="trf",
                            diff_step=1e-3, max_nfev=max_evaluations, x_scale=1.0)
        success, message = bool(sol.success), str(sol.message)
        jac = sol
    except _Budget:
        success, message, jac = False, f"stopped at the budget of {max_evaluations} evaluations", None
    cost, x, model, fun = min(seen, key=lambda e: e[0])  # the best point evaluated
    vals = values_of(x)
    u = (x - lo) / span
    at_bound = tuple(bool(ui <= 1e-6 or ui >= 1 - 1e-6) for ui in u)
    stderr = _stderr(jac, span, params, vals, at_bound) if jac is not None else [math.nan] * len(params)
    return CalibrationResult(
        target.name, tuple(params), tuple(values_of(x0)), tuple(vals), tuple(stderr), at_bound,
        target.labels, target.values, tuple(None if v is None else float(v) for v in model),
        tuple(float(r) for r in fun), tuple(float(r) for r in r0), float(cost),
        success, message, len(seen))


class _Budget(Exception):
    """The evaluation budget of a fit is spent."""
