"""Where each part of a circuit schematic goes (geometry only, in inches; no drawing).

The network is cut into **terminals** (the chamber ports and every internal node that
does not join exactly two branches) and **paths** (the runs of branches between two
terminals through nodes that join exactly two). Each terminal is a vertical bus at its own
column; each path is a horizontal lane between its two terminals' columns, its elements
evenly along it. The columns are ordered cylinder by cylinder (left struts first) with the
junctions between, at the barycentre of their neighbours; they are spaced so that every
lane has room for its elements. Lanes are stacked greedily, a lane with shunts or a motor
leaving room above it for their symbols.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

__all__ = ["Path", "Layout", "layout", "weight"]

#: width of one element's slot along a lane, in
PITCH = 1.35
#: smallest distance between two columns, in
GAP = 0.75
#: height of one lane slot, in
SLOT = 0.72
#: lane slots a tall symbol (accumulator, motor-generator) needs above its lane
TALL = 2


@dataclass(frozen=True)
class Path:
    """A run of branches between two terminals.

    Parameters
    ----------
    start, end : str
        Terminal nodes.
    branches : tuple of (str, bool)
        Branch names in order from ``start``, each with whether it points along the path
        (inlet before outlet).
    nodes : tuple of str
        The internal nodes between them, in order (``len(branches) - 1``).
    """

    start: str
    end: str
    branches: tuple[tuple[str, bool], ...]
    nodes: tuple[str, ...]


@dataclass(frozen=True)
class Layout:
    """The schematic's geometry.

    Parameters
    ----------
    column : dict
        Terminal -> x (in).
    paths : tuple of Path
    lane : tuple of float
        The y (in, downwards negative) of each path's lane.
    width, depth : float
        Extent of the columns and of the lanes (in).
    tall : frozenset of str
        Branches drawn with a tall symbol, two slots wide.
    """

    column: dict
    paths: tuple[Path, ...]
    lane: tuple[float, ...]
    width: float
    depth: float
    tall: frozenset = frozenset()

    def slots(self, k: int) -> list[float]:
        """The x of the centre of each element of path ``k``, and of each node between them.

        Parameters
        ----------
        k : int

        Returns
        -------
        centres, nodes : list of float
        """
        x0, x1 = self.span(k)
        w = weight(self.paths[k], self.tall)
        edges = np.concatenate([[0.0], np.cumsum(w)]) / sum(w) * (x1 - x0) + x0
        return list(0.5 * (edges[1:] + edges[:-1])), list(edges[1:-1])

    def span(self, k: int) -> tuple[float, float]:
        """The x of the start and end of path ``k``.

        Parameters
        ----------
        k : int

        Returns
        -------
        tuple of float
        """
        p = self.paths[k]
        return self.column[p.start], self.column[p.end]


def weight(path: Path, tall=frozenset()) -> list[float]:
    """The slots each element of a path takes (two for a tall one).

    Parameters
    ----------
    path : Path
    tall : set of str
        Branches drawn with a tall symbol.

    Returns
    -------
    list of float
    """
    return [2.0 if b in tall else 1.0 for b, _ in path.branches]


def _paths(net) -> list[Path]:
    touching: dict[str, list] = {n: [] for n in net.all_nodes}
    for b in net.branches:
        touching[b.inlet].append(b)
        touching[b.outlet].append(b)
    terminals = set(net.ports) | {n for n, bs in touching.items() if len(bs) != 2}
    if not terminals - set(net.ports) and not net.ports:
        terminals = {net.all_nodes[0]}
    seen, out = set(), []
    for t in [n for n in net.all_nodes if n in terminals]:
        for first in touching[t]:
            if first.name in seen:
                continue
            node, br, steps, inner = t, first, [], []
            while True:
                seen.add(br.name)
                forward = br.inlet == node
                steps.append((br.name, forward))
                node = br.outlet if forward else br.inlet
                if node in terminals:
                    break
                inner.append(node)
                br = next(b for b in touching[node] if b.name != br.name)
            out.append(Path(t, node, tuple(steps), tuple(inner)))
    return out


def _order(net, paths: list[Path], side: dict[str, float]) -> list[str]:
    """Terminals left to right: cylinder blocks by ``side`` (strut lateral order), junctions between."""
    ports = list(net.ports)
    cyl_of = {c.node: c.cylinder for c in side["chambers"]}
    cylinders = list(dict.fromkeys(cyl_of[p] for p in ports))
    rank = sorted(cylinders, key=lambda c: (side["y"].get(c, 0.0) * -1, -side["x"].get(c, 0.0)))
    n_left = sum(1 for c in rank if side["y"].get(c, 0.0) > 0) or (len(rank) + 1) // 2
    junctions = sorted(({p.start for p in paths} | {p.end for p in paths}) - set(ports))
    value = {}
    for k, c in enumerate(rank):
        v = k if k < n_left else k + len(junctions) + 1
        for j, p in enumerate(p for p in ports if cyl_of[p] == c):
            value[p] = v + 0.1 * j
    for j in junctions:
        value[j] = n_left + 0.5 * len(junctions)
    for _ in range(8):
        for j in junctions:
            nb = [value[p.end if p.start == j else p.start] for p in paths if j in (p.start, p.end)
                  and p.start != p.end]
            value[j] = float(np.mean(nb)) if nb else value[j]
    blocks = {c: min(value[p] for p in ports if cyl_of[p] == c) for c in cylinders}
    keyed = [(blocks[cyl_of[p]], 0, ports.index(p), p) for p in ports] + \
            [(value[j], 1, k, j) for k, j in enumerate(junctions)]
    return [t for *_, t in sorted(keyed)]


def _columns(order: list[str], paths: list[Path], slots: list[float]) -> dict[str, float]:
    """The smallest x, left to right, that gives every lane ``PITCH`` per slot of its elements."""
    pos = {t: i for i, t in enumerate(order)}
    x: dict[str, float] = {}
    for i, t in enumerate(order):
        xi = 0.0 if i == 0 else x[order[i - 1]] + GAP
        for p, n in zip(paths, slots):
            a, b = sorted((pos[p.start], pos[p.end]))
            if b == i and a < i:
                xi = max(xi, x[order[a]] + PITCH * n)
        x[t] = xi
    return x


def _lanes(paths: list[Path], x: dict[str, float], tall: list[int]) -> list[float]:
    """Greedy stacking: shorter lanes nearer the cylinders; a lane keeps ``tall[k]`` slots."""
    taken: list[list[tuple[float, float]]] = []
    lane = [0.0] * len(paths)
    order = sorted(range(len(paths)), key=lambda k: (abs(x[paths[k].end] - x[paths[k].start]), k))
    for k in order:
        lo, hi = sorted((x[paths[k].start], x[paths[k].end]))
        lo, hi = lo - 0.2, hi + 0.2
        h = tall[k]
        slot = 0
        while True:
            while len(taken) < slot + h:
                taken.append([])
            if all(hi < a or lo > b for s in range(slot, slot + h) for a, b in taken[s]):
                break
            slot += 1
        for s in range(slot, slot + h):
            taken[s].append((lo, hi))
        lane[k] = -SLOT * (slot + h)
    return lane


def layout(net, chambers, strut_y: dict[str, float], strut_x: dict[str, float], tall_branches: set[str]) -> Layout:
    """The geometry of a network's schematic.

    Parameters
    ----------
    net : Network
    chambers : tuple of Chamber
        Which cylinder each port belongs to.
    strut_y, strut_x : dict
        Cylinder -> lateral (left positive) and longitudinal position, m (for the order).
    tall_branches : set of str
        Branches drawn with a tall symbol above their lane (motor-generators).

    Returns
    -------
    Layout
    """
    paths = _paths(net)
    order = _order(net, paths, {"chambers": chambers, "y": strut_y, "x": strut_x})
    x = _columns(order, paths, [sum(weight(p, tall_branches)) for p in paths])
    count: dict[str, int] = {}
    for s in net.shunts:
        count[s.node] = count.get(s.node, 0) + 1
    # slots of each lane: one, TALL with a shunt or a motor above it, one more per further shunt at a node
    tall = [max([1] + [TALL if any(b in tall_branches for b, _ in p.branches) else 1]
                + [TALL + count[n] - 1 for n in p.nodes if n in count]) for p in paths]
    lane = _lanes(paths, x, tall)
    depth = -min(lane) if lane else SLOT
    return Layout(x, tuple(paths), tuple(lane), max(x.values()) if x else 0.0, depth, frozenset(tall_branches))
