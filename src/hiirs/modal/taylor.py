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

__all__ = ["TaylorModel"]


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
    """

    __slots__ = ("fl", "c", "r", "h", "order", "_bound")

    def __init__(self, fl, coeffs, remainder, h, order: int) -> None:
        self.fl = fl
        c = list(coeffs)[:order]
        self.c = c + [fl.acb(0)] * (order - len(c))
        self.r = remainder
        self.h = h
        self.order = order
        self._bound = None

    # ------------------------------------------------------------------ helpers
    def _like(self, coeffs, remainder) -> "TaylorModel":
        return TaylorModel(self.fl, coeffs, remainder, self.h, self.order)

    def _poly_bound(self, coeffs, start: int = 0):
        """``Σ_{j ≥ start} |c_j| h^j`` (upper bound)."""
        fl = self.fl
        tot = fl.arb(0)
        hp = self.h ** start
        for cj in coeffs[start:]:
            tot += fl.arb(abs(cj).upper()) * hp
            hp = hp * self.h
        return tot

    def bound(self):
        """Upper bound of ``|P(δ) + r - c_0|`` over the domain (the variation about the centre).

        Returns
        -------
        flint.arb
        """
        if self._bound is None:
            self._bound = self._poly_bound(self.c, 1) + self.r
        return self._bound

    def const(self):
        """The constant coefficient ``c_0`` (the value at the centre, a tight ball).

        Returns
        -------
        flint.acb
        """
        return self.c[0]

    def nonzero(self) -> bool:
        """Whether ``0`` is proven not to be a value over the domain (``|c_0| > bound``).

        Returns
        -------
        bool
        """
        c0 = self.c[0]
        if not c0.is_finite():
            return False
        return bool(abs(c0).lower() > self.bound().upper())

    def enclosure(self):
        """A ball containing every value over the domain.

        Returns
        -------
        flint.acb
        """
        fl = self.fl
        b = self.bound()
        return self.c[0] + fl.acb(fl.arb(0, b.upper()), fl.arb(0, b.upper()))

    def _coerce(self, other) -> "TaylorModel":
        if isinstance(other, TaylorModel):
            return other
        return self._like([self.fl.acb(other)], self.fl.arb(0))

    # ------------------------------------------------------------------ arithmetic
    def __add__(self, other):
        o = self._coerce(other)
        return self._like([a + b for a, b in zip(self.c, o.c)], self.r + o.r)

    __radd__ = __add__

    def __neg__(self):
        return self._like([-a for a in self.c], self.r)

    def __sub__(self, other):
        o = self._coerce(other)
        return self._like([a - b for a, b in zip(self.c, o.c)], self.r + o.r)

    def __rsub__(self, other):
        return self._coerce(other) - self

    def __mul__(self, other):
        if not isinstance(other, TaylorModel):
            a = self.fl.acb(other)
            return self._like([a * x for x in self.c], self.r * abs(a).upper())
        fl = self.fl
        k = self.order
        full = (fl.acb_poly(self.c) * fl.acb_poly(other.c)).coeffs()
        low, high = full[:k], full[k:]
        hb = self._poly_bound(high, 0) * self.h ** k if high else fl.arb(0)
        b1 = abs(self.c[0]).upper() + self.bound()
        b2 = abs(other.c[0]).upper() + other.bound()
        rem = hb + fl.arb(b1) * other.r + fl.arb(b2) * self.r + self.r * other.r
        return self._like(low, rem)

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
        a0 = abs(self.c[0]).lower()
        rho = self.bound() / a0
        s = (1 / fl.acb_series(self.c, prec=k)).coeffs()
        s = s + [fl.acb(0)] * (k - len(s))
        prod = (fl.acb_poly(s) * fl.acb_poly(self.c)).coeffs()
        prod = prod + [fl.acb(0)] * max(0, k - len(prod))
        # 1 - S P: the rounding left in the low coefficients plus the whole high part
        low = [prod[0] - 1] + prod[1:k]
        err = self._poly_bound(low, 0) + self._poly_bound(prod[k:], 0) * self.h ** k
        sb = self._poly_bound(s, 0)
        rem = (err + sb * self.r) / (a0 * (1 - rho))
        return self._like(s, rem)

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
        out.r = out.r + fl.arb(abs(rem).upper())
        out._bound = None
        return out
