"""Coupling of a mechanical model and a hydraulic network through cylinder chambers.

A chamber of area ``A_k`` on cylinder ``c`` with orientation ``σ_k`` sends the flow
``σ_k A_k (d/dt)(g_c · y)`` into the network when the cylinder compresses at the rate
``g_c · ẏ`` (``σ = +1``: the chamber shrinks under compression, the upper chamber of the
paper; ``σ = −1``: it grows, the lower chamber). Its pressure pushes the cylinder apart
with the force ``σ_k A_k P_k``, i.e. the generalised force ``−W^T P`` with
``W = diag(σ A) G`` (``G`` stacks the kinematic rows). With the port admittance
``Y(s)`` of the network (flow injected at the ports per port pressure),
``P = Y⁻¹ s W Y_dof`` and the dynamic stiffness is (paper Eq. 10)

``B(s) = s² M + s C̄(s) + K``, ``C̄(s) = C + Wᵀ Z(s) W``, ``Z = Y⁻¹``.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from hiirs.elements.base import as_s
from hiirs.errors import ModelError
from hiirs.mechanics.model import MechanicalModel
from hiirs.network.graph import Network
from hiirs.network.solve import NetworkSolution, nodal_admittance, solve_network

__all__ = ["Chamber", "CoupledSystem"]


@dataclass(frozen=True)
class Chamber:
    """A cylinder chamber, a port of the network.

    Parameters
    ----------
    node : str
        Port node of the network.
    cylinder : str
        Name of the mechanical model's cylinder.
    area : float
        Piston area in m².
    orientation : int
        ``+1`` if the chamber volume shrinks when the cylinder compresses, ``-1`` if it grows.
    """

    node: str
    cylinder: str
    area: float
    orientation: int

    def __post_init__(self) -> None:
        if not (np.isfinite(self.area) and self.area > 0):
            raise ModelError(f"chamber {self.node!r}: area {self.area!r}, expected a positive number")
        if self.orientation not in (1, -1):
            raise ModelError(f"chamber {self.node!r}: orientation {self.orientation!r}, expected +1 or -1")


@dataclass(frozen=True, eq=False)
class CoupledSystem:
    """A mechanical model, optionally coupled to a hydraulic network.

    Parameters
    ----------
    mechanics : MechanicalModel
    network : Network or None
        ``None`` for a conventional suspension.
    chambers : tuple of Chamber
        One per port of the network, in any order.
    """

    mechanics: MechanicalModel
    network: Network | None
    chambers: tuple[Chamber, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "chambers", tuple(self.chambers))
        if self.network is None:
            if self.chambers:
                raise ModelError("chambers given without a network")
            return
        ports = self.network.ports
        nodes = [c.node for c in self.chambers]
        if sorted(nodes) != sorted(ports):
            raise ModelError(f"chambers {nodes} must be exactly the network ports {list(ports)}")
        for c in self.chambers:
            self.mechanics.cylinder(c.cylinder)

    @property
    def displacement_map(self) -> np.ndarray:
        """``W`` of shape ``(n_ports, n_dof)``: volume sent into each port per unit DOF (m³)."""
        if self.network is None:
            return np.zeros((0, self.mechanics.n_dof))
        w = np.zeros((len(self.network.ports), self.mechanics.n_dof))
        for c in self.chambers:
            w[self.network.ports.index(c.node)] = (
                c.orientation * c.area * self.mechanics.cylinder(c.cylinder).kinematics)
        return w

    def solve_network(self, s: np.ndarray) -> NetworkSolution:
        """The network reduced to its ports at ``s`` (see :func:`hiirs.network.solve_network`).

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape ``S``.

        Returns
        -------
        NetworkSolution
            Port admittance of shape ``S + (n_ports, n_ports)``.

        Raises
        ------
        ModelError
            If the system has no network.
        """
        if self.network is None:
            raise ModelError("this system has no hydraulic network")
        return solve_network(self.network, s)

    def hydraulic_damping(self, s: np.ndarray, solution: NetworkSolution | None = None) -> np.ndarray:
        """``Wᵀ Z(s) W``, the frequency-dependent damping added by the circuit, ``s.shape + (n, n)``.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.
        solution : NetworkSolution, optional
            The network already solved at ``s`` (computed when omitted).

        Returns
        -------
        numpy.ndarray, shape ``s.shape + (n, n)``
            Complex, in the units of the damping matrix ``C`` (N·s/m for translations);
            zeros for a system without network.
        """
        s = as_s(s)
        n = self.mechanics.n_dof
        if self.network is None:
            return np.zeros(s.shape + (n, n), dtype=np.complex128)
        sol = solution if solution is not None else self.solve_network(s)
        w = self.displacement_map
        zw = np.linalg.solve(sol.port_admittance, np.broadcast_to(w, s.shape + w.shape))
        return w.T @ zw

    def dynamic_stiffness(self, s: np.ndarray, solution: NetworkSolution | None = None) -> np.ndarray:
        """``B(s) = s² M + s C̄(s) + K`` (Eq. 10), shape ``s.shape + (n, n)``.

        Parameters
        ----------
        s : array_like
            Complex frequencies in rad/s, any shape.
        solution : NetworkSolution, optional
            A solution at the same ``s`` to reuse.
        """
        s = as_s(s)
        b = self.mechanics.dynamic_stiffness(s)
        if self.network is not None:
            b = b + s[..., None, None] * self.hydraulic_damping(s, solution)
        return b

    def augmented_matrix(self, s: np.ndarray) -> np.ndarray:
        """Mechanics and every node pressure in one matrix, free of the reduction's poles.

        ``[[s²M + sC + K, Wᵀ E], [−s Eᵀ W, Y_nodal]] [y; p] = [K_r ξ + s C_r ξ; 0]``
        with ``E`` placing the ports among all nodes. Its determinant equals
        ``det B(s) · det Y_nodal(s)`` (all nodes; ``= det B · det Y_ii · det Y_port``), and its
        entries have no poles where the reduction to ``B(s)`` divides by an internal pivot.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape.

        Returns
        -------
        numpy.ndarray
            Shape ``s.shape + (n + N, n + N)``.
        """
        s = as_s(s)
        mech = self.mechanics.dynamic_stiffness(s)
        if self.network is None:
            return mech
        n = self.mechanics.n_dof
        y = nodal_admittance(self.network, s)
        nn = y.shape[-1]
        w = np.zeros((nn, n))
        w[: len(self.network.ports)] = self.displacement_map
        out = np.zeros(s.shape + (n + nn, n + nn), dtype=np.complex128)
        out[..., :n, :n] = mech
        out[..., :n, n:] = w.T
        out[..., n:, :n] = -s[..., None, None] * w
        out[..., n:, n:] = y
        return out
