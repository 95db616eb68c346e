"""Completeness of the real eigenvalues: an argument-principle count on thin boxes.

The sign-change scan of :mod:`hiirs.modal.realaxis` misses two roots closer together than
its grid spacing (no sign change between two samples) and says nothing about it. Here the
list gets the same kind of count as the complex region (:mod:`hiirs.modal.certificate`):

1. **Segments.** The real interval minus the excluded neighbourhoods of the declared
   singular points (and, with a network, a gap of :data:`ZERO_GAP` before ``s = 0``, a
   double zero of ``det A`` in a closed circuit) falls into segments ``[lo, hi]``.
2. **Count.** Each segment is the middle line of the box ``[lo, hi] x [-h, h]``. The
   count function has no singularity inside (the declared points are outside), so its
   winding number around the box is the number of eigenvalues inside: the real ones on
   the segment and the complex pairs with ``|Im s| < h``, with multiplicity. The phase is
   sampled from a start grid with spacing at most ``h / 8`` everywhere, denser near the
   declared singular points (:func:`boundary_grid`), then adaptively as for the complex
   region. These first counts do not depend on the scan (:func:`count_segments`), so they
   can run beside it; the counts of the refinement below are also seeded with the roots
   found.
3. **Refine** where the count exceeds the roots found: the box is cut across the real
   axis (the winding of the left part is counted; the right part has the rest, as the
   shared cut cancels) and the parts that still lack roots are scanned again on their own,
   finer grid (:func:`scan_roots`: sign changes, and zooming into dips of ``|f|`` where two
   roots closer than the spacing hide), down to ``1e-10`` relative width.
   A part no wider than ``2 h`` is also searched for complex eigenvalues (the certified
   solver on that box), which the count includes.
4. **Verdict.** The real list is *certified* when on every segment the roots found plus
   the complex eigenvalues of the strip equal the count and every count was resolved;
   otherwise the result says where it failed.

Like the complex count, this is exact up to the sampling of the phase, not a theorem.
Roots inside the excluded neighbourhoods are not counted (infinitely many accumulate at
an essential singularity), and neither are eigenvalues with ``h <= |Im s|`` below the
modal region.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from hiirs.errors import ConfigError
from hiirs.modal._arrays import frozen
from hiirs.modal.certificate import PhaseFunction, mirrored_winding
from hiirs.modal.region import Rectangle
from hiirs.numerics.bracket import multisect

__all__ = ["RealSegment", "RealCertificate", "certify_real_axis", "count_segments", "real_segments", "scan_roots",
           "DEFAULT_HALF_HEIGHT", "ZERO_GAP", "MIN_RELATIVE_WIDTH", "MAX_BOXES"]

#: Half-height of the boxes around the segments (1/s) when the region does not give one.
DEFAULT_HALF_HEIGHT = 0.5
#: Gap left before ``s = 0`` at the end of the interval (1/s).
ZERO_GAP = 1e-6
#: Narrowest part (relative to ``max(|s|, 1)``) the refinement cuts down to.
MIN_RELATIVE_WIDTH = 1e-10
#: Most boxes counted by one certificate (the first count of every segment and every cut of
#: the refinement, over all segments); a refinement that would need more is not certified.
MAX_BOXES = 400
#: Two real roots closer than this (relative) are one root found twice.
SAME_ROOT = 1e-11
#: Uniform samples of one scan of a part.
SCAN_POINTS = 801
#: Interior points of each bracket per evaluation when a sign change is narrowed to rounding.
SECTION_POINTS = 15
#: Levels of zooming into a dip of ``|f|`` without a sign change (a close pair).
ZOOM_DEPTH = 5
#: Dips zoomed into per scan of a part (the sharpest first).
ZOOM_DIPS = 2
#: Cut positions tried, as fractions of a part's width (a cut through an unseen root
#: cannot be resolved; the next is tried).
_CUTS = (0.5, 0.382, 0.618, 0.27, 0.73)


@dataclass(frozen=True)
class RealSegment:
    """The count on one segment of the real interval.

    Attributes
    ----------
    lo, hi : float
        The segment (1/s).
    expected : int or None
        Eigenvalues in ``[lo, hi] x [-h, h]`` by the argument principle (None when the
        winding number could not be resolved).
    found : int
        Real roots found on the segment plus complex eigenvalues found in its box.
    """

    lo: float
    hi: float
    expected: int | None
    found: int

    @property
    def holds(self) -> bool:
        """Whether the count is resolved and equals what was found."""
        return self.expected is not None and self.expected == self.found

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"lo": float(self.lo), "hi": float(self.hi), "expected": self.expected,
                "found": int(self.found), "holds": self.holds}


@dataclass(frozen=True)
class RealCertificate:
    """Whether the list of real eigenvalues is complete (argument principle on thin boxes).

    Attributes
    ----------
    certified : bool
        Every segment's count resolved and equal to what was found.
    expected : int or None
        Sum of the segments' counts (None if one is unresolved).
    found : int
        Real roots plus complex eigenvalues found in the boxes.
    half_height : float
        ``h`` of the boxes ``[lo, hi] x [-h, h]`` (1/s).
    segments : tuple of RealSegment
    roots : numpy.ndarray of float
        The complete (or, if not certified, best) sorted list of real roots.
    added : numpy.ndarray of float
        Roots the refinement found that the grid scan had missed.
    near_axis : numpy.ndarray of complex
        Complex eigenvalues found in the boxes (``0 < |Im s| < h``), both of each pair.
    note : str
    """

    certified: bool
    expected: int | None
    found: int
    half_height: float
    segments: tuple[RealSegment, ...]
    roots: np.ndarray
    added: np.ndarray
    near_axis: np.ndarray
    note: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"certified": bool(self.certified), "expected": self.expected, "found": int(self.found),
                "half_height": float(self.half_height), "segments": [s.to_dict() for s in self.segments],
                "added": [float(x) for x in self.added],
                "near_axis": [[float(z.real), float(z.imag)] for z in self.near_axis], "note": self.note}


def real_segments(interval: Sequence[float], excluded=(), *, zero_gap: float = 0.0) -> tuple[tuple[float, float], ...]:
    """The parts of an interval outside excluded neighbourhoods.

    Parameters
    ----------
    interval : (float, float)
        ``(a, b)``, ``a < b``.
    excluded : sequence of (float, float), optional
        Intervals ``[lo, hi]`` left out.
    zero_gap : float, optional
        When ``b == 0``, the segment ends at ``-zero_gap`` instead (default 0).

    Returns
    -------
    tuple of (float, float)
        Increasing, disjoint, each of positive length.
    """
    a, b = (float(x) for x in interval)
    if not (math.isfinite(a) and math.isfinite(b) and a < b):
        raise ConfigError("interval", interval, "a pair (a, b) of finite reals with a < b")
    if b == 0.0 and zero_gap > 0:
        b = -float(zero_gap)
    out, start = [], a
    for lo, hi in sorted((float(x), float(y)) for x, y in excluded):
        if lo > start:
            out.append((start, min(lo, b)))
        start = max(start, hi)
    if start < b:
        out.append((start, b))
    return tuple((lo, hi) for lo, hi in out if hi > lo)


def _bisect(values: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray, flo: np.ndarray) -> np.ndarray:
    """Sign changes of brackets ``[lo, hi]`` (sign of ``f(lo)`` is ``flo``'s) narrowed to rounding
    (four ulps) by :func:`~hiirs.numerics.bracket.multisect`, :data:`SECTION_POINTS` points a round."""
    lo, hi, _ = multisect(values, lo, hi, flo, points=SECTION_POINTS, rounds=64,
                          narrow=lambda a, b: ~((b - a) > 4.0 * np.finfo(float).eps * np.maximum(np.abs(a), 1.0)))
    return 0.5 * (lo + hi)


def scan_roots(values: Callable[[np.ndarray], np.ndarray], lo: float, hi: float, known: Sequence[float] = (),
               *, n: int = SCAN_POINTS, zoom: int = ZOOM_DEPTH) -> np.ndarray:
    """Sign changes of a real function on ``[lo, hi]`` not explained by known roots, zooming into dips.

    ``f`` is sampled at ``n`` uniform points; each sign change whose bracket holds no known
    root is bisected to rounding. Where ``|f|`` dips (a local minimum with no sign change
    next to it and no known root, the sharpest :data:`ZOOM_DIPS` of them) two roots closer
    than the spacing may hide: the two intervals beside the dip are scanned again the same
    way, ``zoom`` levels deep.

    Parameters
    ----------
    values : callable
        ``values(x)``, real ``f`` at real points (sign and magnitude), NaN where not finite.
    lo, hi : float
    known : sequence of float, optional
        Roots already found.
    n : int, optional
        Samples; default :data:`SCAN_POINTS`.
    zoom : int, optional
        Zoom levels; default :data:`ZOOM_DEPTH`.

    Returns
    -------
    numpy.ndarray of float
        New roots, sorted.
    """
    x = np.linspace(lo, hi, int(n))
    f = np.asarray(values(x), dtype=float)
    kn = np.sort(np.asarray(tuple(known), dtype=float))

    def has_known(a, b):
        i = np.searchsorted(kn, a)
        return (i < kn.size) & (kn[np.minimum(i, max(kn.size - 1, 0))] <= b) if kn.size else np.zeros(np.shape(a), bool)

    ok = np.isfinite(f)
    brk = np.flatnonzero(ok[:-1] & ok[1:] & (np.sign(f[:-1]) * np.sign(f[1:]) < 0))
    brk = brk[~has_known(x[brk], x[brk + 1])]
    out = list(x[(f == 0) & ~has_known(x, x)])
    if brk.size:
        out += list(_bisect(values, x[brk], x[brk + 1], f[brk]))
    if zoom > 0 and x.size >= 3:
        a = np.abs(f)
        i = np.arange(1, x.size - 1)
        dip = ok[i - 1] & ok[i] & ok[i + 1] & (a[i] < a[i - 1]) & (a[i] < a[i + 1]) \
            & (np.sign(f[i - 1]) == np.sign(f[i])) & (np.sign(f[i + 1]) == np.sign(f[i])) \
            & ~has_known(x[i - 1], x[i + 1])
        cand = i[dip]
        sharp = a[cand] / np.maximum(np.minimum(a[cand - 1], a[cand + 1]), np.finfo(float).tiny)
        for j in cand[np.argsort(sharp)][:ZOOM_DIPS]:
            out += list(scan_roots(values, x[j - 1], x[j + 1], list(kn) + out, n=n, zoom=zoom - 1))
    return np.sort(np.asarray(out, dtype=float))


class _Segment:
    """Counting and refinement on one segment (state of :func:`certify_real_axis`)."""

    def __init__(self, phase, values, leaf, half_height, singular, roots) -> None:
        self.phase, self.values, self.leaf, self.h = phase, values, leaf, half_height
        self.singular = tuple(singular)
        self.roots = sorted(float(x) for x in roots)
        self.complex: list[complex] = []
        self.boxes = 0
        self.trouble = ""

    def count(self, lo: float, hi: float) -> int | None:
        box = Rectangle(lo, hi, -self.h, self.h)
        self.boxes += 1
        near = self.singular + tuple((complex(x), 1.0) for x in self.roots if lo - self.h <= x <= hi + self.h)
        n0 = int(min(max(128, math.ceil(4.0 * box.perimeter / self.h)), 10_000))   # spacing h/8
        w = mirrored_winding(self.phase, box, near, n_initial=n0)
        return w.winding if w.resolved else None

    def known(self, lo: float, hi: float) -> int:
        return (sum(lo < x < hi for x in self.roots)
                + sum(lo < z.real < hi for z in self.complex))

    def add_roots(self, new) -> None:
        for x in np.asarray(new, dtype=float):
            if all(abs(x - y) > SAME_ROOT * max(abs(x), 1.0) for y in self.roots):
                self.roots.append(float(x))
        self.roots.sort()

    def add_complex(self, box: Rectangle) -> None:
        for z in np.asarray(self.leaf(box), dtype=complex):
            if abs(z.imag) > 1e-9 * max(abs(z.real), 1.0) and box.contains(z) and \
                    all(abs(z - w) > 1e-9 * max(abs(z), 1.0) for w in self.complex):
                self.complex.append(complex(z))

    def refine(self, lo: float, hi: float, k: int) -> bool:
        """Cut and rescan until each part holds what its count says; False on failure."""
        stack = [(lo, hi, k, False)]
        while stack:
            lo, hi, k, leafed = stack.pop()
            if self.known(lo, hi) >= k:
                if self.known(lo, hi) > k:
                    self.trouble = f"more eigenvalues found than counted on [{lo:.9g}, {hi:.9g}]"
                    return False
                continue
            self.add_roots(scan_roots(self.values, lo, hi, self.roots))
            if not leafed and self.leaf is not None and hi - lo <= 2.0 * self.h and self.known(lo, hi) < k:
                self.add_complex(Rectangle(lo, hi, -self.h, self.h))
                leafed = True
            if self.known(lo, hi) >= k:
                stack.append((lo, hi, k, leafed))
                continue
            if hi - lo <= MIN_RELATIVE_WIDTH * max(abs(lo), abs(hi), 1.0) or self.boxes >= MAX_BOXES:
                self.trouble = (f"{k - self.known(lo, hi)} counted eigenvalue(s) not found on "
                                f"[{lo:.12g}, {hi:.12g}]")
                return False
            for f in _CUTS:
                m = lo + f * (hi - lo)
                kl = self.count(lo, m)
                if kl is not None and 0 <= kl <= k:
                    break
            else:
                self.trouble = f"no cut of [{lo:.9g}, {hi:.9g}] could be counted"
                return False
            stack += [(m, hi, k - kl, leafed), (lo, m, kl, leafed)]
        return True


def _height(half_height: float) -> float:
    h = float(half_height)
    if not (math.isfinite(h) and h > 0):
        raise ConfigError("half_height", half_height, "a finite number > 0")
    return h


def count_segments(phase: PhaseFunction, segments: Sequence[tuple[float, float]], *,
                   half_height: float = DEFAULT_HALF_HEIGHT,
                   singular: Sequence[tuple[complex, float]] = ()) -> tuple[int | None, ...]:
    """The first count of each segment's box: what :func:`certify_real_axis` starts from.

    The start grid is dense near the declared singular points only, not near roots (the
    scan that finds them may still be running), so these counts can be taken beside the
    scan, e.g. on another process. The scan finds simple roots (sign changes), and a simple
    root next to the path turns the phase by at most pi there, which the adaptive refinement
    sees from any start grid; the dense start matters for points of higher order, whose turns
    of 2 pi and more could alias (the singular points, a line's shared by all its elements).

    Parameters
    ----------
    phase : callable
        Phase of the count function (:func:`~hiirs.modal.certificate.scalar_phase`).
    segments : sequence of (float, float)
        Where to count (:func:`real_segments`).
    half_height : float, optional
        ``h`` of the boxes, 1/s; default :data:`DEFAULT_HALF_HEIGHT`.
    singular : sequence of (complex, float), optional
        Points near which the phase turns fast and their order (start grid).

    Returns
    -------
    tuple of (int or None)
        The winding number of each box (zeros minus poles inside), None where the count
        was not resolved.
    """
    state = _Segment(phase, None, None, _height(half_height), singular, ())
    return tuple(state.count(lo, hi) for lo, hi in segments)


def certify_real_axis(phase: PhaseFunction, values: Callable[[np.ndarray], np.ndarray],
                      segments: Sequence[tuple[float, float]], roots: Sequence[float], *,
                      half_height: float = DEFAULT_HALF_HEIGHT, poles: Sequence[float] = (),
                      singular: Sequence[tuple[complex, float]] = (),
                      leaf: Callable[[Rectangle], np.ndarray] | None = None,
                      counts: Sequence[int | None] | None = None) -> RealCertificate:
    """Count the eigenvalues around each real segment and find the ones the scan missed.

    Parameters
    ----------
    phase : callable
        Phase of the count function (:func:`~hiirs.modal.certificate.scalar_phase`),
        analytic in every box except at ``poles``.
    values : callable
        ``values(x)``: the count function at real points as real numbers (its sign changes
        are the real roots; :func:`scan_roots`), NaN where not finite.
    segments : sequence of (float, float)
        Where to count (:func:`real_segments`).
    roots : sequence of float
        The real roots found so far.
    half_height : float, optional
        ``h`` of the boxes, 1/s; default :data:`DEFAULT_HALF_HEIGHT`.
    poles : sequence of float, optional
        Real poles of the count function found on the interval (each adds one to the count
        of its segment, as the winding number is zeros minus poles).
    singular : sequence of (complex, float), optional
        Points near which the phase turns fast and their order (start grid).
    leaf : callable, optional
        ``leaf(box)`` returns the eigenvalues in a small box (the certified solver); used
        to find complex eigenvalues near the axis. Default None: not looked for.
    counts : sequence of (int or None), optional
        The first count of each segment, taken already (:func:`count_segments`); a segment
        whose count is None is counted here. Default None: every segment counted here.

    Returns
    -------
    RealCertificate
    """
    state = _Segment(phase, values, leaf, _height(half_height), singular, roots)
    h = state.h
    if counts is not None and len(counts) != len(segments):
        raise ConfigError("counts", counts, f"one count (or None) for each of the {len(segments)} segments")
    initial = list(state.roots)
    segs, notes = [], []
    for i, (lo, hi) in enumerate(segments):
        given = None if counts is None else counts[i]
        if given is not None:
            state.boxes += 1
        k = state.count(lo, hi) if given is None else int(given)
        if k is not None:
            k += sum(lo < p < hi for p in poles)
            state.trouble = ""
            if not state.refine(lo, hi, k):
                notes.append(state.trouble)
        else:
            notes.append(f"the count on [{lo:.9g}, {hi:.9g}] could not be resolved")
        segs.append(RealSegment(lo, hi, k, state.known(lo, hi)))
    ok = all(s.holds for s in segs)
    expected = sum(s.expected for s in segs) if all(s.expected is not None for s in segs) else None
    found = sum(s.found for s in segs)
    added = [x for x in state.roots if all(abs(x - y) > SAME_ROOT * max(abs(x), 1.0) for y in initial)]
    if ok:
        note = (f"certified: {found} eigenvalue(s) counted and found in |Im s| < {h:g} on "
                f"{len(segs)} segment(s)" + (f", {len(added)} found by refinement" if added else ""))
    else:
        note = "NOT CERTIFIED: " + "; ".join(notes or ["a count does not match"])
    return RealCertificate(ok, expected, found, h, tuple(segs), frozen(np.array(state.roots), float),
                           frozen(np.sort(added), float), frozen(np.array(state.complex, dtype=complex), complex),
                           note)
