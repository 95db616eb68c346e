"""Hydraulic circuits as networks: nodes, series elements between nodes, shunts at nodes."""

from hiirs.network.chain import chain
from hiirs.network.graph import Branch, Network, Shunt
from hiirs.network.plan import EliminationPlan, Reduction, compile_plan
from hiirs.network.solve import NetworkSolution, admittance_parameters, solve_network

__all__ = [
    "Branch",
    "EliminationPlan",
    "Reduction",
    "compile_plan",
    "Network",
    "NetworkSolution",
    "Shunt",
    "admittance_parameters",
    "chain",
    "solve_network",
]
