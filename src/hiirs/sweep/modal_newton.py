"""Newton's method on ``T(s) x = 0`` for every mode of every design of a batch at once.

``T`` is the scaled augmented matrix with the internal nodes eliminated
(:func:`hiirs.sweep.modal_count.port_matrices`, unknowns ``x = [y; p_ports/sigma]``):
unlike ``B(s)`` it has no pole where the port admittance is singular, which near the
real axis leaves ``B``'s Newton basins too small for a continuation step. The unknowns of
one mode are ``(x, s)`` with the normalisation ``w^H x = 1`` (``w`` the start vector), so
each step solves a bordered system (:mod:`hiirs.numerics.newton`). ``T'`` is a forward
difference with step ``1e-7 max(|s|, 1)``: it sets the speed of convergence, not the
converged eigenvalue, which is fixed by the residual (on ``T``).
"""

from __future__ import annotations

import numpy as np

from hiirs.modal.region import Rectangle
from hiirs.numerics.newton import forward_derivative, newton_eigenpairs

__all__ = ["newton", "found_modes", "mechanical_fractions", "ITERATIONS"]

#: Newton iterations at most.
ITERATIONS = 12


def newton(matrix, s: np.ndarray, v: np.ndarray, tol: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Refine eigenpairs of every design of a batch.

    :func:`hiirs.numerics.newton.newton_eigenpairs` on the whole batch at once (the
    matrix takes every design at its own points), ``T'`` a forward difference.

    Parameters
    ----------
    matrix : callable
        ``s (k, nd) -> (k, nd, q, q)``, the matrix of every design at its own points.
    s : numpy.ndarray of complex, shape (m, nd)
        Start eigenvalues (mode ``i`` of design ``d`` at ``[i, d]``).
    v : numpy.ndarray of complex, shape (m, nd, q)
        Start vectors.
    tol : float
        Residual tolerance (:func:`hiirs.numerics.newton.residuals`).

    Returns
    -------
    s : numpy.ndarray of complex, shape (m, nd)
    v : numpy.ndarray of complex, shape (m, nd, q)
        Unit-norm null vectors (the smallest right singular vectors of ``matrix(s)``).
    converged : numpy.ndarray of bool, shape (m, nd)
        Residual at most ``tol``.
    """
    s, vec, res = newton_eigenpairs(lambda x: forward_derivative(matrix, x), s, v, max_iter=ITERATIONS,
                                    each=False)
    return s, vec, np.isfinite(res) & (res <= tol)


def found_modes(s: np.ndarray, converged: np.ndarray, region: Rectangle) -> np.ndarray:
    """Which refined modes count: converged, in the region, not a repeat of another.

    Parameters
    ----------
    s : numpy.ndarray of complex, shape (m, nd)
    converged : numpy.ndarray of bool, shape (m, nd)
    region : Rectangle

    Returns
    -------
    numpy.ndarray of bool, shape (m, nd)
        Of two modes of a design within ``1e-6 max(|s|, 1)`` of each other only the
        first is kept.
    """
    keep = converged & region.contains(s)
    m = s.shape[0]
    for i in range(1, m):
        close = np.abs(s[:i] - s[i]) <= 1e-6 * np.maximum(np.abs(s[i]), 1.0)
        keep[i] &= ~np.any(close & keep[:i], axis=0)
    return keep


def mechanical_fractions(mats, system, s: np.ndarray, v: np.ndarray) -> np.ndarray:
    """Mechanical part of each eigenvector ``[y; p/sigma]``, as :func:`hiirs.modal.solver.modal_analysis`.

    The pressures of every node follow from the flow rows, ``Y p = s E W y``; ``sigma``
    is each design's own scaling (:class:`hiirs.modal.evaluator.SystemMatrices`).

    Parameters
    ----------
    mats : SystemMatrices
        Of one design (its reference point).
    system : CoupledSystem
        With a design axis of length ``nd``.
    s : numpy.ndarray of complex, shape (m, nd)
    v : numpy.ndarray of complex, shape (m, nd, q)
        Null vectors whose first ``n`` entries are the displacements ``y``.

    Returns
    -------
    numpy.ndarray of float, shape (m, nd)
    """
    n_ports, n_nodes = mats.n_ports, mats.n_nodes
    w = np.asarray(system.displacement_map, dtype=float)
    ref = np.full((1, s.shape[1]), mats.reference, dtype=complex)
    mref = np.max(np.abs(system.mechanics.dynamic_stiffness(ref)[0]), axis=(-2, -1))   # (nd,)
    sigma = mref / np.max(np.abs(w), axis=(-2, -1))
    y = v[..., :mats.n]
    y = y / np.linalg.norm(y, axis=-1, keepdims=True)
    rhs = np.zeros(s.shape + (n_nodes,), dtype=complex)
    rhs[..., :n_ports] = s[..., None] * np.einsum("...pn,...n->...p", w, y)
    with np.errstate(all="ignore"):
        p = np.linalg.solve(system.plan.nodal_admittance(s), rhs[..., None])[..., 0]
        full = np.sqrt(1.0 + np.sum(np.abs(p) ** 2, axis=-1) / sigma ** 2)
    return 1.0 / full
