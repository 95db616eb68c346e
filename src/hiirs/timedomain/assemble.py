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
from scipy import sparse

from hiirs.errors import ModelError
from hiirs.system.coupled import CoupledSystem
from hiirs.timedomain.base import Law, readonly
from hiirs.timedomain.groups import by_batch_key, law_group
from hiirs.timedomain.laws import LawOptions, time_domain_law

__all__ = ["Assembly", "LawSlot", "assemble", "chamber_capacitances"]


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
        # the groups of like laws (groups.by_batch_key) serve the right-hand side; for the
        # Jacobian a stateless two-terminal group (the check valves) is one batch through
        # its conductance, every other law gives its own blocks
        groups = by_batch_key(nonlinear)
        batched = [g for g in groups if getattr(g[0].law, "batch_key", None) is not None
                   and g[0].law.n_states == 0 and g[0].law.n_terminals == 2]
        single = [sl for g in groups if not any(g is b for b in batched) for sl in g]
        plan, rows, cols = [], [], []
        for sl in single:
            pr = ps.start + sl.nodes
            xr = np.arange(sl.states.start, sl.states.stop)
            inv = 1.0 / self.node_capacitance[sl.nodes]
            plan.append((sl, pr, inv, xr))
            for r_idx, c_idx in ((pr, pr), (pr, xr), (xr, pr), (xr, xr)):
                rr, cc = np.meshgrid(r_idx, c_idx, indexing="ij")
                rows.append(rr.ravel())
                cols.append(cc.ravel())
        batches = []
        for members in batched:
            pr = np.array([ps.start + sl.nodes for sl in members], dtype=np.intp)       # (k, 2)
            inv = np.array([1.0 / self.node_capacitance[sl.nodes] for sl in members])  # (k, 2)
            batches.append((type(members[0].law).batched(tuple(sl.law for sl in members)), pr, inv))
            rows.append(np.repeat(pr, 2, axis=1).ravel())   # per law: (a,a) (a,b) (b,a) (b,b)
            cols.append(np.tile(pr, (1, 2)).ravel())
        object.__setattr__(self, "_bc", readonly(np.hstack([self.b, self.c[:, None]])))
        object.__setattr__(self, "_groups", tuple(law_group(members, ps.start, self.node_capacitance)
                                                 for members in groups))
        object.__setattr__(self, "_nonlinear", nonlinear)
        object.__setattr__(self, "_plan", tuple(plan))
        object.__setattr__(self, "_batches", tuple(batches))
        object.__setattr__(self, "_pattern", (np.concatenate(rows).astype(np.intp) if rows else np.zeros(0, np.intp),
                                              np.concatenate(cols).astype(np.intp) if cols else np.zeros(0, np.intp)))
        r, c = self._pattern
        s = np.unique(np.concatenate([r, c]))
        object.__setattr__(self, "_block_map", (readonly(s), np.searchsorted(s, r) * s.size + np.searchsorted(s, c)))

    @property
    def nonlinear(self) -> tuple[LawSlot, ...]:
        """The slots whose law is nonlinear."""
        return self._nonlinear

    def derivative(self, z: np.ndarray, u: np.ndarray) -> np.ndarray:
        """``ż`` at state ``z`` and input ``u``; both may carry a trailing sample axis.

        Parameters
        ----------
        z : numpy.ndarray
            ``(n_z,)`` or ``(n_z, nt)``.
        u : numpy.ndarray
            ``(2 r,)`` or ``(2 r, nt)``.

        Returns
        -------
        numpy.ndarray
            The shape of ``z``.
        """
        if z.ndim == 1:
            return self.derivative(z[:, None], np.asarray(u)[:, None])[:, 0]
        out = self.a @ z
        out += self._bc @ np.vstack([u, np.ones((1, z.shape[1]))])       # B u + c
        m = z.shape[1]
        for law, p_rows, x_rows, touched, incidence in self._groups:   # every law of a group at once
            q, xd = law.evaluate(z[p_rows], z[x_rows])                  # (n_t, k, m), (n_s, k, m)
            out[touched] += incidence @ q.reshape(-1, m)
            if x_rows.size:
                out[x_rows.ravel()] += xd.reshape(-1, m)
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
        np.add.at(data, pos, self._law_values(z))
        n = self.z0.size
        return sparse.csc_matrix((data, indices, indptr), shape=(n, n))

    @property
    def nonlinear_indices(self) -> np.ndarray:
        """The states ``S`` the nonlinear laws' Jacobian blocks sit on (rows and columns):
        outside ``S × S`` the Jacobian is the constant ``a``."""
        return self._block_map[0]

    def nonlinear_block(self, z: np.ndarray) -> np.ndarray:
        """The nonlinear laws' part of the Jacobian on ``S × S`` (:attr:`nonlinear_indices`), dense.

        ``jacobian(z) = a + P N Pᵀ`` with ``N`` this block and ``P`` the columns of the
        identity at ``S``.

        Parameters
        ----------
        z : numpy.ndarray
            ``(n_z,)``.

        Returns
        -------
        numpy.ndarray
            ``(|S|, |S|)``.
        """
        s, where = self._block_map
        block = np.zeros(s.size * s.size)
        if where.size:
            np.add.at(block, where, self._law_values(z))
        return block.reshape(s.size, s.size)

    def _law_values(self, z: np.ndarray) -> np.ndarray:
        """The nonlinear laws' Jacobian values at ``z``, in the order of ``_pattern``."""
        vals = []
        for sl, pr, inv, xr in self._plan:
            dq_dp, dq_dx, dx_dp, dx_dx = sl.law.jacobian(z[pr], z[sl.states])
            for blk in (-np.asarray(dq_dp) * inv[:, None], -np.asarray(dq_dx) * inv[:, None], dx_dp, dx_dx):
                vals.append(np.asarray(blk, dtype=np.float64).ravel())
        for batch, pr, inv in self._batches:  # -g/C [[1, -1], [-1, 1]] per law, rows scaled by 1/C
            g = batch.conductance(z[pr[:, 0]] - z[pr[:, 1]])
            vals.append((-g[:, None] * np.array([1.0, -1.0, -1.0, 1.0]) * np.repeat(inv, 2, axis=1)).ravel())
        return np.concatenate(vals) if vals else np.zeros(0)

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


def chamber_capacitances(system: CoupledSystem, strokes: Mapping[str, float], bulk_modulus: float) -> dict[str, float]:
    """Each chamber's oil compliance at mid-stroke, ``A · stroke/2 / β``.

    Parameters
    ----------
    system : CoupledSystem
        With a network.
    strokes : mapping
        Cylinder name -> full stroke in m.
    bulk_modulus : float
        Oil bulk modulus β in Pa.

    Returns
    -------
    dict
        Port node -> capacitance in m³/Pa.
    """
    out = {}
    for ch in system.chambers:
        if ch.cylinder not in strokes:
            raise ModelError(f"chamber {ch.node!r}: no stroke given for cylinder {ch.cylinder!r}")
        out[ch.node] = float(ch.area) * 0.5 * float(strokes[ch.cylinder]) / float(bulk_modulus)
    return out


def assemble(system: CoupledSystem, chamber_capacitance: Mapping[str, float],
             options: LawOptions | None = None) -> Assembly:
    """Assemble the coupled system's first-order form.

    Parameters
    ----------
    system : CoupledSystem
        One design, with a network.
    chamber_capacitance : mapping
        Port node -> chamber capacitance in m³/Pa (:func:`chamber_capacitances`).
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
