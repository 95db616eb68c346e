"""The assembled system in the integrator's semilinear form ``ż = A z + g(t) + P φ(Pᵀ z)``.

Outside the states ``S`` that the nonlinear laws read and write the assembled system is
linear: ``A`` is the linear laws' sparse matrix, ``g(t) = B u(t) + c`` the road's forcing,
and ``φ`` the nonlinear laws' terms on ``S``.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
from scipy import sparse

from hiirs.numerics.ode.semilinear import Semilinear

__all__ = ["split_assembly"]


class _LawsOnS:
    """The nonlinear law groups of an :class:`~hiirs.system.assemble.Assembly`, read
    and written on ``S``: ``φ`` and its Jacobian in one pass over the groups."""

    def __init__(self, asm: object) -> None:
        s, cells = asm._block_map
        self.s = s.size
        self.groups = [(law, np.searchsorted(s, p_rows), np.searchsorted(s, x_rows), blocks)
                       for (law, p_rows, x_rows, _, _), blocks in zip(asm._groups, asm._plan)]
        # the groups' terminal flows and state derivatives to φ: the assembly's own
        # columns for them (after those of z and u), on their rows, which lie in S
        self.scatter = asm._whole[s][:, asm.z0.size + asm.b.shape[1]:].toarray()
        # the laws' Jacobian values to the cells of ∂φ/∂y_S, row-scaled (−1/C on a
        # pressure row); a cell may gather several values (two valves on one node)
        self.gather = np.zeros((cells.size, s.size * s.size))
        self.gather[np.arange(cells.size), cells] = asm._value_scale

    def __call__(self, y_s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        m = y_s.shape[1]
        parts, values = [], []
        for law, p_pos, x_pos, blocks in self.groups:
            # the terminal flows (n_t, k, m), the state derivatives (n_s, k, m) and the
            # Jacobian blocks (a, b, k, m) of every law of the group at once
            q, xd, derivatives = law.terms(y_s[p_pos], y_s[x_pos])
            parts += [q.reshape(-1, m), xd.reshape(-1, m)]
            values += [derivatives[j].reshape(-1, m) for j in blocks]
        if not parts:
            return np.zeros((0, m)), np.zeros((m, 0, 0))
        phi = self.scatter @ np.concatenate(parts)
        jac = (np.concatenate(values).T @ self.gather).reshape(m, self.s, self.s)
        return phi, jac


def split_assembly(asm: object, road: Callable[[np.ndarray], np.ndarray]) -> Semilinear:
    """An assembly and its road input as a :class:`Semilinear` system.

    Parameters
    ----------
    asm : Assembly
        The assembled system.
    road : callable
        ``road(t) -> (2 r, m)``: the input ``u = [ξ, ξ̇]`` at the times ``t``.

    Returns
    -------
    Semilinear
        Its right-hand side equals ``asm.derivative(z, road(t))``.
    """
    b, c = asm.b, asm.c[:, None]

    def forcing(t: np.ndarray) -> np.ndarray:
        out = b @ road(t)
        out += c
        return out

    return Semilinear(sparse.csr_matrix(asm.a), asm.nonlinear_indices, forcing, _LawsOnS(asm))
