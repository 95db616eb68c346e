"""Root loci: the certified modes followed as one parameter of the system varies.

Method
------
The first step is a certified :func:`hiirs.modal.solver.modal_analysis` of the first
system (complex modes in the region, no real-axis search). Every further step is a
*continuation*: Newton's method on ``B(s)`` (:func:`hiirs.modal.refine.newton_refine`)
from the previous step's eigenvalues (linearly extrapolated in the parameter from the two
previous steps) and eigenvectors, all modes at once. The step is accepted when

* every Newton iterate converged (residual <= ``tol``) inside the region,
* no two tracked eigenvalues converged to the same one, and
* the argument-principle count of the scaled ``det A`` on the region's boundary
  (:meth:`hiirs.modal.evaluator.SystemMatrices.count_function`,
  :func:`hiirs.modal.certificate.rectangle_winding`) equals the number tracked,

which is the same certificate as the full solver's: found = counted, residuals within
tolerance. Otherwise the step is re-solved by a full ``modal_analysis`` and its modes are
matched to the tracks (linear sum assignment on the distance to the prediction); a mode
that enters the region starts a new track, a track whose mode leaves it is NaN there.

Labels come from the shapes and energies at each step (:func:`hiirs.modal.labels.assign_labels`, as
for one analysis), so a label can change along a track; such changes are listed, and so
are *crossings*: two tracked eigenvalues within ``crossing_distance`` (relative to the
larger modulus) of each other at a step. Purely hydraulic modes (which ``B(s)`` cannot
see) are not tracked: with one in the region every step is re-solved.
"""

from __future__ import annotations

import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Sequence

import numpy as np

from hiirs.errors import ConfigError
from hiirs.modal._arrays import frozen
from hiirs.modal.certificate import rectangle_winding, scalar_phase
from hiirs.modal.singular import count_singularities
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.labels import assign_labels, component_positions, component_roles, label_inputs
from hiirs.modal.modes import normalise_shape
from hiirs.modal.refine import newton_refine
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.numerics.grid import rad_to_hz

__all__ = ["RootLocus", "root_locus", "DEFAULT_CROSSING_DISTANCE", "continue_modes"]

#: Two tracked eigenvalues closer than this (relative to the larger modulus) cross (1 %).
DEFAULT_CROSSING_DISTANCE = 0.01
#: Newton iterations of one continuation step.
NEWTON_ITERATIONS = 40


@dataclass(frozen=True, eq=False)
class RootLocus:
    """Eigenvalues of the vehicle modes along a parameter (read-only arrays).

    Attributes
    ----------
    key : str
        The varied configuration key.
    unit : str
        Its SI unit.
    values : numpy.ndarray
        Parameter value of each step, ``(n_steps,)``.
    eigenvalues : numpy.ndarray
        ``(n_steps, n_tracks)`` complex, 1/s; NaN where a track has no mode.
    labels : tuple of tuple of str
        Label of each track at each step (``""`` where it has no mode).
    certified : numpy.ndarray
        ``(n_steps,)`` bool: the count of the step equals the modes found and every
        residual is within tolerance.
    methods : tuple of str
        How each step was solved: ``"modal_analysis"`` (first step or a re-solve after
        a count that disagreed) or ``"continuation"``.
    counts : numpy.ndarray
        ``(n_steps,)`` int, the argument-principle count of each step (-1 unresolved).
    crossings : tuple of (int, int, int)
        ``(step, track_i, track_j)``: two eigenvalues within ``crossing_distance``.
    label_changes : tuple of (int, int, str, str)
        ``(step, track, old label, new label)``.
    region : Rectangle
        The contour of the counts.
    seconds : float
        Wall-clock time of the tracking.
    """

    key: str
    unit: str
    values: np.ndarray
    eigenvalues: np.ndarray
    labels: tuple[tuple[str, ...], ...]
    certified: np.ndarray
    methods: tuple[str, ...]
    counts: np.ndarray
    crossings: tuple[tuple[int, int, int], ...]
    label_changes: tuple[tuple[int, int, str, str], ...]
    region: Rectangle
    seconds: float

    @property
    def n_steps(self) -> int:
        """Number of parameter steps."""
        return int(self.values.size)

    @property
    def n_tracks(self) -> int:
        """Number of tracks (modes followed)."""
        return int(self.eigenvalues.shape[1])

    @property
    def frequency_hz(self) -> np.ndarray:
        """Natural frequencies ``|s| / 2 pi``, ``(n_steps, n_tracks)`` Hz (NaN: no mode)."""
        return frozen(rad_to_hz(np.abs(self.eigenvalues)), float)

    @property
    def damping_ratio(self) -> np.ndarray:
        """Damping ratios ``-Re s / |s|``, ``(n_steps, n_tracks)`` (NaN: no mode)."""
        with np.errstate(all="ignore"):
            return frozen(-self.eigenvalues.real / np.abs(self.eigenvalues), float)

    @property
    def all_certified(self) -> bool:
        """Whether every step is certified."""
        return bool(np.all(self.certified))

    def rows(self) -> list[tuple[int, float, int, str, float, float, float, float, int]]:
        """One row per step and mode present.

        Returns
        -------
        list of tuple
            ``(step, value, track, label, re, im, frequency_hz, damping_ratio, certified)``.
        """
        f, z = self.frequency_hz, self.damping_ratio
        out = []
        for k in range(self.n_steps):
            for j in range(self.n_tracks):
                s = self.eigenvalues[k, j]
                if np.isfinite(s):
                    out.append((k, float(self.values[k]), j, self.labels[k][j], float(s.real), float(s.imag),
                                float(f[k, j]), float(z[k, j]), int(self.certified[k])))
        return out

    def _repr_html_(self) -> str:
        head = "".join(f"<th>{h}</th>" for h in ("step", f"{self.key} [{self.unit}]", "modes", "certified",
                                                 "method"))
        body = "".join(
            f"<tr><td>{k}</td><td>{self.values[k]:.6g}</td><td>{', '.join(x for x in self.labels[k] if x)}</td>"
            f"<td>{'yes' if self.certified[k] else 'NO'}</td><td>{self.methods[k]}</td></tr>"
            for k in range(self.n_steps))
        return (f"<p>Root locus over {self.key}: {self.n_steps} steps, {self.n_tracks} tracks, "
                f"{len(self.crossings)} crossings, {len(self.label_changes)} label changes, "
                f"{self.seconds:.2f} s</p><table><tr>{head}</tr>{body}</table>")


def _count(mats: SystemMatrices, region: Rectangle) -> int:
    w = rectangle_winding(scalar_phase(mats.count_function), region,
                          count_singularities(mats.system, region))
    return int(w.winding) if w.resolved else -1


def continue_modes(system, s0: np.ndarray, v0: np.ndarray, region: Rectangle = DEFAULT_MODAL_REGION, *,
                   tol: float = 1e-10) -> tuple[np.ndarray, np.ndarray, bool, int]:
    """One continuation step: Newton from known eigenpairs, checked by the count.

    Parameters
    ----------
    system : CoupledSystem
        The system of the step (one design).
    s0 : numpy.ndarray of complex, shape (k,)
        Predicted eigenvalues.
    v0 : numpy.ndarray of complex, shape (k, n)
        Starting eigenvectors (mechanical DOFs).
    region : Rectangle, optional
        Contour of the count; default the modal region.
    tol : float, optional
        Residual tolerance; default 1e-10.

    Returns
    -------
    s : numpy.ndarray of complex, shape (k,)
    v : numpy.ndarray of complex, shape (k, n)
    ok : bool
        Converged, inside, distinct, and the count equals ``k``.
    count : int
        The argument-principle count (-1 if the boundary was not resolved).
    """
    mats = SystemMatrices(system)
    s, v, res = newton_refine(mats.dynamic_stiffness, np.asarray(s0, complex), np.asarray(v0, complex),
                              poles=np.zeros(0, complex), tol=tol, max_iter=NEWTON_ITERATIONS)
    ok = bool(np.all(res <= tol) and np.all(region.contains(s)))
    if ok and s.size > 1:
        d = np.abs(s[:, None] - s[None, :])
        np.fill_diagonal(d, np.inf)
        ok = bool(np.min(d) > 1e-6 * max(1.0, float(np.max(np.abs(s)))))
    count = _count(mats, region) if system.network is not None else s.size
    return s, v, ok and count == s.size, count


def _solve(system, region: Rectangle, tol: float):
    from hiirs.modal.solver import modal_analysis

    res = modal_analysis(system, region, real_interval=None, tol=tol)
    s = np.array([m.eigenvalue for m in res.modes], complex)
    v = np.array([m.shape for m in res.modes], complex).reshape(s.size, system.mechanics.n_dof)
    return s, v, bool(res.holds), int(res.certificate.expected)


def _match(tracks_pred: np.ndarray, s_new: np.ndarray) -> np.ndarray:
    """Track index of each new eigenvalue (new tracks numbered after the existing ones)."""
    from scipy.optimize import linear_sum_assignment

    out = np.full(s_new.size, -1)
    live = np.flatnonzero(np.isfinite(tracks_pred))
    if live.size and s_new.size:
        cost = np.abs(s_new[:, None] - tracks_pred[None, live])
        r, c = linear_sum_assignment(cost)
        out[r] = live[c]
    nxt = tracks_pred.size
    for i in np.flatnonzero(out < 0):
        out[i] = nxt
        nxt += 1
    return out


def root_locus(systems: Sequence, values: Sequence[float], *, key: str = "parameter", unit: str = "",
               region: Rectangle = DEFAULT_MODAL_REGION, tol: float = 1e-10,
               crossing_distance: float = DEFAULT_CROSSING_DISTANCE,
               progress: Callable[[int], None] | None = None) -> RootLocus:
    """Follow the vehicle modes through a sequence of systems (one per parameter value).

    Parameters
    ----------
    systems : sequence of CoupledSystem
        One system per step, in parameter order (one design each).
    values : sequence of float
        The parameter value of each system.
    key : str, optional
        Name of the parameter (for the result); default ``"parameter"``.
    unit : str, optional
        Its unit; default ``""``.
    region : Rectangle, optional
        Search region and contour of the counts; default the modal region.
    tol : float, optional
        Residual tolerance; default 1e-10.
    crossing_distance : float, optional
        Relative distance under which two eigenvalues are a crossing; default 0.01.
    progress : callable, optional
        Called with the number of steps done after each step.

    Returns
    -------
    RootLocus

    Raises
    ------
    ConfigError
        For fewer than two steps, lengths that disagree or a bad option.
    """
    systems = list(systems)
    vals = np.asarray(values, dtype=float).ravel()
    if len(systems) < 2 or vals.size != len(systems):
        raise ConfigError("values", vals.size, f"at least 2 values, one per system ({len(systems)})")
    if not np.all(np.isfinite(vals)):
        raise ConfigError("values", vals, "finite parameter values")
    if not (isinstance(crossing_distance, (int, float)) and crossing_distance >= 0):
        raise ConfigError("crossing_distance", crossing_distance, "a non-negative number")
    t0 = time.perf_counter()
    n = systems[0].mechanics.n_dof
    roles = component_roles(systems[0].mechanics)
    positions = component_positions(systems[0].mechanics)
    hist_s: list[np.ndarray] = []
    hist_v: list[np.ndarray] = []
    cert, methods, counts = [], [], []
    for k, system in enumerate(systems):
        if k == 0:
            s, v, ok, cnt = _solve(system, region, tol)
            idx = np.arange(s.size)
            methods.append("modal_analysis")
        else:
            prev = hist_s[-1]
            pred = prev.copy()
            if k >= 2 and vals[k - 1] != vals[k - 2]:
                t = (vals[k] - vals[k - 1]) / (vals[k - 1] - vals[k - 2])
                back = hist_s[-2]
                both = np.isfinite(back) & np.isfinite(prev)
                pred[both] = prev[both] + t * (prev[both] - back[both])
            live = np.flatnonzero(np.isfinite(prev))
            ok = False
            if live.size:
                s, v, ok, cnt = continue_modes(system, pred[live], hist_v[-1][live], region, tol=tol)
                idx = live
            if ok:
                methods.append("continuation")
            else:
                s, v, ok, cnt = _solve(system, region, tol)
                idx = _match(pred, s)
                methods.append("modal_analysis")
        width = max(int(idx.max()) + 1 if idx.size else 0, hist_s[-1].size if hist_s else 0)
        row_s = np.full(width, np.nan + 0j)
        row_v = np.zeros((width, n), complex)
        row_s[idx], row_v[idx] = s, v
        hist_s.append(row_s)
        hist_v.append(row_v)
        cert.append(ok)
        counts.append(cnt)
        if progress is not None:
            progress(k + 1)
    nt = max(h.size for h in hist_s)
    ev = np.full((len(systems), nt), np.nan + 0j)
    for k, h in enumerate(hist_s):
        ev[k, :h.size] = h
    labels: list[tuple[str, ...]] = []
    for k, (h, hv) in enumerate(zip(hist_s, hist_v)):
        live = np.flatnonzero(np.isfinite(h))
        lab = [""] * nt
        mass, shares = label_inputs(systems[k], h[live], hv[live])
        for j, name in zip(live, assign_labels([normalise_shape(hv[j]) for j in live], roles, positions,
                                               mass=mass, hydraulic_shares=shares, eigenvalues=h[live])):
            lab[j] = name
        labels.append(tuple(lab))
    changes = tuple((k, j, labels[k - 1][j], labels[k][j]) for k in range(1, len(labels)) for j in range(nt)
                    if labels[k - 1][j] and labels[k][j] and labels[k - 1][j] != labels[k][j])
    crossings = []
    for k in range(len(systems)):
        for i in range(nt):
            for j in range(i + 1, nt):
                a, b = ev[k, i], ev[k, j]
                if np.isfinite(a) and np.isfinite(b) and abs(a - b) <= crossing_distance * max(abs(a), abs(b)):
                    crossings.append((k, i, j))
    return RootLocus(key=str(key), unit=str(unit), values=frozen(vals, float), eigenvalues=frozen(ev, complex),
                     labels=tuple(labels), certified=frozen(cert, bool), methods=tuple(methods),
                     counts=frozen(counts, int), crossings=tuple(crossings), label_changes=changes,
                     region=region, seconds=time.perf_counter() - t0)
