"""Radau IIA of order 5 for the simulator (method ``"RadauIIA"``, the default).

The method is the three-stage Radau IIA collocation method of Hairer & Wanner
(*Solving Ordinary Differential Equations II*, Sec. IV.8): Newton's iteration on the
stages, the embedded third-order error estimate, the predictive (Gustafsson) step-size
control and the cubic collocation polynomial as dense output, with the constants and
control rules of ``scipy.integrate.Radau`` and, from Hairer's RADAU5, the Newton
stopping rule that lets an iteration end after its first increment on the previous
step's contraction. What differs from ``solve_ivp`` is that the method is made for the
simulator's system (161 states, of which ten carry the nonlinear laws, whose switching
valves stall a simplified Newton iteration):

* the system is semilinear, ``ẏ = A y + g(t) + P φ(Pᵀ y)``
  (:class:`~hiirs.numerics.ode.semilinear.Semilinear`); the linear part's matrices are
  factorised once per step size and kept (:mod:`hiirs.numerics.ode.radau_algebra`), the
  linear part of a step is solved exactly by two sparse solves, and Newton's method runs
  on the ``3|S|`` stage values on ``S`` alone, with ``φ``'s Jacobian at each stage
  afresh at every iteration (:mod:`hiirs.numerics.ode.radau_newton`): the iterates of
  Newton's method on the whole system, at the cost of the nonlinear laws and a small
  dense solve;
* step sizes are rounded down to powers of ``2^(1/GRID)`` and the step is that size
  exactly, so that factorisations of one size are found again across the run;
* the laws are evaluated at the three stages in one call, the first iteration of a step
  with the step's start as a fourth column;
* states that feed nothing back (``passengers``: the energy run's quadratures) are
  integrated by the same collocation from the converged stages;
* terminal events are state bounds ``y_k = b``, located on the dense output.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from hiirs.numerics.ode.radau_algebra import IterationMatrices
from hiirs.numerics.ode.radau_control import EPS as _EPS
from hiirs.numerics.ode.radau_control import initial_step, on_grid, predict_factor, rms
from hiirs.numerics.ode.radau_newton import MAXITER as NEWTON_MAXITER
from hiirs.numerics.ode.radau_newton import Dense, collocation
from hiirs.numerics.ode.radau_tableau import A_RADAU as _A_RADAU
from hiirs.numerics.ode.radau_tableau import C as _C
from hiirs.numerics.ode.radau_tableau import E as _E
from hiirs.numerics.ode.radau_tableau import MU_REAL as _MU_REAL
from hiirs.numerics.ode.radau_tableau import P as _P
from hiirs.numerics.ode.semilinear import Semilinear

__all__ = ["Bound", "RadauRun", "Semilinear", "radau"]

MIN_FACTOR = 0.2
MAX_FACTOR = 10.0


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
class RadauRun:
    """What :func:`radau` returns.

    Parameters
    ----------
    t : numpy.ndarray
        ``(nt,)`` the requested output times reached.
    y : numpy.ndarray
        ``(n, nt)`` the states there.
    event : int or None
        Index into ``bounds`` of the bound that stopped the run, or None.
    t_event : float or None
        Where it was reached (s).
    n_rhs, n_jac, n_lu, n_steps, n_rejected : int
        Right-hand-side columns evaluated (the nonlinear part's at each Newton iteration's
        three stages and a step's start, and the whole right-hand side's; for a system
        without a nonlinear part, the forcing's), columns of the nonlinear part's
        Jacobian (evaluated with it), sparse factorisations (a real and a complex one per
        step size visited), accepted and rejected steps.
    """

    t: np.ndarray
    y: np.ndarray
    event: int | None
    t_event: float | None
    n_rhs: int
    n_jac: int
    n_lu: int
    n_steps: int
    n_rejected: int



def radau(system: Semilinear, passengers: Callable[[np.ndarray, np.ndarray], np.ndarray] | None,
          t_span: tuple[float, float], y0: np.ndarray, t_eval: np.ndarray, *, rtol: float,
          atol: np.ndarray, max_step: float, bounds: Sequence[Bound],
          progress: Callable[[float], None] | None) -> RadauRun:
    """Integrate ``y' = A y + g(t) + P φ(Pᵀ y)`` forward over ``t_span`` by Radau IIA (order 5).

    Parameters
    ----------
    system : Semilinear
        The system, of ``n`` states.
    passengers : callable or None
        ``passengers(t, Y) -> (n_p, m)``: the derivatives of ``n_p`` further states that
        depend on the system's states ``Y`` (``(n, m)``) and nothing feeds back from
        (quadratures), or None.
    t_span : tuple of float
        ``(t0, t1)``, ``t1 > t0``.
    y0 : numpy.ndarray
        ``(n + n_p,)`` state at ``t0``.
    t_eval : numpy.ndarray
        Increasing output times within ``t_span``.
    rtol : float
        Relative tolerance (at least ``100 ε``).
    atol : numpy.ndarray
        ``(n + n_p,)`` absolute tolerances.
    max_step : float
        Largest step (``numpy.inf`` for none).
    bounds : sequence of Bound
        Terminal events.
    progress : callable or None
        Called with the end of every step tried.

    Returns
    -------
    RadauRun

    Raises
    ------
    RuntimeError
        When the step size falls below the rounding limit or the right-hand side is not finite.
    ValueError
        For an empty or backward span, ``t_eval`` outside it or not increasing, or a
        tolerance out of range.
    """
    t0, t1 = float(t_span[0]), float(t_span[1])
    y = np.array(y0, dtype=np.float64)
    n_all = y.size
    n = int(system.linear.shape[0])
    atol = np.broadcast_to(np.asarray(atol, dtype=np.float64), (n_all,)).copy()
    t_eval = np.asarray(t_eval, dtype=np.float64)
    if not t1 > t0:
        raise ValueError(f"t_span: {t_span!r}, expected t0 < t1")
    if t_eval.ndim != 1 or np.any(np.diff(t_eval) <= 0) or (t_eval.size and (t_eval[0] < t0 or t_eval[-1] > t1)):
        raise ValueError("t_eval: expected increasing times within t_span")
    if not rtol >= 100 * _EPS or np.any(atol < 0):
        raise ValueError(f"rtol = {rtol!r}: expected at least {100 * _EPS:.3g} (and atol >= 0)")
    if (n_all != n) if passengers is None else (n_all <= n):
        raise ValueError(f"y0: {n_all} states, expected the system's {n}"
                         + (" and the passengers'" if passengers is not None else ""))
    matrices = IterationMatrices(system.linear, system.indices)
    counts = {"rhs": 0, "jac": 0, "steps": 0, "rejected": 0}

    def nonlinear(ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        counts["jac"] += ys.shape[1]
        counts["rhs"] += ys.shape[1]
        return system.nonlinear(ys)

    def forcing(t: np.ndarray) -> np.ndarray:
        if not system.indices.size:            # a linear system: its stages are the forcing's
            counts["rhs"] += t.size
        return system.forcing(t)

    counted = Semilinear(system.linear, system.indices, forcing, nonlinear)

    def f_all(t: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """The whole right-hand side, passengers included."""
        counts["rhs"] += t.size
        out = system.rhs(t, ys[:n])
        return out if passengers is None else np.vstack([out, passengers(t, ys[:n])])

    out_y = []
    k_eval = 0
    if t_eval.size and t_eval[0] == t0:
        out_y.append(y.copy()[:, None])
        k_eval = 1
    bound_idx = np.array([b.index for b in bounds], dtype=np.intp)
    bound_val = np.array([b.value for b in bounds], dtype=np.float64)
    g_old = y[bound_idx] - bound_val

    t = t0
    f = f_all(np.array([t]), y[:, None])[:, 0]
    h_abs = initial_step(f_all, t, y, f, t1 - t0, max_step, rtol, atol)
    h_abs_old = error_norm_old = None
    newton_tol = max(10.0 * _EPS / rtol, min(0.03, rtol ** 0.5))
    faccon = 1.0             # theta/(1 - theta) of the last Newton iteration
    block_start = None       # φ's Jacobian at the step's start (with f there)
    previous = None          # the previous step's collocation polynomial, for the Newton start
    event = t_event = None

    while t < t1:
        min_step = 10.0 * math.ulp(t)
        h_start = h_abs                             # the step's first trial, the next "old" step
        if h_abs > max_step:
            h_abs, h_abs_old, error_norm_old = max_step, None, None
        elif h_abs < min_step:
            h_abs, h_abs_old, error_norm_old = min_step, None, None
        rejected = False
        abs_y = np.abs(y)
        scale = atol + abs_y * rtol
        while True:
            if h_abs < min_step:
                raise RuntimeError(f"step size below the rounding limit at t = {t:.9g} s")
            # the step is the grid size itself (not t_new − t, which differs in the last
            # bits with t: the factorisations of a size would not be found again)
            h = on_grid(h_abs)
            t_new = t + h
            if t_new >= t1:
                t_new, h = t1, t1 - t
            h_abs = h
            if progress is not None:
                progress(t_new)
            step = matrices.step(h)
            # Newton starts from the previous step's polynomial, extrapolated
            z0 = np.zeros((3, n_all)) if previous is None else previous.extrapolate(h)
            first = block_start is None
            newton = collocation(counted, t, y[:n], step, h, z0[:, :n], scale[:n], newton_tol, faccon, first)
            faccon = newton.faccon
            if first:
                f, block_start = newton.f_start, newton.block_start
                if not np.isfinite(f).all():
                    raise RuntimeError(f"right-hand side not finite at t = {t:.9g} s")
            if not newton.converged:
                h_abs *= 0.5
                counts["rejected"] += 1
                continue
            z, n_iter = newton.z, newton.iterations
            if passengers is not None:                 # the same collocation, from the stages
                stages = y[:n, None] + z.T
                if f.size == n:                        # their rates at the step's start too
                    rates = passengers(np.concatenate(([t], t + h * _C)), np.column_stack([y[:n], stages]))
                    f = np.concatenate([f, rates[:, 0]])
                    if not np.isfinite(f).all():
                        raise RuntimeError(f"right-hand side not finite at t = {t:.9g} s")
                    rates = rates[:, 1:]
                else:
                    rates = passengers(t + h * _C, stages)
                z = np.hstack([z, h * (_A_RADAU @ rates.T)])
            y_new = y + z[-1]
            ze = (z.T @ _E) / h
            # the error estimate's filter takes the Jacobian at the step's start (none
            # on the passengers: their rows of (μ/h − J)⁻¹ are h/μ)
            filtered = _filter(step, block_start, n, h)
            error = filtered(f + ze)
            error_scale = atol + np.maximum(abs_y, np.abs(y_new)) * rtol
            error_norm = rms(error / error_scale)
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            if rejected and error_norm > 1.0:
                error = filtered(f_all(np.array([t]), (y + error)[:, None])[:, 0] + ze)
                error_norm = rms(error / error_scale)
            if error_norm > 1.0:
                h_abs *= max(MIN_FACTOR, safety * predict_factor(h_abs, h_abs_old, error_norm, error_norm_old))
                rejected = True
                counts["rejected"] += 1
                continue
            break
        counts["steps"] += 1
        fac = min(MAX_FACTOR, safety * predict_factor(h_abs, h_abs_old, error_norm, error_norm_old))
        h_abs_old, error_norm_old = h_start, error_norm
        dense = Dense(t, h, y, z.T @ _P)
        # terminal bounds crossed within the step
        if bound_idx.size:
            g_new = y_new[bound_idx] - bound_val
            crossed = np.flatnonzero(np.sign(g_new) != np.sign(g_old)) if (g_new * g_old <= 0.0).any() else ()
            if len(crossed):
                roots = [optimize.brentq(lambda s, k=k: dense(s)[bound_idx[k]] - bound_val[k], t, t_new,
                                         xtol=4 * _EPS * max(1.0, abs(t_new)))
                         if g_old[k] != 0.0 else t for k in crossed]
                earliest = int(np.argmin(roots))
                event, t_event = int(crossed[earliest]), float(roots[earliest])
            g_old = g_new
        stop = t_event if event is not None else t_new
        k_stop = int(np.searchsorted(t_eval, stop, side="right"))
        if k_stop > k_eval:                      # the outputs within the step, at once
            out_y.append(dense(t_eval[k_eval:k_stop]))
            k_eval = k_stop
        if event is not None:
            break
        previous = dense
        # f and the block at t_new come with the next step's first iteration
        t, y, f, block_start = t_new, y_new, None, None
        h_abs = h_abs * fac

    return RadauRun(t_eval[:k_eval].copy(), np.hstack(out_y) if out_y else np.zeros((n_all, 0)), event, t_event,
                    counts["rhs"], counts["jac"], matrices.levels, counts["steps"], counts["rejected"])


def _filter(step: object, block: np.ndarray, n: int, h: float) -> Callable[[np.ndarray], np.ndarray]:
    """``b ↦ (μ_0/h − J)⁻¹ b`` on the system's states (``J`` at the step's start), ``h/μ_0 b``
    on the passengers'."""
    solve = step.start(block)

    def filtered(b: np.ndarray) -> np.ndarray:
        if b.size == n:
            return solve(b)
        return np.concatenate([solve(b[:n]), b[n:] * (h / _MU_REAL)])
    return filtered
