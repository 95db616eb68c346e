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

Numba-free, so that the inputs can name the kinds without loading it.
"""

from __future__ import annotations

__all__ = ["PERIODIC", "SINE", "BUMP", "BREAKPOINTS"]

PERIODIC, SINE, BUMP, BREAKPOINTS = 0, 1, 2, 3
