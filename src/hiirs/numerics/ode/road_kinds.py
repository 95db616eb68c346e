"""The kinds of road input the compiled loop evaluates (:mod:`hiirs.numerics.ode.compiled_passengers`).

An input that has a compiled form gives ``(params, table)`` (``compiled_forcing()``):
``params[0]`` one of the kinds below, then its parameters; ``table`` ``(N, 4, 2r)`` the
cubic coefficients of ``u = [ξ, ξ̇]`` (highest power first) on each interval, or zeros of
shape ``(1, 4, 2r)`` for an input given by a formula:

* :data:`PERIODIC`: ``[kind, period, dt]``, intervals of ``dt`` repeating with ``period``
  (:class:`~hiirs.simulation.simulate.RoadInput`);
* :data:`SINE`: ``[kind, ω, A, φ_1 … φ_r]``, ``ξ_i = A sin(ω t + φ_i)``;
* :data:`BUMP`: ``[kind, h, L, speed, start, 2π/L, τ_1 … τ_r]``, the half-cosine bump;
* :data:`BREAKPOINTS`: ``[kind, x_0 … x_N]``, intervals between given breakpoints, the
  end values held outside them (``ξ̇ = 0``).

Numba-free, so that the inputs can name the kinds and build their tables without loading it.
"""

from __future__ import annotations

import numpy as np

__all__ = ["PERIODIC", "SINE", "BUMP", "BREAKPOINTS", "cubic_table"]

PERIODIC, SINE, BUMP, BREAKPOINTS = 0, 1, 2, 3


def cubic_table(c: np.ndarray) -> np.ndarray:
    """The table of ``u = [ξ, ξ̇]`` from the cubics of ``ξ`` on each interval.

    Parameters
    ----------
    c : numpy.ndarray
        ``(4, N, r)``: each interval's coefficients of ``ξ`` in its local variable, highest
        power first (``scipy.interpolate.CubicSpline.c``'s layout).

    Returns
    -------
    numpy.ndarray
        ``(N, 4, 2r)``, contiguous: those of ``ξ``, then those of ``ξ̇`` (``3 c_0, 2 c_1, c_2``
        in the rows of ``x², x, 1``).
    """
    r = c.shape[2]
    table = np.zeros((4, c.shape[1], 2 * r))
    table[:, :, :r] = c
    table[1:, :, r:] = np.stack([3.0 * c[0], 2.0 * c[1], c[2]])
    return np.ascontiguousarray(table.transpose(1, 0, 2))
