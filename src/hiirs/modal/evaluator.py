"""What the modal solver evaluates: ``B(s)``, the scaled ``det A(s)`` and the scaled augmented matrix.

The physics comes from the coupled system: the network reduction from its compiled
plan (:meth:`hiirs.network.plan.EliminationPlan.run`: port admittance and
``log det Y_ii``), ``B(s)`` from :meth:`hiirs.system.CoupledSystem.dynamic_stiffness`,
the augmented matrix from :meth:`hiirs.system.CoupledSystem.augmented_matrix`. What is
modal lives here:

* the scalings: pressures in units of ``sigma`` Pa per m of displacement and
  volume-flow rows multiplied by ``rho``, so that the scaled augmented matrix
  ``diag(I, rho) A(s) diag(I, sigma)`` has blocks of comparable size (same eigenvalues);
* its log-determinant from one reduction,
  ``log det = log det Y_ii + log det [[s^2 M + s C + K, sigma W^T], [-rho s W, rho sigma Y_port]]
  + (N - p) log(rho sigma)``, shifted by its value at a reference point;
* the count functions built on it (the ``size``-th root of the determinant for the
  argument principle, the determinant itself on the real axis);
* the eigenvectors ``[y; p / sigma]``.
"""

from __future__ import annotations

import math

import numpy as np

from hiirs.numerics.phase import log_det

__all__ = ["SystemMatrices"]


def _points(s: np.ndarray) -> np.ndarray:
    return np.asarray(s, dtype=complex).ravel()


class SystemMatrices:
    """Fast evaluation of ``B(s)``, the scaled ``det A(s)`` and the scaled augmented matrix.

    Parameters
    ----------
    system : CoupledSystem
        With or without a network.
    reference : complex, optional
        Point used to choose the scalings (default ``-10 + 50j``).

    Attributes
    ----------
    n : int
        Mechanical DOFs.
    n_nodes : int
        Nodes of the network (0 without one).
    size : int
        ``n + n_nodes``, the size of the augmented matrix.
    sigma, rho : float
        Pressure unit (Pa per m of displacement) and flow-row factor (with a network).
    """

    def __init__(self, system, reference: complex = -10.0 + 50.0j) -> None:
        self.system = system
        self.reference = complex(reference)
        mech = system.mechanics
        self.n = mech.n_dof
        net = system.network
        self.network = net
        self._ref = 0.0
        if net is None:
            self.n_nodes = 0
            self.size = self.n
            return
        self.plan = system.plan
        self.n_ports = self.plan.n_ports
        self.n_nodes = self.plan.n_nodes
        self.size = self.n + self.n_nodes
        self.w = np.asarray(system.displacement_map, dtype=float)  # (ports, n)
        ref = np.array([complex(reference)])
        mref = float(np.max(np.abs(mech.dynamic_stiffness(ref))))
        self.sigma = mref / float(np.max(np.abs(self.w)))
        yref = float(np.max(np.abs(self.nodal_admittance(ref))))
        self.rho = mref / (self.sigma * yref)
        self._ref = float(self.log_det(ref).real[0])

    # ------------------------------------------------------------------ pieces
    def mechanical(self, s: np.ndarray) -> np.ndarray:
        """``s^2 M + s C + K``, shape ``(k, n, n)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.

        Returns
        -------
        numpy.ndarray
            Complex, ``(k, n, n)``.
        """
        return self.system.mechanics.dynamic_stiffness(_points(s))

    def nodal_admittance(self, s: np.ndarray) -> np.ndarray:
        """Dense nodal admittance of every node (ports first), shape ``(k, N, N)``.

        Only for a system with a network.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.

        Returns
        -------
        numpy.ndarray
            Complex, ``(k, N, N)``.
        """
        return self.plan.nodal_admittance(_points(s))

    def dynamic_stiffness(self, s: np.ndarray) -> np.ndarray:
        """``B(s) = s^2 M + s C + K + s W^T Y_port^{-1} W`` (Eq. 10), shape ``(k, n, n)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.

        Returns
        -------
        numpy.ndarray
            Complex, ``(k, n, n)``.
        """
        s = _points(s)
        if self.network is None:
            return self.mechanical(s)
        reduction = self.plan.run(s)
        with np.errstate(all="ignore"):
            return self.system.dynamic_stiffness(s, reduction)

    # ------------------------------------------------------------------ determinant
    def port_block(self, s: np.ndarray, mech: np.ndarray, yp: np.ndarray,
                   w: np.ndarray | None = None) -> np.ndarray:
        """The scaled augmented matrix with the internal nodes eliminated, ``S + (n+p, n+p)``.

        Parameters
        ----------
        s : numpy.ndarray of complex, shape S
            Points (any shape; a design axis among them for a batch of designs).
        mech : numpy.ndarray, shape S + (n, n)
            ``s^2 M + s C + K`` at ``s``.
        yp : numpy.ndarray, shape S + (p, p)
            Port admittance at ``s``.
        w : numpy.ndarray, shape (p, n) or broadcastable to S + (p, n), optional
            Displacement map; default this system's. A batch passes its own (the chamber
            areas may vary by design); the scalings stay this system's.

        Returns
        -------
        numpy.ndarray of complex, shape S + (n+p, n+p)
        """
        n = self.n
        w = self.w if w is None else np.asarray(w, dtype=float)
        out = np.empty(s.shape + (n + self.n_ports, n + self.n_ports), dtype=complex)
        out[..., :n, :n] = mech
        out[..., :n, n:] = self.sigma * np.swapaxes(w, -1, -2)
        np.multiply((-self.rho * s)[..., None, None], w, out=out[..., n:, :n])
        np.multiply(self.rho * self.sigma, yp, out=out[..., n:, n:])
        return out

    def log_det(self, s: np.ndarray) -> np.ndarray:
        """``log det`` of the scaled augmented matrix minus a constant, complex ``(k,)``.

        Real part: ``log |det|`` (``-inf`` at a zero); imaginary part: the phase
        (modulo ``2 pi``). NaN where not finite.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.

        Returns
        -------
        numpy.ndarray
            Complex, ``(k,)``.
        """
        s = _points(s)
        mech = self.mechanical(s)
        with np.errstate(all="ignore"):
            if self.network is None:
                out = log_det(mech)
                la = out.real
                return np.where(np.isfinite(la) | (la == -np.inf), out - self._ref, np.nan)
            reduction = self.plan.run(s)
            logpiv = reduction.log_pivots
            blk = self.port_block(s, mech, reduction.port_admittance)
            ok = np.all(np.isfinite(blk), axis=(1, 2)) & np.isfinite(logpiv)
            out = np.full(s.shape, np.nan, dtype=complex)
            if ok.any():
                ok = slice(None) if ok.all() else ok  # views, no copies, in the usual case
                ld = log_det(blk[ok])
                la = ld.real
                inner = self.n_nodes - self.n_ports
                # scaling of the eliminated rows/columns: rho*sigma per internal node
                la_tot = la + logpiv[ok].real + inner * math.log(self.rho * self.sigma)
                ph = ld.imag + logpiv[ok].imag
                out[ok] = np.where(la == -np.inf, -np.inf + 0j, la_tot + 1j * ph)
        return out - self._ref

    def count_function(self, s: np.ndarray) -> np.ndarray:
        """Scaled determinant ``exp(log det / size)``: same zeros and phase as ``det A``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.

        Returns
        -------
        numpy.ndarray
            Complex, ``(k,)``; NaN where the determinant is not finite.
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

        Returns
        -------
        numpy.ndarray
            Complex, ``(k, 1, 1)``.
        """
        s = _points(s)
        ld = self.log_det(s)
        with np.errstate(all="ignore"):
            f = np.exp(np.clip(ld.real, -700.0, 700.0)) * np.exp(1j * ld.imag)
            f = np.where(np.isfinite(ld.imag), f, np.nan)
            real = (s.imag == 0) & np.isfinite(f)
            f = np.where(real, f.real + 0j, f)
        return f[:, None, None]

    # ------------------------------------------------------------------ augmented matrix
    def augmented_matrix(self, s: np.ndarray) -> np.ndarray:
        """Scaled augmented matrix ``diag(I, rho) A(s) diag(I, sigma)``, shape ``(k, n+N, n+N)``.

        ``A(s)`` is :meth:`hiirs.system.CoupledSystem.augmented_matrix`: its flow rows
        (below the first ``n``) are multiplied by ``rho``, its pressure columns by
        ``sigma``. Without a network this is ``s^2 M + s C + K``, shape ``(k, n, n)``.

        Parameters
        ----------
        s : array_like of complex
            Laplace variable(s) in rad/s, any shape; flattened to ``k = s.size`` points.

        Returns
        -------
        numpy.ndarray
            Complex, ``(k, n + N, n + N)``.
        """
        s = _points(s)
        out = np.asarray(self.system.augmented_matrix(s), dtype=complex)  # a fresh array: scaled in place
        if self.network is None:
            return out
        n = self.n
        out[:, :n, n:] *= self.sigma
        out[:, n:, :n] *= self.rho
        out[:, n:, n:] *= self.rho * self.sigma
        return out

    def full_vectors(self, s: np.ndarray, mech_vectors: np.ndarray | None = None) -> np.ndarray:
        """Eigenvectors ``[y; p/sigma]`` (unit norm) of the scaled augmented matrix.

        With ``mech_vectors`` (null vectors of ``B``) the pressures follow from the flow
        rows of the augmented matrix, ``Y p = s E W y``; otherwise the smallest right
        singular vector is used.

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
        s = _points(s)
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
