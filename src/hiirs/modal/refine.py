"""Newton refinement of eigenpairs, residuals and multiplicities (on :mod:`hiirs.numerics.newton`).

Residual definition used throughout :mod:`hiirs.modal` (:func:`hiirs.numerics.newton.residuals`)::

    residual(s) = sigma_min(B(s)) / (||B(s)||_2 + max(|s|, 1) * ||B'(s)||_2)

with ``sigma_min`` the smallest singular value and ``B'`` the derivative in
``s``. The second term keeps the measure meaningful for 1x1 and diagonal
problems (where ``sigma_min = ||B||`` at every point); ``max(|s|, 1)`` uses the
unit of ``s`` (1/s) as the floor of the frequency scale.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

from hiirs.modal.certificate import circle, winding_number, PhaseFunction
from hiirs.numerics.newton import CAUCHY_POINTS, DERIVATIVE_RADIUS, newton_eigenpairs, residuals
from hiirs.numerics.newton import cauchy_derivative as matrix_and_derivative

__all__ = [
    "CAUCHY_POINTS",
    "DERIVATIVE_RADIUS",
    "matrix_and_derivative",
    "residuals",
    "newton_refine",
    "local_multiplicity",
]

MatrixFunction = Callable[[np.ndarray], np.ndarray]


def newton_refine(
    matrix: MatrixFunction,
    s0: np.ndarray,
    v0: np.ndarray,
    *,
    poles: np.ndarray,
    tol: float,
    max_iter: int,
    step_tol: float = 1e-14,
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Newton's method on ``[B(s) v; w^H v - 1] = 0`` for many starts at once.

    :func:`hiirs.numerics.newton.newton_eigenpairs` with ``B'`` from the Cauchy integral
    (:func:`matrix_and_derivative`), each start stopping on its own.

    Parameters
    ----------
    matrix : callable
        ``(k,) -> (k, n, n)``.
    s0 : numpy.ndarray of complex, shape (k,)
        Starting eigenvalues.
    v0 : numpy.ndarray of complex, shape (k, n)
        Starting eigenvectors (``w = v0 / ||v0||`` fixes the scaling).
    poles : numpy.ndarray of complex, shape (p,)
        Known poles (limit the derivative circle).
    tol : float
        Residual tolerance (module docstring definition); the iteration's end is set by
        ``step_tol``, ``tol`` judges the result.
    max_iter : int
        Iteration limit.
    step_tol : float, optional
        Relative eigenvalue step that ends the iteration; default 1e-14.

    Returns
    -------
    s : numpy.ndarray of complex, shape (k,)
    v : numpy.ndarray of complex, shape (k, n)
        Unit null vectors (smallest right singular vector of ``B(s)``).
    res : numpy.ndarray of float, shape (k,)
    """
    s0 = np.asarray(s0, dtype=complex).ravel()
    return newton_eigenpairs(lambda s: matrix_and_derivative(matrix, s, poles=poles), s0, v0,
                             max_iter=max_iter, step_tol=step_tol)


def local_multiplicity(phase: PhaseFunction, center: complex, radius: float) -> int | None:
    """Algebraic multiplicity of a zero: winding of the count function on a small circle.

    Parameters
    ----------
    phase : callable
        Phase of the count function (see :func:`hiirs.modal.certificate.det_phase`).
    center : complex
        The eigenvalue.
    radius : float
        Circle radius; must exclude other eigenvalues and poles.

    Returns
    -------
    int or None
        The winding number, or None if the circle could not be resolved.
    """
    w = winding_number(phase, circle(center, radius), n_initial=32)
    return w.winding if w.resolved else None
