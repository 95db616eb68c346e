"""The Newton iteration on a step's stages, and the step's dense output, for
:mod:`hiirs.numerics.ode.radau`.

For ``ẏ = A y + g(t) + P φ(Pᵀ y)`` (:class:`~hiirs.numerics.ode.semilinear.Semilinear`)
the collocation equations are linear but for ``φ`` at the stage values ``σ`` on ``S``
(:mod:`hiirs.numerics.ode.radau_algebra`): ``W = W_lin + 𝕄₀⁻¹ Q₁ Φ(σ)`` and ``σ = σ_lin
+ E Φ(σ)``, with ``W_lin`` and ``σ_lin`` the solution without ``φ`` (two sparse solves
per step). Newton's method on ``σ``, with ``φ``'s Jacobian taken at each stage afresh
at every iteration, makes the same iterates as Newton's method on the whole system
(the linear part is solved exactly at every iteration): ``Δσ = (I − E D)⁻¹ (σ_lin + E
Φ − σ)``, ``D`` the stages' Jacobians, and the iterate ``W = W_lin + 𝕄₀⁻¹ Q₁ (Φ + D
Δσ)``. An iteration costs one evaluation of the nonlinear part at the three stages and a
``3|S|``-square dense solve; a term that switches within a step (its derivative growing
by orders of magnitude) is followed as Newton's method follows it.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy.linalg import lapack

from hiirs.numerics.ode.radau_algebra import StepMatrices
from hiirs.numerics.ode.radau_control import EPS, rms
from hiirs.numerics.ode.radau_tableau import C, TI, TI_T, T
from hiirs.numerics.ode.semilinear import Semilinear

__all__ = ["Dense", "Newton", "collocation"]

#: iterations allowed
MAXITER = 6


@dataclass(frozen=True, eq=False)
class Newton:
    """The outcome of :func:`collocation`.

    Parameters
    ----------
    converged : bool
        Whether the iteration met its tolerance.
    iterations : int
        Iterations made.
    z : numpy.ndarray
        ``(3, n)`` the stages' increments over the step's start.
    faccon : float
        ``θ/(1 − θ)`` of the last contraction estimate (the next step's first guess).
    f_start, block_start : numpy.ndarray or None
        ``ẏ`` and ``φ``'s Jacobian at the step's start, when asked for.
    """

    converged: bool
    iterations: int
    z: np.ndarray
    faccon: float
    f_start: np.ndarray | None
    block_start: np.ndarray | None


def collocation(system: Semilinear, t: float, y: np.ndarray, step: StepMatrices, h: float, z0: np.ndarray,
                scale: np.ndarray, tol: float, faccon: float, with_start: bool) -> Newton:
    """Newton's iteration on the stage values on ``S``, with RADAU5's stopping rule.

    The contraction ``θ`` is estimated from successive increments of ``W`` (their
    geometric mean from the third on) and the iteration stops when ``θ/(1 − θ) ‖ΔW‖ ≤
    tol``. Before ``θ`` is known, the factor ``θ/(1 − θ)`` of the previous step stands for
    it (``faccon``, relaxed by the power 0.8 as in Hairer's RADAU5), so that a step whose
    first increment is already small ends after one iteration. Without a nonlinear part
    the first iterate is the solution. The iteration fails when ``θ ≥ 0.99``, after
    ``MAXITER`` iterations, or when the increment is not finite. With ``with_start`` the
    first iteration also evaluates ``ẏ`` and ``φ``'s Jacobian at ``(t, y)``.

    Parameters
    ----------
    system : Semilinear
        The system.
    t : float
        The step's start.
    y : numpy.ndarray
        ``(n,)`` the state there.
    step : StepMatrices
        The matrices of the step size.
    h : float
        The step size.
    z0 : numpy.ndarray
        ``(3, n)`` the starting guess of the stages' increments.
    scale : numpy.ndarray
        ``(n,)`` the tolerance scale of the convergence norm.
    tol : float
        The iteration's tolerance in that norm.
    faccon : float
        The previous step's ``θ/(1 − θ)``.
    with_start : bool
        Evaluate ``ẏ`` and the Jacobian at the step's start too.

    Returns
    -------
    Newton
    """
    outer, n = step.outer, y.size
    s = outer.size
    times = t + h * C
    ay = system.linear @ y
    if with_start:
        g4 = system.forcing(np.concatenate(([t], times)))
        g, f_start = g4[:, 1:], g4[:, 0] + ay
    else:
        g, f_start = system.forcing(times), None
    # without φ: W_lin from the two sparse solves, and its stage values on S
    g += ay[:, None]
    r = g @ TI_T
    x0 = step.real.lu.solve(r[:, 0])
    x1 = step.complex.lu.solve(np.ascontiguousarray(r[:, 1:]).view(np.complex128)[:, 0])
    w_lin = np.empty((3, n))
    w_lin[0] = x0
    w_lin[1:] = x1.view(np.float64).reshape(-1, 2).T
    w = TI @ z0
    faccon = max(faccon, EPS) ** 0.8
    if not s:
        dw_norm = rms((w_lin - w) / scale)
        if not math.isfinite(dw_norm):
            return Newton(False, 1, z0, faccon, f_start, None)
        return Newton(True, 1, T @ w_lin, faccon, f_start, np.zeros((0, 0)))
    y_s = y[outer]
    sigma_lin = step.t_hat @ np.concatenate((x0[outer], x1[outer].view(np.float64)))
    sigma_lin.reshape(3, s)[:] += y_s
    sigma = (y_s + z0[:, outer]).ravel()            # the stages' values on S, stage by stage
    dw_norm_old = thq_old = block_start = None
    k = 0
    for k in range(MAXITER):
        if with_start and k == 0:
            phi4, jac4 = system.nonlinear(np.column_stack([y_s, sigma.reshape(3, s).T]))
            phi, jac, block_start = phi4[:, 1:], jac4[1:], jac4[0]
            f_start[outer] += phi4[:, 0]
        else:
            phi, jac = system.nonlinear(sigma.reshape(3, s).T)
        big_phi = phi.T.ravel()
        # Δσ = (I − E D)⁻¹ (σ_lin + E Φ − σ), the system passed in Fortran order
        rho = step.e @ big_phi
        rho += sigma_lin
        rho -= sigma
        c_t = step.eye - np.matmul(jac.transpose(0, 2, 1), step.e_t).reshape(3 * s, 3 * s)
        d_sigma, info = lapack.dgesv(c_t.T, rho, overwrite_a=True, overwrite_b=True)[2:]
        if info:
            return Newton(False, k + 1, T @ w, faccon, f_start, block_start)
        # the Newton iterate: W = W_lin + 𝕄₀⁻¹ Q₁ (Φ + D Δσ)
        lin_phi = big_phi + np.matmul(jac, d_sigma.reshape(3, s, 1)).reshape(-1)
        w_new = w_lin.copy()
        w_new[0] += step.w_real @ lin_phi
        w_new[1:] += (step.w_complex @ lin_phi).reshape(-1, 2).T
        dw = w_new - w
        dw_norm = rms(dw / scale)
        if not math.isfinite(dw_norm):
            return Newton(False, k + 1, T @ w, faccon, f_start, block_start)
        if dw_norm_old is not None:
            thq = dw_norm / dw_norm_old
            theta = thq if thq_old is None else math.sqrt(thq * thq_old)
            thq_old = thq
            if theta >= 0.99:
                return Newton(False, k + 1, T @ w, faccon, f_start, block_start)
            faccon = theta / (1.0 - theta)
        dw_norm_old = max(dw_norm, EPS)
        w = w_new
        sigma = sigma + d_sigma
        if faccon * dw_norm <= tol:
            return Newton(True, k + 1, T @ w, faccon, f_start, block_start)
    return Newton(False, k + 1, T @ w, faccon, f_start, block_start)


class Dense:
    """A step's collocation polynomial ``y(t) = y_old + Q [x, x², x³]``, ``x = (t − t_old)/h``.

    Parameters
    ----------
    t_old, h : float
        The step's start and size.
    y_old : numpy.ndarray
        ``(n,)`` the state at its start.
    q : numpy.ndarray
        ``(n, 3)`` the coefficients.
    """

    def __init__(self, t_old: float, h: float, y_old: np.ndarray, q: np.ndarray) -> None:
        self.t_old, self.h, self.y_old, self.q = t_old, h, y_old, q

    def extrapolate(self, h: float) -> np.ndarray:
        """``y(t_i) − y(t_old + h_old)`` at the next step's stage times ``t_i = t_old + h_old
        + h c_i``: the next step's starting guess, ``(3, n)`` (the polynomial at the step's
        end is ``y_old + Q 1``, the step's last stage).

        Parameters
        ----------
        h : float
            The next step's size.

        Returns
        -------
        numpy.ndarray
        """
        x = 1.0 + C * (h / self.h)
        powers = np.stack([x - 1.0, x * x - 1.0, x * x * x - 1.0])     # (3 powers, 3 stages)
        return (self.q @ powers).T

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
