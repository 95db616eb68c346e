"""The circuit as data: named nodes, ports, series branches and shunts."""

from __future__ import annotations

from dataclasses import dataclass, field

from hiirs.elements.base import SeriesElement, ShuntElement
from hiirs.errors import NetworkError

__all__ = ["Branch", "Shunt", "Network"]


@dataclass(frozen=True)
class Branch:
    """A series element from ``inlet`` to ``outlet``.

    The positive flow direction is from inlet to outlet; the element's transfer matrix
    maps ``[P, Q]`` at the inlet to ``[P, Q]`` at the outlet.
    """

    name: str
    element: SeriesElement
    inlet: str
    outlet: str


@dataclass(frozen=True)
class Shunt:
    """A shunt element drawing flow from ``node`` to the reference."""

    name: str
    element: ShuntElement
    node: str


@dataclass(frozen=True)
class Network:
    """A hydraulic network.

    Parameters
    ----------
    ports : tuple of str
        Nodes where flow is injected from outside (the cylinder chambers), in the order
        of the port admittance matrix.
    nodes : tuple of str
        Internal nodes.
    branches : tuple of Branch
        Series elements.
    shunts : tuple of Shunt
        Shunt elements.
    aliases : tuple of (str, str)
        Extra names for nodes (``(alias, node)``); a chain uses them to keep the paper's
        node numbering across a tee, whose two sides are one node.

    Raises
    ------
    NetworkError
        On a duplicate name, an element referring to an unknown node, a node no element
        touches, a branch from a node to itself, or a group of nodes joined to no port.
    """

    ports: tuple[str, ...]
    nodes: tuple[str, ...]
    branches: tuple[Branch, ...]
    shunts: tuple[Shunt, ...] = ()
    aliases: tuple[tuple[str, str], ...] = field(default=())

    def __post_init__(self) -> None:
        for name in ("ports", "nodes", "branches", "shunts", "aliases"):
            object.__setattr__(self, name, tuple(getattr(self, name)))
        all_nodes = self.ports + self.nodes
        seen: set[str] = set()
        for n in all_nodes:
            if not isinstance(n, str) or not n:
                raise NetworkError(f"node name {n!r}: expected a non-empty string")
            if n in seen:
                raise NetworkError(f"node {n!r} is declared twice")
            seen.add(n)
        for alias, target in self.aliases:
            if alias in seen:
                raise NetworkError(f"alias {alias!r} clashes with a node name")
            if target not in all_nodes:
                raise NetworkError(f"alias {alias!r} refers to unknown node {target!r}")
        names: set[str] = set()
        touched: set[str] = set()
        for el in self.branches + self.shunts:
            if el.name in names:
                raise NetworkError(f"element name {el.name!r} is used twice")
            names.add(el.name)
        for b in self.branches:
            if not isinstance(b.element, SeriesElement):
                raise NetworkError(f"branch {b.name!r}: element {b.element!r} has no transfer(s)")
            for end in (b.inlet, b.outlet):
                if end not in seen:
                    raise NetworkError(
                        f"branch {b.name!r} refers to unknown node {end!r}; known: {sorted(seen)}")
            if b.inlet == b.outlet:
                raise NetworkError(f"branch {b.name!r} joins node {b.inlet!r} to itself")
            touched.update((b.inlet, b.outlet))
        for sh in self.shunts:
            if not isinstance(sh.element, ShuntElement):
                raise NetworkError(f"shunt {sh.name!r}: element {sh.element!r} has no admittance(s)")
            if sh.node not in seen:
                raise NetworkError(
                    f"shunt {sh.name!r} refers to unknown node {sh.node!r}; known: {sorted(seen)}")
            touched.add(sh.node)
        for n in self.nodes:
            if n not in touched:
                raise NetworkError(f"node {n!r} is floating: no element is connected to it")
        # every internal node must be joined to a port through branches
        adj: dict[str, set[str]] = {n: set() for n in all_nodes}
        for b in self.branches:
            adj[b.inlet].add(b.outlet)
            adj[b.outlet].add(b.inlet)
        reached = set(self.ports)
        stack = list(self.ports)
        while stack:
            for m in adj[stack.pop()]:
                if m not in reached:
                    reached.add(m)
                    stack.append(m)
        loose = [n for n in self.nodes if n not in reached]
        if loose:
            raise NetworkError(f"node {loose[0]!r} is floating: no path of branches joins it "
                               f"to a port ({len(loose)} such node(s))")

    @property
    def all_nodes(self) -> tuple[str, ...]:
        """Ports first, then internal nodes: the order of every nodal array."""
        return self.ports + self.nodes

    def node_index(self, name: str) -> int:
        """Index of a node (or alias) in :attr:`all_nodes`.

        Parameters
        ----------
        name : str
            Port or internal node name, or an alias of one.

        Returns
        -------
        int
            Position in :attr:`all_nodes` (ports first), the index of every nodal array.

        Raises
        ------
        NetworkError
            For an unknown name.
        """
        target = dict(self.aliases).get(name, name)
        try:
            return self.all_nodes.index(target)
        except ValueError:
            raise NetworkError(f"unknown node {name!r}; known: {list(self.all_nodes)}") from None

    def branch_index(self, name: str) -> int:
        """Index of a branch by name.

        Parameters
        ----------
        name : str
            :attr:`Branch.name`.

        Returns
        -------
        int
            Position in :attr:`branches` (the branch axis of flow arrays).

        Raises
        ------
        NetworkError
            For an unknown name.
        """
        for k, b in enumerate(self.branches):
            if b.name == name:
                return k
        raise NetworkError(f"unknown branch {name!r}; known: {[b.name for b in self.branches]}")

    def shunt_index(self, name: str) -> int:
        """Index of a shunt by name.

        Parameters
        ----------
        name : str
            :attr:`Shunt.name`.

        Returns
        -------
        int
            Position in :attr:`shunts` (the shunt axis of flow arrays).

        Raises
        ------
        NetworkError
            For an unknown name.
        """
        for k, sh in enumerate(self.shunts):
            if sh.name == name:
                return k
        raise NetworkError(f"unknown shunt {name!r}; known: {[sh.name for sh in self.shunts]}")
