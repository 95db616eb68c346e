"""Certified modal analysis of a coupled system (paper section 3.1, Tables 2-3).

Method
------
For a system with a hydraulic network the eigenvalues are the zeros of the
augmented matrix (:meth:`hiirs.system.CoupledSystem.augmented_matrix`)

    A(s) = [[s^2 M + s C + K, W^T E], [-s E^T W, Y(s)]],    det A = det Y(s) * det B(s),

with ``Y`` the nodal admittance of every node and ``B(s) = s^2 M + s C(s) + K`` the
dynamic stiffness of Eq. 10. ``B`` alone has poles wherever the port admittance is
singular (the reduction to the ports divides by it); ``A`` has poles only where an
element's admittance parameters do: where a series element's ``T12`` vanishes (the
motor's impedance zero and the zeros ``s = -nu j_{0,k}^2 / r^2`` of a line's series
impedance, both on the negative real axis; the acoustic zeros of ``sinh Gamma`` are
hundreds of Hz away) and at the accumulator poles ``-1/(RC)``; the line transfer
matrices also have essential singularities at ``s = -nu j_{2,k}^2 / r^2``. Everything
singular therefore lies on the negative real axis or far outside the modal region, so
``det A`` is analytic in it and the argument principle counts its zeros exactly.

Fast path (the default): Beyn's contour method and Newton's method work on the 4x4
``B(s)`` (cheap solves; ``B^{-1}`` is analytic where ``B`` has a pole), while the
certificate counts the zeros of ``det A`` evaluated from one Kron reduction of the
network: ``det A = prod(pivots) * det [[s^2 M + s C + K, W^T], [-s W, Y_port]]``
(the pivots of the internal-node elimination give ``det Y_ii``). If the count does
not match (e.g. a purely hydraulic mode that ``B`` cannot see), the solve is
repeated on the scaled augmented matrix, which finds every zero of ``det A``.

Real (overdamped) eigenvalues are bracketed on ``real_interval`` by sign changes of the
same scaled determinant (:func:`hiirs.modal.find_real_eigenvalues`), with the
neighbourhoods of every singular point excluded and listed; the list is then counted on a
thin box around each segment between them and refined until it matches
(:mod:`hiirs.modal.realcert`, ``result.real_certificate``).

The scaled augmented matrix ``diag(I, rho) A(s) diag(I, sigma)`` (pressures in units of
``sigma`` Pa per m of displacement, volume-flow rows multiplied by ``rho``) has the same
eigenvalues; its null vectors give the node pressures of each mode and the
*mechanical fraction* ``||y|| / ||[y; p/sigma]||`` used to tell purely hydraulic modes
(fraction below ``hydraulic_threshold``) from vehicle modes.

This module is the driver. What it evaluates is :class:`SystemMatrices`
(:mod:`hiirs.modal.evaluator`, on the system's compiled network reduction), the
singular points come from the elements (:mod:`hiirs.modal.singular`), the results are
:mod:`hiirs.modal.result` and the mode labels follow from the DOF roles of the
mechanical model (:mod:`hiirs.modal.labels`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from hiirs.errors import ConfigError, expect_type
from hiirs.numerics.arrays import check_count
from hiirs.system.coupled import CoupledSystem
from hiirs.modal._arrays import frozen
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.labels import component_positions, component_roles, label_inputs
from hiirs.modal.modes import Mode, modal_quantities, modes_from_result, normalise_shape
from hiirs.modal.nep import NEPResult, solve_nep
from hiirs.modal.certificate import scalar_phase
from hiirs.modal.realaxis import excluded_intervals, find_real_eigenvalues
from hiirs.modal.realcert import (DEFAULT_HALF_HEIGHT, ZERO_GAP, RealCertificate, certify_real_axis, count_segments,
                                  real_segments)
from hiirs.modal.refine import matrix_and_derivative, residuals
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.modal.result import ModalAnalysis, RealEigenvalue
from hiirs.modal.rigorous import rigorous_certificate
from hiirs.modal.singular import SingularPoint, count_singularities, singular_points

__all__ = [
    "ModalAnalysis",
    "RealEigenvalue",
    "SingularPoint",
    "SystemMatrices",
    "modal_analysis",
    "singular_points",
    "DEFAULT_REAL_INTERVAL",
    "DEFAULT_REAL_GRID",
    "DEFAULT_HYDRAULIC_THRESHOLD",
    "DEFAULT_EXCLUSION",
]

#: Real interval searched for overdamped eigenvalues (1/s).
DEFAULT_REAL_INTERVAL = (-150.0, 0.0)
#: Uniform grid size of the real-axis search (a quarter as many geometric points are added
#: towards each excluded neighbourhood and each end: ``realaxis.CLUSTER_FRACTION``).
DEFAULT_REAL_GRID = 1000
#: Mechanical fraction below which an eigenvector counts as purely hydraulic.
DEFAULT_HYDRAULIC_THRESHOLD = 1e-2
#: Relative half-width of the excluded neighbourhood of each singular point.
DEFAULT_EXCLUSION = 1e-3
#: Tasks the real segments' first counts are shared among on an executor (the longest part of
#: a modal analysis; each segment's count is its own, so the result is the same).
COUNT_PARTS = 2


# --------------------------------------------------------------------------- driver
def _options(system, region, real_interval: Sequence[float] | None, hydraulic_threshold: float,
             dof_names: Sequence[str] | None, real_grid: int) -> tuple[tuple[float, float] | None, tuple[str, ...]]:
    """The validated real interval and mechanical DOF names (the other options checked)."""
    expect_type(system, CoupledSystem, "system", "a CoupledSystem (hiirs.build_system(cfg))")
    if not isinstance(region, Rectangle):
        raise ConfigError("region", region, "a hiirs.modal.Rectangle")
    interval = _interval(real_interval)
    check_count("real_grid", real_grid, 16)
    if not (isinstance(hydraulic_threshold, (int, float)) and 0 < hydraulic_threshold < 1):
        raise ConfigError("hydraulic_threshold", hydraulic_threshold, "a number in (0, 1)")
    mech = system.mechanics
    names = tuple(dof_names) if dof_names is not None else tuple(mech.dof_names)
    if len(names) != mech.n_dof:
        raise ConfigError("dof_names", names, f"{mech.n_dof} names")
    return interval, names


def _interval(real_interval: Sequence[float] | None) -> tuple[float, float] | None:
    if real_interval is None:
        return None
    try:
        a, b = (float(x) for x in real_interval)
    except (TypeError, ValueError):
        raise ConfigError("real_interval", real_interval, "a pair (a, b) of finite reals with a < b <= 0") from None
    if not (math.isfinite(a) and math.isfinite(b) and a < b <= 0):
        raise ConfigError("real_interval", real_interval, "a pair (a, b) of finite reals with a < b <= 0")
    return a, b


@dataclass(frozen=True)
class _RegionSolve:
    """The eigenvalues in the region, and which matrix gave them.

    ``vectors`` are the mechanical parts of the eigenvectors, ``full`` the scaled
    ``[y; p/sigma]`` (None without a network), ``fractions`` the mechanical fractions.
    """

    method: str
    result: NEPResult
    vectors: np.ndarray
    full: np.ndarray | None
    fractions: np.ndarray
    residuals: np.ndarray
    notes: tuple[str, ...]


def _check_finite(mats: SystemMatrices, region: Rectangle) -> None:
    """A one-line ConfigError unless the count function is finite at the region's left corners: far into the
    left half-plane a line's ``cosh γ`` leaves the range of a double, and no count can hold there."""
    corners = np.array([complex(region.re_min, region.im_min), complex(region.re_min, region.im_max)])
    with np.errstate(all="ignore"):
        try:
            finite = np.isfinite(np.asarray(mats.count_function(corners)))
        except np.linalg.LinAlgError:
            finite = np.zeros(2, dtype=bool)
    if not finite.all():
        raise ConfigError("region", f"({region.re_min:g}, {region.re_max:g}, {region.im_min:g}, {region.im_max:g})",
                          f"a rectangle on which the system's determinant is finite (at s = {corners[~finite][0]:.4g} "
                          "1/s it overflows: choose a larger re_min)")


def _solve_region(system, mats: SystemMatrices, region: Rectangle, *, tol: float, n_quad: int) -> _RegionSolve:
    """Solve in ``region``: the polynomial without a network; with one, the fast path on ``B(s)``,
    repeated on the scaled augmented matrix if it does not certify."""
    n = system.mechanics.n_dof
    if system.network is None:
        res = solve_nep(mats.mechanical, region, tol=tol, n_quad=n_quad)
        vecs = np.asarray(res.eigenvectors)
        fr = np.ones(res.eigenvalues.size)
        rres = np.asarray(res.residuals)
        return _RegionSolve("polynomial", res, vecs, None, fr, rres, ())
    _check_finite(mats, region)
    notes: list[str] = []
    method = "stiffness"
    sing = count_singularities(system, region)
    res = solve_nep(mats.dynamic_stiffness, region, count_function=mats.count_function,
                    singular=sing, tol=tol, n_quad=n_quad)
    if res.certificate.holds:
        s = np.asarray(res.eigenvalues)
        vecs = np.asarray(res.eigenvectors)
        full = mats.full_vectors(s, vecs)
        rres = np.asarray(res.residuals)
    else:
        notes.append(f"fast path on B(s) did not certify ({res.certificate.note}); "
                     "repeated on the scaled augmented matrix")
        method = "augmented"
        res = solve_nep(mats.augmented_matrix, region, count_function=mats.count_function,
                        singular=sing, tol=tol, n_quad=max(n_quad, 32))
        s = np.asarray(res.eigenvalues)
        full = np.asarray(res.eigenvectors)
        vecs = full[:, :n]
        rres = np.asarray(res.residuals)
    fr = np.linalg.norm(full[:, :n], axis=1) / np.maximum(np.linalg.norm(full, axis=1), 1e-300)
    return _RegionSolve(method, res, vecs, full, fr, rres, tuple(notes))


def _mode_residuals(matrix, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if s.size == 0:
        return np.zeros(0), np.zeros((0, 0), complex)
    b, db = matrix_and_derivative(matrix, s)
    return residuals(b, db, s)


def _split_modes(system, ev: np.ndarray, mult: np.ndarray, vecs: np.ndarray, full, veh: np.ndarray, names):
    """Vehicle modes (labelled, by frequency) and purely hydraulic modes, with their indices."""
    mech = system.mechanics
    n = mech.n_dof
    order = np.argsort([abs(z) for z in ev[veh]], kind="stable")
    idx_v = np.flatnonzero(veh)[order]

    class _R:  # minimal eigen-solution for modes_from_result
        def __init__(self, e, v, m):
            self.eigenvalues, self.eigenvectors, self.multiplicities = e, v, m

    shapes_v = vecs[idx_v].reshape(idx_v.size, n)
    mass, shares = label_inputs(system, ev[idx_v], shapes_v)
    modes = modes_from_result(_R(ev[idx_v], shapes_v, mult[idx_v]), range(n), names, component_roles(mech),
                              component_positions(mech), mass=mass, hydraulic_shares=shares) \
        if idx_v.size else ()
    idx_h = np.flatnonzero(~veh)
    hyd: list[Mode] = []
    for k in idx_h:
        f, z = modal_quantities(ev[k])
        hyd.append(Mode(eigenvalue=complex(ev[k]), frequency_hz=f, damping_ratio=z,
                        shape=frozen(normalise_shape(full[k, n:]), complex), label="hydraulic",
                        dof_names=tuple(system.network.all_nodes), multiplicity=int(mult[k])))
    return tuple(modes), hyd, idx_v, idx_h


def _half_height(value: float | None, region: Rectangle) -> float:
    """``h`` of the real-axis boxes: given, or the region's ``im_min`` within [0.1, 1]."""
    if value is None:
        return min(max(region.im_min, 0.1), 1.0) if region.im_min > 0 else DEFAULT_HALF_HEIGHT
    if not (isinstance(value, (int, float)) and math.isfinite(value) and value > 0):
        raise ConfigError("real_half_height", value, "a finite number > 0 (1/s)")
    return float(value)


@dataclass(frozen=True)
class _RealAxis:
    """What every part of a real-axis search shares, found once: the interval, the singular
    points (``sp``; on the interval ``pts``; with their order ``sing``), the segments between
    the excluded neighbourhoods and the counts' singular points (with ``s = 0``, a double zero
    of a closed circuit); plain data, sent to the tasks of another process as it is."""

    interval: tuple[float, float]
    exclusion: float
    half_height: float
    sp: tuple[SingularPoint, ...]
    pts: tuple[float, ...]
    sing: tuple[tuple[complex, float], ...]
    segs: tuple[tuple[float, float], ...]
    singular: tuple[tuple[complex, float], ...]


def _real_setup(system, interval, exclusion: float, half_height: float) -> _RealAxis:
    """The :class:`_RealAxis` of a system's search of ``interval``."""
    net = system.network is not None
    sp = tuple(singular_points(system, interval[0]))
    sing = tuple((complex(p.s), float(len(p.source.split(", ")))) for p in sp)
    pts = tuple(p.s for p in sp if interval[0] <= p.s <= interval[1])
    _, excl = excluded_intervals(pts, interval[0], interval[1], exclusion)
    segs = real_segments(interval, excl, zero_gap=ZERO_GAP if net else 0.0)
    singular = sing + (((0j, 2.0),) if net and interval[1] == 0.0 else ())
    return _RealAxis(tuple(interval), exclusion, half_height, sp, pts, sing, segs, singular)


def _real_scan(system, mats: SystemMatrices, ax: _RealAxis, real_grid: int):
    """The sign-change scan of the real interval."""
    return find_real_eigenvalues(mats.real_count_matrix if system.network is not None else mats.mechanical,
                                 ax.interval, singular_points=ax.pts, n_grid=real_grid, exclusion=ax.exclusion)


def _share(segs, part: int, parts: int) -> list[int]:
    """The segments of part ``part`` of ``parts``: consecutive ones, about as much boundary each
    (a count's work goes with its box's perimeter)."""
    cost = np.array([2.0 * (hi - lo) + 1.0 for lo, hi in segs])
    mid = (np.cumsum(cost) - 0.5 * cost) / max(cost.sum(), 1e-300)
    return [i for i in range(len(segs)) if min(int(mid[i] * parts), parts - 1) == part]


def _segment_counts(mats: SystemMatrices, ax: _RealAxis, part: int = 0,
                    parts: int = 1) -> list[tuple[int, int | None]]:
    """The first count of each real segment of a part (:func:`~hiirs.modal.realcert.count_segments`),
    by segment index; each segment's count is its own, whatever the parts."""
    mine = _share(ax.segs, part, parts)
    counts = count_segments(scalar_phase(mats.count_function), [ax.segs[i] for i in mine],
                            half_height=ax.half_height, singular=ax.singular)
    return list(zip(mine, counts))


def _merged(*parts) -> tuple[int | None, ...]:
    """The counts of every segment from the parts of :func:`_segment_counts`."""
    pairs = sorted(pair for part in parts for pair in part)
    assert [i for i, _ in pairs] == list(range(len(pairs))), "every segment counted once"
    return tuple(k for _, k in pairs)


def _real_finish(system, mats: SystemMatrices, ax: _RealAxis, rr, counts, hydraulic_threshold: float):
    """The real list refined to the counts and certified; its singular points, poles, exclusions and notes."""
    notes: list[str] = []
    net = system.network is not None
    poles = np.asarray(rr.poles)
    if ax.interval[1] == 0.0 and net:
        at0 = np.abs(poles) <= 1e-9 * max(abs(ax.interval[0]), 1.0)
        if at0.any():
            poles = poles[~at0]
            notes.append("s = 0 is a zero of det Y_nodal (a uniform pressure change in a closed "
                         "circuit without static compliance); not a vibration mode, left out")

    def values(x: np.ndarray) -> np.ndarray:
        return np.real(mats.count_function(np.asarray(x, dtype=float).astype(complex)))

    def leaf(box: Rectangle) -> np.ndarray:
        if net:
            return solve_nep(mats.augmented_matrix, box, count_function=mats.count_function,
                             singular=ax.sing).eigenvalues
        return solve_nep(mats.mechanical, box).eigenvalues

    cert = certify_real_axis(scalar_phase(mats.count_function), values, ax.segs, rr.roots,
                             half_height=ax.half_height, poles=poles, singular=ax.singular, leaf=leaf, counts=counts)
    if not cert.certified:
        notes.append(f"REAL EIGENVALUES NOT CERTIFIED: {cert.note}")
    return ax.sp, _real_list(mats, cert, net, hydraulic_threshold), poles, np.asarray(rr.excluded), cert, notes


def _real_list(mats: SystemMatrices, cert: RealCertificate, net: bool, hydraulic_threshold: float):
    """The certified real roots as eigenvalues with their residuals, fractions and kinds."""
    roots = np.asarray(cert.roots, dtype=complex)
    if not net:
        res, _ = _mode_residuals(mats.mechanical, roots)
        return [RealEigenvalue(float(x.real), float(r), 1.0, "vehicle") for x, r in zip(roots, res)]
    if not roots.size:
        return []
    res, vec = _mode_residuals(mats.augmented_matrix, roots)
    frac = np.linalg.norm(vec[:, :mats.n], axis=1)
    return [RealEigenvalue(float(x.real), float(r), float(f), "vehicle" if f >= hydraulic_threshold else "hydraulic")
            for x, r, f in zip(roots, res, frac)]


def _real_axis(system, mats: SystemMatrices, ax: _RealAxis, *, real_grid: int, hydraulic_threshold: float):
    """Real eigenvalues on the interval, their certificate, poles, exclusions and notes (all here)."""
    rr = _real_scan(system, mats, ax, real_grid)
    return _real_finish(system, mats, ax, rr, _merged(_segment_counts(mats, ax)), hydraulic_threshold)


# tasks for another process: each builds the system's matrices of its own
def _region_task(system, region: Rectangle, tol: float, n_quad: int) -> _RegionSolve:
    """:func:`_solve_region` (a task for another process)."""
    return _solve_region(system, SystemMatrices(system), region, tol=tol, n_quad=n_quad)


def _real_scan_task(system, ax: _RealAxis, real_grid: int):
    """:func:`_real_scan` (a task for another process)."""
    return _real_scan(system, SystemMatrices(system), ax, real_grid)


def _segment_counts_task(system, ax: _RealAxis, part: int, parts: int):
    """:func:`_segment_counts` of one part (a task for another process)."""
    return _segment_counts(SystemMatrices(system), ax, part, parts)


def _real_finish_task(system, ax: _RealAxis, rr, counts, hydraulic_threshold: float):
    """:func:`_real_finish` of a scan and the counts (a task for another process)."""
    return _real_finish(system, SystemMatrices(system), ax, rr, counts, hydraulic_threshold)


def _pooled(executor, system, region, ax: _RealAxis | None, *, tol, n_quad, real_grid, hydraulic_threshold):
    """Both halves on ``executor``: the real-axis scan and its segments' counts (in
    :data:`COUNT_PARTS` tasks) beside the region, then the refinement of the real list; returns
    the region's solve and the real-axis result."""
    if ax is None:
        return executor.submit(_region_task, system, region, tol, n_quad).result(), None
    scan = executor.submit(_real_scan_task, system, ax, real_grid)
    solved = executor.submit(_region_task, system, region, tol, n_quad)
    counts = [executor.submit(_segment_counts_task, system, ax, k, COUNT_PARTS) for k in range(COUNT_PARTS)]
    axis = executor.submit(_real_finish_task, system, ax, scan.result(), _merged(*(c.result() for c in counts)),
                           hydraulic_threshold)
    return solved.result(), axis.result()


def modal_analysis(
    system,
    region: Rectangle = DEFAULT_MODAL_REGION,
    *,
    real_interval: Sequence[float] | None = DEFAULT_REAL_INTERVAL,
    tol: float = 1e-10,
    n_quad: int = 16,
    real_grid: int = DEFAULT_REAL_GRID,
    exclusion: float = DEFAULT_EXCLUSION,
    hydraulic_threshold: float = DEFAULT_HYDRAULIC_THRESHOLD,
    dof_names: Sequence[str] | None = None,
    rigorous: bool = False,
    real_half_height: float | None = None,
    executor=None,
) -> ModalAnalysis:
    """Certified modes of a coupled system in a region of the ``s`` plane.

    Parameters
    ----------
    system : CoupledSystem
        With a hydraulic network (HIIRS) or without (conventional suspension).
    region : Rectangle, optional
        Search region; default :data:`hiirs.modal.DEFAULT_MODAL_REGION`
        (``-150 <= Re s <= 0``, ``0.5 <= Im s <= 2 pi 30``).
    real_interval : (float, float) or None, optional
        Interval of the negative real axis searched for overdamped eigenvalues;
        default ``(-150, 0)``; None skips the search.
    tol : float, optional
        Residual tolerance of the eigenvalues; default 1e-10.
    n_quad : int, optional
        Gauss-Legendre nodes per box side in Beyn's method; default 16 (boxes are
        subdivided when that is not enough, so the result does not depend on it).
    real_grid : int, optional
        Uniform grid of the real-axis search; default :data:`DEFAULT_REAL_GRID`.
    exclusion : float, optional
        Relative half-width of the excluded neighbourhoods; default 1e-3.
    hydraulic_threshold : float, optional
        Mechanical fraction below which a mode is purely hydraulic; default 1e-2.
    dof_names : sequence of str, optional
        Names of the mechanical DOFs in the mode shapes; default the mechanical
        model's. The labels come from the model's DOF roles, not from names.
    rigorous : bool, optional
        Also prove the count and enclose every eigenvalue in ball arithmetic
        (:func:`hiirs.modal.rigorous.rigorous_certificate`, needs python-flint, the
        ``rigorous`` extra); the proof is ``result.rigorous``. Default False.
    real_half_height : float, optional
        Half-height ``h`` of the boxes ``[lo, hi] x [-h, h]`` on which the real list is
        counted (:mod:`hiirs.modal.realcert`); default the region's ``im_min`` clipped to
        [0.1, 1], so that the boxes reach the region (0.5 for the default region), or 0.5
        if the region starts at or below the real axis.
    executor : concurrent.futures.Executor, optional
        Where the work runs as tasks (e.g. a process pool of two workers: on two cores, with
        nothing of it in this process's interpreter): the real-axis scan, the complex region
        and the real segments' first counts at once (the counts do not need the scan's roots),
        then the refinement of the real list to the counts; with ``rigorous``, a process pool
        also proves the proof's small squares while the region's count is proven here. The
        result is the same, to the bit. Default None: all here, one after the other.

    Returns
    -------
    ModalAnalysis
        ``result.certificate.holds`` tells whether every eigenvalue in the contour was
        found; when it does not hold the result still lists what was found and the
        note says why. ``result.real_certificate.certified`` tells the same of the real
        eigenvalues on ``real_interval``.

    Raises
    ------
    ConfigError
        For invalid options.
    """
    interval, names = _options(system, region, real_interval, hydraulic_threshold, dof_names, real_grid)
    ax = None if interval is None else _real_setup(system, interval, exclusion,
                                                     _half_height(real_half_height, region))
    if executor is not None:   # both halves there: the scan, the counts and the region at once
        mats = None
        solved, axis = _pooled(executor, system, region, ax, tol=tol, n_quad=n_quad, real_grid=real_grid,
                               hydraulic_threshold=hydraulic_threshold)
    else:
        mats, axis = SystemMatrices(system), None
        solved = _solve_region(system, mats, region, tol=tol, n_quad=n_quad)
    res, fr, rres = solved.result, solved.fractions, solved.residuals
    notes = list(solved.notes)
    ev = np.asarray(res.eigenvalues)
    modes, hyd, idx_v, idx_h = _split_modes(system, ev, np.asarray(res.multiplicities), solved.vectors,
                                            solved.full, fr >= hydraulic_threshold, names)

    # real axis
    sp: tuple[SingularPoint, ...] = ()
    real: list[RealEigenvalue] = []
    poles, excl, real_cert = np.zeros(0), np.zeros((0, 2)), None
    if interval is not None:
        sp, real, poles, excl, real_cert, real_notes = axis if axis is not None else _real_axis(
            system, mats, ax, real_grid=real_grid, hydraulic_threshold=hydraulic_threshold)
        notes += real_notes

    if not res.certificate.holds:
        notes.append("CERTIFICATE DOES NOT HOLD: eigenvalues may be missing or spurious")
    proof = rigorous_certificate(system, res.certificate.contour, ev, [r.s for r in real],
                                 executor=executor) if rigorous else None
    return ModalAnalysis(
        modes=tuple(modes),
        residuals=frozen(rres[idx_v], float),
        mechanical_fractions=frozen(fr[idx_v], float),
        hydraulic_modes=tuple(hyd),
        hydraulic_residuals=frozen(rres[idx_h], float),
        hydraulic_fractions=frozen(fr[idx_h], float),
        real_eigenvalues=tuple(real),
        real_poles=frozen(poles, float),
        singular_points=tuple(sp),
        excluded=frozen(excl, float),
        certificate=res.certificate,
        method=solved.method,
        region=region,
        real_interval=interval if interval is not None else (math.nan, math.nan),
        notes=tuple(notes),
        rigorous=proof,
        real_certificate=real_cert,
    )
