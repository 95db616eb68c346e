"""Rectangular regions of the complex ``s`` plane used as search contours.

A :class:`Rectangle` is the closed set
``re_min <= Re s <= re_max, im_min <= Im s <= im_max``; its boundary is
traversed counter-clockwise starting at the corner ``re_min + i im_min``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np

from hiirs.errors import ConfigError
from hiirs.numerics.grid import hz_to_rad

__all__ = ["Rectangle", "DEFAULT_MODAL_REGION"]


def _finite_float(name: str, value: object) -> float:
    try:
        out = float(value)  # type: ignore[arg-type]
    except (TypeError, ValueError):
        raise ConfigError(name, value, "a finite real number") from None
    if not math.isfinite(out):
        raise ConfigError(name, value, "a finite real number")
    return out


@dataclass(frozen=True)
class Rectangle:
    """Axis-parallel rectangle ``[re_min, re_max] x [im_min, im_max]`` in the s plane.

    Parameters
    ----------
    re_min, re_max : float
        Bounds of ``Re s`` (1/s); ``re_min < re_max`` is required.
    im_min, im_max : float
        Bounds of ``Im s`` (rad/s); ``im_min < im_max`` is required.

    Raises
    ------
    ConfigError
        If a bound is not a finite real number or the rectangle is empty.
    """

    re_min: float
    re_max: float
    im_min: float
    im_max: float

    def __post_init__(self) -> None:
        for name in ("re_min", "re_max", "im_min", "im_max"):
            object.__setattr__(self, name, _finite_float(f"region.{name}", getattr(self, name)))
        if not self.re_max > self.re_min:
            raise ConfigError("region.re_max", self.re_max, f"> re_min = {self.re_min!r}")
        if not self.im_max > self.im_min:
            raise ConfigError("region.im_max", self.im_max, f"> im_min = {self.im_min!r}")

    # ------------------------------------------------------------------ geometry
    @property
    def width(self) -> float:
        """Extent along ``Re s``."""
        return self.re_max - self.re_min

    @property
    def height(self) -> float:
        """Extent along ``Im s``."""
        return self.im_max - self.im_min

    @property
    def center(self) -> complex:
        """Centre point of the rectangle."""
        return complex(0.5 * (self.re_min + self.re_max), 0.5 * (self.im_min + self.im_max))

    @property
    def half_diagonal(self) -> float:
        """Half the length of the diagonal (radius of the circumscribed circle)."""
        return 0.5 * math.hypot(self.width, self.height)

    @property
    def perimeter(self) -> float:
        """Length of the boundary."""
        return 2.0 * (self.width + self.height)

    def corners(self) -> np.ndarray:
        """Corners in counter-clockwise order, shape (4,), complex128."""
        return np.array(
            [
                complex(self.re_min, self.im_min),
                complex(self.re_max, self.im_min),
                complex(self.re_max, self.im_max),
                complex(self.re_min, self.im_max),
            ]
        )

    def contains(self, s: np.ndarray | complex, *, margin: float = 0.0) -> np.ndarray:
        """Test membership of points.

        Parameters
        ----------
        s : array_like of complex, any shape
            Points to test.
        margin : float, optional
            Grow (``margin > 0``) or shrink (``margin < 0``) the rectangle by this
            distance before testing. Default 0 (the closed rectangle itself).

        Returns
        -------
        numpy.ndarray of bool, same shape as ``s``
        """
        z = np.asarray(s, dtype=complex)
        return (
            (z.real >= self.re_min - margin)
            & (z.real <= self.re_max + margin)
            & (z.imag >= self.im_min - margin)
            & (z.imag <= self.im_max + margin)
        )

    def distance_to_boundary(self, s: np.ndarray | complex) -> np.ndarray:
        """Euclidean distance of points to the boundary, same shape as ``s``.

        Parameters
        ----------
        s : complex or array_like of complex
            Points of the complex plane (inside or outside the rectangle).

        Returns
        -------
        numpy.ndarray
            Non-negative distances, same shape as ``s`` (0-d for a scalar).
        """
        z = np.asarray(s, dtype=complex)
        x, y = z.real, z.imag
        dx_in = np.minimum(x - self.re_min, self.re_max - x)
        dy_in = np.minimum(y - self.im_min, self.im_max - y)
        inside = (dx_in >= 0) & (dy_in >= 0)
        d_inside = np.minimum(dx_in, dy_in)
        ox = np.maximum(0.0, np.maximum(self.re_min - x, x - self.re_max))
        oy = np.maximum(0.0, np.maximum(self.im_min - y, y - self.im_max))
        return np.where(inside, d_inside, np.hypot(ox, oy))

    # --------------------------------------------------------------- boundary
    def boundary(self, t: np.ndarray) -> np.ndarray:
        """Arc-length parametrisation of the boundary.

        Parameters
        ----------
        t : array_like of float, shape (k,)
            Curve parameter in ``[0, 1]``; ``t = 0`` and ``t = 1`` both map to the
            corner ``re_min + i im_min``; the traversal is counter-clockwise.

        Returns
        -------
        numpy.ndarray of complex128, shape (k,)
        """
        t = np.asarray(t, dtype=float)
        w, h = self.width, self.height
        a = np.clip(t, 0.0, 1.0) * self.perimeter
        c = self.corners()
        z = np.empty(a.shape, dtype=complex)
        m0 = a <= w
        m1 = (a > w) & (a <= w + h)
        m2 = (a > w + h) & (a <= 2 * w + h)
        m3 = a > 2 * w + h
        z[m0] = c[0] + a[m0]
        z[m1] = c[1] + 1j * (a[m1] - w)
        z[m2] = c[2] - (a[m2] - w - h)
        z[m3] = c[3] - 1j * (a[m3] - 2 * w - h)
        return z

    def quadrature(self, n_per_side: int) -> tuple[np.ndarray, np.ndarray]:
        """Gauss-Legendre rule for ``\\oint f(z) dz`` over the boundary.

        Parameters
        ----------
        n_per_side : int
            Number of Gauss-Legendre nodes on each of the four sides.

        Returns
        -------
        nodes : numpy.ndarray of complex128, shape (4 * n_per_side,)
        weights : numpy.ndarray of complex128, shape (4 * n_per_side,)
            Complex weights including ``dz``, so that
            ``sum(weights * f(nodes))`` approximates the contour integral.
        """
        if int(n_per_side) != n_per_side or n_per_side < 2:
            raise ConfigError("n_quad", n_per_side, "an integer >= 2")
        x, w = np.polynomial.legendre.leggauss(int(n_per_side))
        c = self.corners()
        nodes, weights = [], []
        for k in range(4):
            a, b = c[k], c[(k + 1) % 4]
            nodes.append(0.5 * (a + b) + 0.5 * (b - a) * x)
            weights.append(0.5 * (b - a) * w)
        return np.concatenate(nodes), np.concatenate(weights)

    # ------------------------------------------------------------ derived boxes
    def shifted(self, delta: float) -> "Rectangle":
        """Rectangle grown outward by ``delta`` on every side (shrunk if negative).

        Parameters
        ----------
        delta : float
            Margin in rad/s added to each side (both real and imaginary parts).

        Returns
        -------
        Rectangle

        Raises
        ------
        ConfigError
            If ``delta`` is not finite or shrinking would empty the rectangle.
        """
        d = _finite_float("delta", delta)
        if -2.0 * d >= min(self.width, self.height):
            raise ConfigError("delta", delta, f"> -{min(self.width, self.height) / 2!r} (half the smaller side)")
        return Rectangle(self.re_min - d, self.re_max + d, self.im_min - d, self.im_max + d)

    def split(self, fraction: float = 0.5) -> tuple["Rectangle", "Rectangle"]:
        """Cut across the longer side at ``fraction`` of its length.

        Parameters
        ----------
        fraction : float, optional
            Position of the cut in ``(0, 1)``. Default 0.5.

        Returns
        -------
        (Rectangle, Rectangle)
            Lower/left part first.
        """
        f = _finite_float("fraction", fraction)
        if not 0.0 < f < 1.0:
            raise ConfigError("fraction", fraction, "a number in (0, 1)")
        if self.width >= self.height:
            cut = self.re_min + f * self.width
            return (
                Rectangle(self.re_min, cut, self.im_min, self.im_max),
                Rectangle(cut, self.re_max, self.im_min, self.im_max),
            )
        cut = self.im_min + f * self.height
        return (
            Rectangle(self.re_min, self.re_max, self.im_min, cut),
            Rectangle(self.re_min, self.re_max, cut, self.im_max),
        )

    def to_dict(self) -> dict[str, float]:
        """JSON-ready representation."""
        return {"re_min": self.re_min, "re_max": self.re_max, "im_min": self.im_min, "im_max": self.im_max}


#: Region used for vehicle modes: damping rates up to 150 1/s, 0.5 rad/s to 30 Hz.
DEFAULT_MODAL_REGION = Rectangle(-150.0, 0.0, 0.5, float(hz_to_rad(30.0)))
