"""Certified solution of nonlinear eigenvalue problems ``B(s) v = 0`` in a rectangle.

Algorithm (:func:`solve_nep`)
-----------------------------
1. Count: the argument principle on the boundary of the region applied to
   ``det B(s)`` (phase from ``slogdet``, so no overflow) or to a user-supplied
   scalar ``count_function``; expected count = winding number + known poles
   inside (:mod:`hiirs.modal.certificate`).
2. Locate: the rectangle is subdivided recursively until each box holds at
   most ``max_per_box`` eigenvalues (each cut is accepted only if the counts of
   the two halves add up to the parent's); in each box Beyn's block contour
   integral gives starting pairs (:mod:`hiirs.modal.contour`).
3. Refine: Newton's method on the bordered system with a Cauchy-integral
   derivative, to the relative residual ``tol`` (:mod:`hiirs.modal.refine`).
   Starts that converge to one point are merged; the algebraic multiplicity is
   the winding number of the count function on a small circle around it.
   If a box yields fewer eigenvalues than its count it is subdivided again.
   Steps 2-3 are :class:`hiirs.modal.boxes.BoxSolver`.
4. Certify: found (with multiplicity) versus expected. If the count function is
   unresolvable on the boundary, a pole lies within ``boundary_margin`` of it,
   or an eigenvalue is found that close to it, the contour is moved (outward
   first) and the certificate records ``moved=True`` and why.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Callable, Sequence

import numpy as np

from hiirs.errors import ConfigError, ModelError
from hiirs.modal._arrays import complex_to_dict, frozen
from hiirs.modal.boxes import MULTIPLICITY_RADIUS, SPLIT_FRACTIONS, BoxSolver, CountedMatrix, Found
from hiirs.modal.certificate import Certificate, det_phase, scalar_phase
from hiirs.modal.refine import matrix_and_derivative
from hiirs.modal.region import Rectangle

__all__ = [
    "NEPResult",
    "solve_nep",
    "DEFAULT_TOL",
    "DEFAULT_N_QUAD",
    "DEFAULT_MAX_DEPTH",
    "DEFAULT_RANK_TOL",
    "DEFAULT_BOUNDARY_MARGIN",
    "DEFAULT_MAX_MOVES",
    "DEFAULT_MAX_NEWTON",
    "DEFAULT_CLUSTER_TOL",
    "DEFAULT_GEOMETRIC_TOL",
    "MULTIPLICITY_RADIUS",
    "SPLIT_FRACTIONS",
]

#: Residual tolerance (definition in :mod:`hiirs.modal.refine`).
DEFAULT_TOL = 1e-10
#: Gauss-Legendre nodes per side of each box for Beyn's method.
DEFAULT_N_QUAD = 32
#: Maximum depth of the recursive subdivision.
DEFAULT_MAX_DEPTH = 10
#: Relative singular-value threshold for the rank in Beyn's method.
DEFAULT_RANK_TOL = 1e-8
#: Distance (relative to the smaller side of the region) below which a pole or
#: eigenvalue is "on" the boundary and the contour is moved.
DEFAULT_BOUNDARY_MARGIN = 1e-3
#: Number of contour moves tried (outward, inward, 2x outward, 2x inward, ...).
DEFAULT_MAX_MOVES = 4
#: Newton iteration limit.
DEFAULT_MAX_NEWTON = 60
#: Newton results closer than ``cluster_tol * max(|s|, 1)`` are one eigenvalue.
DEFAULT_CLUSTER_TOL = 1e-6
#: Singular values below ``geometric_tol`` times the residual denominator count
#: towards the geometric multiplicity.
DEFAULT_GEOMETRIC_TOL = 1e-6

MatrixFunction = Callable[[np.ndarray], np.ndarray]


@dataclass(frozen=True)
class NEPResult:
    """Eigenvalues of ``B(s) v = 0`` inside a contour, with certificate.

    Eigenvalues are distinct, sorted by ``|s|``, then ``Re s``, then ``Im s``.

    Attributes
    ----------
    eigenvalues : numpy.ndarray of complex128, shape (k,)
    eigenvectors : numpy.ndarray of complex128, shape (k, n)
        Unit right singular vector of the smallest singular value of ``B(s_i)``.
    residuals : numpy.ndarray of float, shape (k,)
        Relative residuals (definition in :mod:`hiirs.modal.refine`).
    multiplicities : numpy.ndarray of int, shape (k,)
        Algebraic multiplicities (local winding number).
    geometric_multiplicities : numpy.ndarray of int, shape (k,)
        Dimension of the numerical null space of ``B(s_i)``.
    certificate : Certificate
    region : Rectangle
        The region that was asked for.
    tol : float
        Residual tolerance used.
    n_boxes : int
        Boxes in which Beyn's method was run.
    n_evaluations : int
        Points ``s`` at which ``matrix`` was evaluated.
    """

    eigenvalues: np.ndarray
    eigenvectors: np.ndarray
    residuals: np.ndarray
    multiplicities: np.ndarray
    geometric_multiplicities: np.ndarray
    certificate: Certificate
    region: Rectangle
    tol: float
    n_boxes: int
    n_evaluations: int

    def to_dict(self) -> dict[str, object]:
        """JSON-ready representation."""
        return {
            "eigenvalues": [complex_to_dict(z) for z in self.eigenvalues],
            "eigenvectors": [[complex_to_dict(z) for z in row] for row in self.eigenvectors],
            "residuals": [float(r) for r in self.residuals],
            "multiplicities": [int(m) for m in self.multiplicities],
            "geometric_multiplicities": [int(m) for m in self.geometric_multiplicities],
            "certificate": self.certificate.to_dict(),
            "region": self.region.to_dict(),
            "tol": float(self.tol),
            "n_boxes": int(self.n_boxes),
            "n_evaluations": int(self.n_evaluations),
        }


def _check_positive(name: str, value: float) -> float:
    v = float(value)
    if not (np.isfinite(v) and v > 0):
        raise ConfigError(name, value, "a finite number > 0")
    return v


def _check_int(name: str, value: int, minimum: int) -> int:
    if int(value) != value or value < minimum:
        raise ConfigError(name, value, f"an integer >= {minimum}")
    return int(value)


def solve_nep(
    matrix: MatrixFunction,
    region: Rectangle,
    *,
    poles: Sequence[complex] = (),
    singular: Sequence[tuple[complex, float]] = (),
    count_function: Callable[[np.ndarray], np.ndarray] | None = None,
    tol: float = DEFAULT_TOL,
    n_quad: int = DEFAULT_N_QUAD,
    n_probe: int | None = None,
    max_per_box: int | None = None,
    max_depth: int = DEFAULT_MAX_DEPTH,
    rank_tol: float = DEFAULT_RANK_TOL,
    seed: int = 0,
    boundary_margin: float = DEFAULT_BOUNDARY_MARGIN,
    max_moves: int = DEFAULT_MAX_MOVES,
    max_newton: int = DEFAULT_MAX_NEWTON,
    cluster_tol: float = DEFAULT_CLUSTER_TOL,
    geometric_tol: float = DEFAULT_GEOMETRIC_TOL,
) -> NEPResult:
    """Find all eigenvalues of ``B(s) v = 0`` in a rectangle, with a count certificate.

    Parameters
    ----------
    matrix : callable
        ``matrix(s)`` with ``s`` complex128 of shape (k,) returns ``B(s)`` of shape
        (k, n, n); analytic in (a neighbourhood of) ``region`` except at ``poles``.
    region : Rectangle
        Search region.
    poles : sequence of complex, optional
        Poles of the count function (``det B`` by default) in or near the region,
        each repeated according to its order. Default: none.
    singular : sequence of (complex, float), optional
        Points where the count function's phase is known to turn fast (a singular point
        of some elements' matrices, e.g. on the real axis just below the region) and their
        order; the count samples the boundary densely near them
        (:func:`hiirs.modal.certificate.boundary_grid`). Default: none.
    count_function : callable, optional
        Scalar function ``(k,) -> (k,)`` whose zeros in the region are the
        eigenvalues with multiplicity (e.g. a scaled determinant). Default None:
        ``det B(s)``.
    tol : float, optional
        Residual tolerance; default :data:`DEFAULT_TOL` (1e-10).
    n_quad : int, optional
        Gauss-Legendre nodes per box side; default :data:`DEFAULT_N_QUAD` (32).
    n_probe : int, optional
        Probe columns in Beyn's method; default None: ``n``.
    max_per_box : int, optional
        Largest count handled by one box; default None: ``n``.
    max_depth : int, optional
        Subdivision depth limit; default :data:`DEFAULT_MAX_DEPTH` (10).
    rank_tol : float, optional
        Rank threshold in Beyn's method; default :data:`DEFAULT_RANK_TOL` (1e-8).
    seed : int, optional
        Seed of the probe matrix; default 0.
    boundary_margin : float, optional
        Relative distance to the boundary that triggers a contour move; default
        :data:`DEFAULT_BOUNDARY_MARGIN` (1e-3 of the smaller side). The contour is
        moved by multiples of twice this distance.
    max_moves : int, optional
        Contour moves tried; default :data:`DEFAULT_MAX_MOVES` (4).
    max_newton : int, optional
        Newton iteration limit; default :data:`DEFAULT_MAX_NEWTON` (60).
    cluster_tol : float, optional
        Merge distance relative to ``max(|s|, 1)``; default
        :data:`DEFAULT_CLUSTER_TOL` (1e-6).
    geometric_tol : float, optional
        Null-space threshold; default :data:`DEFAULT_GEOMETRIC_TOL` (1e-6).

    Returns
    -------
    NEPResult
        Eigenvalues inside ``result.certificate.contour``.

    Raises
    ------
    ConfigError
        For invalid options.
    ModelError
        If ``matrix`` returns arrays of the wrong shape.
    """
    if not isinstance(region, Rectangle):
        raise ConfigError("region", region, "a hiirs.modal.Rectangle")
    tol = _check_positive("tol", tol)
    rank_tol = _check_positive("rank_tol", rank_tol)
    boundary_margin = _check_positive("boundary_margin", boundary_margin)
    cluster_tol = _check_positive("cluster_tol", cluster_tol)
    geometric_tol = _check_positive("geometric_tol", geometric_tol)
    n_quad = _check_int("n_quad", n_quad, 4)
    max_depth = _check_int("max_depth", max_depth, 0)
    max_moves = _check_int("max_moves", max_moves, 0)
    max_newton = _check_int("max_newton", max_newton, 1)
    seed = _check_int("seed", seed, 0)
    pole_arr = np.asarray(tuple(poles), dtype=complex).ravel()
    if not np.all(np.isfinite(pole_arr)):
        raise ConfigError("poles", tuple(poles), "finite complex numbers")

    n = _matrix_size(matrix, region)
    n_probe = n if n_probe is None else _check_int("n_probe", n_probe, 1)
    max_per_box = n if max_per_box is None else _check_int("max_per_box", max_per_box, 1)
    mat = CountedMatrix(matrix, n)
    phase = det_phase(mat) if count_function is None else scalar_phase(count_function)
    boxes = BoxSolver(mat, phase, pole_arr, n=n, n_quad=n_quad, n_probe=n_probe, max_per_box=max_per_box,
                      max_depth=max_depth, seed=seed, max_newton=max_newton, rank_tol=rank_tol, tol=tol,
                      cluster_tol=cluster_tol, singular=tuple((complex(z), float(m)) for z, m in singular))
    margin = boundary_margin * min(region.width, region.height)
    notes: list[str] = []
    contour, found, expected, winding = _search(boxes, region, pole_arr, margin, max_moves, notes)
    uniq = _distinct(found, cluster_tol)
    k = len(uniq)
    ev = np.array([f.s for f in uniq], dtype=complex)
    vecs = np.array([f.v for f in uniq], dtype=complex).reshape(k, n)
    res = np.array([f.res for f in uniq], dtype=float)
    mult = np.array([f.mult for f in uniq], dtype=int)
    geo = _geometric_multiplicities(mat, ev, pole_arr, geometric_tol)
    cert = _certificate(region, contour, expected, int(mult.sum()), bool(np.all(res <= tol)), winding,
                        boxes.poles_in(contour), notes)
    return NEPResult(
        eigenvalues=frozen(ev, complex),
        eigenvectors=frozen(vecs, complex),
        residuals=frozen(res, float),
        multiplicities=frozen(mult, int),
        geometric_multiplicities=frozen(geo, int),
        certificate=cert,
        region=region,
        tol=tol,
        n_boxes=boxes.n_boxes,
        n_evaluations=mat.points,
    )


def _matrix_size(matrix: MatrixFunction, region: Rectangle) -> int:
    """``n`` of ``B(s)``, from one evaluation at the region's centre (the shape checked)."""
    probe = np.asarray(matrix(np.array([region.center], dtype=complex)))
    if probe.ndim != 3 or probe.shape[0] != 1 or probe.shape[1] != probe.shape[2] or probe.shape[1] < 1:
        raise ModelError(f"matrix: returned shape {probe.shape} for 1 point, expected (1, n, n)")
    return probe.shape[1]


def _search(boxes: BoxSolver, region: Rectangle, pole_arr: np.ndarray, margin: float, max_moves: int,
            notes: list[str]) -> tuple[Rectangle, list[Found], int | None, int]:
    """Count and solve on the region, moving the contour off poles and eigenvalues near it.

    Returns the contour, the eigenvalues found in it, the count (None if unresolved) and
    the winding number; ``notes`` is appended to.
    """
    deltas = [0.0] + [(1.0 if i % 2 == 0 else -1.0) * 2.0 * margin * (i // 2 + 1) for i in range(max_moves)]
    found: list[Found] = []
    contour = region
    expected: int | None = None
    winding = 0
    for attempt, delta in enumerate(deltas):
        last = attempt == len(deltas) - 1
        try:
            contour = region if delta == 0.0 else region.shifted(delta)
        except ConfigError:
            continue
        if pole_arr.size:
            dp = contour.distance_to_boundary(pole_arr)
            if np.any(dp < margin):
                p = complex(pole_arr[np.argmin(dp)])
                notes.append(f"pole {p:.6g} within {margin:.3g} of the boundary of {contour.to_dict()}")
                expected = None
                continue
        cnt, winding, trouble = boxes.count(contour)
        if cnt is None:
            notes.append(f"count function unresolved on the boundary near s = {trouble:.6g}")
            expected = None
            continue
        expected = cnt
        found = boxes.solve(contour, cnt, 0) if cnt > 0 else []
        found = [f for f in found if contour.contains(f.s)]
        if found and not last:
            d = contour.distance_to_boundary(np.array([f.s for f in found]))
            if np.any(d < margin):
                z = found[int(np.argmin(d))].s
                notes.append(f"eigenvalue {z:.6g} within {margin:.3g} of the boundary")
                continue
        break
    return contour, found, expected, winding


def _distinct(found: list[Found], cluster_tol: float) -> list[Found]:
    """The eigenvalues once each (boxes share edges: the smallest residual kept), by modulus."""
    uniq: list[Found] = []
    for f in sorted(found, key=lambda f: f.res):
        if all(abs(f.s - g.s) > cluster_tol * max(abs(g.s), 1.0) for g in uniq):
            uniq.append(f)
    uniq.sort(key=lambda f: (abs(f.s), f.s.real, f.s.imag))
    return uniq


def _geometric_multiplicities(mat, ev: np.ndarray, pole_arr: np.ndarray, geometric_tol: float) -> np.ndarray:
    """Singular values of ``B`` at each eigenvalue below ``geometric_tol`` of the residual's scale."""
    if not ev.size:
        return np.zeros(0, dtype=int)
    b, db = matrix_and_derivative(mat, ev, poles=pole_arr)
    sv = np.linalg.svd(b, compute_uv=False)
    denom = sv[:, 0] + np.maximum(np.abs(ev), 1.0) * np.linalg.norm(db, ord=2, axis=(-2, -1))
    return np.maximum(np.sum(sv <= geometric_tol * denom[:, None], axis=1), 1)


def _certificate(region: Rectangle, contour: Rectangle, expected: int | None, n_found: int, within_tol: bool,
                 winding: int, poles_inside: int, notes: list[str]) -> Certificate:
    """Found = counted and every residual within tolerance, with the notes of the search."""
    moved = contour != region
    resolved = expected is not None
    ok = resolved and n_found == expected and within_tol
    if moved:
        notes.insert(0, f"contour moved by {contour.re_max - region.re_max:+.6g} on every side")
    if not resolved:
        notes.append("no contour could be resolved; nothing certified")
    elif n_found != expected:
        notes.append(
            f"found {n_found} eigenvalues (with multiplicity) but the argument principle gives {expected}"
            " (winding + known poles inside); missing poles or unresolved clusters?"
        )
    return Certificate(
        expected=int(expected) if expected is not None else -1,
        found=n_found,
        holds=bool(ok),
        contour=contour,
        moved=bool(moved),
        note="; ".join(notes) if notes else "count matches",
        winding=int(winding) if resolved else 0,
        poles_inside=poles_inside,
    )
