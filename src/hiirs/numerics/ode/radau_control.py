"""Step-size control of :mod:`hiirs.numerics.ode.radau` (Hairer & Wanner, Sec. IV.8).

The starting step, the predictive (Gustafsson) factor from two error estimates, the
tolerance-weighted norm, and the grid the step sizes are rounded down to.
"""

from __future__ import annotations

import math
from collections.abc import Callable

import numpy as np

__all__ = ["EPS", "GRID", "initial_step", "on_grid", "predict_factor", "rms"]

EPS = float(np.finfo(float).eps)

#: step sizes are powers of 2^(1/GRID): the factorisations of one size are reused
GRID = 16


def on_grid(h: float) -> float:
    """The largest grid step size (a power of ``2^(1/GRID)``) not above ``h``.

    Parameters
    ----------
    h : float
        A step size, > 0.

    Returns
    -------
    float
    """
    return 2.0 ** (math.floor(math.log2(h) * GRID) / GRID)


def rms(x: np.ndarray) -> float:
    """The root mean square of a real array (the tolerance-weighted norm of Hairer and Wanner).

    Parameters
    ----------
    x : numpy.ndarray
        Any shape, real (already divided by the tolerance scale).

    Returns
    -------
    float
    """
    v = x.reshape(-1)
    return math.sqrt(float(v @ v) / v.size)


def initial_step(fun: Callable, t0: float, y0: np.ndarray, f0: np.ndarray, span: float,
                 max_step: float, rtol: float, atol: np.ndarray) -> float:
    """Hairer's starting step for an order-3 error estimate (as scipy's ``select_initial_step``).

    Parameters
    ----------
    fun : callable
        ``fun(t, Y)`` on columns, as :func:`hiirs.numerics.ode.radau.radau` takes it.
    t0 : float
        Start time.
    y0, f0 : numpy.ndarray
        ``(n,)`` the state and its derivative there.
    span : float
        Length of the integration interval.
    max_step : float
        Largest step.
    rtol : float
        Relative tolerance.
    atol : numpy.ndarray
        ``(n,)`` absolute tolerances.

    Returns
    -------
    float

    Raises
    ------
    RuntimeError
        When the derivative at the start or at the trial point is not finite (an input that
        overflows): no step size can be chosen from it.
    """
    if not np.all(np.isfinite(f0)):
        raise RuntimeError(f"right-hand side not finite at t = {t0:.9g} s")
    scale = atol + np.abs(y0) * rtol
    d0, d1 = rms(y0 / scale), rms(f0 / scale)
    h0 = 1e-6 if d0 < 1e-5 or d1 < 1e-5 else 0.01 * d0 / d1
    h0 = min(h0, span)
    with np.errstate(all="ignore"):              # an overflow is reported below, in one line
        f1 = fun(np.array([t0 + h0]), (y0 + h0 * f0)[:, None])[:, 0]
    if not np.all(np.isfinite(f1)):
        raise RuntimeError(f"right-hand side not finite at t = {t0 + h0:.9g} s")
    d2 = rms((f1 - f0) / scale) / h0
    h1 = max(1e-6, h0 * 1e-3) if d1 <= 1e-15 and d2 <= 1e-15 else (0.01 / max(d1, d2)) ** 0.25
    return min(100.0 * h0, h1, span, max_step)


def predict_factor(h_abs: float, h_abs_old: float | None, error_norm: float, error_norm_old: float | None) -> float:
    """The factor on the step from this error norm and, when known, the previous step's
    (Gustafsson's predictive controller; infinite for a zero error). A previous error of
    zero says nothing of the error's growth and is not used (the controller's ratio
    would be zero: a zero step).

    Parameters
    ----------
    h_abs : float
        This step.
    h_abs_old : float or None
        The previous step.
    error_norm : float
        This step's error norm.
    error_norm_old : float or None
        The previous step's.

    Returns
    -------
    float
    """
    if error_norm_old is None or h_abs_old is None or error_norm == 0.0 or error_norm_old == 0.0:
        multiplier = 1.0
    else:
        multiplier = h_abs / h_abs_old * (error_norm_old / error_norm) ** 0.25
    return math.inf if error_norm == 0.0 else min(1.0, multiplier) * error_norm ** -0.25
