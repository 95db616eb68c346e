"""The frequency grid: one validated value type for every analysis on frequencies.

A :class:`FrequencyGrid` holds increasing frequencies in Hz, checked once, and gives them
as angular frequencies (``w``, rad/s) and as points ``s = jω`` of the imaginary axis; its
``band`` is its span. Every analysis on a frequency grid takes one (or an array of Hz,
made one by :func:`as_grid`); none builds its own. The conversion Hz → rad/s is written
here only (:func:`hz_to_rad`, :func:`hz_to_s`).
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import ArrayLike, NDArray

from hiirs import defaults
from hiirs.errors import ArgumentError, ConfigError
from hiirs.numerics.arrays import check_count

__all__ = ["FrequencyGrid", "as_grid", "check_band", "hz_to_rad", "hz_to_s", "rad_to_hz", "union_band", "resolve_grid", "SPACINGS"]

#: How a grid was built: log-spaced (``numpy.geomspace``), linear (``numpy.linspace``) or given.
SPACINGS = ("log", "linear", "given")


def hz_to_rad(f: ArrayLike) -> NDArray[np.float64]:
    """Angular frequency ``ω = 2π f`` in rad/s of frequencies in Hz.

    Parameters
    ----------
    f : array_like
        Frequencies in Hz, any shape.

    Returns
    -------
    numpy.ndarray
        ``float64``, same shape.
    """
    return 2 * np.pi * np.asarray(f, dtype=np.float64)


def hz_to_s(f: ArrayLike) -> NDArray[np.complex128]:
    """The Laplace variable ``s = j 2π f`` (rad/s) on the imaginary axis, from Hz.

    Parameters
    ----------
    f : array_like
        Frequencies in Hz, any shape.

    Returns
    -------
    numpy.ndarray
        ``complex128``, same shape; bitwise ``2j * np.pi * f``.
    """
    return np.asarray(2j * np.pi * np.asarray(f, dtype=np.float64), dtype=np.complex128)


def rad_to_hz(w: ArrayLike) -> NDArray[np.float64]:
    """Frequency in Hz of angular frequencies (or of the imaginary parts of ``s``) in rad/s.

    Parameters
    ----------
    w : array_like
        Angular frequencies in rad/s, real, any shape.

    Returns
    -------
    numpy.ndarray
        ``float64``, same shape: ``w / (2π)``.
    """
    return np.asarray(w, dtype=np.float64) / (2 * np.pi)


def check_band(key: str, band: object) -> tuple[float, float]:
    """A validated frequency band, the one check of a band in hiirs.

    Parameters
    ----------
    key : str
        Name of the argument or configuration key, for the error message.
    band : object
        ``(f_lo, f_hi)`` in Hz.

    Returns
    -------
    tuple of float
        ``(f_lo, f_hi)`` with ``0 < f_lo < f_hi``, finite.

    Raises
    ------
    ConfigError
        For anything else.
    """
    try:
        lo, hi = float(band[0]), float(band[1])  # type: ignore[index]
        if len(band) != 2:  # type: ignore[arg-type]
            raise ValueError
    except (TypeError, IndexError, ValueError):
        raise ConfigError(key, band, "a pair (f_lo, f_hi) of frequencies in Hz") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and 0.0 < lo < hi):
        raise ConfigError(key, band, "0 < f_lo < f_hi, finite, in Hz")
    return lo, hi


def union_band(*bands: tuple[float, float], key: str = "band") -> tuple[float, float]:
    """The smallest band containing every given band (each validated).

    Parameters
    ----------
    *bands : tuple of float
        ``(f_lo, f_hi)`` in Hz, at least one.
    key : str
        Name of the bands in an error message.

    Returns
    -------
    tuple of float
        ``(min f_lo, max f_hi)``.
    """
    if not bands:
        raise ConfigError(key, bands, "at least one band")
    checked = [check_band(key, b) for b in bands]
    return min(b[0] for b in checked), max(b[1] for b in checked)


def _frozen(a: NDArray) -> NDArray:
    a = np.array(a, copy=True)
    a.setflags(write=False)
    return a


class FrequencyGrid:
    """Increasing frequencies in Hz, validated once, read-only (a value type).

    Build one with :meth:`log`, :meth:`linear`, :meth:`from_band` or :meth:`from_hz`.
    Two grids are equal when their frequencies are bitwise equal (the spacing is how they
    were made, not part of the value).

    Attributes
    ----------
    f : numpy.ndarray
        Frequencies in Hz, ``(n,)``, read-only, finite, >= 0, strictly increasing.
    spacing : str
        ``"log"``, ``"linear"`` or ``"given"``.
    """

    __slots__ = ("_f", "_spacing", "_w", "_s", "_rules")

    def __init__(self, f: ArrayLike, spacing: str = "given", *, key: str = "f", min_points: int = 1) -> None:
        if spacing not in SPACINGS:
            raise ConfigError("spacing", spacing, f"one of {', '.join(SPACINGS)}")
        try:
            arr = np.array(f, dtype=np.float64, copy=True)
        except (TypeError, ValueError):
            raise ConfigError(key, f, "an array of frequencies in Hz") from None
        if arr.ndim != 1 or arr.size < min_points:
            raise ConfigError(key, f"shape {arr.shape}", f"a 1-D array of at least {min_points} frequencies")
        if not np.all(np.isfinite(arr)) or np.any(arr < 0.0) or np.any(np.diff(arr) <= 0.0):
            raise ConfigError(key, "grid", "strictly increasing, finite frequencies >= 0 in Hz")
        arr.setflags(write=False)
        object.__setattr__(self, "_f", arr)
        object.__setattr__(self, "_spacing", spacing)
        object.__setattr__(self, "_w", None)
        object.__setattr__(self, "_s", None)
        object.__setattr__(self, "_rules", {})

    def __setattr__(self, name, value):
        raise AttributeError(f"FrequencyGrid is immutable (cannot set {name!r})")

    def __reduce__(self):
        return (type(self), (self._f, self._spacing))

    @classmethod
    def log(cls, f_min: float, f_max: float, n: int, *, key: str = "band") -> FrequencyGrid:
        """``n`` log-spaced frequencies from ``f_min`` to ``f_max`` (``numpy.geomspace``).

        Parameters
        ----------
        f_min, f_max : float
            Ends in Hz, ``0 < f_min < f_max`` (exactly the first and last points).
        n : int
            Number of points (>= 2).
        key : str
            Name of the ends in an error message.

        Returns
        -------
        FrequencyGrid
        """
        lo, hi = check_band(key, (f_min, f_max))
        return cls(np.geomspace(lo, hi, check_count("points", n, 2)), "log")

    @classmethod
    def linear(cls, f_min: float, f_max: float, n: int, *, key: str = "band") -> FrequencyGrid:
        """``n`` evenly spaced frequencies from ``f_min`` to ``f_max`` (``numpy.linspace``).

        Parameters
        ----------
        f_min, f_max, n, key : as for :meth:`log`

        Returns
        -------
        FrequencyGrid
        """
        lo, hi = check_band(key, (f_min, f_max))
        return cls(np.linspace(lo, hi, check_count("points", n, 2)), "linear")

    @classmethod
    def from_band(cls, band: tuple[float, float], n: int, spacing: str = "log", *,
                  key: str = "band") -> FrequencyGrid:
        """``n`` frequencies spanning ``band`` exactly.

        Parameters
        ----------
        band : tuple of float
            ``(f_lo, f_hi)`` in Hz.
        n : int
            Number of points (>= 2).
        spacing : {"log", "linear"}
            Log (default) or linear spacing.
        key : str
            Name of the band in an error message.

        Returns
        -------
        FrequencyGrid
        """
        lo, hi = check_band(key, band)
        if spacing == "log":
            return cls.log(lo, hi, n, key=key)
        if spacing == "linear":
            return cls.linear(lo, hi, n, key=key)
        raise ConfigError("spacing", spacing, "log or linear")

    @classmethod
    def from_hz(cls, f: ArrayLike, *, key: str = "f") -> FrequencyGrid:
        """The grid of given frequencies in Hz (copied, validated).

        Parameters
        ----------
        f : array_like
            1-D, at least 1 point, strictly increasing, finite, >= 0.
        key : str
            Name of the frequencies in an error message.

        Returns
        -------
        FrequencyGrid
        """
        return cls(f, "given", key=key)

    @property
    def f(self) -> NDArray[np.float64]:
        """Frequencies in Hz, ``(n,)``, read-only."""
        return self._f

    @property
    def spacing(self) -> str:
        """``"log"``, ``"linear"`` or ``"given"``."""
        return self._spacing

    @property
    def n(self) -> int:
        """Number of frequencies."""
        return int(self._f.size)

    @property
    def band(self) -> tuple[float, float]:
        """``(f[0], f[-1])`` in Hz."""
        return float(self._f[0]), float(self._f[-1])

    @property
    def w(self) -> NDArray[np.float64]:
        """Angular frequencies ``2π f`` in rad/s, read-only."""
        if self._w is None:
            object.__setattr__(self, "_w", _frozen(hz_to_rad(self._f)))
        return self._w

    @property
    def s(self) -> NDArray[np.complex128]:
        """``s = jω`` (rad/s), complex128, read-only."""
        if self._s is None:
            object.__setattr__(self, "_s", _frozen(hz_to_s(self._f)))
        return self._s

    def band_rule(self, band: tuple[float, float]) -> tuple[slice, NDArray, NDArray, NDArray]:
        """The sampling of the band integrals over ``band`` (computed once per band).

        The points strictly inside the band (a slice: the grid increases) and the two
        edges, where a density is interpolated linearly between the grid points ``j`` and
        ``j + 1`` with weights ``t``; ``d`` are the trapezoids' widths over the edges and the
        inner points (``numpy.diff`` of them, as ``numpy.trapezoid`` forms it).

        Parameters
        ----------
        band : tuple of float
            ``(f_lo, f_hi)`` in Hz inside the grid (validated by :meth:`check`).

        Returns
        -------
        (slice, numpy.ndarray, numpy.ndarray, numpy.ndarray)
            ``inner``, ``j`` (2,), ``t`` (2,), ``d`` (read-only).
        """
        lo, hi = self.check(band)
        rule = self._rules.get((lo, hi))
        if rule is None:
            f = self._f
            inner = slice(int(np.searchsorted(f, lo, side="right")), int(np.searchsorted(f, hi, side="left")))
            j = np.clip(np.searchsorted(f, [lo, hi], side="right") - 1, 0, f.size - 2)
            t = (np.array([lo, hi]) - f[j]) / (f[j + 1] - f[j])
            d = np.diff(np.concatenate(([lo], f[inner], [hi])))
            rule = (inner, _frozen(j), _frozen(t), _frozen(d))
            self._rules[(lo, hi)] = rule
        return rule

    def contains(self, band: tuple[float, float]) -> bool:
        """Whether ``band`` (validated) lies inside the grid's span.

        Parameters
        ----------
        band : tuple of float
            ``(f_lo, f_hi)`` in Hz.

        Returns
        -------
        bool
        """
        lo, hi = check_band("band", band)
        return bool(self._f[0] <= lo and hi <= self._f[-1])

    def check(self, band: tuple[float, float] | None = None, key: str = "band") -> tuple[float, float]:
        """A validated band inside the grid (the grid's own band when ``None``).

        Parameters
        ----------
        band : tuple of float, optional
            ``(f_lo, f_hi)`` in Hz.
        key : str
            Name of the band in an error message.

        Returns
        -------
        tuple of float
            ``(f_lo, f_hi)``.

        Raises
        ------
        ConfigError
            For an ill-formed band or one not inside ``[f[0], f[-1]]`` (named ``key``).
        """
        if band is None:
            return self.band
        lo, hi = check_band(key, band)
        if lo < self._f[0] or hi > self._f[-1]:
            raise ConfigError(key, band, f"a band inside the frequency grid [{self._f[0]:g}, {self._f[-1]:g}] Hz")
        return lo, hi

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, FrequencyGrid):
            return NotImplemented
        return self._f.shape == other._f.shape and bool(np.array_equal(self._f, other._f))

    def __hash__(self) -> int:
        return hash(self._f.tobytes())

    def __repr__(self) -> str:
        return f"FrequencyGrid({self.n} points, {self._spacing}, {self._f[0]:g}-{self._f[-1]:g} Hz)"


def as_grid(f: FrequencyGrid | ArrayLike, key: str = "f") -> FrequencyGrid:
    """A :class:`FrequencyGrid` as given, or the grid of an array of frequencies in Hz.

    Parameters
    ----------
    f : FrequencyGrid or array_like
        The grid, or its frequencies in Hz (:meth:`FrequencyGrid.from_hz`).
    key : str
        Name of the frequencies in an error message.

    Returns
    -------
    FrequencyGrid
    """
    if isinstance(f, FrequencyGrid):
        return f
    if isinstance(f, (str, bytes)) or f is None:
        raise ArgumentError(f"{key}: got {f!r}, expected a FrequencyGrid or an array of frequencies in Hz")
    return FrequencyGrid.from_hz(f, key=key)


def resolve_grid(grid: FrequencyGrid | ArrayLike | None = None, band: tuple[float, float] | None = None, *,
                 cover: tuple[tuple[float, float], ...] = (), points: str = "frequency.points",
                 key: str = "band") -> tuple[FrequencyGrid, tuple[float, float]]:
    """The grid of an analysis and its band, uniformly for every analysis.

    Parameters
    ----------
    grid : FrequencyGrid or array_like, optional
        The grid (an array of Hz is made one); ``None``: the log grid of
        ``defaults.get(points)`` points spanning ``band`` (``defaults.get("frequency.band")``
        when ``None``) and every band of ``cover``.
    band : tuple of float, optional
        The analysis band in Hz, inside the grid; ``None``: the grid's band.
    cover : tuple of tuple of float
        Further bands the default grid must span (a peak band).
    points : str
        Key of :mod:`hiirs.defaults` giving the number of points of the default grid.
    key : str
        Name of the band in an error message.

    Returns
    -------
    tuple
        ``(grid, band)``, the band validated and inside the grid.
    """
    if grid is None:
        span = defaults.get("frequency.band") if band is None else band
        grid = FrequencyGrid.from_band(union_band(span, *cover, key=key), defaults.get(points), key=key)
        return grid, (grid.check(band, key) if band is not None else check_band(key, span))
    grid = as_grid(grid)
    return grid, grid.check(band, key)
