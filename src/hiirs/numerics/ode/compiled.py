"""Radau IIA compiled with numba (method ``"RadauIIA-numba"``): the numpy path's algorithm.

:func:`radau_compiled` integrates the semilinear form ``ẏ = A y + g(t) + P φ(Pᵀ y)``
as :func:`hiirs.numerics.ode.radau.radau` does, with the step loop, the Newton iteration,
the error estimate, the step control and the dense output compiled
(:mod:`hiirs.numerics.ode.compiled_loop`), ``φ`` a compiled function (a C pointer of
:data:`SIGNATURE`, e.g. :data:`hiirs.laws.kernels.laws_on_s_pointer`) and ``g(t) = B
u(t) + c`` with ``u`` a periodic piecewise cubic (the road's spline). Each new step
size's matrices are made inside the loop too (:mod:`hiirs.numerics.ode.compiled_slots`:
a compiled sparse LU with diagonal pivots on a pattern analysed once,
:mod:`hiirs.numerics.ode.compiled_sparse`; a factorisation failing its check raises
:class:`PivotFallback`, and the caller takes the numpy path). What stays on the Python
side runs once or rarely: the checks, the symbolic analysis, the starting step
(:func:`~hiirs.numerics.ode.radau_control.initial_step`, on ``system``), a return
every ``PAUSE_EVERY`` steps for the progress display (``SIGNAL_EVERY`` without one: a signal
stops the run there), the progress at the end, and the location of a crossed bound
(``brentq`` on the step's :class:`~hiirs.numerics.ode.radau_newton.Dense`). Passengers (the energy run's
quadratures) are compiled rates too (:mod:`hiirs.numerics.ode.compiled_passengers`),
treated as the numpy path treats them. A system without nonlinear states (every law
linear) runs too: as on the numpy path, its first iterate is the solution. ``AVAILABLE``
is False without numba.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable, Sequence
from dataclasses import dataclass

import numpy as np
from scipy import optimize, sparse

from hiirs.numerics.ode.driver import check_max_step, check_times, check_tolerances
from hiirs.numerics.ode.radau import Bound, RadauRun
from hiirs.numerics.ode.radau_control import EPS, initial_step
from hiirs.numerics.ode.radau_newton import Dense
from hiirs.numerics.ode.semilinear import Semilinear

try:
    import numba  # noqa: F401
    AVAILABLE = True
except ImportError:                               # pragma: no cover - exercised without numba
    AVAILABLE = False

__all__ = ["AVAILABLE", "CompiledForm", "PivotFallback", "radau_compiled"]


class PivotFallback(ArithmeticError):
    """A step size's factorisation with diagonal pivots failed its check: the caller
    takes the numpy path (SuperLU with partial pivoting)."""

#: steps between the loop's returns to Python for a progress display
PAUSE_EVERY = 500
#: steps between its returns without a display: the interpreter's signal handlers run there, so
#: that a Ctrl-C or SIGTERM stops a run at once, not at its end (a return costs about 0.15 ms,
#: measured on the shared two-core machine on 2026-12-25: 0.1 % of a run at this spacing)
SIGNAL_EVERY = 5000


@dataclass(frozen=True, eq=False)
class CompiledForm:
    """The compiled pieces of a :class:`~hiirs.numerics.ode.semilinear.Semilinear` system.

    Parameters
    ----------
    nonlinear : tuple
        ``(function, ints, floats)``: ``function(y_S, ints, floats, φ, J)`` compiled
        (``numba.cfunc``), writing ``φ`` ``(|S|, m)`` and ``J`` ``(m, |S|, |S|)``.
    forcing : tuple
        ``(B (n, 2r), c (n,), table (N, 4, 2r), params)``: ``g(t) = B u(t) + c`` with ``u``
        the road input of the kind and parameters ``params`` and the cubic ``table``
        (:mod:`hiirs.numerics.ode.road_kinds`).
    passengers : tuple or None
        ``(function, ints, floats, n_p)``: the rates of ``n_p`` passengers, ``function``
        of :data:`hiirs.numerics.ode.compiled_passengers.SIGNATURE`; None for none.
    """

    nonlinear: tuple
    forcing: tuple
    passengers: tuple | None = None


def _check(system: Semilinear, t_span: tuple, y0: np.ndarray, t_eval: np.ndarray, rtol: float,
           atol: np.ndarray, max_step: float, n_p: int) -> None:
    """``radau``'s argument checks (``y0`` with the ``n_p`` passengers)."""
    check_times(t_eval, float(t_span[0]), float(t_span[1]))
    check_tolerances(rtol, atol)
    check_max_step(max_step)
    if y0.size != system.linear.shape[0] + n_p:
        raise ValueError(f"y0: {y0.size} states, expected the system's {system.linear.shape[0]} and {n_p} more")


def _event(bounds: Sequence[Bound], t: float, t_new: float, h: float, y: np.ndarray, q: np.ndarray,
           g_old: np.ndarray, y_new: np.ndarray) -> tuple[int, float, Dense]:
    """The earliest bound crossed within the step, located as ``radau`` locates it."""
    bound_idx = np.array([b.index for b in bounds], dtype=np.intp)
    bound_val = np.array([b.value for b in bounds], dtype=np.float64)
    dense = Dense(t, h, y, q)
    g_new = y_new[bound_idx] - bound_val
    crossed = np.flatnonzero(np.sign(g_new) != np.sign(g_old))
    roots = [optimize.brentq(lambda s, k=k: dense(s)[bound_idx[k]] - bound_val[k], t, t_new,
                             xtol=4 * EPS * max(1.0, abs(t_new)))
             if g_old[k] != 0.0 else t for k in crossed]
    earliest = int(np.argmin(roots))
    return int(crossed[earliest]), float(roots[earliest]), dense


def _writable(items: tuple) -> tuple:
    """The arrays of ``items`` contiguous and writable (copies where not; the rest as they
    are), so that the compiled loop sees one signature whatever the caller's arrays are:
    numba types a read-only array apart and would compile the whole loop again for it."""
    return tuple(np.require(a, requirements=("C", "W")) if isinstance(a, np.ndarray) else a for a in items)


def _forcing_arrays(forcing: tuple) -> tuple:
    """The compiled loop's forcing: ``(B, c, table, params)`` (the road input's kind, its
    parameters and cubic table: :mod:`hiirs.numerics.ode.road_kinds`) and ``B``'s nonzeros
    by rows (pointers, columns, values)."""
    b, c, table, params = forcing
    b_rows = sparse.csr_matrix(b)
    b_rows.sort_indices()
    return (b, c, np.ascontiguousarray(table, dtype=np.float64), np.asarray(params, dtype=np.float64),
            b_rows.indptr.astype(np.int64), b_rows.indices.astype(np.int64), b_rows.data.astype(np.float64))


def radau_compiled(system: Semilinear, form: CompiledForm, t_span: tuple[float, float], y0: np.ndarray,
                   t_eval: np.ndarray, *, rtol: float, atol: np.ndarray, max_step: float,
                   bounds: Sequence[Bound], progress: Callable[[float], None] | None) -> RadauRun:
    """:func:`hiirs.numerics.ode.radau.radau` with the step loop compiled.

    Parameters
    ----------
    system : Semilinear
        The system, of ``n`` states (its ``rhs`` gives the starting step).
    form : CompiledForm
        Its nonlinear part, forcing and passengers, compiled.
    t_span : tuple of float
        ``(t0, t1)``, ``t1 > t0``.
    y0 : numpy.ndarray
        ``(n + n_p,)`` state at ``t0``, passengers last.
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
        Called with the time reached every ``PAUSE_EVERY`` steps.

    Returns
    -------
    RadauRun
        As :func:`~hiirs.numerics.ode.radau.radau`'s, counts included.

    Raises
    ------
    RuntimeError
        When the step size falls below the rounding limit or the right-hand side is not finite.
    ValueError
        For the arguments :func:`~hiirs.numerics.ode.radau.radau` refuses.
    """
    from hiirs.numerics.ode import compiled_loop as loop
    from hiirs.numerics.ode.compiled_slots import Slots
    from hiirs.numerics.ode.compiled_passengers import no_passengers, passenger_rates
    from hiirs.numerics.ode.compiled_sparse import analyse

    t0, t1 = float(t_span[0]), float(t_span[1])
    y = np.array(y0, dtype=np.float64)
    n, n_all = system.linear.shape[0], y.size
    pas = form.passengers or (no_passengers, np.zeros(0, dtype=np.int64), np.zeros(0), 0)
    law, pas = _writable(form.nonlinear), _writable(pas[:3]) + (pas[3],)
    atol = np.broadcast_to(np.asarray(atol, dtype=np.float64), (n_all,)).copy()
    t_eval = np.require(t_eval, np.float64, ("C", "W"))
    _check(system, t_span, y, t_eval, rtol, atol, max_step, pas[3])
    a = sparse.csc_matrix(system.linear, dtype=np.float64)
    csr = sparse.csr_matrix(a)
    lin = (csr.indptr.astype(np.int64), csr.indices.astype(np.int64), csr.data.astype(np.float64))
    frc = _writable(_forcing_arrays(form.forcing))
    outer = np.require(system.indices, np.int64, ("C", "W"))
    slots = Slots(analyse(a), n, outer.size)
    n_rhs = 0

    def f_all(tt: np.ndarray, ys: np.ndarray) -> np.ndarray:
        nonlocal n_rhs
        n_rhs += tt.size
        out = system.rhs(tt, ys[:n])
        if n_all == n:
            return out
        with warnings.catch_warnings():
            warnings.filterwarnings("ignore", message="First-class function type feature is experimental")
            rates = passenger_rates(pas[:3], frc, pas[3], np.asarray(tt, dtype=np.float64),
                                    np.ascontiguousarray(ys[:n], dtype=np.float64))
        return np.vstack([out, rates])

    f, h_abs = _start(f_all, t0, y, t1, max_step, rtol, atol)
    fs = np.full(16, np.nan)
    fs[[loop.F_T, loop.F_T1, loop.F_H_ABS, loop.F_FACCON, loop.F_RTOL, loop.F_MAX_STEP]] = (
        t0, t1, h_abs, 1.0, rtol, max_step)
    fs[loop.F_NEWTON_TOL] = max(10.0 * EPS / rtol, min(0.03, rtol ** 0.5))
    ist = np.zeros(16, dtype=np.int64)
    ist[loop.I_RHS] = n_rhs
    ist[loop.I_PAUSE_EVERY] = PAUSE_EVERY if progress is not None else SIGNAL_EVERY
    out = np.zeros((n_all, t_eval.size))
    if t_eval.size and t_eval[0] == t0:
        out[:, 0] = y
        ist[loop.I_K_EVAL] = 1
    bound_idx = np.array([bd.index for bd in bounds], dtype=np.int64)
    bound_val = np.array([bd.value for bd in bounds], dtype=np.float64)
    s = outer.size
    state = (y, f, np.zeros((s, s)), np.zeros((n_all, 3)), np.zeros((n_all, 3)), np.zeros(n_all),
             y[bound_idx] - bound_val)
    work = _work_arrays(loop, n, s, n_all, frc[2].shape[2])
    event = t_event = None
    while True:
        status = _advance(loop, law, pas[:3], lin, frc, slots, outer, atol, t_eval, out, bound_idx, bound_val,
                          state, fs, ist, work)
        if status != loop.PAUSE:
            break
        if progress is not None:
            progress(float(fs[loop.F_T]))
    t = float(fs[loop.F_T])
    if status == loop.DONE and progress is not None:   # the end reached: the display's last line
        progress(t)
    if status == loop.EVENT:
        event, t_event, dense = _event(bounds, t, float(fs[loop.F_T_NEW]), float(fs[loop.F_H]), y.copy(),
                                       state[4].copy(), state[6], state[5])
        k0 = int(ist[loop.I_K_EVAL])
        k_stop = int(np.searchsorted(t_eval, t_event, side="right"))
        if k_stop > k0:
            out[:, k0:k_stop] = dense(t_eval[k0:k_stop])
        ist[loop.I_K_EVAL] = max(k0, k_stop)
    elif status in (loop.FAIL_STEP, loop.FAIL_FINITE):
        what = "step size below the rounding limit" if status == loop.FAIL_STEP else "right-hand side not finite"
        raise RuntimeError(f"{what} at t = {t:.9g} s")
    elif status == loop.FAIL_SINGULAR:
        raise np.linalg.LinAlgError("singular iteration matrix at a step's start")
    elif status == loop.FAIL_PIVOT:
        raise PivotFallback(f"a factorisation with diagonal pivots failed its check at t = {t:.9g} s")
    k_eval = int(ist[loop.I_K_EVAL])
    return RadauRun(t_eval[:k_eval].copy(), out[:, :k_eval], event, t_event, int(ist[loop.I_RHS]),
                    int(ist[loop.I_JAC]), int(ist[loop.I_LU]), int(ist[loop.I_STEPS]), int(ist[loop.I_REJECTS]))


def _work_arrays(loop: object, n: int, s: int, n_all: int, r2: int) -> tuple:
    """The loop's work arrays, held by the caller for the whole run: the loop borrows them
    (:func:`~hiirs.numerics.ode.compiled_loop.borrowed`), so they must outlive every call."""
    return (loop.workspace(n, s), loop.attempt_arrays(n, s, n_all, r2), np.empty(n_all), np.empty(n_all),
            np.empty((n_all, 3)))


def _start(f_all: Callable, t0: float, y: np.ndarray, t1: float, max_step: float, rtol: float,
           atol: np.ndarray) -> tuple[np.ndarray, float]:
    """The derivative at the start and the starting step (a derivative that overflows is
    :func:`~hiirs.numerics.ode.radau_control.initial_step`'s one-line error, without numpy's warnings)."""
    with np.errstate(all="ignore"):
        f = f_all(np.array([t0]), y[:, None])[:, 0]
    return f, initial_step(f_all, t0, y, f, t1 - t0, max_step, rtol, atol)


def _advance(loop: object, law: tuple, pas: tuple, lin: tuple, frc: tuple, slots: object, outer: np.ndarray,
             atol: np.ndarray, t_eval: np.ndarray, out: np.ndarray, bound_idx: np.ndarray,
             bound_val: np.ndarray, state: tuple, fs: np.ndarray, ist: np.ndarray, work: tuple) -> int:
    """One call of the compiled loop (until it returns); numba's notice that passing the
    laws as a compiled function is an experimental feature is not shown."""
    with warnings.catch_warnings():
        warnings.filterwarnings("ignore", message="First-class function type feature is experimental")
        return int(loop.advance(law, pas, lin, frc, slots.real, slots.complex, slots.dense, slots.constants,
                                slots.keys, slots.used, outer, atol, t_eval, out, bound_idx, bound_val, *state, fs, ist,
                                work))
