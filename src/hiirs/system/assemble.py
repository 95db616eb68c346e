"""The coupled system as one first-order system, assembled from the frequency model's data.

State ``z = [y, ẏ, p, x_1, x_2, …]``: the mechanical DOFs and velocities, the pressure of
every node of the :class:`~hiirs.network.graph.Network` (ports first, as
``network.all_nodes``), and the states of each element's law (branches, then shunts).

* ``M ÿ + C ẏ + K y = K_r ξ + C_r ξ̇ − Wᵀ (p_ports − p_ref)`` (``W`` the system's
  displacement map, ``p_ref`` the reference pressure the static equilibrium is taken at);
* ``C_n ṗ_n = (W ẏ)_n − Σ_e q_{e,n}``: the node's capacitance ``C_n`` is the sum of what
  its elements add (a line's end volumes, a compliance) and, at a chamber, the oil
  volume of the chamber over the bulk modulus (a closed chamber is a stiff spring);
* ``ẋ_e`` from each law.

Linear laws act on the deviations ``p − p_ref`` (their states are deviations too: a
line's internal pressures). They enter one sparse matrix ``A`` and a constant vector (``ż = A z + B u + c``,
``u = [ξ, ξ̇]``); nonlinear laws are added element by element, with their exact
Jacobian blocks.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np

from hiirs.numerics.lazy import lazy_module
from hiirs.errors import ModelError
from hiirs.system.coupled import CoupledSystem
from hiirs.laws.base import Law, readonly
from hiirs.laws.groups import by_batch_key, law_group
from hiirs.laws.options import LawOptions
from hiirs.elements import time_domain_law

sparse = lazy_module("scipy.sparse")

__all__ = ["Assembly", "LawSlot", "assemble"]


@dataclass(frozen=True, eq=False)
class LawSlot:
    """One element's law in the assembled system.

    Parameters
    ----------
    name : str
        Branch or shunt name.
    kind : {"branch", "shunt"}
    law : Law
    nodes : numpy.ndarray
        Node index of each terminal.
    states : slice
        Its states within ``z``.
    """

    name: str
    kind: str
    law: Law
    nodes: np.ndarray
    states: slice


@dataclass(frozen=True, eq=False)
class Assembly:
    """The assembled first-order system (see the module docstring).

    Parameters
    ----------
    system : CoupledSystem
    options : LawOptions
    slots : tuple of LawSlot
    a : scipy.sparse.csr_matrix
        ``(n_z, n_z)`` linear part.
    b : numpy.ndarray
        ``(n_z, 2 r)`` road input matrix, ``u = [ξ, ξ̇]``.
    c : numpy.ndarray
        ``(n_z,)`` constant part.
    node_capacitance : numpy.ndarray
        ``(n_node,)`` m³/Pa.
    z0 : numpy.ndarray
        Initial state: at rest at the operating point.
    scale : numpy.ndarray
        Typical magnitude of each state (absolute tolerances).
    reference_pressure : float
        ``p_ref`` in Pa (0 for the linear laws).
    """

    system: CoupledSystem
    options: LawOptions
    slots: tuple[LawSlot, ...]
    a: sparse.csr_matrix
    b: np.ndarray
    c: np.ndarray
    node_capacitance: np.ndarray
    z0: np.ndarray
    scale: np.ndarray
    reference_pressure: float

    @property
    def n_dof(self) -> int:
        """Mechanical DOFs."""
        return self.system.mechanics.n_dof

    @property
    def pressure_slice(self) -> slice:
        """Node pressures within ``z``."""
        n = self.n_dof
        return slice(2 * n, 2 * n + self.node_capacitance.size)

    def __post_init__(self) -> None:
        # what the right-hand side and the Jacobian need of each nonlinear law, computed
        # once: its pressure rows, 1/C of its nodes, its state rows and the Jacobian's
        # sparsity pattern (the values are filled at every call)
        ps = self.pressure_slice
        nonlinear = tuple(sl for sl in self.slots if not sl.law.is_linear)
        # the groups of like laws (groups.by_batch_key) serve the right-hand side and the
        # Jacobian: each group's law is evaluated, and differentiated, on all its members at once
        groups = by_batch_key(nonlinear)
        object.__setattr__(self, "_groups", tuple(law_group(members, ps.start, self.node_capacitance)
                                                 for members in groups))
        # where each group's Jacobian blocks go: (∂q/∂p, ∂q/∂x, ∂ẋ/∂p, ∂ẋ/∂x) of shape
        # (a, b, k); the flow rows are scaled by −1/C of their node afterwards (the scale
        # depends on the row only: flow blocks sit on pressure rows, the others on state rows)
        plan, rows, cols = [], [], []
        for _, p_rows, x_rows, _, _ in self._groups:
            blocks = []
            for j, (r_idx, c_idx) in enumerate(((p_rows, p_rows), (p_rows, x_rows), (x_rows, p_rows),
                                                (x_rows, x_rows))):
                shape = (r_idx.shape[0], c_idx.shape[0], r_idx.shape[1])
                if not shape[0] * shape[1]:
                    continue
                rows.append(np.broadcast_to(r_idx[:, None, :], shape).ravel())
                cols.append(np.broadcast_to(c_idx[None, :, :], shape).ravel())
                blocks.append(j)
            plan.append(tuple(blocks))
        object.__setattr__(self, "_plan", tuple(plan))
        object.__setattr__(self, "_pattern", (np.concatenate(rows).astype(np.intp) if rows else np.zeros(0, np.intp),
                                              np.concatenate(cols).astype(np.intp) if cols else np.zeros(0, np.intp)))
        object.__setattr__(self, "_c_column", readonly(self.c[:, None]))
        # one matrix takes the state, the road input and every group's terminal flows and
        # state derivatives to ż: [a, B, then per group its incidence and the identity on its states]
        columns = [self.b]
        for _, p_rows, x_rows, touched, incidence in self._groups:
            flows = np.zeros((self.z0.size, incidence.shape[1]))
            flows[touched] = incidence
            states = np.zeros((self.z0.size, x_rows.size))
            states[x_rows.ravel(), np.arange(x_rows.size)] = 1.0
            columns += [flows, states]
        # with the linear part in front: one sparse product gives ż − c from [z, u, terms]
        object.__setattr__(self, "_whole", sparse.hstack([sparse.csr_matrix(self.a), sparse.csr_matrix(
            np.hstack(columns))], format="csr"))
        object.__setattr__(self, "_nonlinear", nonlinear)
        r, c = self._pattern
        s = np.unique(np.concatenate([r, c]))
        object.__setattr__(self, "_block_map", (readonly(s, np.intp), np.searchsorted(s, r) * s.size + np.searchsorted(s, c)))
        # the scale of each row of the laws' values: −1/C on a pressure row, 1 on a state row
        row_scale = np.ones(self.z0.size)
        row_scale[ps] = -1.0 / self.node_capacitance
        object.__setattr__(self, "_value_scale", readonly(row_scale[r]))

    @property
    def nonlinear(self) -> tuple[LawSlot, ...]:
        """The slots whose law is nonlinear."""
        return self._nonlinear

    def derivative(self, z: np.ndarray, u: np.ndarray, rows: slice | None = None) -> np.ndarray:
        """``ż`` at state ``z`` and input ``u``; both may carry a trailing sample axis.

        Parameters
        ----------
        z : numpy.ndarray
            ``(n_z,)`` or ``(n_z, nt)``.
        u : numpy.ndarray
            ``(2 r,)`` or ``(2 r, nt)``.
        rows : slice, optional
            Only these rows of ``ż`` (e.g. the accelerations), each equal to the same row of
            the whole; all when omitted.

        Returns
        -------
        numpy.ndarray
            The shape of ``z`` (its rows ``rows``).
        """
        if z.ndim == 1:
            return self.derivative(z[:, None], np.asarray(u)[:, None], rows)[:, 0]
        m = z.shape[1]
        whole, c, used = self._whole, self._c_column, None
        if rows is not None:                                        # the columns the asked rows read
            whole, c = whole[rows], c[rows]
            used = np.zeros(whole.shape[1], dtype=bool)
            used[whole.indices] = True
        parts, start = [z, u], z.shape[0] + u.shape[0]
        for law, p_rows, x_rows, _, incidence in self._groups:   # every law of a group at once
            stop = start + incidence.shape[1] + x_rows.size
            if used is None or used[start:stop].any():             # terms no asked row reads are not made
                q, xd = law.evaluate(z[p_rows], z[x_rows])         # (n_t, k, m), (n_s, k, m)
                parts += [q.reshape(-1, m), xd.reshape(-1, m)]
            else:
                parts.append(np.zeros((stop - start, m)))
            start = stop
        out = whole @ np.concatenate(parts)                         # a z, B u and the laws' terms
        out += c
        return out

    def jacobian(self, z: np.ndarray) -> sparse.csc_matrix:
        """``∂ż/∂z`` at ``z`` (exact: the linear part plus each nonlinear law's blocks).

        Parameters
        ----------
        z : numpy.ndarray
            ``(n_z,)``.

        Returns
        -------
        scipy.sparse.csc_matrix
        """
        if not self._nonlinear:
            return self.a.tocsc()
        base, pos, indices, indptr = self._csc
        data = base.copy()
        np.add.at(data, pos, self._law_values(z[:, None])[:, 0] * self._value_scale)
        n = self.z0.size
        return sparse.csc_matrix((data, indices, indptr), shape=(n, n))

    @property
    def nonlinear_indices(self) -> np.ndarray:
        """The states ``S`` the nonlinear laws' Jacobian blocks sit on (rows and columns):
        outside ``S × S`` the Jacobian is the constant ``a``."""
        return self._block_map[0]

    def _law_values(self, z: np.ndarray) -> np.ndarray:
        """The nonlinear laws' Jacobian values at the ``m`` columns of ``z``, ``(n_values, m)``
        in the order of ``_pattern``, before their rows are scaled (``_value_scale``)."""
        m = z.shape[1]
        vals = []
        for (law, p_rows, x_rows, _, _), blocks in zip(self._groups, self._plan):
            derivatives = law.jacobian(z[p_rows], z[x_rows])   # (a, b, k, m) each
            vals += [derivatives[j].reshape(-1, m) for j in blocks]
        return np.concatenate(vals) if vals else np.zeros((0, m))

    @property
    def _csc(self) -> tuple:
        """The Jacobian's CSC structure (the linear part's pattern and the laws'), computed once:
        the linear part's values on it and where each law value goes."""
        cached = self.__dict__.get("_csc_cache")
        if cached is None:
            n = self.z0.size
            r, c = self._pattern
            a = self.a.tocoo()
            rows = np.concatenate([a.row, r]).astype(np.intp)
            cols = np.concatenate([a.col, c]).astype(np.intp)
            key = cols * n + rows                       # CSC order: by column, then row
            uniq, where = np.unique(key, return_inverse=True)
            indices, col_of = (uniq % n).astype(np.int32), uniq // n
            indptr = np.searchsorted(col_of, np.arange(n + 1)).astype(np.int32)
            base = np.zeros(uniq.size)
            np.add.at(base, where[:a.nnz], a.data)
            cached = (base, where[a.nnz:], indices, indptr)
            object.__setattr__(self, "_csc_cache", cached)
        return cached


def assemble(system: CoupledSystem, chamber_capacitance: Mapping[str, float],
             options: LawOptions | None = None) -> Assembly:
    """Assemble the coupled system's first-order form.

    Parameters
    ----------
    system : CoupledSystem
        One design, with a network.
    chamber_capacitance : mapping
        Port node -> chamber capacitance in m³/Pa
        (:attr:`hiirs.system.physical.PhysicalModel.capacitances`).
    options : LawOptions, optional
        Linear (default) or nonlinear laws.

    Returns
    -------
    Assembly

    Raises
    ------
    ModelError
        For a batch, a system without network, or a node without any capacitance.
    """
    opts = options if options is not None else LawOptions()
    net = system.network
    if net is None or system.design_shape:
        raise ModelError("the time-domain simulator needs one design with a hydraulic network")
    if not opts.linear and opts.pressure is None:
        raise ModelError("nonlinear laws need the charge pressure (LawOptions.pressure)")
    p_ref = 0.0 if opts.linear else float(opts.pressure)
    mech = system.mechanics
    n = mech.n_dof
    nodes = net.all_nodes
    n_node = len(nodes)
    slots, offset = [], 2 * n + n_node
    for kind, items in (("branch", net.branches), ("shunt", net.shunts)):
        for it in items:
            law = time_domain_law(it.element, opts, it.name)
            ends = (it.inlet, it.outlet) if kind == "branch" else (it.node,)
            idx = np.array([net.node_index(e) for e in ends])
            slots.append(LawSlot(it.name, kind, law, idx, slice(offset, offset + law.n_states)))
            offset += law.n_states
    nz = offset
    cap = np.zeros(n_node)
    for port, value in chamber_capacitance.items():
        cap[net.node_index(port)] += float(value)
    for sl in slots:
        np.add.at(cap, sl.nodes, sl.law.capacitance)
    if np.any(cap <= 0):
        raise ModelError(f"node {nodes[int(np.argmin(cap > 0))]!r} has no capacitance (no line end, "
                         "chamber or compliance): add a compliance element there")
    a = np.zeros((nz, nz))
    b = np.zeros((nz, 2 * len(mech.road_names)))
    c = np.zeros(nz)
    minv = np.linalg.inv(mech.mass)
    w = np.asarray(system.displacement_map)
    npt = w.shape[0]
    yv, vv, pp = slice(0, n), slice(n, 2 * n), slice(2 * n, 2 * n + n_node)
    a[yv, vv] = np.eye(n)
    a[vv, yv] = -minv @ mech.stiffness
    a[vv, vv] = -minv @ mech.damping
    a[vv, 2 * n:2 * n + npt] = -minv @ w.T
    c[vv] = minv @ w.T @ np.full(npt, p_ref)
    r = len(mech.road_names)
    b[vv, :r] = minv @ mech.road_stiffness
    b[vv, r:] = minv @ mech.road_damping
    a[2 * n:2 * n + npt, vv] = w / cap[:npt, None]
    for sl in slots:
        if not sl.law.is_linear:
            continue
        law = sl.law
        pr = pp.start + sl.nodes
        inv_c = 1.0 / cap[sl.nodes][:, None]
        a[np.ix_(pr, pr)] -= law.d * inv_c
        if law.n_states:
            a[np.ix_(pr, np.arange(sl.states.start, sl.states.stop))] -= law.c * inv_c
            a[sl.states, sl.states] = law.a
            a[np.ix_(np.arange(sl.states.start, sl.states.stop), pr)] = law.b
            np.add.at(c, pr, (law.c @ law.x0) / cap[sl.nodes])
            c[sl.states] -= law.a @ law.x0 + law.b @ np.full(law.n_terminals, p_ref)
        np.add.at(c, pr, (law.d @ np.full(law.n_terminals, p_ref)) / cap[sl.nodes])
    z0 = np.zeros(nz)
    z0[pp] = p_ref
    scale = np.concatenate([np.full(n, 1e-2), np.full(n, 1e-1), np.full(n_node, 1e5)]
                           + [np.asarray(sl.law.scale, dtype=np.float64) for sl in slots])
    for sl in slots:
        z0[sl.states] = sl.law.x0
    for arr in (b, c, cap, z0, scale):
        arr.setflags(write=False)
    return Assembly(system, opts, tuple(slots), sparse.csr_matrix(a), b, c, cap, z0, scale, p_ref)
