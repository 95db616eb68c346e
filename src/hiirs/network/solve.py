"""Solve a network for all s at once by sparse Kron reduction of its nodal admittance.

Every series element is turned into its admittance (y-) parameters; the nodal admittance
matrix is kept as a sparse map ``(i, j) -> array over s`` and the internal nodes are
eliminated one at a time (fewest neighbours first), which for a chain costs a handful of
element-wise array operations per node whatever the number of frequencies. What remains
is the port admittance. The eliminated rows are kept, so the pressure of every internal
node, and from it the flow in every element, follows for any port pressure.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements.base import as_s
from hiirs.errors import ModelError
from hiirs.network.graph import Network

__all__ = ["admittance_parameters", "NetworkSolution", "solve_network", "nodal_admittance",
           "elimination_order"]


def admittance_parameters(t: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Admittance parameters of a two-port from its transfer matrix (erratum 4).

    With ``[P_o, Q_o] = T [P_i, Q_i]`` and ``Q_i`` the flow entering at the inlet,
    ``Q_o`` the flow leaving at the outlet:
    ``Q_i = (P_o − T11 P_i)/T12`` and ``Q_o = T21 P_i + T22 Q_i``. Written as the flows
    each node sends into the element,

    ``[Q_i, −Q_o] = [[y_ii, y_io], [y_oi, y_oo]] [P_i, P_o]``

    with ``y_ii = −T11/T12``, ``y_io = 1/T12``, ``y_oi = det T / T12``, ``y_oo = −T22/T12``.

    Parameters
    ----------
    t : numpy.ndarray
        Transfer matrices, shape ``(..., 2, 2)``.

    Returns
    -------
    y_ii, y_io, y_oi, y_oo : numpy.ndarray
        Each of shape ``t.shape[:-2]``.
    """
    t11, t12, t21, t22 = t[..., 0, 0], t[..., 0, 1], t[..., 1, 0], t[..., 1, 1]
    inv = 1.0 / t12
    det = t11 * t22 - t12 * t21
    return -t11 * inv, inv, det * inv, -t22 * inv


def _stamp(network: Network, s: np.ndarray):
    """Sparse nodal admittance entries, and the y-parameters of every branch stacked.

    Identical elements (equal frozen values) are evaluated once.
    """
    entries: dict[tuple[int, int], np.ndarray] = {}

    def add(i: int, j: int, v: np.ndarray) -> None:
        if (i, j) in entries:
            entries[(i, j)] = entries[(i, j)] + v
        else:
            entries[(i, j)] = v

    cache: dict[object, tuple] = {}

    def evaluate(element, method: str):
        try:
            key = (method, element)
            hash(key)
        except TypeError:
            key = (method, id(element))
        if key not in cache:
            cache[key] = getattr(element, method)(s)
        return cache[key]

    nb = len(network.branches)
    ypar = np.empty((4,) + s.shape + (nb,), dtype=np.complex128)
    for k, b in enumerate(network.branches):
        t = np.broadcast_to(evaluate(b.element, "transfer"), s.shape + (2, 2))
        yii, yio, yoi, yoo = admittance_parameters(t)
        i, o = network.node_index(b.inlet), network.node_index(b.outlet)
        add(i, i, yii)
        add(i, o, yio)
        add(o, i, yoi)
        add(o, o, yoo)
        ypar[0, ..., k], ypar[1, ..., k], ypar[2, ..., k], ypar[3, ..., k] = yii, yio, yoi, yoo
    ns = len(network.shunts)
    yshunt = np.empty(s.shape + (ns,), dtype=np.complex128)
    for k, sh in enumerate(network.shunts):
        y = np.broadcast_to(np.asarray(evaluate(sh.element, "admittance"), dtype=np.complex128),
                            s.shape)
        add(network.node_index(sh.node), network.node_index(sh.node), y)
        yshunt[..., k] = y
    return entries, ypar, yshunt


def nodal_admittance(network: Network, s: np.ndarray) -> np.ndarray:
    """Dense nodal admittance matrix of every node (ports first).

    Parameters
    ----------
    network : Network
    s : array_like
        Complex frequencies in rad/s, any shape.

    Returns
    -------
    numpy.ndarray
        Shape ``s.shape + (N, N)`` with ``N = len(network.all_nodes)``: the flow each node
        sends into the elements per unit of each node pressure.
    """
    s = as_s(s)
    entries, _, _ = _stamp(network, s)
    n = len(network.all_nodes)
    out = np.zeros(s.shape + (n, n), dtype=np.complex128)
    for (i, j), v in entries.items():
        out[..., i, j] = v
    return out


def elimination_order(n_ports: int, n_nodes: int, pattern: set[tuple[int, int]]) -> list[int]:
    """Greedy minimum-degree order of the internal nodes (structure only, no values).

    Parameters
    ----------
    n_ports : int
        Number of ports; nodes ``0 .. n_ports - 1`` are kept, never eliminated.
    n_nodes : int
        Total number of nodes (ports first).
    pattern : set of tuple of int
        Structurally nonzero entries ``(i, j)`` of the nodal admittance matrix, with
        ``0 <= i, j < n_nodes`` (diagonal entries are ignored).

    Returns
    -------
    list of int
        The internal nodes ``n_ports .. n_nodes - 1`` in elimination order; ties in
        degree go to the lower index.
    """
    nbrs: dict[int, set[int]] = {k: set() for k in range(n_nodes)}
    for i, j in pattern:
        if i != j:
            nbrs[i].add(j)
            nbrs[j].add(i)
    remaining = set(range(n_ports, n_nodes))
    order = []
    while remaining:
        k = min(remaining, key=lambda m: (len(nbrs[m]), m))
        order.append(k)
        remaining.remove(k)
        ks = nbrs.pop(k)
        for a in ks:
            nbrs[a].discard(k)
            nbrs[a].update(ks - {a})
    return order


@dataclass(frozen=True, eq=False)
class NetworkSolution:
    """A network solved at an array of complex frequencies.

    Attributes
    ----------
    network : Network
    s : numpy.ndarray
        Complex frequencies, shape ``S`` (any).
    port_admittance : numpy.ndarray
        Shape ``S + (n_ports, n_ports)``: flow injected at each port per unit port pressure,
        all internal nodes free of injection.
    """

    network: Network
    s: np.ndarray
    port_admittance: np.ndarray
    _eliminated: tuple
    _ypar: np.ndarray
    _yshunt: np.ndarray

    def node_pressures(self, port_pressures: np.ndarray) -> np.ndarray:
        """Pressure of every node for given port pressures.

        Parameters
        ----------
        port_pressures : numpy.ndarray
            Shape ``S + (n_ports,)`` or ``S + (n_ports, m)`` (``m`` excitations at once).

        Returns
        -------
        numpy.ndarray
            Shape ``S + (N,)`` or ``S + (N, m)``, nodes in :attr:`Network.all_nodes` order.
        """
        p = np.asarray(port_pressures, dtype=np.complex128)
        npt = len(self.network.ports)
        vec = p.shape[len(self.s.shape):] == (npt,)
        if vec:
            p = p[..., None]
        if p.shape[len(self.s.shape)] != npt:
            raise ModelError(f"port_pressures: shape {p.shape} does not end in ({npt},) or ({npt}, m)")
        n = len(self.network.all_nodes)
        out = np.zeros(p.shape[:-2] + (n, p.shape[-1]), dtype=np.complex128)
        out[..., :npt, :] = p
        for k, row, pivot in reversed(self._eliminated):
            acc = 0.0
            for j, v in row:
                acc = acc + v[..., None] * out[..., j, :]
            out[..., k, :] = -acc / pivot[..., None]
        return out[..., 0] if vec else out

    def branch_flows(self, node_pressures: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Inlet and outlet flow of every branch.

        Parameters
        ----------
        node_pressures : numpy.ndarray
            Shape ``S + (N,)`` or ``S + (N, m)`` from :meth:`node_pressures`.

        Returns
        -------
        inlet, outlet : numpy.ndarray
            Each of shape ``S + (n_branches,)`` or ``S + (n_branches, m)``: the flow entering
            each branch at its inlet and the flow leaving it at its outlet.
        """
        p = np.asarray(node_pressures, dtype=np.complex128)
        vec = p.ndim == self.s.ndim + 1
        if vec:
            p = p[..., None]
        net = self.network
        i_in = [net.node_index(b.inlet) for b in net.branches]
        i_out = [net.node_index(b.outlet) for b in net.branches]
        pi, po = p[..., i_in, :], p[..., i_out, :]
        yii, yio, yoi, yoo = (y[..., None] for y in self._ypar)
        q_in = yii * pi + yio * po
        q_out = -(yoi * pi + yoo * po)
        if vec:
            return q_in[..., 0], q_out[..., 0]
        return q_in, q_out

    def shunt_flows(self, node_pressures: np.ndarray) -> np.ndarray:
        """Flow into every shunt, shape ``S + (n_shunts,)`` or ``S + (n_shunts, m)``.

        Parameters
        ----------
        node_pressures : numpy.ndarray
            Shape ``S + (N,)`` or ``S + (N, m)`` from :meth:`node_pressures` (Pa).

        Returns
        -------
        numpy.ndarray
            ``Y_shunt p`` at each shunt's node in m³/s, in the order of ``network.shunts``.
        """
        p = np.asarray(node_pressures, dtype=np.complex128)
        vec = p.ndim == self.s.ndim + 1
        if vec:
            p = p[..., None]
        idx = [self.network.node_index(sh.node) for sh in self.network.shunts]
        q = self._yshunt[..., None] * p[..., idx, :]
        return q[..., 0] if vec else q


def solve_network(network: Network, s: np.ndarray) -> NetworkSolution:
    """Reduce a network to its port admittance at every ``s``.

    Parameters
    ----------
    network : Network
    s : array_like
        Complex frequencies in rad/s, any shape ``S``.

    Returns
    -------
    NetworkSolution
        With ``port_admittance`` of shape ``S + (n_ports, n_ports)``.
    """
    s = as_s(s)
    entries, ypar, yshunt = _stamp(network, s)
    npt = len(network.ports)
    n = len(network.all_nodes)
    order = elimination_order(npt, n, set(entries))
    rows: dict[int, dict[int, np.ndarray]] = {k: {} for k in range(n)}
    for (i, j), v in entries.items():
        rows[i][j] = v
    eliminated = []
    for k in order:
        row = rows.pop(k)
        pivot = row.pop(k, None)
        if pivot is None:
            raise ModelError(f"node {network.all_nodes[k]!r} has no self-admittance")
        col = {}
        for i, r in rows.items():
            if k in r:
                col[i] = r.pop(k)
        inv = 1.0 / pivot
        for i, yik in col.items():
            f = yik * inv
            ri = rows[i]
            for j, ykj in row.items():
                ri[j] = ri[j] - f * ykj if j in ri else -f * ykj
        eliminated.append((k, tuple(row.items()), pivot))
    yp = np.zeros(s.shape + (npt, npt), dtype=np.complex128)
    for i in range(npt):
        for j, v in rows[i].items():
            yp[..., i, j] = v
    return NetworkSolution(network, s, yp, tuple(eliminated), ypar, yshunt)
