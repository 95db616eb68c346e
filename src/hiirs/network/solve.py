"""Solve a network at an array of ``s``: the elimination plan compiled and run in one call.

Convenience functions over :mod:`hiirs.network.plan`, the one implementation of the
network reduction. Code that evaluates the same network many times (the coupled system,
the modal solver) compiles the plan once and runs it.
"""

from __future__ import annotations

import numpy as np

from hiirs.network.graph import Network
from hiirs.network.plan import Reduction, admittance_parameters, compile_plan, elimination_order

__all__ = ["admittance_parameters", "NetworkSolution", "solve_network", "nodal_admittance",
           "elimination_order"]

#: The solution of a network at an array of ``s`` (an alias of :class:`~hiirs.network.plan.Reduction`).
NetworkSolution = Reduction


def solve_network(network: Network, s: np.ndarray) -> Reduction:
    """Reduce a network to its port admittance at every ``s``.

    Parameters
    ----------
    network : Network
    s : array_like
        Complex frequencies in rad/s, any shape ``S``.

    Returns
    -------
    Reduction
        With ``port_admittance`` of shape ``S + (n_ports, n_ports)``.
    """
    return compile_plan(network).run(s)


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
    return compile_plan(network).nodal_admittance(s)
