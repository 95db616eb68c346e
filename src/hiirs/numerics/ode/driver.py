"""One driver for every integrator: output times, terminal state bounds, dense output.

An integrator is anything with the interface of ``scipy.integrate.OdeSolver``:
``step()``, ``dense_output()``, ``t``, ``t_old``, ``t_bound``, ``y``, ``status``,
``nfev``, ``njev``, ``nlu``. :func:`drive` steps it to the end of its span (as
``solve_ivp`` does), evaluates the dense output of each step at the output times within
it and stops at the first state bound reached, located on the dense output.
:func:`scipy_solver` makes one of ``solve_ivp``'s methods by name;
:class:`hiirs.numerics.ode.radau.RadauIIA` is hiirs's own.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from scipy import integrate, optimize

from hiirs.errors import ConfigError

__all__ = ["Bound", "Run", "RTOL_MIN", "check_max_step", "check_times", "check_tolerances", "drive", "scipy_solver",
           "SCIPY_METHODS"]

#: ``solve_ivp``'s methods, by name
SCIPY_METHODS = ("Radau", "BDF", "LSODA", "RK45", "RK23", "DOP853")
_EPS = float(np.finfo(float).eps)
#: the smallest relative tolerance an integrator takes (``solve_ivp``'s floor, 100 eps)
RTOL_MIN = 100 * _EPS


@dataclass(frozen=True)
class Bound:
    """A terminal event: the run stops where state ``index`` reaches ``value``.

    Parameters
    ----------
    index : int
        State index.
    value : float
        The bound.
    """

    index: int
    value: float


@dataclass(frozen=True, eq=False)
class Run:
    """What :func:`drive` returns.

    Parameters
    ----------
    t : numpy.ndarray
        ``(nt,)`` the output times reached.
    y : numpy.ndarray
        ``(n, nt)`` the states there.
    event : int or None
        Index into ``bounds`` of the bound that stopped the run, or None.
    t_event : float or None
        Where it was reached.
    nfev, njev, nlu : int
        The integrator's counts at the end of the run.
    """

    t: np.ndarray
    y: np.ndarray
    event: int | None
    t_event: float | None
    nfev: int
    njev: int
    nlu: int


def scipy_solver(method: str, fun, t0: float, y0: np.ndarray, t_bound: float, *, rtol: float,
                 atol: float | np.ndarray, max_step: float = np.inf, jac=None):
    """One of ``solve_ivp``'s integrators, made as ``solve_ivp`` makes it.

    Parameters
    ----------
    method : str
        One of :data:`SCIPY_METHODS`.
    fun : callable
        ``fun(t, y) -> (n,)``.
    t0 : float
        Start of the span.
    y0 : numpy.ndarray
        ``(n,)`` the initial state.
    t_bound : float
        End of the span.
    rtol : float
        Relative tolerance.
    atol : float or numpy.ndarray
        Absolute tolerance(s).
    max_step : float, optional
        Largest step; default none.
    jac : callable, matrix or None, optional
        The Jacobian, for the implicit methods; default None (none given).

    Returns
    -------
    scipy.integrate.OdeSolver
    """
    if method not in SCIPY_METHODS:
        raise ValueError(f"method: {method!r}, expected one of {', '.join(SCIPY_METHODS)}")
    check_tolerances(rtol, atol)                 # as RadauIIA: no silent clipping to 100 eps
    check_max_step(max_step)
    options = {"rtol": rtol, "atol": atol, "max_step": max_step}
    if jac is not None:
        options["jac"] = jac
    return getattr(integrate, method)(fun, float(t0), y0, float(t_bound), vectorized=False, **options)


def check_tolerances(rtol: float, atol: np.ndarray, keys: tuple[str, str] = ("rtol", "atol")) -> None:
    """A one-line :class:`~hiirs.errors.ConfigError` unless ``100 eps <= rtol < 1`` and ``0 < atol < inf``.

    Below ``100 eps`` no step can meet the tolerance (``solve_ivp`` would raise it with a
    warning); from 1 up the relative error control accepts any step. Without an absolute
    part a state at zero (every state starts there or crosses it) has no error scale:
    ``solve_ivp``'s ``Radau`` then shrinks its steps without end (0.2 s of ``physical_hiirs``
    ran for over 5 min); an infinite one accepts any step. The one rule of every
    integrator, also checked where a command or a campaign spec reads the tolerances.

    Parameters
    ----------
    rtol : float
    atol : numpy.ndarray
        Per state.
    keys : (str, str), optional
        The names of ``rtol`` and ``atol`` in the error (an option or a spec key).
    """
    if not RTOL_MIN <= rtol < 1.0:
        raise ConfigError(keys[0], rtol, f"a relative tolerance with {RTOL_MIN:.3g} <= rtol < 1")
    bad = np.asarray(atol, dtype=np.float64).ravel()
    ok = (bad > 0) & np.isfinite(bad)
    if not np.all(ok):
        raise ConfigError(keys[1], float(bad[~ok][0]), "a finite absolute tolerance > 0")


def check_max_step(max_step: float, key: str = "max_step") -> None:
    """A one-line :class:`~hiirs.errors.ConfigError` unless ``max_step > 0`` (``inf``: no limit).

    ``nan`` compares false with every step, so a limit of ``nan`` would be no limit.

    Parameters
    ----------
    max_step : float
        Largest step, s.
    key : str, optional
        Its name in the error.
    """
    if not float(max_step) > 0.0:
        raise ConfigError(key, max_step, "a largest step > 0 s (inf: no limit)")


def check_times(t_eval: np.ndarray, t0: float, t1: float) -> None:
    """A one-line :class:`~hiirs.errors.ConfigError` unless ``t0 < t1`` and ``t_eval`` increases within them.

    Parameters
    ----------
    t_eval : numpy.ndarray
        Output times, s.
    t0, t1 : float
        The span, s.
    """
    if not t1 > t0:
        raise ConfigError("t_span", (t0, t1), "(t0, t1) with t0 < t1, s")
    if (t_eval.ndim != 1 or not np.all(np.isfinite(t_eval)) or np.any(np.diff(t_eval) <= 0)
            or (t_eval.size and (t_eval[0] < t0 or t_eval[-1] > t1))):
        raise ConfigError("t_eval", f"{t_eval.size} times" + (f" from {t_eval.min():g} to {t_eval.max():g} s"
                                                              if t_eval.size else ""),
                          "increasing times within t_span")


def _first_bound(dense, bound_idx: np.ndarray, bound_val: np.ndarray, g_old: np.ndarray, g_new: np.ndarray,
                 t_old: float, t: float) -> tuple[int | None, float | None]:
    """The first bound crossed within a step and where, located on the step's dense output."""
    if not (g_new * g_old <= 0.0).any():
        return None, None
    crossed = np.flatnonzero(np.sign(g_new) != np.sign(g_old))
    if not crossed.size:
        return None, None
    roots = [optimize.brentq(lambda s, k=k: dense(s)[bound_idx[k]] - bound_val[k], t_old, t,
                             xtol=4 * _EPS * max(1.0, abs(t)))
             if g_old[k] != 0.0 else t_old for k in crossed]
    earliest = int(np.argmin(roots))
    return int(crossed[earliest]), float(roots[earliest])


def drive(solver, t_eval: np.ndarray, bounds: Sequence[Bound] = ()) -> Run:
    """Step an integrator to the end of its span: outputs at ``t_eval``, terminal bounds.

    Parameters
    ----------
    solver : scipy.integrate.OdeSolver or the like
        Forward in time (``t_bound > t``), not yet stepped.
    t_eval : array_like
        Increasing output times within ``[t, t_bound]``.
    bounds : sequence of Bound, optional
        Terminal events: the run stops where the first is reached.

    Returns
    -------
    Run

    Raises
    ------
    RuntimeError
        When the integrator fails (its message).
    ValueError
        For output times outside the span or not increasing.
    """
    t_eval = np.asarray(t_eval, dtype=np.float64)
    check_times(t_eval, solver.t, solver.t_bound)
    bound_idx = np.array([b.index for b in bounds], dtype=np.intp)
    bound_val = np.array([b.value for b in bounds], dtype=np.float64)
    g_old = solver.y[bound_idx] - bound_val
    out_y = []
    k_eval = 0
    event = t_event = None
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            raise RuntimeError(message)
        dense = None
        stop = solver.t
        if bound_idx.size:
            g_new = solver.y[bound_idx] - bound_val
            if (g_new * g_old <= 0.0).any():
                dense = solver.dense_output()
                event, t_event = _first_bound(dense, bound_idx, bound_val, g_old, g_new, solver.t_old, solver.t)
            g_old = g_new
        if event is not None:
            stop = t_event
        k_stop = int(np.searchsorted(t_eval, stop, side="right"))
        if k_stop > k_eval:                      # the outputs within the step, at once
            if dense is None:
                dense = solver.dense_output()
            out_y.append(dense(t_eval[k_eval:k_stop]))
            k_eval = k_stop
        if event is not None:
            break
    y = np.hstack(out_y) if out_y else np.zeros((solver.y.size, 0))
    return Run(t_eval[:k_eval].copy(), y, event, t_event, int(solver.nfev), int(solver.njev), int(solver.nlu))
