"""The network reduction, compiled once: an elimination plan that runs on any array of ``s``.

A network's topology is turned once into a straight-line program over numbered entries
of its nodal admittance matrix: which element values are stamped into which entry, and
for each internal node (in a greedy minimum-degree order) which entries the elimination
reads and updates. Running the plan at an array of complex frequencies ``s`` of any
shape ``S`` — ``(nfreq,)``, or ``(nfreq, n_design)`` for a design study — costs a handful
of element-wise array operations per node, whatever the number of points:

* the port admittance ``Y_port(s)``, shape ``S + (n_port, n_port)``;
* ``log det Y_ii`` (the sum of the pivots' logarithms), shape ``S``: with
  ``det Y_nodal = det Y_ii · det Y_port`` it gives the determinant of the augmented
  matrix without forming it;
* the eliminated rows, from which every internal pressure (and every element flow)
  follows for given port pressures (:class:`Reduction`).

This is the only implementation of the reduction: the frequency response, the modal
problem, the energy balance and the design sweeps all run it.

Element values are evaluated once per distinct element (the twelve equal line segments
of the paper's circuit cost one pipeline evaluation), and an elimination step that would
repeat an earlier one bitwise (the same operations on the same values: the mirror chains
of the paper's circuit, a full car's other axle) takes its results instead. An element whose type is
frequency independent (a linear resistance) is evaluated at one point. On a design grid
(``s`` of shape ``(nfreq, n_design)`` whose columns are equal) an element with scalar
parameters is evaluated on one column and broadcast.
"""

from __future__ import annotations

import cmath
from dataclasses import dataclass

import numpy as np

from hiirs.elements import element_type
from hiirs.numerics.arrays import as_s
from hiirs.errors import ModelError
from hiirs.network.graph import Network
from hiirs.network.reduction import Reduction

__all__ = ["EliminationPlan", "Reduction", "compile_plan", "admittance_parameters",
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


def _slot_key(element: object) -> object:
    try:
        key = ("el", element)
        hash(key)
    except TypeError:
        key = ("id", id(element))
    return key


def _scalar_parameters(element: object) -> bool:
    """Whether every declared field (and the fluid's) of an element is a scalar."""
    etype = element_type(element)
    values = [getattr(element, f.name) for f in etype.fields if f.unit is not None]
    if etype.uses_fluid:
        fl = element.fluid
        values += [fl.density, fl.dynamic_viscosity, fl.bulk_modulus]
    return all(np.ndim(v) == 0 for v in values)


@dataclass(frozen=True, eq=False)
class EliminationPlan:
    """A network's reduction to its ports, compiled once (see the module docstring).

    Build with :func:`compile_plan`. Attributes are the compiled program; use
    :meth:`run` and :meth:`nodal_admittance`.
    """

    network: Network
    n_ports: int
    n_nodes: int
    elements: tuple
    branch_slots: tuple[int, ...]
    shunt_slots: tuple[int, ...]
    branch_inlets: tuple[int, ...]
    branch_outlets: tuple[int, ...]
    shunt_nodes: tuple[int, ...]
    stamps: tuple[tuple[int, int, int], ...]
    n_entries: int
    initial_entries: tuple[tuple[int, int, int], ...]
    program: tuple
    steps: tuple
    port_entries: tuple[tuple[int, int, int], ...]
    port_blocks: tuple[tuple[int, ...], ...]
    #: per step of ``program``: the earlier step whose results it repeats (-1: none)
    shared: tuple[int, ...] = ()
    #: per step: whether a later step repeats its results (they are kept)
    kept: tuple[bool, ...] = ()

    # ------------------------------------------------------------------ element values
    def _element_values(self, s, scalar: bool) -> list:
        """Per distinct element: its four admittance parameters (series) or admittance (shunt)."""
        grid = (not scalar) and s.ndim >= 2 and bool(np.all(s == s[..., :1]))
        out = []
        shunt = set(self.shunt_slots)
        for k, el in enumerate(self.elements):
            etype = element_type(el)
            if etype.frequency_independent:
                pt = np.zeros(1, dtype=np.complex128)
                at = pt
            elif scalar:
                at = s.reshape(1)
            elif grid and _scalar_parameters(el):
                at = s[..., :1]
            else:
                at = s
            if k in shunt:
                y = np.asarray(el.admittance(at), dtype=np.complex128)
                if etype.frequency_independent or scalar:
                    y = complex(y.reshape(-1)[0]) if (scalar or y.size == 1) else y
                out.append(y)
            else:
                t = np.asarray(el.transfer(at))
                y4 = admittance_parameters(t)
                if scalar or (etype.frequency_independent and t.shape[:-2] in ((1,), ())):
                    y4 = tuple(complex(np.asarray(v).reshape(-1)[0]) for v in y4)
                out.append(y4)
        return out

    def _initial(self, vals: list) -> list:
        e: list = [0.0] * self.n_entries
        first = [True] * self.n_entries
        for idx, k, par in self.stamps:
            v = vals[k] if par < 0 else vals[k][par]
            if first[idx]:  # the first value stamped into an entry is taken as it is (0 + v = v)
                e[idx] = v
                first[idx] = False
            else:
                e[idx] = e[idx] + v
        return e

    # ------------------------------------------------------------------ evaluations
    def nodal_admittance(self, s: np.ndarray) -> np.ndarray:
        """Dense nodal admittance matrix of every node (ports first).

        Parameters
        ----------
        s : array_like
            Complex frequencies in rad/s, any shape ``S``.

        Returns
        -------
        numpy.ndarray
            ``S + (N, N)``: the flow each node sends into the elements per unit of each
            node pressure.
        """
        s = as_s(s)
        e = self._initial(self._element_values(s, False))
        out = np.zeros(s.shape + (self.n_nodes, self.n_nodes), dtype=np.complex128)
        for i, j, idx in self.initial_entries:
            out[..., i, j] = e[idx]
        return out

    def run(self, s: np.ndarray) -> Reduction:
        """Reduce the network to its ports at every ``s``.

        Parameters
        ----------
        s : array_like
            Complex frequencies in rad/s, any shape ``S`` (a single point takes a scalar
            path, the Newton steps of the modal solver).

        Returns
        -------
        Reduction
            Port admittance ``S + (n_port, n_port)``, ``log det Y_ii`` and what recovers
            every internal pressure and flow.
        """
        s = as_s(s)
        scalar = s.size == 1
        vals = self._element_values(s, scalar)
        e = self._initial(vals)
        broken = False
        if scalar:
            for p, cols, ups in self.program:
                piv = e[p]
                if piv == 0 or not cmath.isfinite(piv):
                    broken = True
                    break
                inv = 1.0 / piv
                fs = [e[a] * inv for a in cols]
                for t, fi, b, fresh in ups:
                    e[t] = -fs[fi] * e[b] if fresh else e[t] - fs[fi] * e[b]
        else:
            store: dict[int, list] = {}
            with np.errstate(all="ignore"):
                for n, (p, cols, ups) in enumerate(self.program):
                    src = self.shared[n]
                    if src >= 0:  # the same values as an earlier step (an identical circuit)
                        for (t, _, _, _), v in zip(ups, store[src]):
                            e[t] = v
                        continue
                    inv = 1.0 / e[p]
                    fs = [e[a] * inv for a in cols]
                    for t, fi, b, fresh in ups:
                        e[t] = -fs[fi] * e[b] if fresh else e[t] - fs[fi] * e[b]
                    if self.kept[n]:
                        store[n] = [e[t] for t, _, _, _ in ups]
        return Reduction(self, s, tuple(e), tuple(vals), broken)


def compile_plan(network: Network) -> EliminationPlan:
    """Compile a network's reduction to its ports (structure only; no ``s`` is evaluated).

    Parameters
    ----------
    network : Network

    Returns
    -------
    EliminationPlan
    """
    elements: list = []
    keys: dict[object, int] = {}

    def slot(el) -> int:
        element_type(el)
        key = _slot_key(el)
        if key not in keys:
            keys[key] = len(elements)
            elements.append(el)
        return keys[key]

    idx = network.node_index
    branches = [(slot(b.element), idx(b.inlet), idx(b.outlet)) for b in network.branches]
    shunts = [(slot(sh.element), idx(sh.node)) for sh in network.shunts]
    n_ports, n_nodes = len(network.ports), len(network.all_nodes)
    ids: dict[tuple[int, int], int] = {}

    def eid(i: int, j: int) -> int:
        if (i, j) not in ids:
            ids[(i, j)] = len(ids)
        return ids[(i, j)]

    stamps: list[tuple[int, int, int]] = []  # (entry, slot, parameter 0..3 or -1 for a shunt)
    for k, i, o in branches:
        stamps += [(eid(i, i), k, 0), (eid(i, o), k, 1), (eid(o, i), k, 2), (eid(o, o), k, 3)]
    for k, i in shunts:
        stamps.append((eid(i, i), k, -1))
    initial = tuple((i, j, e) for (i, j), e in ids.items())
    order = elimination_order(n_ports, n_nodes, set(ids))
    alive = set(range(n_nodes))
    program, steps = [], []
    for k in order:
        if (k, k) not in ids:
            raise ModelError(f"node {network.all_nodes[k]!r} has no self-admittance")
        alive.discard(k)
        col = [i for i in sorted(alive) if (i, k) in ids]
        row = [j for j in sorted(alive) if (k, j) in ids]
        fs = [(ids[(i, k)], i) for i in col]
        ups = []
        for fi, (_, i) in enumerate(fs):
            for j in row:
                fresh = (i, j) not in ids
                ups.append((eid(i, j), fi, ids[(k, j)], fresh))
        program.append((ids[(k, k)], tuple(a for a, _ in fs), tuple(ups)))
        steps.append((k, ids[(k, k)], tuple((j, ids[(k, j)]) for j in row)))
    ports = tuple((i, j, e) for (i, j), e in ids.items() if i < n_ports and j < n_ports)
    shared = _shared_steps(program, stamps, len(ids))
    kept = [False] * len(program)
    for src in shared:
        if src >= 0:
            kept[src] = True
    return EliminationPlan(
        network, n_ports, n_nodes, tuple(elements),
        tuple(k for k, _, _ in branches), tuple(k for k, _ in shunts),
        tuple(i for _, i, _ in branches), tuple(o for _, _, o in branches),
        tuple(i for _, i in shunts), tuple(stamps), len(ids), initial, tuple(program),
        tuple(steps), ports, _components(n_ports, ports), shared, tuple(kept))


def _shared_steps(program, stamps, n_entries: int) -> tuple[int, ...]:
    """For each elimination step, an earlier step that computes bitwise the same values.

    Every entry gets an expression id: its stamps (element slot and parameter, in stamp
    order, as they are summed), then, step by step, the operation that updates it and the
    ids it reads. Two steps whose updated entries get the same ids, in the same order,
    perform the same floating-point operations on the same values: the second can take
    the first's results. Identical circuits (a full car's axles, the mirror chains of the
    paper's circuit) are reduced once.
    """
    intern: dict[tuple, int] = {}

    def iid(x: tuple) -> int:
        return intern.setdefault(x, len(intern))

    init: dict[int, list] = {}
    for entry, k, par in stamps:
        init.setdefault(entry, []).append((k, par))
    key = [iid(("init",) + tuple(init.get(e, ()))) for e in range(n_entries)]
    seen: dict[tuple, int] = {}
    out = []
    for n, (p, cols, ups) in enumerate(program):
        f = [iid(("f", key[a], key[p])) for a in cols]
        new = tuple(iid(("n", f[fi], key[b])) if fresh else iid(("u", key[t], f[fi], key[b]))
                    for t, fi, b, fresh in ups)
        first = seen.setdefault(new, n) if new else n
        out.append(first if first != n else -1)
        for (t, _, _, _), v in zip(ups, new):
            key[t] = v
    return tuple(out)


def _components(n_ports: int, entries) -> tuple[tuple[int, ...], ...]:
    """Groups of ports joined by the reduced admittance (independent circuits), in port order."""
    parent = list(range(n_ports))

    def root(i: int) -> int:
        while parent[i] != i:
            parent[i] = parent[parent[i]]
            i = parent[i]
        return i

    for i, j, _ in entries:
        parent[root(i)] = root(j)
    groups: dict[int, list[int]] = {}
    for i in range(n_ports):
        groups.setdefault(root(i), []).append(i)
    return tuple(tuple(g) for g in sorted(groups.values()))
