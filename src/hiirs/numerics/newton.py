"""Newton's method on a nonlinear eigenvalue problem ``T(s) x = 0``, many starts at once.

The unknowns of one eigenpair are ``(x, s)`` with the normalisation ``w^H x = 1`` (``w``
the unit start vector), so that each step solves the bordered system

    [[T(s), T'(s) x], [w^H, 0]] [dx; ds] = -[T(s) x; w^H x - 1].

The matrix and its derivative come from a callable (:func:`cauchy_derivative` or
:func:`forward_derivative` make one from ``T`` alone); the starts are a stack of any
shape. The converged pairs are judged by the relative residual

    residual(s) = sigma_min(T(s)) / (||T(s)||_2 + max(|s|, 1) ||T'(s)||_2)

(:func:`residuals`): the second term keeps the measure meaningful for 1x1 and diagonal
problems, where ``sigma_min = ||T||`` everywhere; ``max(|s|, 1)`` floors the scale of
``s`` at its unit.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np

__all__ = ["cauchy_derivative", "forward_derivative", "residuals", "newton_eigenpairs",
           "CAUCHY_POINTS", "DERIVATIVE_RADIUS", "FORWARD_STEP"]

#: Points on the small circle of the Cauchy-integral derivative.
CAUCHY_POINTS = 16
#: Radius of that circle relative to ``max(|s|, 1)`` (further capped by known poles).
DERIVATIVE_RADIUS = 1e-4
#: Step of the forward-difference derivative relative to ``max(|s|, 1)``.
FORWARD_STEP = 1e-7

MatrixFunction = Callable[[np.ndarray], np.ndarray]
#: ``s -> (T(s), T'(s))``, shapes ``S -> S + (n, n)`` twice
Evaluate = Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]


def _radius(s: np.ndarray, poles: np.ndarray, rel: float) -> np.ndarray:
    rho = rel * np.maximum(np.abs(s), 1.0)
    if poles.size:
        d = np.min(np.abs(s[:, None] - poles[None, :]), axis=1)
        rho = np.minimum(rho, 0.1 * np.maximum(d, 1e-300))
    return rho


def cauchy_derivative(matrix: MatrixFunction, s: np.ndarray, *, poles: np.ndarray | None = None,
                      radius: float = DERIVATIVE_RADIUS) -> tuple[np.ndarray, np.ndarray]:
    """``T(s)`` and ``T'(s)`` in one vectorised call, ``T'`` by a Cauchy integral.

    ``T'`` is ``(1/2 pi i) \\oint T(z)/(z - s)^2 dz`` on a circle of
    :data:`CAUCHY_POINTS` points and radius ``radius * max(|s|, 1)``, capped at 0.1 times
    the distance to the nearest known pole.

    Parameters
    ----------
    matrix : callable
        ``(k,) -> (k, n, n)``.
    s : numpy.ndarray of complex, shape (k,)
    poles : numpy.ndarray of complex, shape (p,), optional
        Known poles of ``T``; default None (none known).
    radius : float, optional
        Relative circle radius; default :data:`DERIVATIVE_RADIUS`.

    Returns
    -------
    T : numpy.ndarray, shape (k, n, n)
    dT : numpy.ndarray, shape (k, n, n)
    """
    s = np.asarray(s, dtype=complex).ravel()
    p = np.asarray(poles if poles is not None else (), dtype=complex).ravel()
    rho = _radius(s, p, radius)
    m = CAUCHY_POINTS
    e = np.exp(2j * np.pi * np.arange(m) / m)
    z = (s[:, None] + rho[:, None] * e[None, :]).ravel()
    allb = np.asarray(matrix(np.concatenate([s, z])), dtype=complex)
    k = s.size
    b = allb[:k]
    bz = allb[k:].reshape(k, m, *allb.shape[1:])
    db = np.einsum("kmij,m->kij", bz, np.conj(e)) / (m * rho[:, None, None])
    return b, db


def forward_derivative(matrix: MatrixFunction, s: np.ndarray, *,
                       step: float = FORWARD_STEP) -> tuple[np.ndarray, np.ndarray]:
    """``T(s)`` and a forward difference ``T'(s)``, step ``step * max(|s|, 1)``.

    Parameters
    ----------
    matrix : callable
        ``s (k,) + D -> (k,) + D + (n, n)``: points stacked on the first axis.
    s : numpy.ndarray of complex, shape (k,) + D
    step : float, optional
        Relative step; default :data:`FORWARD_STEP`.

    Returns
    -------
    T, dT : numpy.ndarray, shape (k,) + D + (n, n)
    """
    h = step * np.maximum(np.abs(s), 1.0)
    bb = matrix(np.concatenate([s, s + h]))
    m = s.shape[0]
    return bb[:m], (bb[m:] - bb[:m]) / h[..., None, None]


def residuals(b: np.ndarray, db: np.ndarray, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Relative residuals and null vectors from ``T(s)`` and ``T'(s)``.

    Parameters
    ----------
    b, db : numpy.ndarray, shape S + (n, n)
        Any stack shape ``S``.
    s : numpy.ndarray, shape S

    Returns
    -------
    res : numpy.ndarray of float, shape S
        See the module docstring for the definition.
    vecs : numpy.ndarray of complex, shape S + (n,)
        Unit right singular vectors of the smallest singular value.
    """
    _, sv, vh = np.linalg.svd(b)
    nb = sv[..., 0]
    ndb = np.linalg.norm(db, ord=2, axis=(-2, -1))
    denom = nb + np.maximum(np.abs(s), 1.0) * ndb
    with np.errstate(invalid="ignore", divide="ignore"):
        res = np.where(denom > 0, sv[..., -1] / denom, np.inf)
    return res, np.conj(vh[..., -1, :])


def _solve_stack(jac: np.ndarray, rhs: np.ndarray) -> np.ndarray:
    """Solve a stack of systems; a singular one by least squares, not the others."""
    try:
        return np.linalg.solve(jac, rhs[..., None])[..., 0]
    except np.linalg.LinAlgError:
        out = np.empty_like(rhs)
        for idx in np.ndindex(rhs.shape[:-1]):
            try:
                out[idx] = np.linalg.solve(jac[idx], rhs[idx])
            except np.linalg.LinAlgError:
                out[idx] = np.linalg.lstsq(jac[idx], rhs[idx], rcond=None)[0]
        return out


def _bordered_step(b: np.ndarray, db: np.ndarray, v: np.ndarray, w: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """One Newton step ``[dx; ds]`` on the bordered system; zero where it is not finite."""
    n = v.shape[-1]
    jac = np.zeros(v.shape[:-1] + (n + 1, n + 1), dtype=complex)
    jac[..., :n, :n] = b
    jac[..., :n, n] = np.einsum("...ij,...j->...i", db, v)
    jac[..., n, :n] = np.conj(w)
    rhs = np.concatenate([-np.einsum("...ij,...j->...i", b, v),
                          (1.0 - np.einsum("...i,...i->...", np.conj(w), v))[..., None]], axis=-1)
    step = _solve_stack(jac, rhs)
    ok = np.all(np.isfinite(step), axis=-1)
    step[~ok] = 0.0
    return step, ok


def _finite(b: np.ndarray, db: np.ndarray) -> np.ndarray:
    return np.all(np.isfinite(b), axis=(-2, -1)) & np.all(np.isfinite(db), axis=(-2, -1))


def _each(evaluate: Evaluate, s: np.ndarray, v: np.ndarray, w: np.ndarray, max_iter: int,
          step_tol: float) -> None:
    """Iterate each start on its own (in place) until its step is small or stalls."""
    k, n = v.shape
    active = np.ones(k, dtype=bool)
    prev = np.full(k, np.inf)
    for _ in range(int(max_iter)):
        idx = np.flatnonzero(active)
        if idx.size == 0:
            break
        b, db = evaluate(s[idx])
        finite = _finite(b, db)
        if not finite.all():
            active[idx[~finite]] = False
            idx, b, db = idx[finite], b[finite], db[finite]
            if idx.size == 0:
                break
        step, ok = _bordered_step(b, db, v[idx], w[idx])
        v[idx] = v[idx] + step[:, :n]
        s[idx] = s[idx] + step[:, n]
        ds = np.abs(step[:, n])
        scale = np.maximum(np.abs(s[idx]), 1.0)
        small = ds <= step_tol * scale
        # stagnation at round-off level: the step no longer shrinks
        stalled = (ds < 1e-9 * scale) & (ds >= 0.9 * prev[idx])
        prev[idx] = ds
        active[idx[small | stalled | ~ok]] = False


def _joint(evaluate: Evaluate, s: np.ndarray, v: np.ndarray, w: np.ndarray, max_iter: int,
           step_tol: float) -> None:
    """Iterate every start (in place) until all steps are small."""
    n = v.shape[-1]
    for _ in range(int(max_iter)):
        b, db = evaluate(s)
        step, _ = _bordered_step(b, db, v, w)
        v += step[..., :n]
        s += step[..., n]
        if np.all(np.abs(step[..., n]) <= step_tol * np.maximum(np.abs(s), 1.0)):
            break


def newton_eigenpairs(evaluate: Evaluate, s0: np.ndarray, v0: np.ndarray, *, max_iter: int,
                      step_tol: float = 1e-14, each: bool = True) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton's method on ``[T(s) x; w^H x - 1] = 0`` from a stack of starts.

    The iteration goes on after the residual is small until the eigenvalue step is below
    ``step_tol * max(|s|, 1)`` (so that a multiple eigenvalue, where Newton's method
    converges linearly, still reaches full accuracy) or ``max_iter`` is reached.

    Parameters
    ----------
    evaluate : callable
        ``s -> (T(s), T'(s))``: ``S' -> S' + (n, n)`` twice; with ``each`` it is called
        on the active starts (``S' = (k',)``), otherwise on the whole stack.
    s0 : numpy.ndarray of complex, shape S
        Starting eigenvalues (``S = (k,)`` with ``each``).
    v0 : numpy.ndarray of complex, shape S + (n,)
        Starting vectors (``w = v0 / ||v0||`` fixes the scaling).
    max_iter : int
        Iteration limit.
    step_tol : float, optional
        Relative eigenvalue step that ends the iteration; default 1e-14.
    each : bool, optional
        True (default): each start stops on its own (a small step, a stalled one at
        round-off level, a matrix not finite) and only the active ones are evaluated.
        False: every start is iterated until all steps are small (for a matrix that
        takes the whole stack at once, e.g. one design per column).

    Returns
    -------
    s : numpy.ndarray of complex, shape S
    v : numpy.ndarray of complex, shape S + (n,)
        Unit null vectors (smallest right singular vectors of ``T(s)``); zero where
        ``T(s)`` is not finite.
    res : numpy.ndarray of float, shape S
        :func:`residuals`; ``inf`` where ``T(s)`` is not finite.
    """
    s = np.array(s0, dtype=complex)
    v = np.array(v0, dtype=complex)
    nv = np.linalg.norm(v, axis=-1, keepdims=True)
    nv[nv == 0] = 1.0
    v = v / nv
    w = v.copy()
    with np.errstate(all="ignore"):
        (_each if each else _joint)(evaluate, s, v, w, max_iter, step_tol)
        b, db = evaluate(s)
        finite = _finite(b, db)
        res = np.full(s.shape, np.inf)
        vec = np.zeros(v.shape, dtype=complex)
        if finite.all():
            res, vec = residuals(b, db, s)
        elif finite.any():
            res[finite], vec[finite] = residuals(b[finite], db[finite], s[finite])
    return s, vec, res
