"""Build a chain of two-ports between two nodes (the paper's Eq. 15) as network pieces."""

from __future__ import annotations

from collections.abc import Sequence

from hiirs.elements.base import SeriesElement, ShuntElement
from hiirs.errors import NetworkError
from hiirs.network.graph import Branch, Shunt

__all__ = ["chain"]


def chain(name: str, inlet: str, outlet: str,
          segments: Sequence[SeriesElement | ShuntElement],
          ) -> tuple[tuple[str, ...], tuple[Branch, ...], tuple[Shunt, ...], tuple[tuple[str, str], ...]]:
    """Lay ``segments`` in order from ``inlet`` to ``outlet``.

    Nodes are numbered as in the paper: the inlet is ``X1``, segment ``k`` joins
    ``X_k`` to ``X_{k+1}``, the outlet is ``X_{m+1}``. Internal node ``X_j`` is named
    ``f"{name}.x{j}"``. A shunt segment (a tee with an accumulator) adds no node: its two
    sides ``X_k`` and ``X_{k+1}`` are one node and the second name is an alias.

    Parameters
    ----------
    name : str
        Chain name, the prefix of its node and element names (``"a"`` gives ``a.x2``,
        element ``a.3`` for segment 3).
    inlet, outlet : str
        End nodes (ports or internal nodes declared elsewhere).
    segments : sequence of elements
        Series elements (with ``transfer``) and shunt elements (with ``admittance``).

    Returns
    -------
    nodes, branches, shunts, aliases : tuples
        Pieces to pass to :class:`~hiirs.network.Network`.
    """
    if not segments:
        raise NetworkError(f"chain {name!r}: expected at least one segment")
    nodes: list[str] = []
    branches: list[Branch] = []
    shunts: list[Shunt] = []
    aliases: list[tuple[str, str]] = []
    m = len(segments)
    series_after = [any(isinstance(x, SeriesElement) for x in segments[k + 1:]) for k in range(m)]
    if not any(isinstance(x, SeriesElement) for x in segments):
        raise NetworkError(f"chain {name!r}: expected at least one series element")
    alias_map: dict[str, str] = {}
    current = inlet  # physical node of X_k
    for k, seg in enumerate(segments, start=1):
        label = f"{name}.{k}"
        if isinstance(seg, SeriesElement):
            nxt = outlet if not series_after[k - 1] else f"{name}.x{k + 1}"
            if nxt != outlet:
                nodes.append(nxt)
            branches.append(Branch(label, seg, current, nxt))
            current = nxt
        elif isinstance(seg, ShuntElement):
            shunts.append(Shunt(label, seg, current))
            alias_map[f"{name}.x{k + 1}"] = current
        else:
            raise NetworkError(f"chain {name!r}, segment {k}: {seg!r} is not a hydraulic element")
    alias_map.setdefault(f"{name}.x1", inlet)
    alias_map.setdefault(f"{name}.x{m + 1}", outlet)
    aliases = [(a, t) for a, t in alias_map.items() if a != t]
    return tuple(nodes), tuple(branches), tuple(shunts), tuple(aliases)
