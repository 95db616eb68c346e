"""The integrator's form of a system: ``ẏ = A y + g(t) + P φ(Pᵀ y)``.

Outside a few states ``S`` (``P`` the identity's columns there) the system is linear:
``A`` a sparse matrix, ``g(t)`` the forcing, and ``φ`` the nonlinear terms on ``S`` as a
function of the states on ``S`` alone. :func:`hiirs.numerics.ode.radau.radau` integrates
this form: its Newton iteration works on the ``3|S|`` stage values on ``S``.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass

import numpy as np

__all__ = ["Semilinear"]


@dataclass(frozen=True, eq=False)
class Semilinear:
    """``ẏ = A y + g(t) + P φ(Pᵀ y)``, with ``φ`` and its Jacobian on the states ``S``.

    Parameters
    ----------
    linear : scipy.sparse matrix
        ``(n, n)`` the linear part ``A``.
    indices : numpy.ndarray
        The states ``S`` (increasing) that ``φ`` reads and writes.
    forcing : callable
        ``forcing(t) -> (n, m)``: ``g`` at the ``m`` times ``t``.
    nonlinear : callable
        ``nonlinear(Y_S) -> (φ, J)`` at the ``m`` columns of ``Y_S`` (``(|S|, m)``):
        ``φ`` of shape ``(|S|, m)`` and ``∂φ/∂y_S`` of shape ``(m, |S|, |S|)``.
    """

    linear: object
    indices: np.ndarray
    forcing: Callable[[np.ndarray], np.ndarray]
    nonlinear: Callable[[np.ndarray], tuple[np.ndarray, np.ndarray]]

    def rhs(self, t: np.ndarray, y: np.ndarray) -> np.ndarray:
        """``ẏ`` at ``m`` points.

        Parameters
        ----------
        t : numpy.ndarray
            ``(m,)`` times.
        y : numpy.ndarray
            ``(n, m)`` states.

        Returns
        -------
        numpy.ndarray
            ``(n, m)``.
        """
        out = self.linear @ y
        out += self.forcing(t)
        if self.indices.size:
            out[self.indices] += self.nonlinear(y[self.indices])[0]
        return out
