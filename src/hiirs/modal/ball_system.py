"""``det A(s)`` of a coupled system in ball arithmetic (``python-flint``'s ``acb``).

The same determinant the fast evaluator (:class:`hiirs.modal.evaluator.SystemMatrices`)
computes in floating point, but as a ball proven to contain ``det A(z)`` for every ``z``
of the ball argument:

* each distinct element gives its matrix in ball arithmetic (``ball_transfer`` /
  ``ball_admittance``, next to its numpy formula in :mod:`hiirs.elements`), turned into
  admittance parameters (``y_ii = −T11/T12``, ``y_io = 1/T12``, ``y_oi = det T/T12``,
  ``y_oo = −T22/T12``, as :func:`hiirs.network.plan.admittance_parameters`);
* they are stamped and the internal nodes eliminated by the system's compiled plan
  (:mod:`hiirs.network.plan`: its stamps, its straight-line program and its port
  entries are run on balls instead of arrays), giving ``det Y_ii`` (the product of the
  pivots) and the port admittance;
* ``det A = det Y_ii · det [[s²M + sC + K, Wᵀ], [−s W, Y_port]]`` (an ``acb_mat``
  determinant); without a network ``det(s²M + sC + K)``.

The mechanical matrices and ``W`` are taken as exact floats. A division by a ball that
contains 0 (a pivot, or ``T12``, not separated from zero over the ball) gives a
non-finite ball, which the caller treats as a failed evaluation.
"""

from __future__ import annotations

import numpy as np

from hiirs.elements.ball import flint
from hiirs.modal.taylor import TaylorModel

__all__ = ["BallMatrices"]


class BallMatrices:
    """Evaluate ``det A`` of a coupled system on complex balls.

    Parameters
    ----------
    system : CoupledSystem
        One design (no design axis), with or without a network.

    Raises
    ------
    ModuleNotFoundError
        Without python-flint (the ``rigorous`` extra).
    ModelError
        For a system with a design axis.
    """

    def __init__(self, system) -> None:
        from hiirs.errors import ModelError

        fl = flint()
        self._fl = fl
        if system.design_shape != ():
            raise ModelError("ball arithmetic evaluates one design: the system has a design axis "
                             f"{system.design_shape}")
        mech = system.mechanics
        self.n = mech.n_dof
        self._m = [[fl.arb(float(v)) for v in row] for row in np.asarray(mech.mass, float)]
        self._c = [[fl.arb(float(v)) for v in row] for row in np.asarray(mech.damping, float)]
        self._k = [[fl.arb(float(v)) for v in row] for row in np.asarray(mech.stiffness, float)]
        self.plan = system.plan
        if self.plan is not None:
            self._w = [[fl.arb(float(v)) for v in row] for row in np.asarray(system.displacement_map, float)]
            self._shunt = set(self.plan.shunt_slots)

    def _element_values(self, z) -> list:
        out = []
        for k, el in enumerate(self.plan.elements):
            if k in self._shunt:
                out.append(el.ball_admittance(z))
                continue
            t11, t12, t21, t22 = el.ball_transfer(z)
            if not _nonzero(self._fl, t12):
                raise ZeroDivisionError("T12 not separated from zero")
            inv = 1 / t12
            out.append((-t11 * inv, inv, (t11 * t22 - t12 * t21) * inv, -t22 * inv))
        return out

    def det(self, z):
        """Enclosure of ``det A(s)`` over the ball ``z``.

        Parameters
        ----------
        z : flint.acb or flint.acb_series
            A complex ball of Laplace variables (rad/s), or a power series in them.

        Returns
        -------
        flint.acb or flint.acb_series or None
            Contains ``det A(s)`` for every ``s`` in ``z``. With a power series
            ``z`` (``flint.acb_series``, e.g. ``m + x``) the Taylor coefficients of
            ``det A`` about it. None where the evaluation would divide by a ball
            containing 0.
        """
        try:
            return self._det(z)
        except ZeroDivisionError:
            return None

    def entries_finite(self, center, radius, order: int = 8) -> bool:
        """Whether every element's admittance parameters are proven analytic on a disc.

        The elements are evaluated on a Taylor model about ``center``; success proves
        every divisor nonzero and every formula finite on ``|s − center| ≤ radius``, so
        every entry of ``A(s)`` (and ``det A``) is analytic there.

        Parameters
        ----------
        center : flint.acb
            Centre of the disc.
        radius : flint.arb
            Its radius.
        order : int, optional
            Taylor model order (default 8).

        Returns
        -------
        bool
        """
        if self.plan is None:
            return True
        z = TaylorModel(self._fl, [center, self._fl.acb(1)], self._fl.arb(0), radius, order)
        try:
            vals = self._element_values(z)
        except (ZeroDivisionError, ValueError):
            return False
        flat = [v for x in vals for v in (x if isinstance(x, tuple) else (x,))]
        return all(v.const().is_finite() and v.bound().is_finite() if isinstance(v, TaylorModel)
                   else self._fl.acb(v).is_finite() for v in flat)

    def det_taylor(self, center, radius, order: int):
        """Taylor model of ``det A(s)`` over the disc ``|s − center| ≤ radius``.

        Parameters
        ----------
        center : flint.acb
            Centre ``m`` of the piece (an exact point).
        radius : flint.arb
            Bound ``h`` of ``|s − m|`` over the piece.
        order : int
            Polynomial coefficients kept (the remainder is of order ``h^order``).

        Returns
        -------
        TaylorModel or None
            None where a division could not be proven safe over the piece.
        """
        z = TaylorModel(self._fl, [center, self._fl.acb(1)], self._fl.arb(0), radius, order)
        parts = None
        try:
            parts = self._parts(z)
            return self._det(z, parts)
        except ZeroDivisionError:
            if parts is None:  # an element not proven finite: so it would be in the full matrix
                return None
        try:  # a pivot of the plan's fixed order near zero: the full matrix, pivoted
            return self._det(z, parts, full=True)
        except ZeroDivisionError:
            return None

    def _parts(self, z):
        """The mechanical block ``s²M + sC + K`` and the elements' values at ``z``."""
        n = self.n
        z2 = z * z
        mech = [[z2 * self._m[i][j] + z * self._c[i][j] + self._k[i][j] for j in range(n)] for i in range(n)]
        return mech, (None if self.plan is None else self._element_values(z))

    def _det(self, z, parts=None, full: bool = False):
        fl = self._fl
        mech, vals = self._parts(z) if parts is None else parts
        if self.plan is None:
            return _det(fl, mech)
        plan = self.plan
        n = self.n
        if full:
            return self._full_det(z, mech, vals)
        e = [fl.acb(0)] * plan.n_entries
        for idx, k, par in plan.stamps:
            e[idx] = e[idx] + (vals[k] if par < 0 else vals[k][par])
        det_ii = fl.acb(1)
        for p, cols, ups in plan.program:
            piv = e[p]
            if not _nonzero(fl, piv):
                raise ZeroDivisionError("elimination pivot not separated from zero")
            det_ii = det_ii * piv
            inv = 1 / piv
            fs = [e[a] * inv for a in cols]
            neg: dict = {}  # -fs[fi], negated once (exactly) for all its fresh entries
            for t, fi, b, fresh in ups:
                if fresh:
                    if fi not in neg:
                        neg[fi] = -fs[fi]
                    e[t] = neg[fi] * e[b]
                else:
                    e[t] = e[t] - fs[fi] * e[b]
        npt = plan.n_ports
        size = n + npt
        rows = [[fl.acb(0)] * size for _ in range(size)]
        for i in range(n):
            rows[i][:n] = mech[i]
            for j in range(npt):
                rows[i][n + j] = fl.acb(self._w[j][i])
        for i in range(npt):
            for j in range(n):
                rows[n + i][j] = -z * self._w[i][j]
        for i, j, idx in plan.port_entries:
            rows[n + i][n + j] = e[idx]
        d = _det(fl, rows)
        return None if d is None else det_ii * d


def _full_det(self, z, mech, vals):
    """``det A`` from the whole augmented matrix (all nodes), completely pivoted."""
    fl = self._fl
    n, plan = self.n, self.plan
    size = n + plan.n_nodes
    rows = [[0] * size for _ in range(size)]
    ent: dict = {}
    for idx, k, par in plan.stamps:
        ent[idx] = ent.get(idx, 0) + (vals[k] if par < 0 else vals[k][par])
    for i, j, idx in plan.initial_entries:
        rows[n + i][n + j] = ent.get(idx, 0)
    for i in range(n):
        rows[i][:n] = mech[i]
        for j in range(plan.n_ports):
            rows[i][n + j] = fl.acb(self._w[j][i])
    for i in range(plan.n_ports):
        for j in range(n):
            rows[n + i][j] = -z * self._w[i][j]
    d = _det(fl, rows)
    if d is None:
        raise ZeroDivisionError("pivot not separated from zero")
    return d


BallMatrices._full_det = _full_det


def _const(fl, v):
    """The constant term of a ball, a power series of balls or a Taylor model."""
    if isinstance(v, TaylorModel):
        return v.const()
    if isinstance(v, fl.acb_series):
        c = v.coeffs()
        return c[0] if c else fl.acb(0)
    return fl.acb(v)


def _nonzero(fl, v) -> bool:
    if isinstance(v, TaylorModel):
        return v.nonzero()
    c = _const(fl, v)
    return bool(c.is_finite() and not c.contains(0))


def _margin(v) -> float:
    """How safely a pivot is nonzero over the piece: ``1 − bound/|c_0|`` (1 for a ball)."""
    if type(v) is TaylorModel:
        return v.separation()
    return 1.0


def _is_zero(v) -> bool:
    """An exact zero entry (structural zeros are skipped in the elimination)."""
    if type(v) is TaylorModel:
        return False
    return isinstance(v, (int, float)) and v == 0 or (not hasattr(v, "order") and hasattr(v, "is_zero")
                                                      and v.is_zero())


def _size(fl, v) -> float:
    """``|mid|`` of an entry's value at the centre (0 for an exact zero), for the pivot choice."""
    if type(v) is TaylorModel:
        return v.center_size()
    return 0.0 if _is_zero(v) else abs(complex(_const(fl, v).mid()))


def _det(fl, rows):
    """Determinant of a square list of balls (``acb_mat``) or power series (elimination).

    None when a pivot cannot be separated from zero.
    """
    if all(isinstance(v, (fl.acb, fl.arb, int, float)) for row in rows for v in row):
        d = fl.acb_mat([[fl.acb(v) for v in row] for row in rows]).det()
        return d if d.is_finite() else None
    a = [list(row) for row in rows]
    size = len(a)
    det = fl.acb(1)
    cols = list(range(size))  # complete pivoting, each column scaled by its largest entry
    for k in range(size):
        mag = [[_size(fl, a[i][cols[j]]) for j in range(k, size)] for i in range(k, size)]
        scale = [max(mag[i][j] for i in range(size - k)) or 1.0 for j in range(size - k)]
        cand = [(i, j) for i in range(size - k) for j in range(size - k) if mag[i][j] >= 0.1 * scale[j]]
        _, pi, pj = max((_margin(a[k + i][cols[k + j]]), i, j) for i, j in cand)
        p, q = k + pi, k + pj
        if p != k:
            a[k], a[p] = a[p], a[k]
            det = -det
        if q != k:
            cols[k], cols[q] = cols[q], cols[k]
            det = -det
        ck = cols[k]
        piv = a[k][ck]
        if not _nonzero(fl, piv):
            return None
        det = det * piv
        inv = 1 / piv
        for i in range(k + 1, size):
            if _is_zero(a[i][ck]):
                continue
            f = a[i][ck] * inv
            for j in cols[k + 1:]:
                if not _is_zero(a[k][j]):
                    a[i][j] = -(f * a[k][j]) if _is_zero(a[i][j]) else a[i][j] - f * a[k][j]
    return det

