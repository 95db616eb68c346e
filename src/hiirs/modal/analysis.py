"""Certified modal analysis of a coupled system (paper section 3.1, Tables 2-3).

Method
------
For a system with a hydraulic network the eigenvalues are the zeros of the
augmented matrix (:meth:`hiirs.system.CoupledSystem.augmented_matrix`)

    A(s) = [[s^2 M + s C + K, W^T E], [-s E^T W, Y(s)]],    det A = det Y(s) * det B(s),

with ``Y`` the nodal admittance of every node and ``B(s) = s^2 M + s C(s) + K`` the
dynamic stiffness of Eq. 10. ``B`` alone has poles wherever the port admittance is
singular (the reduction to the ports divides by it); ``A`` has poles only where an
element's admittance parameters do: where a series element's ``T12`` vanishes (the
motor's impedance zero and the zeros ``s = -nu j_{0,k}^2 / r^2`` of a line's series
impedance, both on the negative real axis; the acoustic zeros of ``sinh Gamma`` are
hundreds of Hz away) and at the accumulator poles ``-1/(RC)``; the line transfer
matrices also have essential singularities at ``s = -nu j_{2,k}^2 / r^2``. Everything
singular therefore lies on the negative real axis or far outside the modal region, so
``det A`` is analytic in it and the argument principle counts its zeros exactly.

Fast path (the default): Beyn's contour method and Newton's method work on the 4x4
``B(s)`` (cheap solves; ``B^{-1}`` is analytic where ``B`` has a pole), while the
certificate counts the zeros of ``det A`` evaluated from one Kron reduction of the
network: ``det A = prod(pivots) * det [[s^2 M + s C + K, W^T], [-s W, Y_port]]``
(the pivots of the internal-node elimination give ``det Y_ii``). If the count does
not match (e.g. a purely hydraulic mode that ``B`` cannot see), the solve is
repeated on the scaled augmented matrix, which finds every zero of ``det A``.

Real (overdamped) eigenvalues are bracketed on ``real_interval`` by sign changes of the
same scaled determinant (:func:`hiirs.modal.find_real_eigenvalues`), with the
neighbourhoods of every singular point excluded and listed.

The scaled augmented matrix ``diag(I, rho) A(s) diag(I, sigma)`` (pressures in units of
``sigma`` Pa per m of displacement, volume-flow rows multiplied by ``rho``) has the same
eigenvalues; its null vectors give the node pressures of each mode and the
*mechanical fraction* ``||y|| / ||[y; p/sigma]||`` used to tell purely hydraulic modes
(fraction below ``hydraulic_threshold``) from vehicle modes.
"""

from __future__ import annotations

import cmath
import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np
from scipy.special import jn_zeros

from hiirs.network.solve import elimination_order
from hiirs.elements.accumulator import Accumulator
from hiirs.elements.motor import MotorGenerator
from hiirs.elements.pipeline import Pipeline
from hiirs.elements.resistance import Resistance
from hiirs.errors import ConfigError, ModelError
from hiirs.modal._arrays import complex_to_dict, frozen
from hiirs.modal.certificate import Certificate
from hiirs.modal.modes import HALF_CAR_DOFS, Mode, modal_quantities, modes_from_result, normalise_shape
from hiirs.modal.nep import NEPResult, solve_nep
from hiirs.modal.realaxis import find_real_eigenvalues, pipeline_singular_points
from hiirs.modal.refine import matrix_and_derivative, residuals
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.network.solve import admittance_parameters

__all__ = [
    "ModalAnalysis",
    "RealEigenvalue",
    "SingularPoint",
    "SystemMatrices",
    "modal_analysis",
    "singular_points",
    "DEFAULT_REAL_INTERVAL",
    "DEFAULT_REAL_GRID",
    "DEFAULT_HYDRAULIC_THRESHOLD",
    "DEFAULT_EXCLUSION",
]

#: Real interval searched for overdamped eigenvalues (1/s).
DEFAULT_REAL_INTERVAL = (-150.0, 0.0)
#: Uniform grid size of the real-axis search (as many geometric points are added
#: towards each excluded neighbourhood and each end).
DEFAULT_REAL_GRID = 1000
#: Mechanical fraction below which an eigenvector counts as purely hydraulic.
DEFAULT_HYDRAULIC_THRESHOLD = 1e-2
#: Relative half-width of the excluded neighbourhood of each singular point.
DEFAULT_EXCLUSION = 1e-3


# --------------------------------------------------------------------------- singularities
@dataclass(frozen=True)
class SingularPoint:
    """A point of the real axis where the system matrices are not analytic.

    Attributes
    ----------
    s : float
        Location in 1/s.
    kind : str
        ``"pipeline essential singularity"`` (``-nu j_{2,k}^2/r^2``),
        ``"pipeline impedance zero"`` (``-nu j_{0,k}^2/r^2``, a pole of the line's
        admittance parameters), ``"accumulator pole"`` (``-1/(RC)``) or
        ``"motor impedance zero"`` (``Z_M(s) = 0``, a pole of its admittance parameters).
    source : str
        Names of the network elements that produce it (comma separated).
    """

    s: float
    kind: str
    source: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"s": float(self.s), "kind": self.kind, "source": self.source}


def _bessel_points(nu: float, radius: float, order: int, s_min: float) -> np.ndarray:
    if order == 2:
        return pipeline_singular_points(nu, radius, s_min)
    scale = nu / radius ** 2
    k = 4
    while True:
        s = -scale * jn_zeros(order, k) ** 2
        if s[-1] < s_min:
            return s[s >= s_min]
        k *= 2


def singular_points(system, s_min: float) -> tuple[SingularPoint, ...]:
    """Singular points of the system matrices on ``[s_min, 0)``, collected by element type.

    Parameters
    ----------
    system : CoupledSystem
    s_min : float
        Most negative point of interest (< 0).

    Returns
    -------
    tuple of SingularPoint
        Sorted by decreasing ``s`` (closest to 0 first); points produced by several
        elements (equal within 1e-12 relative) are listed once with every source.
    """
    if not (isinstance(s_min, (int, float)) and math.isfinite(s_min) and s_min < 0):
        raise ConfigError("real_interval", s_min, "a lower end that is finite and < 0")
    net = system.network
    if net is None:
        return ()
    raw: list[tuple[float, str, str]] = []
    for b in net.branches:
        el = b.element
        if isinstance(el, Pipeline):
            nu = el.fluid.kinematic_viscosity
            if nu > 0:
                raw += [(float(x), "pipeline essential singularity", b.name)
                        for x in _bessel_points(nu, el.radius, 2, s_min)]
                raw += [(float(x), "pipeline impedance zero", b.name)
                        for x in _bessel_points(nu, el.radius, 0, s_min)]
        elif isinstance(el, MotorGenerator):
            if el.inertia > 0:
                z0 = -el.torque_constant * el.speed_to_current / el.inertia
                if s_min <= z0 < 0:
                    raw.append((float(z0), "motor impedance zero", b.name))
    for sh in net.shunts:
        el = sh.element
        if isinstance(el, Accumulator) and math.isfinite(el.pole) and s_min <= el.pole < 0:
            raw.append((float(el.pole), "accumulator pole", sh.name))
    raw.sort(key=lambda t: (-t[0], t[1]))
    out: list[list] = []
    for s, kind, name in raw:
        for item in out:
            if item[1] == kind and abs(item[0] - s) <= 1e-12 * max(abs(s), 1.0):
                if name not in item[2]:
                    item[2].append(name)
                break
        else:
            out.append([s, kind, [name]])
    return tuple(SingularPoint(s, kind, ", ".join(names)) for s, kind, names in out)


# --------------------------------------------------------------------------- fast evaluator
class SystemMatrices:
    """Fast evaluation of ``B(s)``, the scaled ``det A(s)`` and the scaled augmented matrix.

    Distinct elements are evaluated once per call (the twelve equal line segments of
    the paper's circuit cost one pipeline evaluation), the internal nodes are
    eliminated in a fixed minimum-degree order computed once, and the mechanical
    matrices and ``W`` are precomputed.

    Parameters
    ----------
    system : CoupledSystem
        With or without a network.
    reference : complex, optional
        Point used to choose the scalings (default ``-10 + 50j``).
    """

    def __init__(self, system, reference: complex = -10.0 + 50.0j) -> None:
        self.system = system
        mech = system.mechanics
        self.n = mech.n_dof
        self.mass = np.asarray(mech.mass, dtype=float)
        self.damping = np.asarray(mech.damping, dtype=float)
        self.stiffness = np.asarray(mech.stiffness, dtype=float)
        net = system.network
        self.network = net
        if net is None:
            self.n_nodes = 0
            self.size = self.n
            self._ref = 0.0
            return
        self.n_ports = len(net.ports)
        self.n_nodes = len(net.all_nodes)
        self.size = self.n + self.n_nodes
        self.w = np.asarray(system.displacement_map, dtype=float)  # (ports, n)
        elements: list[object] = []
        keys: dict[object, int] = {}

        def slot(el) -> int:
            try:
                key = ("el", el)
                hash(key)
            except TypeError:
                key = ("id", id(el))
            if key not in keys:
                keys[key] = len(elements)
                elements.append(el)
            return keys[key]

        self._elements = elements
        self._branches = [(slot(b.element), net.node_index(b.inlet), net.node_index(b.outlet))
                          for b in net.branches]
        self._shunts = [(slot(sh.element), net.node_index(sh.node)) for sh in net.shunts]
        self._is_shunt = [False] * len(elements)
        for k, _ in self._shunts:
            self._is_shunt[k] = True
        # s-independent elements (linear resistances): admittance parameters computed once
        self._constant: dict[int, tuple] = {}
        for k, el in enumerate(elements):
            if isinstance(el, Resistance):
                r = 1.0 / el.resistance
                self._constant[k] = (r, -r, -r, r)
        self._compile()
        # scalings: pressure unit sigma (Pa per m of displacement) and flow-row factor rho
        ref = np.array([complex(reference)])
        mref = float(np.max(np.abs(mech.dynamic_stiffness(ref))))
        self.sigma = mref / float(np.max(np.abs(self.w)))
        yref = float(np.max(np.abs(self.nodal_admittance(ref))))
        self.rho = mref / (self.sigma * yref)
        self._ref = 0.0
        self._ref = float(self.log_det(ref).real[0])

    def _compile(self) -> None:
        """Symbolic Kron reduction: a straight-line program over numbered entries."""
        ids: dict[tuple[int, int], int] = {}

        def eid(i: int, j: int) -> int:
            if (i, j) not in ids:
                ids[(i, j)] = len(ids)
            return ids[(i, j)]

        stamps: list[tuple[int, int, int]] = []  # (entry, slot, parameter 0..3 or -1 shunt)
        for k, i, o in self._branches:
            stamps += [(eid(i, i), k, 0), (eid(i, o), k, 1), (eid(o, i), k, 2), (eid(o, o), k, 3)]
        for k, i in self._shunts:
            stamps.append((eid(i, i), k, -1))
        self._stamps = stamps
        self._n_initial = len(ids)
        pattern = set(ids)
        order = elimination_order(self.n_ports, self.n_nodes, pattern)
        alive = set(range(self.n_nodes))
        program = []
        for k in order:
            alive.discard(k)
            col = [i for i in sorted(alive) if (i, k) in ids]
            row = [j for j in sorted(alive) if (k, j) in ids]
            fs = [(ids[(i, k)], i) for i in col]
            ups = []
            for fi, (a, i) in enumerate(fs):
                for j in row:
                    fresh = (i, j) not in ids
                    ups.append((eid(i, j), fi, ids[(k, j)], fresh))
            program.append((ids[(k, k)], [a for a, _ in fs], ups))
        self._program = program
        self._n_entries = len(ids)
        self._port_entries = [(i, j, e) for (i, j), e in ids.items()
                              if i < self.n_ports and j < self.n_ports]
        self._all_entries = list(ids.items())[: self._n_initial]

    # -- pieces
    def mechanical(self, s: np.ndarray) -> np.ndarray:
        """``s^2 M + s C + K``, shape ``(k, n, n)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        z = np.asarray(s, dtype=complex).ravel()[:, None, None]
        return z * z * self.mass + z * self.damping + self.stiffness

    def _element_values(self, s: np.ndarray, scalar: bool) -> list:
        out = []
        for k, el in enumerate(self._elements):
            if k in self._constant:
                out.append(self._constant[k])
            elif self._is_shunt[k]:
                y = np.broadcast_to(np.asarray(el.admittance(s), dtype=complex), s.shape)
                out.append(complex(y[0]) if scalar else y)
            else:
                t = np.broadcast_to(el.transfer(s), s.shape + (2, 2))
                y4 = admittance_parameters(t)
                out.append(tuple(complex(v[0]) for v in y4) if scalar else y4)
        return out

    def _initial(self, s: np.ndarray, scalar: bool) -> list:
        vals = self._element_values(s, scalar)
        e: list = [0.0] * self._n_entries
        for idx, k, par in self._stamps:
            v = vals[k] if par < 0 else vals[k][par]
            e[idx] = e[idx] + v
        return e

    def nodal_admittance(self, s: np.ndarray) -> np.ndarray:
        """Dense nodal admittance of every node (ports first), shape ``(k, N, N)``.

        Only for a system with a network.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        s = np.asarray(s, dtype=complex).ravel()
        e = self._initial(s, False)
        out = np.zeros((s.size, self.n_nodes, self.n_nodes), dtype=complex)
        for (i, j), idx in self._all_entries:
            out[:, i, j] = e[idx]
        return out

    def _reduce(self, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Port admittance ``(k, p, p)`` and ``sum log(pivot)`` ``(k,)`` (= log det Y_ii)."""
        scalar = s.size == 1
        e = self._initial(s, scalar)
        if scalar:
            logpiv = 0j
            for p, cols, ups in self._program:
                piv = e[p]
                if piv == 0 or not cmath.isfinite(piv):
                    logpiv = complex(math.nan, math.nan)
                    break
                logpiv += cmath.log(piv)
                inv = 1.0 / piv
                fs = [e[a] * inv for a in cols]
                for t, fi, b, fresh in ups:
                    e[t] = -fs[fi] * e[b] if fresh else e[t] - fs[fi] * e[b]
            logpiv = np.array([logpiv])
        else:
            logpiv = np.zeros(s.shape, dtype=complex)
            prod = np.ones(s.shape, dtype=complex)
            with np.errstate(all="ignore"):
                for step, (p, cols, ups) in enumerate(self._program):
                    piv = e[p]
                    prod = prod * piv
                    if step % 4 == 3:
                        logpiv = logpiv + np.log(prod)
                        prod = np.ones(s.shape, dtype=complex)
                    inv = 1.0 / piv
                    fs = [e[a] * inv for a in cols]
                    for t, fi, b, fresh in ups:
                        e[t] = -fs[fi] * e[b] if fresh else e[t] - fs[fi] * e[b]
                logpiv = logpiv + np.log(prod)
        yp = np.zeros(s.shape + (self.n_ports, self.n_ports), dtype=complex)
        for i, j, idx in self._port_entries:
            yp[:, i, j] = e[idx]
        return yp, logpiv

    # -- public evaluations
    def stiffness_matrix(self, s: np.ndarray) -> np.ndarray:
        """``B(s) = s^2 M + s C + K + s W^T Y_port^{-1} W`` (Eq. 10), shape ``(k, n, n)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        s = np.asarray(s, dtype=complex).ravel()
        mech = self.mechanical(s)
        if self.network is None:
            return mech
        yp, _ = self._reduce(s)
        with np.errstate(all="ignore"):
            zw = np.linalg.solve(yp, np.broadcast_to(self.w, yp.shape[:1] + self.w.shape))
        return mech + s[:, None, None] * (self.w.T @ zw)

    def _port_block(self, s: np.ndarray, mech: np.ndarray, yp: np.ndarray) -> np.ndarray:
        n, p = self.n, self.n_ports
        out = np.empty((s.size, n + p, n + p), dtype=complex)
        out[:, :n, :n] = mech
        out[:, :n, n:] = self.sigma * self.w.T
        out[:, n:, :n] = -self.rho * s[:, None, None] * self.w
        out[:, n:, n:] = (self.rho * self.sigma) * yp
        return out

    def log_det(self, s: np.ndarray) -> np.ndarray:
        """``log det`` of the scaled augmented matrix minus a constant, complex ``(k,)``.

        Real part: ``log |det|`` (``-inf`` at a zero); imaginary part: the phase
        (modulo ``2 pi``). NaN where not finite.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        s = np.asarray(s, dtype=complex).ravel()
        mech = self.mechanical(s)
        with np.errstate(all="ignore"):
            if self.network is None:
                sign, la = np.linalg.slogdet(mech)
                out = la + 1j * np.angle(sign)
                return np.where(np.isfinite(la) | (la == -np.inf), out - self._ref, np.nan)
            yp, logpiv = self._reduce(s)
            blk = self._port_block(s, mech, yp)
            ok = np.all(np.isfinite(blk), axis=(1, 2)) & np.isfinite(logpiv)
            out = np.full(s.shape, np.nan, dtype=complex)
            if ok.any():
                sign, la = np.linalg.slogdet(blk[ok])
                inner = self.n_nodes - self.n_ports
                # scaling of the eliminated rows/columns: rho*sigma per internal node
                la_tot = la + logpiv[ok].real + inner * math.log(self.rho * self.sigma)
                ph = np.angle(sign) + logpiv[ok].imag
                out[ok] = np.where(sign == 0, -np.inf + 0j, la_tot + 1j * ph)
        return out - self._ref

    def count_function(self, s: np.ndarray) -> np.ndarray:
        """Scaled determinant ``exp(log det / size)``: same zeros and phase as ``det A``.

        Shape ``(k,)``; NaN where the determinant is not finite.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        ld = self.log_det(s)
        with np.errstate(all="ignore"):
            mag = np.exp(np.clip(ld.real / self.size, -700.0, 700.0))
            return np.where(np.isfinite(ld.imag), mag * np.exp(1j * ld.imag), np.nan)

    def real_count_matrix(self, s: np.ndarray) -> np.ndarray:
        """Scaled ``det A`` itself (no root taken) as a ``(k, 1, 1)`` matrix.

        Used for the real-axis search, which tells zeros from poles by how deep
        ``log |det|`` dips at a sign change (a root would flatten the dip). On the real
        axis the phase is 0 or pi up to rounding, which is removed.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        s = np.asarray(s, dtype=complex).ravel()
        ld = self.log_det(s)
        with np.errstate(all="ignore"):
            f = np.exp(np.clip(ld.real, -700.0, 700.0)) * np.exp(1j * ld.imag)
            f = np.where(np.isfinite(ld.imag), f, np.nan)
            real = (s.imag == 0) & np.isfinite(f)
            f = np.where(real, f.real + 0j, f)
        return f[:, None, None]

    def augmented_matrix(self, s: np.ndarray) -> np.ndarray:
        """Scaled augmented matrix ``diag(I, rho) A(s) diag(I, sigma)``, shape ``(k, n+N, n+N)``.

        Without a network this is ``s^2 M + s C + K``, shape ``(k, n, n)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.
        """
        s = np.asarray(s, dtype=complex).ravel()
        mech = self.mechanical(s)
        if self.network is None:
            return mech
        n, nn = self.n, self.n_nodes
        out = np.zeros((s.size, n + nn, n + nn), dtype=complex)
        out[:, :n, :n] = mech
        out[:, :n, n:n + self.n_ports] = self.sigma * self.w.T
        out[:, n:n + self.n_ports, :n] = -self.rho * s[:, None, None] * self.w
        out[:, n:, n:] = (self.rho * self.sigma) * self.nodal_admittance(s)
        return out

    def full_vectors(self, s: np.ndarray, mech_vectors: np.ndarray | None = None) -> np.ndarray:
        """Eigenvectors ``[y; p/sigma]`` (unit norm) of the scaled augmented matrix.

        With ``mech_vectors`` (null vectors of ``B``) the pressures follow from
        ``Y p = s E W y``; otherwise the smallest right singular vector is used.

        Parameters
        ----------
        s : array_like of complex
            Eigenvalue(s) in rad/s, flattened to ``k = s.size`` points.
        mech_vectors : numpy.ndarray, shape (k, n), optional
            Mechanical eigenvectors ``y`` (one row per eigenvalue). Required for a
            system without a network, where they are only normalised.

        Returns
        -------
        numpy.ndarray, shape (k, n + N)
            Unit-norm rows ``[y; p / sigma]`` (``(k, n)`` without a network).
        """
        s = np.asarray(s, dtype=complex).ravel()
        if self.network is None:
            v = np.asarray(mech_vectors, dtype=complex)
            return v / np.linalg.norm(v, axis=1, keepdims=True)
        if mech_vectors is None:
            _, _, vh = np.linalg.svd(self.augmented_matrix(s))
            return np.conj(vh[:, -1, :])
        y = np.asarray(mech_vectors, dtype=complex).reshape(s.size, self.n)
        rhs = np.zeros((s.size, self.n_nodes), dtype=complex)
        rhs[:, :self.n_ports] = s[:, None] * (y @ self.w.T)
        p = np.linalg.solve(self.nodal_admittance(s), rhs[..., None])[..., 0]
        x = np.concatenate([y, p / self.sigma], axis=1)
        return x / np.linalg.norm(x, axis=1, keepdims=True)


# --------------------------------------------------------------------------- results
@dataclass(frozen=True)
class RealEigenvalue:
    """A real (overdamped) eigenvalue.

    Attributes
    ----------
    s : float
        1/s (negative: a decaying motion ``exp(s t)``).
    residual : float
        Relative residual of the scaled augmented matrix (of ``B`` without a network).
    mechanical_fraction : float
        ``||y|| / ||[y; p/sigma]||`` of its eigenvector (1 without a network).
    kind : str
        ``"vehicle"`` or ``"hydraulic"``.
    """

    s: float
    residual: float
    mechanical_fraction: float
    kind: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"s": float(self.s), "residual": float(self.residual),
                "mechanical_fraction": float(self.mechanical_fraction), "kind": self.kind,
                "time_constant_s": float(-1.0 / self.s) if self.s != 0 else math.inf}


@dataclass(frozen=True)
class ModalAnalysis:
    """Result of :func:`modal_analysis`.

    Attributes
    ----------
    modes : tuple of Mode
        Vehicle modes inside the (possibly moved) region, sorted by frequency; shapes
        are the mechanical DOFs scaled so that the largest component is 1 (Table 3).
    residuals : numpy.ndarray, shape (len(modes),)
        Relative residuals of ``B(s) v = 0`` (definition in :mod:`hiirs.modal.refine`).
    mechanical_fractions : numpy.ndarray, shape (len(modes),)
    hydraulic_modes : tuple of Mode
        Eigenvalues in the region whose eigenvector has a negligible mechanical part;
        shapes are the node pressures (``dof_names`` = node names), label ``"hydraulic"``.
    hydraulic_residuals, hydraulic_fractions : numpy.ndarray
    real_eigenvalues : tuple of RealEigenvalue
        Sign changes of ``det A`` on ``real_interval`` outside the excluded neighbourhoods.
    real_poles : numpy.ndarray
        Sign changes through infinity found on the real interval (not eigenvalues).
    singular_points : tuple of SingularPoint
        Singular points of the matrices on ``real_interval``.
    excluded : numpy.ndarray, shape (m, 2)
        Excluded neighbourhoods ``[lo, hi]`` of the real-axis search.
    certificate : Certificate
        Argument-principle count of the complex eigenvalues (``det A`` with a network,
        ``det B`` without).
    method : str
        ``"stiffness"`` (Beyn/Newton on ``B``, certificate on ``det A``),
        ``"augmented"`` (everything on the scaled augmented matrix, after the fast path
        failed to certify) or ``"polynomial"`` (no network: ``B`` is quadratic).
    region : Rectangle
    real_interval : (float, float)
    notes : tuple of str
    """

    modes: tuple[Mode, ...]
    residuals: np.ndarray
    mechanical_fractions: np.ndarray
    hydraulic_modes: tuple[Mode, ...]
    hydraulic_residuals: np.ndarray
    hydraulic_fractions: np.ndarray
    real_eigenvalues: tuple[RealEigenvalue, ...]
    real_poles: np.ndarray
    singular_points: tuple[SingularPoint, ...]
    excluded: np.ndarray
    certificate: Certificate
    method: str
    region: Rectangle
    real_interval: tuple[float, float]
    notes: tuple[str, ...] = ()

    @property
    def holds(self) -> bool:
        """Whether the certificate holds."""
        return bool(self.certificate.holds)

    @property
    def eigenvalues(self) -> np.ndarray:
        """Eigenvalues of the vehicle modes, complex ``(len(modes),)``."""
        return np.array([m.eigenvalue for m in self.modes], dtype=complex)

    def mode(self, label: str) -> Mode:
        """The (first) vehicle mode with a given label.

        Parameters
        ----------
        label : str
            :attr:`Mode.label` (``"bounce"``, ``"roll"``, …).

        Returns
        -------
        Mode

        Raises
        ------
        ModelError
            If no vehicle mode has that label.
        """
        for m in self.modes:
            if m.label == label:
                return m
        raise ModelError(f"no mode labelled {label!r}; found {[m.label for m in self.modes]}")

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""

        def mode_dict(m: Mode, res: float, frac: float) -> dict[str, object]:
            return {
                "label": m.label,
                "eigenvalue": complex_to_dict(m.eigenvalue),
                "frequency_hz": float(m.frequency_hz),
                "damping_ratio": float(m.damping_ratio),
                "shape": {name: complex_to_dict(z) for name, z in zip(m.dof_names, m.shape)},
                "multiplicity": int(m.multiplicity),
                "residual": float(res),
                "mechanical_fraction": float(frac),
            }

        c = self.certificate
        return {
            "modes": [mode_dict(m, r, f) for m, r, f in zip(self.modes, self.residuals, self.mechanical_fractions)],
            "hydraulic_modes": [mode_dict(m, r, f) for m, r, f in
                                zip(self.hydraulic_modes, self.hydraulic_residuals, self.hydraulic_fractions)],
            "real_eigenvalues": [r.to_dict() for r in self.real_eigenvalues],
            "real_poles": [float(x) for x in self.real_poles],
            "singular_points": [p.to_dict() for p in self.singular_points],
            "excluded": [[float(a), float(b)] for a, b in self.excluded],
            "certificate": {
                "expected": int(c.expected),
                "found": int(c.found),
                "holds": bool(c.holds),
                "moved": bool(c.moved),
                "note": c.note,
                "contour": c.contour.to_dict(),
                "winding": int(c.winding),
                "poles_inside": int(c.poles_inside),
            },
            "method": self.method,
            "region": self.region.to_dict(),
            "real_interval": [float(self.real_interval[0]), float(self.real_interval[1])],
            "notes": list(self.notes),
        }


# --------------------------------------------------------------------------- driver
def _interval(real_interval: Sequence[float] | None) -> tuple[float, float] | None:
    if real_interval is None:
        return None
    try:
        a, b = (float(x) for x in real_interval)
    except (TypeError, ValueError):
        raise ConfigError("real_interval", real_interval, "a pair (a, b) of finite reals with a < b <= 0") from None
    if not (math.isfinite(a) and math.isfinite(b) and a < b <= 0):
        raise ConfigError("real_interval", real_interval, "a pair (a, b) of finite reals with a < b <= 0")
    return a, b


def _mode_residuals(matrix, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if s.size == 0:
        return np.zeros(0), np.zeros((0, 0), complex)
    b, db = matrix_and_derivative(matrix, s)
    return residuals(b, db, s)


def modal_analysis(
    system,
    region: Rectangle = DEFAULT_MODAL_REGION,
    *,
    real_interval: Sequence[float] | None = DEFAULT_REAL_INTERVAL,
    tol: float = 1e-10,
    n_quad: int = 16,
    real_grid: int = DEFAULT_REAL_GRID,
    exclusion: float = DEFAULT_EXCLUSION,
    hydraulic_threshold: float = DEFAULT_HYDRAULIC_THRESHOLD,
    dof_names: Sequence[str] | None = None,
) -> ModalAnalysis:
    """Certified modes of a coupled system in a region of the ``s`` plane.

    Parameters
    ----------
    system : CoupledSystem
        With a hydraulic network (HIIRS) or without (conventional suspension).
    region : Rectangle, optional
        Search region; default :data:`hiirs.modal.DEFAULT_MODAL_REGION`
        (``-150 <= Re s <= 0``, ``0.5 <= Im s <= 2 pi 30``).
    real_interval : (float, float) or None, optional
        Interval of the negative real axis searched for overdamped eigenvalues;
        default ``(-150, 0)``; None skips the search.
    tol : float, optional
        Residual tolerance of the eigenvalues; default 1e-10.
    n_quad : int, optional
        Gauss-Legendre nodes per box side in Beyn's method; default 16 (boxes are
        subdivided when that is not enough, so the result does not depend on it).
    real_grid : int, optional
        Uniform grid of the real-axis search; default :data:`DEFAULT_REAL_GRID`.
    exclusion : float, optional
        Relative half-width of the excluded neighbourhoods; default 1e-3.
    hydraulic_threshold : float, optional
        Mechanical fraction below which a mode is purely hydraulic; default 1e-2.
    dof_names : sequence of str, optional
        Names of the mechanical DOFs for labels; default the mechanical model's.

    Returns
    -------
    ModalAnalysis
        ``result.certificate.holds`` tells whether every eigenvalue in the contour was
        found; when it does not hold the result still lists what was found and the
        note says why.

    Raises
    ------
    ConfigError
        For invalid options.
    """
    if not isinstance(region, Rectangle):
        raise ConfigError("region", region, "a hiirs.modal.Rectangle")
    interval = _interval(real_interval)
    if not (isinstance(hydraulic_threshold, (int, float)) and 0 < hydraulic_threshold < 1):
        raise ConfigError("hydraulic_threshold", hydraulic_threshold, "a number in (0, 1)")
    mech = system.mechanics
    names = tuple(dof_names) if dof_names is not None else tuple(mech.dof_names)
    if len(names) != mech.n_dof:
        raise ConfigError("dof_names", names, f"{mech.n_dof} names")
    mats = SystemMatrices(system)
    n = mech.n_dof
    notes: list[str] = []

    if system.network is None:
        method = "polynomial"
        res = solve_nep(mats.mechanical, region, tol=tol, n_quad=n_quad)
        vecs = np.asarray(res.eigenvectors)
        fr = np.ones(res.eigenvalues.size)
        rres = np.asarray(res.residuals)
    else:
        method = "stiffness"
        res = solve_nep(mats.stiffness_matrix, region, count_function=mats.count_function,
                        tol=tol, n_quad=n_quad)
        if res.certificate.holds:
            s = np.asarray(res.eigenvalues)
            vecs = np.asarray(res.eigenvectors)
            full = mats.full_vectors(s, vecs)
            rres = np.asarray(res.residuals)
        else:
            notes.append(f"fast path on B(s) did not certify ({res.certificate.note}); "
                         "repeated on the scaled augmented matrix")
            method = "augmented"
            res = solve_nep(mats.augmented_matrix, region, count_function=mats.count_function,
                            tol=tol, n_quad=max(n_quad, 32))
            s = np.asarray(res.eigenvalues)
            full = np.asarray(res.eigenvectors)
            vecs = full[:, :n]
            rres = np.asarray(res.residuals)
        fr = np.linalg.norm(full[:, :n], axis=1) / np.maximum(np.linalg.norm(full, axis=1), 1e-300)

    ev = np.asarray(res.eigenvalues)
    mult = np.asarray(res.multiplicities)
    veh = fr >= hydraulic_threshold
    order = np.argsort([abs(z) for z in ev[veh]], kind="stable")
    idx_v = np.flatnonzero(veh)[order]

    class _R:  # minimal eigen-solution for modes_from_result
        def __init__(self, e, v, m):
            self.eigenvalues, self.eigenvectors, self.multiplicities = e, v, m

    modes = modes_from_result(_R(ev[idx_v], vecs[idx_v].reshape(idx_v.size, n), mult[idx_v]),
                              range(n), names) if idx_v.size else ()
    idx_h = np.flatnonzero(~veh)
    hyd: list[Mode] = []
    for k in idx_h:
        f, z = modal_quantities(ev[k])
        p = full[k, n:]
        hyd.append(Mode(eigenvalue=complex(ev[k]), frequency_hz=f, damping_ratio=z,
                        shape=frozen(normalise_shape(p), complex), label="hydraulic",
                        dof_names=tuple(system.network.all_nodes), multiplicity=int(mult[k])))

    # real axis
    sp = singular_points(system, interval[0]) if interval is not None else ()
    real: list[RealEigenvalue] = []
    poles = np.zeros(0)
    excl = np.zeros((0, 2))
    if interval is not None:
        pts = [p.s for p in sp if interval[0] <= p.s <= interval[1]]
        if system.network is None:
            rr = find_real_eigenvalues(mats.mechanical, interval, n_grid=real_grid, exclusion=exclusion)
            for x, r in zip(rr.roots, rr.residuals):
                real.append(RealEigenvalue(float(x), float(r), 1.0, "vehicle"))
        else:
            rr = find_real_eigenvalues(mats.real_count_matrix, interval, singular_points=pts,
                                       n_grid=real_grid, exclusion=exclusion)
            roots = np.asarray(rr.roots, dtype=complex)
            if roots.size:
                r_res, r_vec = _mode_residuals(mats.augmented_matrix, roots)
                r_fr = np.linalg.norm(r_vec[:, :n], axis=1)
                for x, r, f in zip(rr.roots, r_res, r_fr):
                    real.append(RealEigenvalue(float(x), float(r), float(f),
                                               "vehicle" if f >= hydraulic_threshold else "hydraulic"))
        poles = np.asarray(rr.poles)
        excl = np.asarray(rr.excluded)
        if interval[1] == 0.0 and system.network is not None:
            at0 = np.abs(poles) <= 1e-9 * max(abs(interval[0]), 1.0)
            if at0.any():
                poles = poles[~at0]
                notes.append("s = 0 is a zero of det Y_nodal (a uniform pressure change in a closed "
                             "circuit without static compliance); not a vibration mode, left out")

    if not res.certificate.holds:
        notes.append("CERTIFICATE DOES NOT HOLD: eigenvalues may be missing or spurious")
    return ModalAnalysis(
        modes=tuple(modes),
        residuals=frozen(rres[idx_v], float),
        mechanical_fractions=frozen(fr[idx_v], float),
        hydraulic_modes=tuple(hyd),
        hydraulic_residuals=frozen(rres[idx_h], float),
        hydraulic_fractions=frozen(fr[idx_h], float),
        real_eigenvalues=tuple(real),
        real_poles=frozen(poles, float),
        singular_points=tuple(sp),
        excluded=frozen(excl, float),
        certificate=res.certificate,
        method=method,
        region=region,
        real_interval=interval if interval is not None else (math.nan, math.nan),
        notes=tuple(notes),
    )
