"""Radau IIA of order 5 for the simulator (method ``"RadauIIA"``, the default).

The method is the three-stage Radau IIA collocation method of Hairer & Wanner
(*Solving Ordinary Differential Equations II*, Sec. IV.8): Newton's iteration on the
stages, the embedded third-order error estimate, the predictive (Gustafsson) step-size
control and the cubic collocation polynomial as dense output, with the constants and
control rules of ``scipy.integrate.Radau`` and, from Hairer's RADAU5, the Newton
stopping rule that lets an iteration end after its first increment on the previous
step's contraction. What differs from ``solve_ivp`` is that the method is made for a
large sparse system of which a few states carry nonlinear terms, switching ones that
stall a simplified Newton iteration (the simulator's; its figures are in
``docs/time-domain.md``):

* the system is semilinear, ``ẏ = A y + g(t) + P φ(Pᵀ y)``
  (:class:`~hiirs.numerics.ode.semilinear.Semilinear`); the linear part's matrices are
  factorised once per step size and kept (:mod:`hiirs.numerics.ode.radau_algebra`), the
  linear part of a step is solved exactly by two sparse solves, and Newton's method runs
  on the ``3|S|`` stage values on ``S`` alone, with ``φ``'s Jacobian at each stage
  afresh at every iteration (:mod:`hiirs.numerics.ode.radau_newton`): the iterates of
  Newton's method on the whole system, at the cost of the nonlinear part and a small
  dense solve;
* step sizes are rounded down to powers of ``2^(1/GRID)`` and the step is that size
  exactly, so that factorisations of one size are found again across the run;
* the nonlinear part is evaluated at the three stages in one call, the first iteration of a step
  with the step's start as a fourth column;
* states that feed nothing back (``passengers``, e.g. quadratures) are
  integrated by the same collocation from the converged stages.

:class:`RadauIIA` has the interface of ``scipy.integrate.OdeSolver`` (``step``,
``dense_output``, ``t``, ``y``, ``status``, ``nfev``, ``njev``, ``nlu``), so that
:func:`hiirs.numerics.ode.driver.drive` steps it as it steps ``solve_ivp``'s methods
(output times, terminal state bounds on the dense output); :func:`radau` is the two
together.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy.integrate import OdeSolver

from hiirs.errors import ConfigError
from hiirs.numerics.ode.driver import Bound, check_max_step, check_tolerances, drive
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

__all__ = ["Bound", "RadauIIA", "RadauRun", "Semilinear", "radau"]

MIN_FACTOR = 0.2
MAX_FACTOR = 10.0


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


class RadauIIA(OdeSolver):
    """Radau IIA (order 5) on ``y' = A y + g(t) + P φ(Pᵀ y)``, as a ``scipy.integrate.OdeSolver``.

    Parameters
    ----------
    system : Semilinear
        The system, of ``n`` states.
    passengers : callable or None
        ``passengers(t, Y) -> (n_p, m)``: the derivatives of ``n_p`` further states that
        depend on the system's states ``Y`` (``(n, m)``) and nothing feeds back from
        (quadratures), or None.
    t0, t_bound : float
        Start and end of the span, ``t_bound > t0``.
    y0 : numpy.ndarray
        ``(n + n_p,)`` state at ``t0``.
    rtol : float
        Relative tolerance (at least ``100 ε``).
    atol : numpy.ndarray
        ``(n + n_p,)`` absolute tolerances.
    max_step : float, optional
        Largest step; default none.
    progress : callable or None, optional
        Called with the end of every step tried.

    Attributes
    ----------
    t, t_old, y, t_bound, direction, n, status, nfev, njev, nlu
        As for ``scipy.integrate.OdeSolver``: ``nfev`` counts right-hand-side columns,
        ``njev`` columns of the nonlinear part's Jacobian, ``nlu`` sparse factorisations.
    n_steps, n_rejected : int
        Accepted and rejected steps.

    Raises
    ------
    ValueError
        For an empty or backward span, a tolerance out of range or a state of the wrong size.
    """

    def __init__(self, system: Semilinear, passengers: Callable[[np.ndarray, np.ndarray], np.ndarray] | None,
                 t0: float, y0: np.ndarray, t_bound: float, *, rtol: float, atol: np.ndarray,
                 max_step: float = np.inf, progress: Callable[[float], None] | None = None) -> None:
        t0, t1 = float(t0), float(t_bound)
        self.y = np.array(y0, dtype=np.float64)
        n_all = self.y.size
        n = int(system.linear.shape[0])
        atol = np.broadcast_to(np.asarray(atol, dtype=np.float64), (n_all,)).copy()
        _check_arguments(t0, t1, rtol, atol, n_all, n, passengers is not None)
        check_max_step(max_step)
        self.t, self.t_old, self.t_bound, self.direction = t0, None, t1, 1.0
        self.n, self.status, self.vectorized = n_all, "running", True
        self.n_steps = self.n_rejected = 0
        self._n, self._system, self._passengers, self._progress = n, system, passengers, progress
        self.rtol, self.atol, self.max_step = rtol, atol, max_step
        self._matrices = IterationMatrices(system.linear, system.indices)
        # the counted parts hold no reference to the solver (no cycle: its factorisations
        # are freed with it)
        self._counts = _Counts(system)
        self._counted = Semilinear(system.linear, system.indices, self._counts.forcing, self._counts.nonlinear)
        with np.errstate(all="ignore"):          # a derivative that overflows: initial_step says so, in one line
            self._f = self.fun(np.array([t0]), self.y[:, None])[:, 0]
        self._h_abs = initial_step(self.fun, t0, self.y, self._f, t1 - t0, max_step, rtol, atol)
        self._h_abs_old = self._error_norm_old = None
        self._newton_tol = max(10.0 * _EPS / rtol, min(0.03, rtol ** 0.5))
        self._faccon = 1.0         # theta/(1 - theta) of the last Newton iteration
        self._block_start = None   # φ's Jacobian at the step's start (with f there)
        self._previous = None      # the previous step's collocation polynomial, for the Newton start
        self._dense = None

    @property
    def nlu(self) -> int:
        """Sparse factorisations so far (a real and a complex one per step size visited)."""
        return self._matrices.levels

    @property
    def nfev(self) -> int:
        """Right-hand-side columns evaluated so far."""
        return self._counts.rhs

    @property
    def njev(self) -> int:
        """Columns of the nonlinear part's Jacobian evaluated so far."""
        return self._counts.jac

    def fun(self, t: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """The whole right-hand side on columns, passengers included (counted).

        Parameters
        ----------
        t : numpy.ndarray
            ``(m,)`` times.
        ys : numpy.ndarray
            ``(n + n_p, m)`` states.

        Returns
        -------
        numpy.ndarray
            ``(n + n_p, m)``.
        """
        self._counts.rhs += t.size
        out = self._system.rhs(t, ys[:self._n])
        return out if self._passengers is None else np.vstack([out, self._passengers(t, ys[:self._n])])

    def _step_impl(self) -> tuple[bool, str | None]:
        t, y, n = self.t, self.y, self._n
        min_step = 10.0 * math.ulp(t)
        h_abs = self._h_abs
        h_start = h_abs                             # the step's first trial, the next "old" step
        if h_abs > self.max_step:
            h_abs, self._h_abs_old, self._error_norm_old = self.max_step, None, None
        elif h_abs < min_step:
            h_abs, self._h_abs_old, self._error_norm_old = min_step, None, None
        rejected = False
        abs_y = np.abs(y)
        scale = self.atol + abs_y * self.rtol
        while True:
            if h_abs < min_step:
                return False, f"step size below the rounding limit at t = {t:.9g} s"
            # the step is the grid size itself (not t_new − t, which differs in the last
            # bits with t: the factorisations of a size would not be found again)
            h = on_grid(h_abs)
            t_new = t + h
            if t_new >= self.t_bound:
                t_new, h = self.t_bound, self.t_bound - t
            h_abs = h
            if self._progress is not None:
                self._progress(t_new)
            trial = self._trial(h, scale[:n])
            if isinstance(trial, str):
                return False, trial
            if trial is None:
                h_abs *= 0.5
                self.n_rejected += 1
                continue
            z, step, n_iter = trial
            y_new = y + z[-1]
            error_norm, safety = self._error(step, z, h, y_new, abs_y, n_iter, rejected)
            if error_norm > 1.0:
                h_abs *= max(MIN_FACTOR, safety * predict_factor(h_abs, self._h_abs_old, error_norm,
                                                                 self._error_norm_old))
                rejected = True
                self.n_rejected += 1
                continue
            break
        self._accept(t_new, h, h_abs, h_start, y_new, z, error_norm, safety)
        return True, None

    def _trial(self, h: float, scale: np.ndarray):
        """Newton's method on a trial step's stages (passengers appended): ``(z, step,
        iterations)``, None if it did not converge, or the message of a failure."""
        t, y, n = self.t, self.y, self._n
        step = self._matrices.step(h)
        # Newton starts from the previous step's polynomial, extrapolated
        z0 = np.zeros((3, self.n)) if self._previous is None else self._previous.extrapolate(h)
        first = self._block_start is None
        newton = collocation(self._counted, t, y[:n], step, h, z0[:, :n], scale, self._newton_tol,
                             self._faccon, first)
        self._faccon = newton.faccon
        if first:
            self._f, self._block_start = newton.f_start, newton.block_start
            if not np.isfinite(self._f).all():
                return f"right-hand side not finite at t = {t:.9g} s"
        if not newton.converged:
            return None
        z = newton.z
        if self._passengers is not None:               # the same collocation, from the stages
            stages = y[:n, None] + z.T
            if self._f.size == n:                      # their rates at the step's start too
                rates = self._passengers(np.concatenate(([t], t + h * _C)), np.column_stack([y[:n], stages]))
                self._f = np.concatenate([self._f, rates[:, 0]])
                if not np.isfinite(self._f).all():
                    return f"right-hand side not finite at t = {t:.9g} s"
                rates = rates[:, 1:]
            else:
                rates = self._passengers(t + h * _C, stages)
            z = np.hstack([z, h * (_A_RADAU @ rates.T)])
        return z, step, newton.iterations

    def _error(self, step, z: np.ndarray, h: float, y_new: np.ndarray, abs_y: np.ndarray, n_iter: int,
               rejected: bool) -> tuple[float, float]:
        """The embedded error estimate's scaled norm, and the safety factor of the step control."""
        ze = (z.T @ _E) / h
        # the error estimate's filter takes the Jacobian at the step's start (none
        # on the passengers: their rows of (μ/h − J)⁻¹ are h/μ)
        filtered = _filter(step, self._block_start, self._n, h)
        error = filtered(self._f + ze)
        error_scale = self.atol + np.maximum(abs_y, np.abs(y_new)) * self.rtol
        error_norm = rms(error / error_scale)
        safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
        if rejected and error_norm > 1.0:
            error = filtered(self.fun(np.array([self.t]), (self.y + error)[:, None])[:, 0] + ze)
            error_norm = rms(error / error_scale)
        return error_norm, safety

    def _accept(self, t_new: float, h: float, h_abs: float, h_start: float, y_new: np.ndarray, z: np.ndarray,
                error_norm: float, safety: float) -> None:
        self.n_steps += 1
        fac = min(MAX_FACTOR, safety * predict_factor(h_abs, self._h_abs_old, error_norm, self._error_norm_old))
        self._h_abs_old, self._error_norm_old = h_start, error_norm
        self._dense = self._previous = Dense(self.t, h, self.y, z.T @ _P)
        # f and the block at t_new come with the next step's first iteration
        self.t, self.y, self._f, self._block_start = t_new, y_new, None, None
        self._h_abs = h_abs * fac

    def _dense_output_impl(self) -> Dense:
        return self._dense


class _Counts:
    """A system's forcing and nonlinear part, counting the columns they evaluate."""

    def __init__(self, system: Semilinear) -> None:
        self.system, self.rhs, self.jac = system, 0, 0

    def nonlinear(self, ys: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        self.jac += ys.shape[1]
        self.rhs += ys.shape[1]
        return self.system.nonlinear(ys)

    def forcing(self, t: np.ndarray) -> np.ndarray:
        if not self.system.indices.size:    # a linear system: its stages are the forcing's
            self.rhs += t.size
        return self.system.forcing(t)


def _check_arguments(t0: float, t1: float, rtol: float, atol: np.ndarray, n_all: int, n: int,
                     passengers: bool) -> None:
    if not t1 > t0:
        raise ConfigError("t_span", (t0, t1), "(t0, t1) with t0 < t1, s")
    check_tolerances(rtol, atol)
    if (n_all <= n) if passengers else (n_all != n):
        raise ValueError(f"y0: {n_all} states, expected the system's {n}"
                         + (" and the passengers'" if passengers else ""))


def radau(system: Semilinear, passengers: Callable[[np.ndarray, np.ndarray], np.ndarray] | None,
          t_span: tuple[float, float], y0: np.ndarray, t_eval: np.ndarray, *, rtol: float,
          atol: np.ndarray, max_step: float, bounds: Sequence[Bound],
          progress: Callable[[float], None] | None) -> RadauRun:
    """Integrate ``y' = A y + g(t) + P φ(Pᵀ y)`` forward over ``t_span`` by :class:`RadauIIA`.

    Parameters
    ----------
    system : Semilinear
        The system, of ``n`` states.
    passengers : callable or None
        As for :class:`RadauIIA`.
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
    solver = RadauIIA(system, passengers, t_span[0], y0, t_span[1], rtol=rtol, atol=atol, max_step=max_step,
                      progress=progress)
    run = drive(solver, t_eval, bounds)
    return RadauRun(run.t, run.y, run.event, run.t_event, run.nfev, run.njev, run.nlu, solver.n_steps,
                    solver.n_rejected)


def _filter(step: object, block: np.ndarray, n: int, h: float) -> Callable[[np.ndarray], np.ndarray]:
    """``b ↦ (μ_0/h − J)⁻¹ b`` on the system's states (``J`` at the step's start), ``h/μ_0 b``
    on the passengers'."""
    solve = step.start(block)

    def filtered(b: np.ndarray) -> np.ndarray:
        if b.size == n:
            return solve(b)
        return np.concatenate([solve(b[:n]), b[n:] * (h / _MU_REAL)])
    return filtered
