"""Modal metrics of many designs at once: continuation from certified neighbours, batched.

Method
------
1. *Order.* The designs are visited along a spanning tree of their neighbour graph
   (:mod:`hiirs.sweep.modal_tree`), level by level; the root of each connected part (the
   design nearest its centre) gets a full certified :func:`hiirs.modal.solver.modal_analysis`.
2. *Continuation.* Every other design starts from its parent's eigenpairs (all
   eigenvalues in the region, vehicle and hydraulic) and Newton's method on ``B(s)`` runs
   for every mode of every design of a level at once: one
   :func:`hiirs.sweep.batch.build_batch` system with a design axis, ``B`` evaluated on
   ``s`` of shape ``(modes, designs)``. A mode is *found* when its residual (as in
   :mod:`hiirs.modal.refine`) is below ``tol``, it lies in the region and no other mode of
   the design is the same eigenvalue.
3. *Count.* The design's eigenvalue count is its parent's plus the winding number of the
   ratio of their determinants (:mod:`hiirs.sweep.modal_count`). The design is
   *certified* when that count equals the number of modes found: then every eigenvalue
   in the region was found, whichever eigenvalue each Newton iteration converged to.
   Otherwise (or when the ratio did not resolve) the design gets its own certified
   ``modal_analysis``; if that does not certify either, the design is *flagged*
   (``certified = False``) with the modes found, never dropped.
4. *Labels* per design from its vehicle modes' shapes, exactly as the solver does
   (:func:`hiirs.modal.modes.modes_from_result`).

The certificate has the standing of the single-design one (the phase is sampled, see
:mod:`hiirs.modal.certificate`); the counts, the eigenvalues and the labels agree with a
per-design ``modal_analysis`` (tested, and measured by ``bench/bench_modal_sweep.py``).
"""

from __future__ import annotations

import time
from collections.abc import Mapping
from dataclasses import dataclass
from types import MappingProxyType

import numpy as np

from hiirs.errors import ConfigError
from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.labels import base_label, component_positions, component_roles, label_inputs
from hiirs.modal.modes import modes_from_result
from hiirs.modal.region import DEFAULT_MODAL_REGION, Rectangle
from hiirs.modal.solver import DEFAULT_HYDRAULIC_THRESHOLD, modal_analysis
from hiirs.numerics.phase import phase_steps
from hiirs.sweep.batch import build_batch
from hiirs.sweep.designs import design_system
from hiirs.sweep.modal_count import STEP, grid_phases, port_matrices, ratio_windings
from hiirs.sweep.modal_newton import found_modes, mechanical_fractions, newton
from hiirs.sweep.modal_tree import typical_steps, unit_coordinates, visit_order
from hiirs.numerics.grid import rad_to_hz

__all__ = ["ModalSweep", "modal_sweep", "DEFAULT_GRID", "BLOCK_DESIGNS"]

#: Intervals of the uniform boundary grid shared by every design (even: they are checked
#: in pairs). It need not be graded towards the singular points as a single design's
#: count is (:func:`hiirs.modal.certificate.boundary_grid`): a point shared by two
#: designs turns the phase of both alike and drops out of their ratio.
DEFAULT_GRID = 256
#: Designs solved together by Newton (bounds the memory).
BLOCK_DESIGNS = 1000


@dataclass(frozen=True, eq=False)
class ModalSweep:
    """The vehicle modes of every design of a sweep.

    Attributes
    ----------
    eigenvalues : numpy.ndarray of complex, shape (n_design, m)
        Vehicle eigenvalues of each design in the solver's order (by ``|s|``), NaN after
        the last.
    labels : numpy.ndarray of str (object), shape (n_design, m)
        Their labels, ``""`` after the last.
    certified : numpy.ndarray of bool, shape (n_design,)
        Whether the count of the design's eigenvalues was established; a design that is
        not is *flagged*: its modes are what was found.
    method : numpy.ndarray of str (object), shape (n_design,)
        ``"anchor"`` (its own analysis, a root of the tree), ``"continued"`` (Newton from
        its parent and the ratio count) or ``"re-solved"`` (its own analysis after the
        continuation failed).
    stats : Mapping
        Counts of each method, flagged designs, the determinant evaluations of the counts
        (shared grid, probes and refinements) and seconds.
    """

    eigenvalues: np.ndarray
    labels: np.ndarray
    certified: np.ndarray
    method: np.ndarray
    stats: Mapping

    def metric(self, name: str) -> np.ndarray:
        """A modal metric of every design (``<label>_frequency_hz`` or ``<label>_damping_ratio``).

        Parameters
        ----------
        name : str
            ``bounce_frequency_hz`` and the like; the label is the part before the
            first underscore, as in :data:`hiirs.sweep.metrics.MODAL_METRICS`.

        Returns
        -------
        numpy.ndarray of float, shape (n_design,)
            The first mode with that label, or of that base label (``"bounce (1)"``,
            :func:`~hiirs.modal.labels.base_label`); NaN for a design without one.
        """
        label, _, what = name.partition("_")
        if what not in ("frequency_hz", "damping_ratio"):
            raise ConfigError("metric", name, "<label>_frequency_hz or <label>_damping_ratio")
        hit = (self.labels == label) | (_base_labels(self.labels) == label)   # "bounce (1)" answers "bounce"
        first = np.argmax(hit, axis=1)
        has = hit.any(axis=1)
        lam = self.eigenvalues[np.arange(first.size), first]
        with np.errstate(all="ignore"):
            val = rad_to_hz(np.abs(lam)) if what == "frequency_hz" else -lam.real / np.abs(lam)
        return np.where(has, val, np.nan)


#: the base label of every entry of a label array
_base_labels = np.frompyfunc(base_label, 1, 1)


def _probe_weights(values, centre: int, mats, build_values, z) -> np.ndarray:
    """Per key: 1 + the number of grid intervals where one typical step changes the ratio fast."""
    steps = typical_steps(values)
    lo, hi = values.min(axis=0), values.max(axis=0)
    probes = [values[centre]]
    for k, h in enumerate(steps):
        row = values[centre].copy()
        row[k] = min(row[k] + h, hi[k]) if hi[k] - row[k] >= row[k] - lo[k] else max(row[k] - h, lo[k])
        probes.append(row)
    probes = np.asarray(probes)
    ph = grid_phases(mats, lambda rows: build_values(probes[rows]), probes.shape[0], z)
    r = ph[:, 1:] - ph[:, :1]
    bad = np.sum(~(np.abs(phase_steps(r, axis=0)) < STEP), axis=0)
    return 1.0 + bad.astype(float)


def _without_circuit(config, keys, values, region, tol, t0) -> ModalSweep:
    """A car without a circuit: its modes are the roots of a polynomial, solved per design."""
    res = [modal_analysis(design_system(config, keys, row), region, real_interval=None, tol=tol)
           for row in values]
    m = max(1, max(len(r.modes) for r in res))
    eig = np.full((len(res), m), np.nan + 0j)
    lab = np.full((len(res), m), "", dtype=object)
    for d, r in enumerate(res):
        eig[d, :len(r.modes)] = [mo.eigenvalue for mo in r.modes]
        lab[d, :len(r.modes)] = [mo.label for mo in r.modes]
    cert = np.array([r.certificate.holds for r in res])
    method = np.full(len(res), "anchor", dtype=object)
    for a in (eig, lab, cert, method):
        a.setflags(write=False)
    stats = {"designs": len(res), "anchors": len(res), "continued": 0, "re-solved": 0,
             "flagged": int(np.sum(~cert)), "evaluations": 0, "seconds": time.perf_counter() - t0}
    return ModalSweep(eig, lab, cert, method, MappingProxyType(stats))


@dataclass(eq=False)
class _Continuation:
    """A sweep's continuation state: every design's tracked eigenpairs, count and method."""

    config: object
    keys: tuple
    values: np.ndarray
    region: Rectangle
    tol: float
    hydraulic_threshold: float
    mats: SystemMatrices
    build: object                      # rows -> CoupledSystem with a design axis over them
    track_s: list                      # all eigenvalues of a design in the region
    track_v: list                      # their null vectors of the port block
    count: np.ndarray                  # established count (-1: unknown)
    method: np.ndarray

    @classmethod
    def start(cls, config, keys, values, region, tol, hydraulic_threshold, mats, build) -> _Continuation:
        nd = values.shape[0]
        return cls(config, tuple(keys), values, region, tol, hydraulic_threshold, mats, build, [None] * nd,
                   [None] * nd, np.full(nd, -1, dtype=int), np.empty(nd, dtype=object))

    def solve(self, d: int, how: str) -> None:
        """A design's own certified analysis; its eigenpairs start its children's Newton."""
        r = modal_analysis(design_system(self.config, self.keys, self.values[d]), self.region,
                           real_interval=None, tol=self.tol, hydraulic_threshold=self.hydraulic_threshold)
        found = tuple(r.modes) + tuple(r.hydraulic_modes)
        s = np.array([mo.eigenvalue for mo in found], dtype=complex)
        v = np.zeros((0, self.mats.n + self.mats.n_ports), dtype=complex)
        if s.size:  # the null vectors, the start of the children's Newton
            _, _, vh = np.linalg.svd(port_matrices(self.mats, self.build(np.full(s.size, d)), s[None, :])[0][0])
            v = np.conj(vh[:, -1, :])
        self.track_s[d], self.track_v[d] = s, v
        self.count[d] = sum(mo.multiplicity for mo in found) if r.certificate.holds else -1
        self.method[d] = how

    def continue_from(self, blk: np.ndarray, par: np.ndarray, target: np.ndarray) -> np.ndarray:
        """Newton from the parents' modes; accept where the found modes are ``target`` many."""
        m, q = self.track_s[par[0]].size, self.mats.n + self.mats.n_ports
        if m:
            sysb = self.build(blk)
            s0 = np.stack([self.track_s[p] for p in par], axis=1)
            v0 = np.stack([self.track_v[p] for p in par], axis=1)
            s, v, conv = newton(lambda x: port_matrices(self.mats, sysb, x)[0], s0, v0, self.tol)
            keep = found_modes(s, conv, self.region)
        else:
            s, v = np.zeros((0, blk.size), complex), np.zeros((0, blk.size, q), complex)
            keep = np.zeros((0, blk.size), bool)
        n_found = keep.sum(axis=0)
        ok = (target >= 0) & (n_found == target)
        for i in np.flatnonzero(ok):
            d = blk[i]
            self.track_s[d], self.track_v[d] = s[keep[:, i], i], v[keep[:, i], i, :]
            self.count[d], self.method[d] = int(n_found[i]), "continued"
        return ok

    def grouped(self, ds: np.ndarray, par: np.ndarray, target: np.ndarray) -> np.ndarray:
        """:meth:`continue_from` over blocks of designs whose parents track as many modes."""
        ok = np.zeros(ds.size, bool)
        m_of = np.array([self.track_s[p].size for p in par], dtype=int)
        for m in np.unique(m_of):
            sel = np.flatnonzero(m_of == m)
            for a in range(0, sel.size, BLOCK_DESIGNS):
                i = sel[a:a + BLOCK_DESIGNS]
                ok[i] = self.continue_from(ds[i], par[i], target[i])
        return ok

    def level(self, level: np.ndarray, parent: np.ndarray, near: np.ndarray, t: np.ndarray,
              phases: np.ndarray) -> int:
        """Continue one level of the tree from its parents; returns the count's evaluations."""
        par = parent[level]
        known = self.count[par] >= 0
        wind, resolved, spent = ratio_windings(self.mats, self.build, self.region, t, phases, level[known],
                                               par[known])
        target = np.full(level.size, -1, dtype=int)
        target[np.flatnonzero(known)[resolved]] = (self.count[par[known]] + wind)[resolved]
        ok = self.grouped(level, par, target)
        self._retry(level, par, near, target, ok)
        for i in np.flatnonzero(~ok):
            self.solve(int(level[i]), "re-solved")
        return spent

    def _retry(self, level: np.ndarray, par: np.ndarray, near: np.ndarray, target: np.ndarray,
               ok: np.ndarray) -> None:
        """A design whose count is known but whose parent lacked a mode (one was born, or
        Newton went astray): continue from a solved neighbour with that many modes (in place)."""
        retry = np.flatnonzero(~ok & (target >= 0))
        while retry.size:
            alt = np.full(retry.size, -1, dtype=int)
            for j, i in enumerate(retry):
                for nb in near[level[i]]:
                    if self.count[nb] == target[i] and self.track_s[nb].size == target[i] and nb != par[i]:
                        alt[j] = nb
                        break
            has = alt >= 0
            if has.any():
                got = self.grouped(level[retry[has]], alt[has], target[retry[has]])
                ok[retry[has][got]] = True
            left = retry[~ok[retry]]
            if left.size == 0:
                break
            self.solve(int(level[left[0]]), "re-solved")  # one own analysis, then retry the rest
            ok[left[0]] = True
            retry = left[1:]


def _vehicle_modes(cont: _Continuation, mechanics) -> tuple[np.ndarray, np.ndarray]:
    """Vehicle eigenvalues and labels of every design, as the solver forms them."""
    roles, positions = component_roles(mechanics), component_positions(mechanics)
    n, names = mechanics.n_dof, tuple(mechanics.dof_names)
    nd = len(cont.track_s)
    m_max = max(s.size for s in cont.track_s)
    eig = np.full((nd, max(m_max, 1)), np.nan + 0j)
    lab = np.full((nd, max(m_max, 1)), "", dtype=object)
    sizes = np.array([s.size for s in cont.track_s])
    for m in np.unique(sizes):
        ds = np.flatnonzero(sizes == m)
        if m == 0:
            continue
        for a in range(0, ds.size, BLOCK_DESIGNS):
            blk = ds[a:a + BLOCK_DESIGNS]
            s = np.stack([cont.track_s[d] for d in blk], axis=1)
            v = np.stack([cont.track_v[d] for d in blk], axis=1)
            sysb = cont.build(blk)
            fr = mechanical_fractions(cont.mats, sysb, s, v)
            # the shapes as the solver has them: the null vector of B(s) itself (the same
            # direction as the port block's displacements, but labels of near-tied modes,
            # e.g. a full car's wheel hops, follow the last bits of a shape)
            with np.errstate(all="ignore"):
                _, _, vh = np.linalg.svd(sysb.dynamic_stiffness(s))
            shapes = np.conj(vh[..., -1, :])
            mass, shares = label_inputs(sysb, s, shapes)
            for i, d in enumerate(blk):
                veh = np.flatnonzero(fr[:, i] >= cont.hydraulic_threshold)
                veh = veh[np.argsort(np.abs(s[veh, i]), kind="stable")]
                if veh.size == 0:
                    continue

                class _R:
                    eigenvalues, eigenvectors = s[veh, i], shapes[veh, i, :]

                modes = modes_from_result(_R, range(n), names, roles, positions,
                                          mass=mass if mass.ndim == 2 else mass[i], hydraulic_shares=shares[veh, i])
                eig[d, :veh.size] = [mo.eigenvalue for mo in modes]
                lab[d, :veh.size] = [mo.label for mo in modes]
    return eig, lab


def _check_sweep(keys, values: np.ndarray, n_grid) -> None:
    if values.ndim != 2 or values.shape[1] != len(keys) or values.shape[0] == 0:
        raise ConfigError("values", values.shape, f"(n_design >= 1, {len(keys)})")
    if isinstance(n_grid, bool) or not isinstance(n_grid, int) or n_grid < 8 or n_grid % 2:
        raise ConfigError("n_grid", n_grid, "an even number of intervals, at least 8")


def modal_sweep(config, keys, values, *, region: Rectangle = DEFAULT_MODAL_REGION,
                n_grid: int = DEFAULT_GRID, tol: float = 1e-10,
                hydraulic_threshold: float = DEFAULT_HYDRAULIC_THRESHOLD) -> ModalSweep:
    """Certified vehicle modes of every design: eigenvalues, labels and certification.

    Parameters
    ----------
    config : Config
        Base configuration (with a hydraulic circuit).
    keys : sequence of str
        Swept keys (:mod:`hiirs.sweep.keys`).
    values : array_like, shape (n_design, len(keys))
        SI values.
    region : Rectangle, optional
        Modal region; default the solver's.
    n_grid : int, optional
        Intervals of the shared boundary grid; default :data:`DEFAULT_GRID`.
    tol : float, optional
        Residual tolerance of the eigenvalues; default 1e-10 (the solver's).
    hydraulic_threshold : float, optional
        Mechanical fraction below which a mode is hydraulic; default the solver's.

    Returns
    -------
    ModalSweep
    """
    t0 = time.perf_counter()
    values = np.asarray(values, dtype=float)
    _check_sweep(keys, values, n_grid)
    nd = values.shape[0]
    u = unit_coordinates(values)
    centre = int(np.argmin(np.sum((u - u.mean(axis=0)) ** 2, axis=1)))
    base = design_system(config, keys, values[centre])
    if base.network is None:
        return _without_circuit(config, keys, values, region, tol, t0)
    mats = SystemMatrices(base)

    def build_values(v):
        return build_batch(config, keys, v).system

    def build(rows):
        return build_values(values[rows])

    t = np.linspace(0.0, 1.0, n_grid + 1)
    z = region.boundary(t)
    weights = _probe_weights(values, centre, mats, build_values, z)
    roots, levels, parent, near = visit_order(values, weights)
    phases = grid_phases(mats, build, nd, z)
    evals = phases.size + (n_grid + 1) * (len(keys) + 1)
    cont = _Continuation.start(config, keys, values, region, tol, hydraulic_threshold, mats, build)
    for r0 in roots:
        cont.solve(int(r0), "anchor")
    for level in levels:
        evals += cont.level(level, parent, near, t, phases)
    eig, lab = _vehicle_modes(cont, base.mechanics)
    certified, method = cont.count >= 0, cont.method
    for a in (eig, lab, certified, method):
        a.setflags(write=False)
    stats = {"designs": nd, "anchors": int(np.sum(method == "anchor")),
             "continued": int(np.sum(method == "continued")),
             "re-solved": int(np.sum(method == "re-solved")), "flagged": int(np.sum(~certified)),
             "evaluations": int(evals), "seconds": time.perf_counter() - t0}
    return ModalSweep(eig, lab, certified, method, MappingProxyType(stats))
