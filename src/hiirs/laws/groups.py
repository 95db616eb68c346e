"""The nonlinear laws of an assembly in groups that the right-hand side evaluates at once.

Laws with equal ``batch_key`` (and equal numbers of terminals and states) form one group
and are evaluated by one call of their class's ``batched(laws)`` law, on every law of
the group and every sample at once; a law without one is a group of its own. Each group
carries the pressure and state rows it reads and an incidence matrix that takes its
terminal flows to ``ṗ = −q/C`` at their nodes.
"""

from __future__ import annotations

import numpy as np

from hiirs.laws.base import Law

__all__ = ["by_batch_key", "law_group"]


def by_batch_key(slots: tuple) -> list[list]:
    """The nonlinear slots in groups that evaluate together: equal ``batch_key`` (and
    numbers of terminals and states), or alone.

    Parameters
    ----------
    slots : tuple of LawSlot
        The assembly's nonlinear slots.

    Returns
    -------
    list of list of LawSlot
        In the order of their first member.
    """
    groups: dict = {}
    for k, sl in enumerate(slots):
        key = getattr(sl.law, "batch_key", None)
        key = (k,) if key is None else (key, sl.law.n_terminals, sl.law.n_states)
        groups.setdefault(key, []).append(sl)
    return list(groups.values())


class _Alone:
    """One law without a batch form, with the batch's ``(n, 1, m)`` calling convention."""

    def __init__(self, law: Law) -> None:
        self.law = law

    def evaluate(self, p: np.ndarray, x: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        q, xd = self.law.evaluate(p[:, 0], x[:, 0])
        return np.asarray(q)[:, None], np.asarray(xd)[:, None]

    def terms(self, p: np.ndarray, x: np.ndarray) -> tuple:
        q, xd = self.evaluate(p, x)
        return q, xd, self.jacobian(p, x)

    def dissipation(self, p: np.ndarray, x: np.ndarray) -> np.ndarray:
        return np.asarray(self.law.dissipation(p[:, 0], x[:, 0]), dtype=np.float64)[:, None]

    def jacobian(self, p: np.ndarray, x: np.ndarray) -> tuple:
        extra = p.ndim - 1                      # the group's axes: (k = 1, ...)
        return tuple(np.asarray(b, dtype=np.float64).reshape(np.shape(b) + (1,) * extra)
                     for b in self.law.jacobian(p[(slice(None),) + (0,) * extra], x[(slice(None),) + (0,) * extra]))


def law_group(members: list, pressure_start: int, capacitance: np.ndarray) -> tuple:
    """What the right-hand side needs of one group.

    Parameters
    ----------
    members : list of LawSlot
        One group of :func:`by_batch_key`.
    pressure_start : int
        Index of the first node pressure in the state.
    capacitance : numpy.ndarray
        ``(n_node,)`` node capacitances, m³/Pa.

    Returns
    -------
    tuple
        The evaluating law (``evaluate(p (n_t, k, m), x (n_s, k, m))``, its Jacobian
        blocks ``jacobian(p, x)`` of shape ``(a, b, k, m)``, and ``terms(p, x)``: both at
        once), the pressure rows
        ``(n_t, k)`` and state rows ``(n_s, k)`` it reads, the pressure rows it writes and
        the incidence matrix that takes its terminal flows there (``−1/C`` of the
        terminal's node).
    """
    laws = tuple(sl.law for sl in members)
    law = type(laws[0]).batched(laws) if hasattr(type(laws[0]), "batched") else _Alone(laws[0])
    p_rows = np.array([pressure_start + sl.nodes for sl in members], dtype=np.intp).T        # (n_t, k)
    x_rows = np.array([np.arange(sl.states.start, sl.states.stop) for sl in members], dtype=np.intp).T
    x_rows = x_rows.reshape(laws[0].n_states, len(members))
    touched = np.unique(p_rows)
    incidence = np.zeros((touched.size, p_rows.size))
    inv = 1.0 / capacitance[p_rows - pressure_start]
    np.add.at(incidence, (np.searchsorted(touched, p_rows.ravel()), np.arange(p_rows.size)), -inv.ravel())
    return law, p_rows, x_rows, touched, incidence
