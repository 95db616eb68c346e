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

from hiirs.numerics.arrays import as_s
from hiirs.errors import ArgumentError, ModelError
from hiirs.mechanics.model import MechanicalModel
from hiirs.network.graph import Network
from hiirs.network.plan import EliminationPlan, Reduction, compile_plan
from hiirs.numerics.small import SMALL_STACK, small_inverse, small_inverse_entries
from hiirs.numerics.stacked import nonzero_entries, real_product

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
        area = np.array(self.area, dtype=np.float64)
        if area.ndim > 1 or not (np.all(np.isfinite(area)) and np.all(area > 0)):
            raise ModelError(f"chamber {self.node!r}: area {self.area!r}, expected a positive number "
                             "(or a 1-D array of them, a design axis)")
        if area.ndim:
            area.setflags(write=False)
            object.__setattr__(self, "area", area)
        else:
            object.__setattr__(self, "area", float(area))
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
        One per port of the network, in any order (empty without a network).

    Notes
    -----
    The system owns the network's compiled :class:`~hiirs.network.plan.EliminationPlan`
    and is the one place where ``B(s)`` and the augmented matrix are formed. The
    mechanics, the chamber areas and the elements may carry a design axis: evaluated
    at ``s`` of shape ``(nfreq, n_design)`` every design is computed at once.
    """

    mechanics: MechanicalModel
    network: Network | None
    chambers: tuple[Chamber, ...] = ()

    def __post_init__(self) -> None:
        object.__setattr__(self, "chambers", tuple(self.chambers))
        if not isinstance(self.mechanics, MechanicalModel):
            raise ArgumentError(f"mechanics: got {type(self.mechanics).__name__}, expected a MechanicalModel")
        if self.network is None:
            if self.chambers:
                raise ModelError("chambers given without a network")
            object.__setattr__(self, "_plan", None)
            object.__setattr__(self, "_w", np.zeros((0, self.mechanics.n_dof)))
            object.__setattr__(self, "_w_common", None)
            return
        ports = self.network.ports
        nodes = [c.node for c in self.chambers]
        if sorted(nodes) != sorted(ports):
            raise ModelError(f"chambers {nodes} must be exactly the network ports {list(ports)}")
        for c in self.chambers:
            self.mechanics.cylinder(c.cylinder)
        object.__setattr__(self, "_plan", compile_plan(self.network))
        object.__setattr__(self, "_w", self._displacement_map())
        w = self._w.reshape((-1,) + self._w.shape[-2:])
        object.__setattr__(self, "_w_common", w[0] if np.all(w == w[:1]) else None)

    def _displacement_map(self) -> np.ndarray:
        mech = self.mechanics
        rows = {}
        for c in self.chambers:
            kin = mech.cylinder(c.cylinder).kinematics
            area = np.asarray(c.area)
            rows[c.node] = c.orientation * (area[:, None] if area.ndim else area) * kin
        lead = np.broadcast_shapes(*(r.shape[:-1] for r in rows.values()))
        w = np.zeros(lead + (len(self.network.ports), mech.n_dof))
        for k, port in enumerate(self.network.ports):
            w[..., k, :] = rows[port]
        w.setflags(write=False)
        return w

    @property
    def long_stack_ready(self) -> bool:
        """Whether :meth:`stacked_matrices` applies: a network, and one displacement map
        ``W`` for every design (the chamber areas and kinematics do not vary)."""
        return self._w_common is not None

    @property
    def plan(self) -> EliminationPlan | None:
        """The network's compiled reduction (None without a network)."""
        return self._plan

    @property
    def design_shape(self) -> tuple[int, ...]:
        """``()`` for one design, ``(n_design,)`` when the mechanics or areas carry a design axis."""
        return np.broadcast_shapes(self.mechanics.design_shape, self._w.shape[:-2])

    @property
    def displacement_map(self) -> np.ndarray:
        """``W`` of shape ``(n_ports, n_dof)`` (``(n_design, n_ports, n_dof)`` for a batch):
        volume sent into each port per unit DOF (m³). Read-only."""
        return self._w

    def solve_network(self, s: np.ndarray) -> Reduction:
        """The network reduced to its ports at ``s`` (see :func:`hiirs.network.solve_network`).

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), any shape ``S``.

        Returns
        -------
        Reduction
            Port admittance of shape ``S + (n_ports, n_ports)``.

        Raises
        ------
        ModelError
            If the system has no network.
        """
        if self.network is None:
            raise ModelError("this system has no hydraulic network")
        return self._plan.run(s)

    def port_impedance_map(self, s: np.ndarray, solution: Reduction) -> np.ndarray:
        """``Z(s) W = Y_port⁻¹ W``, shape ``S + (n_ports, n_dof)``: port pressure per unit
        of ``s`` times each DOF's displacement.

        Parameters
        ----------
        s : array_like
            Laplace variable in rad/s (complex), shape ``S``.
        solution : Reduction
            The network reduced at the same ``s``.

        Returns
        -------
        numpy.ndarray
            Complex.
        """
        w = self._w
        yp = solution.port_admittance
        blocks = self._plan.port_blocks
        wb = np.broadcast_to(w, yp.shape[:-2] + w.shape[-2:])
        out = np.empty(wb.shape, dtype=np.complex128)  # independent circuits: one block each
        done: list[tuple[np.ndarray, np.ndarray]] = []   # (Y, Y^-1) of the blocks so far
        for b in blocks:
            idx = np.array(b)
            contiguous = bool(np.all(np.diff(idx) == 1))
            rows = slice(idx[0], idx[-1] + 1) if contiguous else idx
            y = yp[..., rows, rows] if contiguous else yp[..., idx[:, None], idx[None, :]]
            if idx.size in (1, 2, 4) and y.size >= SMALL_STACK * idx.size ** 2:
                # a long stack: explicit inverse (hiirs.numerics.small), then Z W; an identical
                # circuit (a full car's other axle) has a bitwise equal block: inverted once
                zi = next((z for y0, z in done if y0.shape == y.shape and np.array_equal(y0, y)), None)
                if zi is None:
                    zi = small_inverse(y)
                    done.append((y, zi))
                out[..., rows, :] = zi @ w[..., rows, :]
            else:
                out[..., rows, :] = np.linalg.solve(y, wb[..., rows, :])
        return out

    def stacked_matrices(self, s: np.ndarray, solution: Reduction,
                         out: np.ndarray | None = None) -> tuple[np.ndarray, np.ndarray]:
        """``B(s)`` and ``Z(s) W`` stored with the stack axes last, for a long stack.

        The same quantities as :meth:`dynamic_stiffness` and :meth:`port_impedance_map`
        (equal to rounding), laid out ``(rows, columns) + S`` (:mod:`hiirs.numerics.stacked`):
        ``Z`` of each circuit by the explicit inverse of its port admittance entries
        (:func:`~hiirs.numerics.small.small_inverse_entries`, once for bitwise-equal
        circuits), ``Z W`` and ``Wᵀ (Z W)`` as real matrix products on the real and
        imaginary parts (``W`` is real), the mechanics added on the non-zero entries of
        ``M``, ``C`` and ``K``.

        Parameters
        ----------
        s : numpy.ndarray
            Complex frequencies in rad/s, shape ``S`` (the design axes last).
        solution : Reduction
            The network reduced at the same ``s``.
        out : numpy.ndarray, optional
            ``(n, n) + S``, complex, each row contiguous (the first columns of an augmented
            matrix): receives ``B`` (a new array when omitted).

        Returns
        -------
        b : numpy.ndarray
            ``(n, n) + S``, complex: ``s² M + s C + K + s Wᵀ Z W`` (``out`` if given).
        zw : numpy.ndarray
            ``(n_ports, n) + S``, complex: ``Z W``.

        Raises
        ------
        ModelError
            Without a network, or when ``W`` differs between designs (see
            :attr:`long_stack_ready`; use :meth:`dynamic_stiffness` then).
        """
        if self._w_common is None:
            raise ModelError("stacked_matrices: needs a network and one displacement map for every design")
        w = self._w_common
        npt, n = w.shape
        zw = np.empty((npt, n) + s.shape, dtype=np.complex128)   # every port is in one circuit
        done: list[tuple[list, np.ndarray]] = []   # (entries of Y, Y^-1) of the circuits so far
        for blk in self._plan.port_blocks:
            y = solution.port_entries(blk)
            zi = next((z for y0, z in done if _same_entries(y0, y)), None)
            if zi is None:
                zi = small_inverse_entries(y, s.shape)
                done.append((y, zi))
            wt = np.ascontiguousarray(w[list(blk)].T)
            for k, port in enumerate(blk):
                real_product(wt, zi[k], zw[port])
        b = np.empty((n, n) + s.shape, dtype=np.complex128) if out is None else out
        real_product(np.ascontiguousarray(w.T), zw, b)
        b *= s
        mech = self.mechanics
        nz, (m, c, k) = nonzero_entries(s.ndim, mech.mass, mech.damping, mech.stiffness)
        s2 = s * s
        for a, mi, ci, ki in zip(nz, m, c, k):
            b[a // n, a % n] += (s2 * mi + s * ci) + ki   # s² M + s C + K, as dynamic_stiffness
        return b, zw

    def hydraulic_damping(self, s: np.ndarray, solution: Reduction | None = None) -> np.ndarray:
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
        return np.swapaxes(self._w, -1, -2) @ self.port_impedance_map(s, sol)

    def dynamic_stiffness(self, s: np.ndarray, solution: Reduction | None = None) -> np.ndarray:
        """``B(s) = s² M + s C̄(s) + K`` (Eq. 10), shape ``s.shape + (n, n)``.

        Parameters
        ----------
        s : array_like
            Complex frequencies in rad/s, any shape.
        solution : Reduction, optional
            A solution at the same ``s`` to reuse.

        Returns
        -------
        numpy.ndarray
            Complex, ``S + (n, n)`` (with the design axis among ``S`` for a batch).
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
        y = self._plan.nodal_admittance(s)
        nn = y.shape[-1]
        npt = len(self.network.ports)
        w = self._w
        out = np.zeros(np.broadcast_shapes(s.shape, w.shape[:-2]) + (n + nn, n + nn), dtype=np.complex128)
        out[..., :n, :n] = mech
        out[..., :n, n:n + npt] = np.swapaxes(w, -1, -2)
        out[..., n:n + npt, :n] = -s[..., None, None] * w
        out[..., n:, n:] = y
        return out


def _same_entries(a: list, b: list) -> bool:
    """Whether two nested lists of entries are bitwise equal."""
    return all(np.array_equal(x, y) for ra, rb in zip(a, b) for x, y in zip(ra, rb))
