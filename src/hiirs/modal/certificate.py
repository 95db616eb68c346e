"""Argument-principle certificate: robust winding numbers of a scalar function.

The phase of ``f(z)`` is sampled along a closed curve; wherever two consecutive
samples differ in phase by ``max_phase_step`` or more, the parameter interval is
bisected. After the refinement has converged, every interval is bisected once
more as a check. The winding number is the sum of the wrapped phase increments
divided by ``2 pi``. If a sample is zero or non-finite, or an interval cannot be
resolved above ``min_step``, the result is marked unresolved (something lies on,
or extremely close to, the curve).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable

import numpy as np

from hiirs.errors import ConfigError, ModelError
from hiirs.modal.region import Rectangle
from hiirs.numerics.arrays import check_count
from hiirs.numerics.phase import det_phase as phase_of_det
from hiirs.numerics.phase import wrap_phase

__all__ = [
    "boundary_grid",
    "wrap_phase",
    "Certificate",
    "WindingResult",
    "winding_number",
    "mirrored_winding",
    "UpperHalf",
    "det_phase",
    "scalar_phase",
    "circle",
    "rectangle_winding",
    "WINDING_INITIAL_POINTS",
    "WINDING_MAX_POINTS",
    "WINDING_MIN_STEP",
    "WINDING_MAX_PHASE_STEP",
    "MIRROR_PHASE_TOL",
]

#: Uniform samples on a curve before adaptive refinement.
WINDING_INITIAL_POINTS = 256
#: Upper bound on the number of samples on one curve.
WINDING_MAX_POINTS = 200_000
#: Smallest parameter interval (curve parameter runs over [0, 1]).
WINDING_MIN_STEP = 1e-11
#: Largest accepted phase increment between consecutive samples (rad).
WINDING_MAX_PHASE_STEP = math.pi / 4

#: Largest |sin(arg f)| accepted as real where the mirrored count's path meets the real axis.
MIRROR_PHASE_TOL = 1e-8

PhaseFunction = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class Certificate:
    """Outcome of the argument-principle count for a solve.

    Attributes
    ----------
    expected : int
        Eigenvalues inside ``contour`` counted with multiplicity, from the
        argument principle: winding number plus known poles inside.
    found : int
        Eigenvalues found inside ``contour``, counted with algebraic multiplicity.
    holds : bool
        ``expected == found``, the boundary was resolved, and every residual is
        within tolerance.
    contour : Rectangle
        The contour the count refers to (the requested region unless ``moved``).
    moved : bool
        Whether the contour was moved off the requested region.
    note : str
        Human-readable explanation (why it moved, why it fails).
    winding : int
        Winding number of the count function around ``contour``.
    poles_inside : int
        Known poles inside ``contour`` (with multiplicity).
    """

    expected: int
    found: int
    holds: bool
    contour: Rectangle
    moved: bool
    note: str
    winding: int = 0
    poles_inside: int = 0

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {
            "expected": int(self.expected),
            "found": int(self.found),
            "holds": bool(self.holds),
            "contour": self.contour.to_dict(),
            "moved": bool(self.moved),
            "note": self.note,
            "winding": int(self.winding),
            "poles_inside": int(self.poles_inside),
        }


@dataclass(frozen=True)
class WindingResult:
    """Winding number of a function along a closed curve.

    Attributes
    ----------
    winding : int
        Net number of counter-clockwise turns of ``f`` (zeros minus poles inside).
    resolved : bool
        False if the phase could not be tracked (zero, pole or non-finite value on
        or next to the curve).
    n_points : int
        Number of samples used.
    trouble : complex or None
        A curve point where resolution failed (None if resolved).
    """

    winding: int
    resolved: bool
    n_points: int
    trouble: complex | None


def winding_number(
    phase: PhaseFunction,
    curve: Callable[[np.ndarray], np.ndarray],
    *,
    n_initial: int = WINDING_INITIAL_POINTS,
    max_points: int = WINDING_MAX_POINTS,
    min_step: float = WINDING_MIN_STEP,
    max_phase_step: float = WINDING_MAX_PHASE_STEP,
    t_initial: np.ndarray | None = None,
) -> WindingResult:
    """Adaptive winding number of ``f`` along a closed curve.

    Parameters
    ----------
    phase : callable
        ``phase(z)`` with ``z`` complex of shape (k,) returns ``arg f(z)`` of shape
        (k,), NaN where ``f`` is zero or not finite.
    curve : callable
        ``curve(t)`` with ``t`` in ``[0, 1]`` of shape (k,) returns points of shape
        (k,); ``curve(0) == curve(1)``.
    n_initial : int, optional
        Initial uniform samples. Default :data:`WINDING_INITIAL_POINTS` (256).
    max_points : int, optional
        Sample budget. Default :data:`WINDING_MAX_POINTS` (200 000).
    min_step : float, optional
        Smallest parameter interval. Default :data:`WINDING_MIN_STEP` (1e-11).
    max_phase_step : float, optional
        Accepted phase increment per interval, rad. Default pi/4.
    t_initial : numpy.ndarray, optional
        Initial samples instead of the uniform ones (increasing, from 0 to 1), e.g.
        :func:`boundary_grid`, dense where the phase is known to turn fast.

    Returns
    -------
    WindingResult
    """
    check_count("n_initial", n_initial, 8)
    total, n, trouble = _tracked_phase(phase, curve, _start_samples(n_initial, t_initial),
                                       max_points=max_points, min_step=min_step, max_phase_step=max_phase_step)
    if trouble is not None:
        return WindingResult(0, False, n, trouble)
    return WindingResult(int(round(total / (2.0 * np.pi))), True, n, None)


def _start_samples(n_initial: int, t_initial: np.ndarray | None) -> np.ndarray:
    """The first samples of a curve: ``t_initial`` checked, or ``n_initial`` uniform ones."""
    if t_initial is None:
        return np.linspace(0.0, 1.0, int(n_initial) + 1)
    t = np.asarray(t_initial, dtype=float)
    if t.ndim != 1 or t.size < 9 or t[0] != 0.0 or t[-1] != 1.0 or np.any(np.diff(t) <= 0):
        raise ConfigError("t_initial", t.shape, "increasing samples from 0 to 1, at least 9")
    return t


def _tracked_phase(phase: PhaseFunction, curve: Callable[[np.ndarray], np.ndarray], t: np.ndarray, *,
                   max_points: int, min_step: float, max_phase_step: float) -> tuple[float, int, complex | None]:
    """The continuous phase change of ``f`` along ``curve`` from ``t = 0`` to ``1``, adaptively.

    Returns the change (rad), the number of samples and None, or a curve point where it could
    not be resolved in place of None (the change is then meaningless).
    """
    ph = np.asarray(phase(curve(t)), dtype=float)
    checked = False
    while True:
        bad_pt = ~np.isfinite(ph)
        if bad_pt.any():
            i = int(np.flatnonzero(bad_pt)[0])
            return 0.0, t.size, complex(curve(t[i : i + 1])[0])
        d = wrap_phase(np.diff(ph))
        bad = np.abs(d) >= max_phase_step
        if not bad.any():
            if checked:
                break
            bad = np.ones_like(bad)  # verification: bisect every interval once
            checked = True
        else:
            checked = False
        idx = np.flatnonzero(bad)
        dt = t[idx + 1] - t[idx]
        if np.any(dt < min_step) or t.size + idx.size > max_points:
            j = idx[np.argmin(dt)]
            return 0.0, t.size, complex(curve(t[j : j + 1])[0])
        tm = 0.5 * (t[idx] + t[idx + 1])
        pm = np.asarray(phase(curve(tm)), dtype=float)
        t = np.insert(t, idx + 1, tm)
        ph = np.insert(ph, idx + 1, pm)
    return float(np.sum(d)), t.size, None


@dataclass(frozen=True)
class UpperHalf:
    """The upper half of the boundary of a box symmetric about the real axis.

    From ``re_max`` on the real axis up the right side, left along the top and down the left
    side to ``re_min``, parametrised by arc length on ``[0, 1]``: the path of
    :func:`mirrored_winding`, with the attributes :func:`boundary_grid` samples.

    Parameters
    ----------
    box : Rectangle
        With ``im_min == -im_max``.
    """

    box: Rectangle

    def __post_init__(self) -> None:
        if self.box.im_min != -self.box.im_max:
            raise ConfigError("box.im_min", self.box.im_min, f"-im_max = {-self.box.im_max!r} (a box "
                              "symmetric about the real axis)")

    @property
    def perimeter(self) -> float:
        """Length of the path (half the box's perimeter)."""
        return self.box.width + 2.0 * self.box.im_max

    def boundary(self, t: np.ndarray) -> np.ndarray:
        """Points of the path.

        Parameters
        ----------
        t : array_like of float
            Curve parameters in ``[0, 1]``.

        Returns
        -------
        numpy.ndarray of complex128, ``t.shape``
        """
        b = self.box
        h = b.im_max
        a = np.clip(np.asarray(t, dtype=float), 0.0, 1.0) * self.perimeter
        z = np.empty(a.shape, dtype=complex)
        up, down = a <= h, a > h + b.width
        top = ~up & ~down
        z[up] = b.re_max + 1j * a[up]
        z[top] = (b.re_max - (a[top] - h)) + 1j * h
        z[down] = b.re_min + 1j * (2.0 * h + b.width - a[down])
        return z

    def distance_to_boundary(self, s: np.ndarray) -> np.ndarray:
        """Euclidean distance of points to the path.

        Parameters
        ----------
        s : complex or array_like of complex
            Points of the complex plane.

        Returns
        -------
        numpy.ndarray
            Non-negative distances, ``s.shape``.
        """
        b = self.box
        z = np.asarray(s, dtype=complex)
        x, y = z.real, z.imag
        off_y = np.maximum(0.0, np.maximum(-y, y - b.im_max))
        off_x = np.maximum(0.0, np.maximum(b.re_min - x, x - b.re_max))
        sides = np.minimum(np.hypot(x - b.re_min, off_y), np.hypot(x - b.re_max, off_y))
        return np.minimum(sides, np.hypot(off_x, y - b.im_max))


def mirrored_winding(phase: PhaseFunction, box: Rectangle, singular=(),
                     n_initial: int = WINDING_INITIAL_POINTS // 2) -> WindingResult:
    """Winding number around a box symmetric about the real axis, from the upper half alone.

    For ``f`` real on the real axis (``f(conj z) = conj f(z)``, a system with real
    coefficients) the lower half of the boundary is the mirror of the upper half traversed
    the other way, and the phase changes by as much along it: the winding number is the
    upper half's phase change over ``pi``, counted from half the samples of
    :func:`winding_number` on the whole boundary (the same refinement and check). Where the
    path meets the real axis ``f`` must be real (its phase within :data:`MIRROR_PHASE_TOL`
    of 0 or pi); otherwise the count is unresolved, with that point as its trouble.

    Parameters
    ----------
    phase : callable
        Phase function of ``f``.
    box : Rectangle
        With ``im_min == -im_max``.
    singular : sequence of (complex, float), optional
        Known singular points and their order (:func:`boundary_grid`).
    n_initial : int, optional
        Uniform samples of the half path; default half of :data:`WINDING_INITIAL_POINTS`.

    Returns
    -------
    WindingResult
    """
    check_count("n_initial", n_initial, 8)
    path = UpperHalf(box)
    ends = path.boundary(np.array([0.0, 1.0]))
    off_axis = np.abs(np.sin(np.asarray(phase(ends), dtype=float))) > MIRROR_PHASE_TOL
    if np.any(off_axis):   # not real where the path meets the real axis (or not finite): no mirror
        return WindingResult(0, False, 2, complex(ends[np.argmax(off_axis)]))
    total, n, trouble = _tracked_phase(phase, path.boundary, boundary_grid(path, singular, n_initial=n_initial),
                                       max_points=WINDING_MAX_POINTS, min_step=WINDING_MIN_STEP,
                                       max_phase_step=WINDING_MAX_PHASE_STEP)
    if trouble is not None:
        return WindingResult(0, False, n, trouble)
    return WindingResult(int(round(total / np.pi)), True, n, None)


def det_phase(matrix: Callable[[np.ndarray], np.ndarray]) -> PhaseFunction:
    """Phase of ``det(matrix(z))`` computed with ``slogdet`` (no overflow).

    Parameters
    ----------
    matrix : callable
        ``matrix(z)`` with ``z`` of shape (k,) returns shape (k, n, n).

    Returns
    -------
    callable
        ``z -> arg det matrix(z)``, shape (k,), NaN where the determinant is zero
        or not finite.
    """

    def phase(z: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"):
            b = np.asarray(matrix(np.asarray(z, dtype=complex)))
            out = np.full(z.shape, np.nan)
            ok = np.all(np.isfinite(b), axis=(-2, -1))
            if ok.any():
                out[ok] = phase_of_det(b[ok])
        return out

    return phase


def scalar_phase(func: Callable[[np.ndarray], np.ndarray]) -> PhaseFunction:
    """Phase of a user-supplied scalar count function.

    Parameters
    ----------
    func : callable
        ``func(z)`` with ``z`` of shape (k,) returns complex values of shape (k,)
        whose zeros are the eigenvalues.

    Returns
    -------
    callable
        ``z -> arg func(z)``, NaN where ``func`` is zero or not finite.
    """

    def phase(z: np.ndarray) -> np.ndarray:
        with np.errstate(all="ignore"):
            f = np.asarray(func(np.asarray(z, dtype=complex)), dtype=complex)
            if f.shape != z.shape:
                raise ModelError(f"count_function: returned shape {f.shape}, expected {z.shape}")
            good = np.isfinite(f) & (f != 0)
            return np.where(good, np.angle(f), np.nan)

    return phase


def circle(center: complex, radius: float) -> Callable[[np.ndarray], np.ndarray]:
    """Counter-clockwise circle ``t -> center + radius exp(2 pi i t)``.

    Parameters
    ----------
    center : complex
        Centre of the circle.
    radius : float
        Radius (> 0 for a counter-clockwise circle).

    Returns
    -------
    callable
        Curve ``t -> z`` mapping ``t`` in ``[0, 1]`` (array, any shape) to complex
        points of the same shape, for :func:`winding_number`.
    """
    return lambda t: center + radius * np.exp(2j * np.pi * np.asarray(t, dtype=float))


def boundary_grid(box: Rectangle, singular=(), n_initial: int = WINDING_INITIAL_POINTS,
                  step: float = WINDING_MAX_PHASE_STEP / 2) -> np.ndarray:
    """Initial samples of a box's boundary, dense near known singular points.

    A zero or pole of order ``m`` at distance ``d`` from the boundary turns the phase by
    up to ``m / d`` rad per unit of arc length; a pipeline's real-axis singular points are
    shared by every segment of the line (order 12 in the paper's circuit), 0.5 rad/s below
    the default region. Aliased, such a turn looks like no change at all, and an
    adaptive refinement from a uniform grid may never see it. The samples here have an arc
    length spacing of at most ``step * d_j / m_j`` for every point ``j`` (and of the
    uniform grid's spacing everywhere), so that each such turn is resolved from the start.

    Parameters
    ----------
    box : Rectangle or UpperHalf
        The path sampled (its ``perimeter``, ``boundary(t)`` and ``distance_to_boundary(z)``).
    singular : sequence of (complex, float)
        Points and their order (the number of elements that share the point).
    n_initial : int, optional
        Samples of the uniform part; default :data:`WINDING_INITIAL_POINTS`.
    step : float, optional
        Phase step the spacing aims at, rad; default half the accepted step.

    Returns
    -------
    numpy.ndarray of float
        Increasing curve parameters from 0 to 1 (at least ``n_initial + 1``).
    """
    t = np.linspace(0.0, 1.0, int(n_initial) + 1)
    pts = [(complex(z), float(m)) for z, m in singular if m > 0]
    if not pts:
        return t
    per = box.perimeter
    base = n_initial / per                                     # samples per unit arc length
    # a point whose largest density (at its distance from the boundary) stays below the
    # uniform one changes nothing: left out before the boundary is sampled
    dist = np.maximum(box.distance_to_boundary(np.array([zj for zj, _ in pts])), 1e-9 * per)
    pts = [(zj, mj) for (zj, mj), dj in zip(pts, dist) if mj / (step * dj) * (1.0 + 1e-6) >= base]
    fine = np.linspace(0.0, 1.0, 40_001)
    z = box.boundary(fine)
    dens = np.full(fine.size, base)
    for zj, mj in pts:
        d = np.maximum(np.abs(z - zj), 1e-9 * per)
        dens = np.maximum(dens, mj / (step * d))
    cum = np.concatenate([[0.0], np.cumsum(0.5 * (dens[1:] + dens[:-1]) * np.diff(fine) * per)])
    n_tot = int(np.ceil(cum[-1]))
    out = np.interp(np.linspace(0.0, cum[-1], n_tot + 1), cum, fine)
    out[0], out[-1] = 0.0, 1.0
    return np.unique(out)


def rectangle_winding(phase: PhaseFunction, box: Rectangle, singular=()) -> WindingResult:
    """Winding number of ``f`` around the boundary of ``box`` (default settings).

    Parameters
    ----------
    phase : callable
        Phase function of ``f`` (e.g. from :func:`det_phase` or :func:`scalar_phase`).
    box : Rectangle
        Rectangle whose boundary is traversed counter-clockwise.
    singular : sequence of (complex, float), optional
        Known singular points and their order, for the initial samples
        (:func:`boundary_grid`); default none (uniform).

    Returns
    -------
    WindingResult
        As :func:`winding_number` with its default refinement settings.
    """
    return winding_number(phase, box.boundary, t_initial=boundary_grid(box, singular))
