"""Taylor models in ball arithmetic: a polynomial in ``δ = s − m`` plus a proven remainder.

Interval (ball) evaluation of the network over a whole contour piece loses every
correlation between the entries (the elimination subtracts nearly equal admittances),
so its enclosures blow up long before the piece is small. A Taylor model keeps the
dependence on ``s`` explicit: a value is ``P(δ) + r`` with ``P`` a polynomial of degree
``< order`` whose coefficients are tight balls (evaluated at the piece's centre ``m``)
and ``|r| ≤ R`` for every ``|δ| ≤ h``. Sums, products and reciprocals keep that form
(the truncated terms and the remainders are bounded by ``Σ |c_j| h^j``), so the
determinant's enclosure over the piece is ``P(δ) + r`` with a remainder of order
``h^order`` instead of a width proportional to ``h``.

The element formulas (:mod:`hiirs.elements`, their ``ball_*`` methods) run on Taylor
models as they run on balls. Their one transcendental function, the entire
``₀F₁(;a;u)`` (``a > 0``), is composed by :meth:`TaylorModel.hyp0f1`: its Taylor
polynomial at the centre ``u_0`` applied to ``u − u_0``, with the Lagrange remainder
bounded through the positive coefficients of ``₀F₁``:
``|g^(k)(ξ)/k!| ≤ ₀F₁(;a+k;|u_0|+ρ) / ((a)_k k!)`` for ``|ξ − u_0| ≤ ρ``.
"""

from __future__ import annotations

import math
from operator import add as _add, mul as _mul, neg as _neg, sub as _sub

__all__ = ["TaylorModel"]


class _Powers:
    """The powers of ``h`` the bounds of one domain use, computed once for all its models.

    Each sequence is formed by the multiplications a bound ``Σ_{j ≥ start} |c_j| h^j``
    performs (``h**start``, then repeated products by ``h``), so sharing them changes
    no ball: ``from0[j] = h**0·h···h`` and ``from1[j] = h**1·h···h`` (``j`` products),
    ``top = h**order``.
    """

    __slots__ = ("from0", "from1", "top", "zero", "upper")

    def __init__(self, fl, h, order: int) -> None:
        self.from0 = _chain(h ** 0, h, order)
        self.from1 = _chain(h ** 1, h, max(order - 1, 0))
        self.top = h ** order
        self.zero = fl.arb(0)
        self.upper = fl.arb.upper


def _chain(first, h, n: int) -> list:
    out, hp = [], first
    for _ in range(n):
        out.append(hp)
        hp = hp * h
    return out


def _abs_sum(pw: _Powers, coeffs, powers):
    """``Σ_j |c_j| p_j`` (upper bound, summed left to right from 0), ``p`` the given powers."""
    if len(coeffs) > len(powers):
        raise ValueError("more coefficients than powers of h")
    return sum(map(_mul, map(pw.upper, map(abs, coeffs)), powers), pw.zero)


def _make(fl, c, r, h, order, pw) -> "TaylorModel":
    """A model from a coefficient list of full length (taken as it is, no copy)."""
    t = object.__new__(TaylorModel)
    t.fl, t.c, t.r, t.h, t.order, t._pw = fl, c, r, h, order, pw
    t._bound = t._abs0 = t._b1 = t._acbp = t._mid = t._sep = None
    return t


class TaylorModel:
    """``P(δ) + r``, ``|δ| ≤ h``, ``|r| ≤ R``: see the module docstring.

    Parameters
    ----------
    fl : module
        ``flint``.
    coeffs : list of flint.acb
        Coefficients of ``P`` (``order`` of them; missing ones are 0).
    remainder : flint.arb
        The bound ``R`` (nonnegative).
    h : flint.arb
        Radius of the ``δ`` domain.
    order : int
        Number of polynomial coefficients kept.
    powers : _Powers, optional
        The powers of ``h`` shared by the models of one domain (made here when omitted).

    Notes
    -----
    A model caches what its operations reuse: its :meth:`bound`, ``|c_0|``, the bound
    ``|c_0| + bound`` of ``|P + r|``, ``P`` as a ``flint.acb_poly`` and the floats of
    :meth:`center_size` and :meth:`separation`. Each is computed by the same operations
    as when it is first needed, so caching changes no ball; the coefficients and the
    remainder are never modified after construction.
    """

    __slots__ = ("fl", "c", "r", "h", "order", "_pw", "_bound", "_abs0", "_b1", "_acbp", "_mid", "_sep")

    def __init__(self, fl, coeffs, remainder, h, order: int, powers: _Powers | None = None) -> None:
        self.fl = fl
        c = list(coeffs)[:order]
        self.c = c + [fl.acb(0)] * (order - len(c))
        self.r = remainder
        self.h = h
        self.order = order
        self._pw = _Powers(fl, h, order) if powers is None else powers
        self._bound = self._abs0 = self._b1 = self._acbp = self._mid = self._sep = None

    # ------------------------------------------------------------------ helpers
    def _like(self, coeffs, remainder) -> "TaylorModel":
        if len(coeffs) == self.order:
            return _make(self.fl, coeffs, remainder, self.h, self.order, self._pw)
        return TaylorModel(self.fl, coeffs, remainder, self.h, self.order, self._pw)

    def _abs_c0(self):
        """``|c_0|`` (a ball), computed once."""
        if self._abs0 is None:
            self._abs0 = abs(self.c[0])
        return self._abs0

    def _magnitude(self):
        """``|c_0|`` (upper) plus :meth:`bound`: a bound of ``|P(δ) + r|`` over the domain."""
        if self._b1 is None:
            a0 = self._abs0 if self._abs0 is not None else self._abs_c0()
            self._b1 = a0.upper() + self.bound()
        return self._b1

    def _poly(self):
        """``P`` as a ``flint.acb_poly``, built once."""
        if self._acbp is None:
            self._acbp = self.fl.acb_poly(self.c)
        return self._acbp

    def bound(self):
        """Upper bound of ``|P(δ) + r - c_0|`` over the domain (the variation about the centre).

        Returns
        -------
        flint.arb
        """
        if self._bound is None:
            pw = self._pw
            self._bound = _abs_sum(pw, self.c[1:], pw.from1) + self.r
        return self._bound

    def const(self):
        """The constant coefficient ``c_0`` (the value at the centre, a tight ball).

        Returns
        -------
        flint.acb
        """
        return self.c[0]

    def center_size(self) -> float:
        """``|mid c_0|`` in floating point (computed once), the pivot size at the centre.

        Returns
        -------
        float
        """
        if self._mid is None:
            self._mid = abs(complex(self.c[0].mid()))
        return self._mid

    def separation(self) -> float:
        """How safely the model is nonzero: ``1 − bound/|mid c_0|`` in floating point
        (``-inf`` when ``mid c_0 = 0``), computed once.

        Returns
        -------
        float
        """
        if self._sep is None:
            c0 = self.center_size()
            self._sep = 1.0 - float(self.bound().upper()) / c0 if c0 > 0 else -math.inf
        return self._sep

    def nonzero(self) -> bool:
        """Whether ``0`` is proven not to be a value over the domain (``|c_0| > bound``).

        Returns
        -------
        bool
        """
        if not self.c[0].is_finite():
            return False
        return bool(self._abs_c0().lower() > self.bound().upper())

    def enclosure(self):
        """A ball containing every value over the domain.

        Returns
        -------
        flint.acb
        """
        fl = self.fl
        b = self.bound()
        return self.c[0] + fl.acb(fl.arb(0, b.upper()), fl.arb(0, b.upper()))

    # ------------------------------------------------------------------ arithmetic
    def _shifted(self, c0) -> "TaylorModel":
        """This model with the constant coefficient ``c0``, and the same bound.

        Adding a constant ``a`` leaves ``c_j + 0 = c_j`` (``j ≥ 1``) and ``r + 0 = r``
        exactly, so the higher coefficients, the remainder and the bound are shared.
        """
        out = _make(self.fl, [c0] + self.c[1:], self.r, self.h, self.order, self._pw)
        out._bound = self._bound
        return out

    def __add__(self, other):
        if not isinstance(other, TaylorModel):
            return self._shifted(self.c[0] + self.fl.acb(other))
        return _make(self.fl, list(map(_add, self.c, other.c)), self.r + other.r, self.h, self.order, self._pw)

    __radd__ = __add__

    def __neg__(self):
        out = _make(self.fl, list(map(_neg, self.c)), self.r, self.h, self.order, self._pw)
        # |−c_j| = |c_j| exactly: the same bounds
        out._bound, out._abs0, out._b1 = self._bound, self._abs0, self._b1
        return out

    def __sub__(self, other):
        if not isinstance(other, TaylorModel):
            return self._shifted(self.c[0] - self.fl.acb(other))
        return _make(self.fl, list(map(_sub, self.c, other.c)), self.r + other.r, self.h, self.order, self._pw)

    def __rsub__(self, other):
        return (-self)._shifted(self.fl.acb(other) - self.c[0])

    def __mul__(self, other):
        if not isinstance(other, TaylorModel):
            a = self.fl.acb(other)
            return _make(self.fl, list(map(a.__mul__, self.c)), self.r * abs(a).upper(), self.h, self.order,
                         self._pw)
        k = self.order
        pw = self._pw
        p1 = self._acbp if self._acbp is not None else self._poly()
        # a square as the product of two distinct polynomials: flint squares an aliased
        # operand by another formula, with other radii
        if other is self:
            p2 = self.fl.acb_poly(self.c)
        else:
            p2 = other._acbp if other._acbp is not None else other._poly()
        full = (p1 * p2).coeffs()
        if len(full) > k:
            hb = _abs_sum(pw, full[k:], pw.from0) * pw.top
            del full[k:]
        else:
            hb = pw.zero
        b1 = self._b1 if self._b1 is not None else self._magnitude()
        b2 = other._b1 if other._b1 is not None else other._magnitude()
        rem = hb + b1 * other.r + b2 * self.r + self.r * other.r
        if len(full) == k:
            return _make(self.fl, full, rem, self.h, k, pw)
        return TaylorModel(self.fl, full, rem, self.h, k, pw)

    __rmul__ = __mul__

    def reciprocal(self) -> "TaylorModel | None":
        """``1 / (P + r)`` as a Taylor model, or None unless ``P + r`` is proven nonzero.

        Returns
        -------
        TaylorModel or None
        """
        fl = self.fl
        if not self.nonzero():
            return None
        k = self.order
        pw = self._pw
        a0 = self._abs_c0().lower()
        rho = self.bound() / a0
        s = (1 / fl.acb_series(self.c, prec=k)).coeffs()
        s = s + [fl.acb(0)] * (k - len(s))
        sp = fl.acb_poly(s)
        prod = (sp * self._poly()).coeffs()
        prod = prod + [fl.acb(0)] * max(0, k - len(prod))
        # 1 - S P: the rounding left in the low coefficients plus the whole high part
        low = [prod[0] - 1] + prod[1:k]
        err = _abs_sum(pw, low, pw.from0) + _abs_sum(pw, prod[k:], pw.from0) * pw.top
        ups = list(map(pw.upper, map(abs, s)))
        sb = sum(map(_mul, ups, pw.from0), pw.zero)
        rem = (err + sb * self.r) / (a0 * (1 - rho))
        out = _make(fl, s, rem, self.h, k, pw)
        # its bound from the same |s_j| (what bound() would compute)
        out._acbp, out._bound = sp, sum(map(_mul, ups[1:], pw.from1), pw.zero) + rem
        return out

    def __truediv__(self, other):
        if not isinstance(other, TaylorModel):
            return self * (1 / self.fl.acb(other))
        inv = other.reciprocal()
        if inv is None:
            raise ZeroDivisionError("Taylor model divisor not separated from zero")
        return self * inv

    def __rtruediv__(self, other):
        inv = self.reciprocal()
        if inv is None:
            raise ZeroDivisionError("Taylor model divisor not separated from zero")
        return inv * other

    def hyp0f1(self, a):
        """``₀F₁(;a;u)`` of this Taylor model ``u`` (``a > 0`` real).

        Parameters
        ----------
        a : int or flint.arb
            Parameter (positive).

        Returns
        -------
        TaylorModel
        """
        fl = self.fl
        k = self.order
        u0 = self.c[0]
        w = self - u0
        rho = w.bound()
        g = fl.acb_series.hypgeom([], [fl.acb_series([fl.acb(a)], prec=k)], fl.acb_series([u0, 1], prec=k)).coeffs()
        g = g + [fl.acb(0)] * (k - len(g))
        out = self._like([g[-1]], fl.arb(0))
        for gj in reversed(g[:-1]):
            out = out * w + gj
        ak = fl.arb(a).rising(k) * fl.arb(k).fac()
        big = fl.arb(abs(u0).upper() + rho.upper())
        rem = fl.acb(big).hypgeom_0f1(fl.arb(a) + k).real / ak * rho.upper() ** k
        return out._like(out.c, out.r + fl.arb(abs(rem).upper()))
