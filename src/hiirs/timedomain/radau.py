"""Radau IIA of order 5 for the simulator (method ``"RadauIIA"``, the default).

The method is the three-stage Radau IIA collocation method of Hairer & Wanner
(*Solving Ordinary Differential Equations II*, Sec. IV.8): the simplified Newton
iteration on the transformed stages, the embedded third-order error estimate, the
predictive (Gustafsson) step-size control and the cubic collocation polynomial as dense
output, with the constants and control rules of ``scipy.integrate.Radau`` and, from
Hairer's RADAU5, the Newton stopping rule that lets an iteration end after its first
increment on the previous step's contraction. What differs from ``solve_ivp`` is the
cost of a step for the simulator's system, 161 states of which ten carry the nonlinear
laws:

* the iteration matrices ``c I − J`` (:mod:`hiirs.timedomain.radau_algebra`) come from
  a :class:`SplitJacobian`: the constant part is factorised once per step size and
  kept, the nonlinear block enters by the Woodbury identity, so a new Jacobian after
  every step costs a 10 × 10 solve;
* step sizes are rounded down to powers of ``2^(1/GRID)`` and the step is that size
  exactly, so that factorisations of one size are found again across the run;
* the three stages of a Newton iteration are evaluated in one call of a right-hand
  side vectorised over columns (``fun(t, Y)`` with ``t`` of shape ``(m,)`` and ``Y``
  of shape ``(n, m)``), the first iteration of a step with the derivative at the step's
  start as a fourth column;
* terminal events are state bounds ``y_k = b``, located on the dense output.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import optimize

from hiirs.timedomain.radau_algebra import SplitJacobian, algebra_for
from hiirs.timedomain.radau_control import EPS as _EPS
from hiirs.timedomain.radau_control import initial_step, on_grid, predict_factor, rms

__all__ = ["Bound", "RadauRun", "SplitJacobian", "radau"]

_S6 = 6.0 ** 0.5
#: collocation nodes
_C = np.array([(4.0 - _S6) / 10.0, (4.0 + _S6) / 10.0, 1.0])
#: error estimate weights
_E = np.array([-13.0 - 7.0 * _S6, -13.0 + 7.0 * _S6, -1.0]) / 3.0
#: eigenvalues of the inverse of the method's matrix: one real, one complex pair
_MU_REAL = 3.0 + 3.0 ** (2.0 / 3.0) - 3.0 ** (1.0 / 3.0)
_MU_COMPLEX = (3.0 + 0.5 * (3.0 ** (1.0 / 3.0) - 3.0 ** (2.0 / 3.0))
               - 0.5j * (3.0 ** (5.0 / 6.0) + 3.0 ** (7.0 / 6.0)))
#: the transformation that block-diagonalises it, and its inverse
_T = np.array([[0.09443876248897524, -0.14125529502095421, 0.03002919410514742],
               [0.25021312296533332, 0.20412935229379994, -0.38294211275726192],
               [1.0, 1.0, 0.0]])
_TI = np.array([[4.17871859155190428, 0.32768282076106237, 0.52337644549944951],
                [-4.17871859155190428, -0.32768282076106237, 0.47662355450055044],
                [0.50287263494578682, -2.57192694985560522, 0.59603920482822492]])
#: the inverse Radau matrix in the W coordinates, in real block form: ``μ`` on the
#: real stage, ``(Re, Im)`` of ``(α + iβ)(w1 + i w2)`` on the complex pair
_LAM = np.array([[_MU_REAL, 0.0, 0.0],
                 [0.0, _MU_COMPLEX.real, -_MU_COMPLEX.imag],
                 [0.0, _MU_COMPLEX.imag, _MU_COMPLEX.real]])
_TI_T = np.ascontiguousarray(_TI.T)
#: dense output: the collocation polynomial's coefficients from the stages
_P = np.array([[13.0 / 3.0 + 7.0 * _S6 / 3.0, -23.0 / 3.0 - 22.0 * _S6 / 3.0, 10.0 / 3.0 + 5.0 * _S6],
               [13.0 / 3.0 - 7.0 * _S6 / 3.0, -23.0 / 3.0 + 22.0 * _S6 / 3.0, 10.0 / 3.0 - 5.0 * _S6],
               [1.0 / 3.0, -8.0 / 3.0, 10.0 / 3.0]])

NEWTON_MAXITER = 6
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
        Right-hand-side columns evaluated, Jacobians, iteration-matrix factorisations
        (real and complex counted apart; for a split Jacobian the small dense solves, the
        sparse factorisations being one per step size), accepted and rejected steps.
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


def radau(fun: Callable[[np.ndarray, np.ndarray], np.ndarray], jac: Callable[[float, np.ndarray], object],
          t_span: tuple[float, float], y0: np.ndarray, t_eval: np.ndarray, *, rtol: float,
          atol: np.ndarray, newton_early_stop: bool, max_step: float = np.inf, bounds: Sequence[Bound] = (),
          progress: Callable[[float], None] | None = None) -> RadauRun:
    """Integrate ``y' = fun(t, y)`` forward over ``t_span`` by Radau IIA (order 5).

    Parameters
    ----------
    fun : callable
        ``fun(t, Y) -> (n, m)`` with ``t`` of shape ``(m,)`` and ``Y`` of shape ``(n, m)``:
        the right-hand side at ``m`` points at once.
    jac : callable
        ``jac(t, y)``: the Jacobian as a sparse matrix (or an array). Its structure may
        change between calls (a new pattern is then built); calls with the same
        structure reuse the pattern.
    t_span : tuple of float
        ``(t0, t1)``, ``t1 > t0``.
    y0 : numpy.ndarray
        ``(n,)`` state at ``t0``.
    t_eval : numpy.ndarray
        Increasing output times within ``t_span``.
    rtol : float
        Relative tolerance (at least ``100 ε``).
    atol : numpy.ndarray
        ``(n,)`` absolute tolerances.
    newton_early_stop : bool
        Let the Newton iteration stop after its first increment on the previous step's
        contraction (Hairer's RADAU5). It needs every state in the convergence norm: a
        state whose tolerance is too large to be seen there (a quadrature of the energy
        run) would keep the first increment's error; False waits for a second one.
    max_step : float
        Largest step.
    bounds : sequence of Bound
        Terminal events.
    progress : callable, optional
        Called with the latest time of every right-hand-side call.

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
    n = y.size
    atol = np.broadcast_to(np.asarray(atol, dtype=np.float64), (n,)).copy()
    t_eval = np.asarray(t_eval, dtype=np.float64)
    if not t1 > t0:
        raise ValueError(f"t_span: {t_span!r}, expected t0 < t1")
    if t_eval.ndim != 1 or np.any(np.diff(t_eval) <= 0) or (t_eval.size and (t_eval[0] < t0 or t_eval[-1] > t1)):
        raise ValueError("t_eval: expected increasing times within t_span")
    if not rtol >= 100 * _EPS or np.any(atol < 0):
        raise ValueError(f"rtol = {rtol!r}: expected at least {100 * _EPS:.3g} (and atol >= 0)")
    counts = {"rhs": 0, "jac": 0, "lu": 0, "steps": 0, "rejected": 0}

    def f_cols(t: np.ndarray, ys: np.ndarray) -> np.ndarray:
        counts["rhs"] += t.size
        if progress is not None:
            progress(float(t.max()))
        return fun(t, ys)

    algebra = algebra_for(jac, n)

    def jacobian(t: float, yy: np.ndarray) -> None:
        counts["jac"] += 1
        algebra.update(t, yy)

    def factor(c: complex) -> object:
        counts["lu"] += 1
        return algebra.factor(c)

    out_y = []
    k_eval = 0
    if t_eval.size and t_eval[0] == t0:
        out_y.append(y.copy()[:, None])
        k_eval = 1
    bound_idx = np.array([b.index for b in bounds], dtype=np.intp)
    bound_val = np.array([b.value for b in bounds], dtype=np.float64)
    g_old = y[bound_idx] - bound_val

    t = t0
    f = f_cols(np.array([t]), y[:, None])[:, 0]
    h_abs = initial_step(f_cols, t, y, f, t1 - t0, max_step, rtol, atol)
    h_abs_old = error_norm_old = None
    newton_tol = max(10.0 * _EPS / rtol, min(0.03, rtol ** 0.5))
    faccon = 1.0             # theta/(1 - theta) of the last Newton iteration
    jacobian(t, y)
    current_jac = True
    lu_real = lu_complex = None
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
            # Newton starts from the previous step's polynomial, extrapolated
            z0 = np.zeros((3, n)) if previous is None else (previous(t + h * _C) - y[:, None]).T
            converged = False
            while not converged:
                if lu_real is None or lu_complex is None:
                    lu_real = factor(_MU_REAL / h)
                    lu_complex = factor(_MU_COMPLEX / h)
                converged, n_iter, z, rate, faccon, f_start = _collocation(
                    f_cols, t, y, h, z0, scale, newton_tol, lu_real, lu_complex, faccon, newton_early_stop, f is None)
                if f is None:
                    f = f_start
                    if not np.all(np.isfinite(f)):
                        raise RuntimeError(f"right-hand side not finite at t = {t:.9g} s")
                if not converged:
                    if current_jac:
                        break
                    jacobian(t, y)
                    current_jac = True
                    lu_real = lu_complex = None
            if not converged:
                h_abs *= 0.5
                lu_real = lu_complex = None
                counts["rejected"] += 1
                continue
            y_new = y + z[-1]
            ze = (z.T @ _E) / h
            error = lu_real.solve(f + ze)
            error_scale = atol + np.maximum(abs_y, np.abs(y_new)) * rtol
            error_norm = rms(error / error_scale)
            safety = 0.9 * (2 * NEWTON_MAXITER + 1) / (2 * NEWTON_MAXITER + n_iter)
            if rejected and error_norm > 1.0:
                error = lu_real.solve(f_cols(np.array([t]), (y + error)[:, None])[:, 0] + ze)
                error_norm = rms(error / error_scale)
            if error_norm > 1.0:
                h_abs *= max(MIN_FACTOR, safety * predict_factor(h_abs, h_abs_old, error_norm, error_norm_old))
                lu_real = lu_complex = None
                rejected = True
                counts["rejected"] += 1
                continue
            break
        counts["steps"] += 1
        # a cheap Jacobian (a small block) is taken afresh after every step: fewer Newton
        # iterations; otherwise only when the iteration converged slowly
        recompute_jac = algebra.cheap or (n_iter > 2 and rate is not None and rate > 1e-3)
        fac = min(MAX_FACTOR, safety * predict_factor(h_abs, h_abs_old, error_norm, error_norm_old))
        if not recompute_jac and fac < 1.2:
            fac = 1.0
        else:
            lu_real = lu_complex = None
        if recompute_jac:
            jacobian(t_new, y_new)
            current_jac = True
        else:
            current_jac = False
        h_abs_old, error_norm_old = h_start, error_norm
        dense = _Dense(t, h, y, z.T @ _P)
        # terminal bounds crossed within the step
        if bound_idx.size:
            g_new = y_new[bound_idx] - bound_val
            crossed = np.flatnonzero(np.sign(g_new) != np.sign(g_old)) if (g_new * g_old <= 0.0).any() else ()
            if len(crossed):
                roots = [optimize.brentq(lambda s, k=k: dense(s)[bound_idx[k]] - bound_val[k], t, t_new,
                                         xtol=4 * _EPS * max(1.0, abs(t_new)))
                         if g_old[k] != 0.0 else t for k in crossed]
                first = int(np.argmin(roots))
                event, t_event = int(crossed[first]), float(roots[first])
            g_old = g_new
        stop = t_event if event is not None else t_new
        k_stop = int(np.searchsorted(t_eval, stop, side="right"))
        if k_stop > k_eval:                      # the outputs within the step, at once
            out_y.append(dense(t_eval[k_eval:k_stop]))
            k_eval = k_stop
        if event is not None:
            break
        previous = dense
        t, y, f = t_new, y_new, None        # f at t_new comes with the next step's first iteration
        h_abs = h_abs * fac

    return RadauRun(t_eval[:k_eval].copy(), np.hstack(out_y) if out_y else np.zeros((n, 0)), event, t_event,
                    counts["rhs"], counts["jac"], counts["lu"], counts["steps"], counts["rejected"])


class _Dense:
    """The step's collocation polynomial ``y(t) = y_old + Q [x, x², x³]``, ``x = (t − t_old)/h``."""

    def __init__(self, t_old: float, h: float, y_old: np.ndarray, q: np.ndarray) -> None:
        self.t_old, self.h, self.y_old, self.q = t_old, h, y_old, q

    def __call__(self, t: float | np.ndarray) -> np.ndarray:
        """``(n,)`` at a time, ``(n, m)`` at ``m`` times."""
        x = (np.asarray(t, dtype=np.float64) - self.t_old) / self.h
        if x.ndim == 0:
            xf = float(x)
            return self.q @ np.array([xf, xf * xf, xf * xf * xf]) + self.y_old
        powers = np.empty((3,) + x.shape)
        powers[0] = x
        np.multiply(x, x, out=powers[1])
        np.multiply(powers[1], x, out=powers[2])
        return self.q @ powers + self.y_old[:, None]


def _collocation(fun: Callable, t: float, y: np.ndarray, h: float, z0: np.ndarray, scale: np.ndarray,
                 tol: float, lu_real: object, lu_complex: object, faccon: float, early_stop: bool,
                 with_start: bool) -> tuple[bool, int, np.ndarray, float | None, float, np.ndarray | None]:
    """The simplified Newton iteration on the transformed stages, with RADAU5's stopping rule.

    The contraction ``θ`` of the iteration is estimated from successive increments
    (their geometric mean from the third on) and the iteration stops when
    ``θ/(1 − θ) ‖ΔW‖ ≤ tol``. Before ``θ`` is known, the factor ``θ/(1 − θ)`` of the
    previous step stands for it (``faccon``, relaxed by the power 0.8 as in Hairer's
    RADAU5), so that a step whose first increment is already small ends after one
    iteration (``early_stop``; otherwise after two at least). The iteration fails when
    ``θ ≥ 0.99``, when the remaining iterations cannot reach the tolerance at the present
    ``θ``, or when the right-hand side is not finite. With ``with_start`` the first call
    of ``fun`` also evaluates ``fun(t, y)``.

    Returns
    -------
    converged, iterations, Z, θ (None after one iteration), faccon, ``fun(t, y)`` (or None)
    """
    lam_t = _LAM.T / h
    w = _TI @ z0
    z = z0
    times = t + h * _C
    dw = np.empty_like(w)
    faccon = max(faccon, _EPS) ** 0.8
    dw_norm_old = theta = thq_old = f_start = None
    k = 0
    for k in range(NEWTON_MAXITER):
        if with_start and k == 0:
            f4 = fun(np.concatenate([[t], times]), np.column_stack([y, y[:, None] + z.T]))
            f, f_start = f4[:, 1:], f4[:, 0]
        else:
            f = fun(times, y[:, None] + z.T)          # (n, 3)
        # the transformed residuals: column 0 real, columns 1-2 the complex pair
        r = f @ _TI_T - w.T @ lam_t
        f_complex = np.ascontiguousarray(r[:, 1:]).view(np.complex128)[:, 0]
        dw[0] = lu_real.solve(r[:, 0])
        dw[1:] = lu_complex.solve(f_complex).view(np.float64).reshape(-1, 2).T
        dw_norm = rms(dw / scale)
        if not math.isfinite(dw_norm):
            return False, k + 1, z, theta, faccon, f_start
        if dw_norm_old is not None:
            thq = dw_norm / dw_norm_old
            theta = thq if thq_old is None else math.sqrt(thq * thq_old)
            thq_old = thq
            if theta >= 0.99:
                return False, k + 1, z, theta, faccon, f_start
            faccon = theta / (1.0 - theta)
            if faccon * dw_norm * theta ** (NEWTON_MAXITER - 1 - k) > tol:   # would not converge in time
                return False, k + 1, z, theta, faccon, f_start
        dw_norm_old = max(dw_norm, _EPS)
        w += dw
        z = _T @ w
        if faccon * dw_norm <= tol and (k > 0 or early_stop):
            return True, k + 1, z, theta, faccon, f_start
    return False, k + 1, z, theta, faccon, f_start
