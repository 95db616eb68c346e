"""The result of running an elimination plan: port admittance and what recovers every node.

See :mod:`hiirs.network.plan` for the plan itself.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import cached_property
from typing import TYPE_CHECKING

import cmath
import math

import numpy as np

from hiirs.errors import ModelError
from hiirs.network.graph import Network

if TYPE_CHECKING:
    from hiirs.network.plan import EliminationPlan

__all__ = ["Reduction"]


@dataclass(frozen=True, eq=False)
class Reduction:
    """The result of running an :class:`EliminationPlan` at an array ``s`` of shape ``S``.

    Attributes
    ----------
    plan : EliminationPlan
    s : numpy.ndarray
        Complex frequencies, shape ``S``.
    port_admittance : numpy.ndarray
        ``S + (n_port, n_port)``: flow injected at each port per unit port pressure, all
        internal nodes free of injection (formed on first use; :meth:`port_entries` gives
        the entries of some ports without forming it).
    log_pivots : numpy.ndarray
        ``S``, complex: ``log det Y_ii`` (imaginary part modulo 2π), NaN where a pivot
        vanished or was not finite.
    branch_parameters : numpy.ndarray
        ``(4,) + S + (n_branch,)``: ``y_ii, y_io, y_oi, y_oo`` of every branch (formed on
        first use: the modal solver never needs it).
    shunt_admittance : numpy.ndarray
        ``S + (n_shunt,)`` (formed on first use).
    """

    plan: EliminationPlan
    s: np.ndarray
    _entries: tuple
    _values: tuple
    _broken: bool

    @cached_property
    def port_admittance(self) -> np.ndarray:
        """``S + (n_port, n_port)``: the reduced admittance (formed on first use)."""
        n = self.plan.n_ports
        yp = np.zeros(self.s.shape + (n, n), dtype=np.complex128)
        for i, j, idx in self.plan.port_entries:
            yp[..., i, j] = self._entries[idx]
        return yp

    def port_entries(self, ports: tuple[int, ...]) -> list[list]:
        """Entries of the port admittance among some ports, without forming the matrix.

        Parameters
        ----------
        ports : tuple of int
            Port indices.

        Returns
        -------
        list of list
            ``out[a][b]`` is ``Y_port[ports[a], ports[b]]``: an array of shape ``S`` (or a
            complex number, for an entry independent of ``s``; ``0j`` for an entry that is
            structurally zero). Read them only.
        """
        where = {(i, j): idx for i, j, idx in self.plan.port_entries}
        return [[self._entries[where[(i, j)]] if (i, j) in where else 0j for j in ports] for i in ports]

    @cached_property
    def log_pivots(self) -> np.ndarray:
        """``S``, complex: ``log det Y_ii``, the sum of the pivots' logarithms (formed on
        first use; NaN where a pivot vanished or was not finite)."""
        shape = self.s.shape
        pivots = [self._entries[p] for p, _, _ in self.plan.program]
        if self.s.size == 1:
            if self._broken:
                return np.full(shape, complex(math.nan, math.nan), dtype=np.complex128)
            total = 0j
            for piv in pivots:
                total += cmath.log(piv)
            return np.full(shape, total, dtype=np.complex128)
        logpiv = np.zeros(shape, dtype=np.complex128)
        prod = np.ones(shape, dtype=np.complex128)
        with np.errstate(all="ignore"):
            for step, piv in enumerate(pivots):
                prod = prod * piv
                if step % 4 == 3:  # a product of four pivots neither overflows nor underflows
                    logpiv = logpiv + np.log(prod)
                    prod = np.ones(shape, dtype=np.complex128)
            logpiv = logpiv + np.log(prod)
        logpiv.setflags(write=False)
        return logpiv

    @cached_property
    def branch_parameters(self) -> np.ndarray:
        """``(4,) + S + (n_branch,)``: the admittance parameters of every branch."""
        shape = self.s.shape
        out = np.empty((4,) + shape + (len(self.plan.branch_slots),), dtype=np.complex128)
        for b, k in enumerate(self.plan.branch_slots):
            for q in range(4):
                out[q, ..., b] = self._values[k][q]
        out.setflags(write=False)
        return out

    @cached_property
    def shunt_admittance(self) -> np.ndarray:
        """``S + (n_shunt,)``: the admittance of every shunt."""
        out = np.empty(self.s.shape + (len(self.plan.shunt_slots),), dtype=np.complex128)
        for b, k in enumerate(self.plan.shunt_slots):
            out[..., b] = self._values[k]
        out.setflags(write=False)
        return out

    @property
    def network(self) -> Network:
        """The network that was reduced."""
        return self.plan.network

    def node_pressures(self, port_pressures: np.ndarray) -> np.ndarray:
        """Pressure of every node for given port pressures (back substitution).

        Parameters
        ----------
        port_pressures : numpy.ndarray
            ``S + (n_port,)`` or ``S + (n_port, m)`` (``m`` excitations at once).

        Returns
        -------
        numpy.ndarray
            ``S + (N,)`` or ``S + (N, m)``, nodes in :attr:`Network.all_nodes` order.
        """
        plan = self.plan
        p = np.asarray(port_pressures, dtype=np.complex128)
        npt = plan.n_ports
        nd = self.s.ndim
        vec = p.shape[nd:] == (npt,)
        if vec:
            p = p[..., None]
        if p.shape[nd:nd + 1] != (npt,):
            raise ModelError(f"port_pressures: shape {p.shape} does not end in ({npt},) or ({npt}, m)")
        lead = np.broadcast_shapes(p.shape[:-2], self.s.shape)
        # node axis first while substituting: every node's block is contiguous
        work = np.zeros((plan.n_nodes,) + lead + (p.shape[-1],), dtype=np.complex128)
        work[:npt] = np.moveaxis(p, -2, 0)
        e = self._entries
        tmp = np.empty(lead + (p.shape[-1],), dtype=np.complex128)
        for k, pivot, row in reversed(plan.steps):
            acc = work[k]
            for j, idx in row:
                np.multiply(np.asarray(e[idx])[..., None], work[j], out=tmp)
                acc += tmp
            acc /= -np.asarray(e[pivot])[..., None]
        out = np.moveaxis(work, 0, -2)
        return out[..., 0] if vec else out

    def branch_flows(self, node_pressures: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Inlet and outlet flow of every branch.

        Parameters
        ----------
        node_pressures : numpy.ndarray
            ``S + (N,)`` or ``S + (N, m)`` from :meth:`node_pressures`.

        Returns
        -------
        inlet, outlet : numpy.ndarray
            Each ``S + (n_branch,)`` or ``S + (n_branch, m)``: the flow entering each
            branch at its inlet and the flow leaving it at its outlet.
        """
        p = np.asarray(node_pressures, dtype=np.complex128)
        vec = p.ndim == self.s.ndim + 1
        if vec:
            p = p[..., None]
        plan = self.plan
        pi, po = p[..., plan.branch_inlets, :], p[..., plan.branch_outlets, :]
        yii, yio, yoi, yoo = (y[..., None] for y in self.branch_parameters)
        q_in = yii * pi + yio * po
        q_out = -(yoi * pi + yoo * po)
        if vec:
            return q_in[..., 0], q_out[..., 0]
        return q_in, q_out

    def branch_flow(self, k: int, node_pressures: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Inlet and outlet flow of one branch (without forming every branch's parameters).

        Parameters
        ----------
        k : int
            Index of the branch in ``network.branches``.
        node_pressures : numpy.ndarray
            ``S + (N, m)`` from :meth:`node_pressures`.

        Returns
        -------
        inlet, outlet : numpy.ndarray
            Each ``S + (m,)``.
        """
        p = np.asarray(node_pressures, dtype=np.complex128)
        plan = self.plan
        yii, yio, yoi, yoo = (np.asarray(v)[..., None] for v in self._values[plan.branch_slots[k]])
        pi, po = p[..., plan.branch_inlets[k], :], p[..., plan.branch_outlets[k], :]
        return yii * pi + yio * po, -(yoi * pi + yoo * po)

    def shunt_flows(self, node_pressures: np.ndarray) -> np.ndarray:
        """Flow into every shunt, ``S + (n_shunt,)`` or ``S + (n_shunt, m)``, in m³/s.

        Parameters
        ----------
        node_pressures : numpy.ndarray
            ``S + (N,)`` or ``S + (N, m)`` from :meth:`node_pressures` (Pa).

        Returns
        -------
        numpy.ndarray
            ``Y_shunt p`` at each shunt's node, in the order of ``network.shunts``.
        """
        p = np.asarray(node_pressures, dtype=np.complex128)
        vec = p.ndim == self.s.ndim + 1
        if vec:
            p = p[..., None]
        q = self.shunt_admittance[..., None] * p[..., self.plan.shunt_nodes, :]
        return q[..., 0] if vec else q
