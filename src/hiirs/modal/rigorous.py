"""Rigorous eigenvalue count and enclosures in ball arithmetic (``python-flint``).

The adaptive certificate (:mod:`hiirs.modal.certificate`) samples the phase of
``det A`` on the contour: a proof only up to sampling. Here the count is a theorem:

1. The contour (a rectangle) is cut into straight pieces. On each piece
   ``|s − m| ≤ h`` ``det A(s)`` is enclosed by a Taylor model (:mod:`hiirs.modal.taylor`,
   evaluated by :class:`hiirs.modal.ball_system.BallMatrices`):
   ``det A(s) ∈ {c_0 + v : |v| ≤ ρ}`` with ``|c_0| > ρ`` proven. So ``det A`` has no zero
   on the piece, and its values lie in a disc not containing 0, hence in an open
   half-plane: the continuous change of ``arg det A`` along the piece is the principal
   argument of ``det A(b) / det A(a)`` (endpoint enclosures), in ``(−π, π)``.
2. The increments (balls) are summed; the winding number is the unique integer in
   ``Σ/(2π)``. ``det A`` is analytic inside (its singularities lie on the negative real
   axis and far away, :mod:`hiirs.modal.solver`); the element formulas are entire
   functions of ``s`` except for their declared poles, and a pole near a piece shows as
   a failed division there. So the count of eigenvalues inside is proven.
3. Each eigenvalue of the adaptive solver gets a small square around it (half-side
   ``box_half_width``, at higher precision) whose count is proven to be 1: the square's
   circumscribed disc (radius ``√2 ·`` half-side) holds exactly one eigenvalue. If the
   squares are disjoint, inside the region and their number equals the region's count,
   every eigenvalue of the region is enclosed.

Pieces are walked along each side with a growing step, halved where the proof fails;
below ``min_piece`` the proof fails *for that piece*, and the result says where and why
(an eigenvalue on or next to the contour, or an enclosure that blew up). Nothing more
than what was proven is claimed.
"""

from __future__ import annotations

import math
import time
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass

from hiirs.elements.ball import flint
from hiirs.modal.ball_system import BallMatrices
from hiirs.modal.region import Rectangle

__all__ = ["PieceFailure", "RigorousCount", "Enclosure", "RigorousCertificate",
           "rigorous_count", "rigorous_certificate", "DEFAULT_BOX_HALF_WIDTH"]

#: Half-side of the square proven to hold one eigenvalue (disc radius √2 times it).
DEFAULT_BOX_HALF_WIDTH = 4e-9
_ORDER = 8


@dataclass(frozen=True)
class PieceFailure:
    """A contour piece on which the proof failed.

    Attributes
    ----------
    start, end : complex
        The piece.
    reason : str
        Why (an eigenvalue on or next to it, or an enclosure blow-up).
    """

    start: complex
    end: complex
    reason: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"start": [self.start.real, self.start.imag], "end": [self.end.real, self.end.imag],
                "reason": self.reason}


@dataclass(frozen=True)
class RigorousCount:
    """The proven number of zeros of ``det A`` inside a rectangle (or why not).

    Attributes
    ----------
    contour : Rectangle
    count : int or None
        The winding number, None when not proven.
    proven : bool
    pieces : int
        Pieces whose enclosure excluded zero.
    failure : PieceFailure or None
        The first piece where the proof failed.
    winding_enclosure : tuple of float
        ``[lo, hi]`` enclosing ``Σ Δ arg / (2π)``.
    """

    contour: Rectangle
    count: int | None
    proven: bool
    pieces: int
    failure: PieceFailure | None
    winding_enclosure: tuple[float, float]

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"contour": self.contour.to_dict(), "count": self.count, "proven": self.proven,
                "pieces": self.pieces, "failure": None if self.failure is None else self.failure.to_dict(),
                "winding_enclosure": list(self.winding_enclosure)}


@dataclass(frozen=True)
class Enclosure:
    """A disc proven to hold exactly one eigenvalue (or why it is not proven).

    Attributes
    ----------
    center : complex
        The adaptive solver's eigenvalue (the centre of the square).
    radius : float
        Radius of the disc circumscribing the square.
    proven : bool
    note : str
    """

    center: complex
    radius: float
    proven: bool
    note: str

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"center": [self.center.real, self.center.imag], "radius": self.radius,
                "proven": self.proven, "note": self.note}


@dataclass(frozen=True)
class RigorousCertificate:
    """Proven count of the region and enclosures of the eigenvalues.

    Attributes
    ----------
    region : RigorousCount
    enclosures : tuple of Enclosure
        One per complex eigenvalue of the adaptive solve in the region.
    real_enclosures : tuple of Enclosure
        One per real eigenvalue of the adaptive solve (proven or reported not proven).
    holds : bool
        The region's count is proven, every complex eigenvalue is enclosed, the discs are
        disjoint and inside the region, and their number equals the count.
    note : str
    seconds : float
        Wall time of the proof.
    """

    region: RigorousCount
    enclosures: tuple[Enclosure, ...]
    real_enclosures: tuple[Enclosure, ...]
    holds: bool
    note: str
    seconds: float

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {"region": self.region.to_dict(), "enclosures": [e.to_dict() for e in self.enclosures],
                "real_enclosures": [e.to_dict() for e in self.real_enclosures], "holds": self.holds,
                "note": self.note, "seconds": self.seconds}


def _sides(rect: Rectangle) -> list[tuple[complex, complex]]:
    c = [complex(z) for z in rect.corners()]
    return [(c[0], c[1]), (c[1], c[2]), (c[2], c[3]), (c[3], c[0])]


def _piece(bm: BallMatrices, fl, a: complex, b: complex, order: int):
    """Increment of arg det A over [a, b] as an arb ball, or (None, reason)."""
    m = 0.5 * (a + b)
    mb = fl.acb(m.real, m.imag)
    ab, bb = fl.acb(a.real, a.imag), fl.acb(b.real, b.imag)
    h = max(abs(ab - mb).upper(), abs(bb - mb).upper())
    tm = bm.det_taylor(mb, fl.arb(h), order)
    if tm is None:
        return None, "the enclosure of det A over the piece is not finite (interval blow-up: a division " \
                     "by a quantity not separated from 0, e.g. a singular point near the contour)"
    if not tm.nonzero():
        c0 = bm.det(mb)
        if c0 is None or c0.contains(0):
            return None, "det A is not separated from 0 at the piece's centre: an eigenvalue on the contour"
        return None, "the enclosure of det A over the piece contains 0: an eigenvalue on or next to the contour"

    def at(delta):
        v = fl.acb(0)
        for cj in reversed(tm.c):
            v = v * delta + cj
        return v + fl.acb(fl.arb(0, tm.r.upper()), fl.arb(0, tm.r.upper()))

    fa, fb = at(ab - mb), at(bb - mb)
    d = (fb / fa).arg()
    if not d.is_finite() or d.rad() > 1e-3:
        return None, "argument increment not resolved"
    return d, ""


def rigorous_count(bm: BallMatrices, rect: Rectangle, *, min_piece: float | None = None,
                   initial_piece: float | None = None, order: int = _ORDER) -> RigorousCount:
    """Prove the number of zeros of ``det A`` inside a rectangle (argument principle in balls).

    Parameters
    ----------
    bm : BallMatrices
        The system's ball evaluator.
    rect : Rectangle
        The contour.
    min_piece : float, optional
        Shortest piece before the proof gives up (default ``1e-7`` of the perimeter).
    initial_piece : float, optional
        First step along each side (default ``perimeter / 400``).
    order : int, optional
        Taylor model order (default 8).

    Returns
    -------
    RigorousCount
    """
    fl = flint()
    per = rect.perimeter
    min_piece = per * 1e-7 if min_piece is None else float(min_piece)
    step0 = per / 400 if initial_piece is None else float(initial_piece)
    total = fl.arb(0)
    n_ok = 0
    for a, b in _sides(rect):
        length = abs(b - a)
        pos, step = 0.0, min(step0, length)
        while pos < length:
            step = min(step, length - pos)
            lo = a + (b - a) * (pos / length)
            end = pos + step
            hi = b if end >= length else a + (b - a) * (end / length)
            d, why = _piece(bm, fl, lo, hi, order)
            if d is None:
                if step <= min_piece:
                    return RigorousCount(rect, None, False, n_ok, PieceFailure(lo, hi, why),
                                         (math.nan, math.nan))
                step *= 0.5
                continue
            total += d
            n_ok += 1
            pos = length if end >= length else end
            step *= 1.3
    w = total / (2 * fl.arb.pi())
    lo_w, hi_w = float(w.lower()), float(w.upper())
    k = math.floor(hi_w)
    if lo_w > k - 1 and math.ceil(lo_w) == k:
        return RigorousCount(rect, int(k), True, n_ok, None, (lo_w, hi_w))
    return RigorousCount(rect, None, False, n_ok,
                         PieceFailure(complex(rect.corners()[0]), complex(rect.corners()[0]),
                                      f"the winding enclosure [{lo_w}, {hi_w}] holds no unique integer"),
                         (lo_w, hi_w))


def prove_analytic(bm: BallMatrices, rect: Rectangle, *, min_tile: float = 1e-3) -> str:
    """Prove every entry of ``A(s)`` analytic inside a rectangle (quadtree of ball evaluations).

    Parameters
    ----------
    bm : BallMatrices
    rect : Rectangle
    min_tile : float, optional
        Smallest tile side before giving up (default 1e-3).

    Returns
    -------
    str
        Empty when proven, otherwise the tile where it failed.
    """
    fl = flint()
    todo = [(rect.re_min, rect.re_max, rect.im_min, rect.im_max)]
    while todo:
        a, b, c, d = todo.pop()
        center = fl.acb((a + b) / 2, (c + d) / 2)
        radius = max(abs(center - fl.acb(x, y)).upper() for x in (a, b) for y in (c, d))
        if bm.entries_finite(center, fl.arb(radius)):
            continue
        if max(b - a, d - c) < min_tile:
            return (f"an element's matrix is not proven finite on [{a:.6g}, {b:.6g}] x [{c:.6g}, {d:.6g}] "
                    "(a pole or essential singularity inside or next to the region)")
        ma, mc = (a + b) / 2, (c + d) / 2
        todo += [(a, ma, c, mc), (ma, b, c, mc), (a, ma, mc, d), (ma, b, mc, d)]
    return ""


def _box(center: complex, half: float) -> Rectangle:
    return Rectangle(center.real - half, center.real + half, center.imag - half, center.imag + half)


def _enclose(bm, center: complex, half: float) -> Enclosure:
    rad = math.sqrt(2.0) * half
    res = rigorous_count(bm, _box(center, half), min_piece=half * 1e-3, initial_piece=half / 2)
    if not res.proven:
        return Enclosure(center, rad, False, f"not proven: {res.failure.reason}")
    if res.count != 1:
        return Enclosure(center, rad, False, f"not proven: the square holds {res.count} eigenvalues")
    return Enclosure(center, rad, True, "exactly one eigenvalue")


def _enclosures_task(system, centers, half: float, box_precision: int) -> tuple[Enclosure, ...]:
    """The enclosing squares of ``centers`` in ``box_precision`` bits, on a ball evaluator of their own
    (the same balls in any process: a task for another one)."""
    fl = flint()
    old = fl.ctx.prec
    try:
        fl.ctx.prec = int(box_precision)
        bm = BallMatrices(system)
        return tuple(_enclose(bm, c, half) for c in centers)
    finally:
        fl.ctx.prec = old


def rigorous_certificate(system, region: Rectangle, eigenvalues, real_eigenvalues=(), *,
                         box_half_width: float = DEFAULT_BOX_HALF_WIDTH,
                         precision: int = 96, box_precision: int = 160, executor=None) -> RigorousCertificate:
    """Prove the eigenvalue count of a region and enclose each eigenvalue found.

    Parameters
    ----------
    system : CoupledSystem
        One design.
    region : Rectangle
        The region whose count is proven.
    eigenvalues : sequence of complex
        The adaptive solver's eigenvalues in the region (each with multiplicity 1).
    real_eigenvalues : sequence of float, optional
        The adaptive real-axis search's eigenvalues: each is enclosed or reported not proven.
    box_half_width : float, optional
        Half-side of the enclosing squares (default 4e-9: discs of radius 5.7e-9).
    precision : int, optional
        Bits of the ball arithmetic on the region's contour (default 96).
    box_precision : int, optional
        Bits on the small squares (default 160).
    executor : concurrent.futures.ProcessPoolExecutor, optional
        Where the small squares are proven while the region's count is proven here: the same
        balls. Only a pool of processes (flint's precision is global to a process; any other
        executor is not used). Default None: here.

    Returns
    -------
    RigorousCertificate
    """
    fl = flint()
    t0 = time.perf_counter()
    centers = [complex(z) for z in eigenvalues] + [complex(float(x), 0.0) for x in real_eigenvalues]
    # flint's precision is global to a process: the squares go to another process, never to a thread
    boxes = executor.submit(_enclosures_task, system, centers, box_half_width, box_precision) \
        if isinstance(executor, ProcessPoolExecutor) else None
    old = fl.ctx.prec
    try:
        fl.ctx.prec = int(precision)
        bm = BallMatrices(system)
        trouble = prove_analytic(bm, region)
        count = rigorous_count(bm, region)
        if trouble and count.proven:
            count = RigorousCount(region, None, False, count.pieces,
                                  PieceFailure(region.center, region.center, trouble), count.winding_enclosure)
    finally:
        fl.ctx.prec = old
    every = boxes.result() if boxes is not None else _enclosures_task(system, centers, box_half_width,
                                                                       box_precision)
    encl, real = every[:len(eigenvalues)], every[len(eigenvalues):]
    notes = []
    if not count.proven:
        f = count.failure
        notes.append(f"count not proven on the piece {f.start:.6g} .. {f.end:.6g}: {f.reason}")
    bad = [e for e in encl if not e.proven]
    if bad:
        notes.append(f"{len(bad)} enclosure(s) not proven ({bad[0].note})")
    inside = all(region.contains(e.center, margin=-e.radius) for e in encl)
    disjoint = all(abs(p.center - q.center) > p.radius + q.radius
                   for i, p in enumerate(encl) for q in encl[i + 1:])
    if not inside:
        notes.append("an enclosure reaches outside the region")
    if not disjoint:
        notes.append("two enclosures overlap")
    holds = bool(count.proven and not bad and inside and disjoint and count.count == len(encl))
    if count.proven and count.count != len(encl):
        notes.append(f"the region holds {count.count} eigenvalues, {len(encl)} enclosed")
    if holds:
        notes.append(f"proven: exactly {count.count} eigenvalues in the region, each in its disc")
    n_real = sum(e.proven for e in real)
    if real:
        notes.append(f"real axis: {n_real} of {len(real)} eigenvalues enclosed (each disc proven to hold one; "
                     "completeness on the interval not proven; it is counted by the adaptive real-axis "
                     "certificate)")
    return RigorousCertificate(count, encl, real, holds, "; ".join(notes), time.perf_counter() - t0)
