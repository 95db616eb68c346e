"""Mode counts of many designs from a certified neighbour: the winding of a ratio of determinants.

The number of eigenvalues of a design inside the modal region is the winding number of
its scaled augmented determinant ``f_d`` (:class:`hiirs.modal.evaluator.SystemMatrices`)
on the region's boundary (the argument principle; the determinant has no poles inside
the region, its singular points lie on the real axis). For two neighbouring designs

    wind(f_d) = wind(f_p) + wind(f_d / f_p),

and while ``f_d`` alone winds quickly near the real-axis zeros and poles below the bottom
edge (several thousand boundary points for one design), the ratio of two neighbours
varies slowly: its zeros and poles come in close pairs. The ratio's winding is taken from
the phases ``arg f_d - arg f_p`` on a boundary grid shared by every design, refined
interval by interval (for that pair of designs only) until every phase step is below
:data:`STEP` (pi/8, half the single-design acceptance threshold, in place of its
verification bisection). A pair whose steps do not resolve within :data:`MAX_DEPTH`
bisections, or where a determinant is not finite, is reported unresolved, and the caller
counts that design another way.

Like the single-design count this is exact up to the sampling of the phase, not a proof
(for a proof see :mod:`hiirs.modal.rigorous`).
"""

from __future__ import annotations

import math

import numpy as np

from hiirs.modal.evaluator import SystemMatrices
from hiirs.modal.region import Rectangle
from hiirs.numerics.phase import det_phase, wrap_phase

__all__ = ["STEP", "MAX_DEPTH", "port_matrices", "design_phases", "grid_phases", "ratio_windings"]

#: Largest accepted phase step of the ratio between two boundary samples, rad (each
#: accepted step is checked at its midpoint as well).
STEP = math.pi / 8
#: Bisections of one interval before its pair is reported unresolved.
MAX_DEPTH = 14
#: Complex entries of the largest block matrix formed at once (bounds the memory).
BLOCK_ENTRIES = 2_000_000


def port_matrices(mats: SystemMatrices, system, s: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    """Scaled augmented matrices (internal nodes eliminated) of each design at its own points.

    Parameters
    ----------
    mats : SystemMatrices
        Of one design of the batch (its scalings, positive constants: they change
        neither the eigenvalues nor the phase of the determinant).
    system : CoupledSystem
        With a design axis of length ``nd`` (a :class:`hiirs.sweep.batch.DesignBatch`'s).
    s : numpy.ndarray of complex, shape (k, nd)
        Points, column ``d`` for design ``d``.

    Returns
    -------
    blocks : numpy.ndarray of complex, shape (k, nd, n+p, n+p)
        :meth:`hiirs.modal.evaluator.SystemMatrices.port_block`; singular exactly at the
        eigenvalues, with no pole where ``Y_port`` is singular (unlike ``B(s)``).
    log_pivots : numpy.ndarray of complex, shape (k, nd)
        Log of the eliminated pivots (the rest of ``log det A``).
    """
    s = np.asarray(s, dtype=complex)
    with np.errstate(all="ignore"):
        mech = system.mechanics.dynamic_stiffness(s)
        red = system.plan.run(s)
        blk = mats.port_block(s, mech, red.port_admittance, w=system.displacement_map)
        return blk, red.log_pivots


def design_phases(mats: SystemMatrices, system, s: np.ndarray) -> np.ndarray:
    """Phase of the scaled augmented determinant of each design at its own points.

    Parameters
    ----------
    mats : SystemMatrices
    system : CoupledSystem
        With a design axis of length ``nd``.
    s : numpy.ndarray of complex, shape (k, nd)

    Returns
    -------
    numpy.ndarray of float, shape (k, nd)
        ``arg det`` modulo ``2 pi``; NaN where the determinant is zero or not finite.
    """
    blk, logpiv = port_matrices(mats, system, s)
    return det_phase(blk, logpiv)


def _blocked(mats: SystemMatrices, build, rows: np.ndarray, s: np.ndarray) -> np.ndarray:
    """:func:`design_phases` of designs ``rows`` (built by ``build(rows)``) at ``s`` (k, len(rows))."""
    size = (mats.n + mats.n_ports) ** 2 + mats.n_nodes ** 2
    per = max(1, BLOCK_ENTRIES // max(1, s.shape[0] * size))
    out = np.empty(s.shape, dtype=float)
    for a in range(0, rows.size, per):
        sl = slice(a, a + per)
        out[:, sl] = design_phases(mats, build(rows[sl]), s[:, sl])
    return out


def grid_phases(mats: SystemMatrices, build, n_design: int, z: np.ndarray) -> np.ndarray:
    """Phases of every design at the same boundary points.

    Parameters
    ----------
    mats : SystemMatrices
    build : callable
        ``rows (int array) -> CoupledSystem`` with a design axis over those designs.
    n_design : int
    z : numpy.ndarray of complex, shape (k,)

    Returns
    -------
    numpy.ndarray of float, shape (k, n_design)
    """
    rows = np.arange(n_design)
    return _blocked(mats, build, rows, np.broadcast_to(z[:, None], (z.size, n_design)))


def ratio_windings(mats: SystemMatrices, build, region: Rectangle, t: np.ndarray,
                   phases: np.ndarray, child: np.ndarray, parent: np.ndarray,
                   *, max_evaluations: int = 2_000_000) -> tuple[np.ndarray, np.ndarray, int]:
    """Winding numbers of ``f_child / f_parent`` on the region's boundary.

    An interval of the grid is accepted when the ratio's phase steps over both its
    halves are below :data:`STEP` (every accepted step is thus checked at its midpoint,
    as the single-design count verifies its grid by one more bisection); otherwise each
    half is bisected in turn, for that pair of designs only.

    Parameters
    ----------
    mats : SystemMatrices
    build : callable
        ``rows -> CoupledSystem`` with a design axis over those designs.
    region : Rectangle
    t : numpy.ndarray of float, shape (2 k + 1,)
        The shared grid of boundary parameters, from 0 to 1 (closed contour); an even
        number of intervals, taken in pairs.
    phases : numpy.ndarray, shape (2 k + 1, n_design)
        :func:`grid_phases` of every design on ``t``.
    child, parent : numpy.ndarray of int, shape (m,)
        Design pairs.
    max_evaluations : int, optional
        Budget of determinant evaluations for the refinement (pairs still unresolved
        when it runs out are reported so); default 2 000 000.

    Returns
    -------
    winding : numpy.ndarray of int, shape (m,)
        ``wind(f_child) - wind(f_parent)``; meaningful where ``resolved``.
    resolved : numpy.ndarray of bool, shape (m,)
    evaluations : int
        Determinant evaluations spent on the refinement.
    """
    if (t.size - 1) % 2:
        raise ValueError("the shared grid needs an even number of intervals")
    child, parent = np.asarray(child, dtype=int), np.asarray(parent, dtype=int)
    r = wrap_phase(phases[:, child] - phases[:, parent])              # (2k+1, m)
    resolved = np.all(np.isfinite(r), axis=0)
    h1, h2 = wrap_phase(r[1::2] - r[0:-1:2]), wrap_phase(r[2::2] - r[1::2])
    good = (np.abs(h1) < STEP) & (np.abs(h2) < STEP)              # NaN -> not good
    total = np.where(good, h1 + h2, 0.0).sum(axis=0)
    # open intervals (each half of a rejected one): pair, ends, ratio phase at the ends
    i, j = np.nonzero(~good & resolved[None, :])
    j = np.concatenate([j, j])
    tl = np.concatenate([t[2 * i], t[2 * i + 1]])
    tr = np.concatenate([t[2 * i + 1], t[2 * i + 2]])
    rl = np.concatenate([r[2 * i, j[:i.size]], r[2 * i + 1, j[:i.size]]])
    rr = np.concatenate([r[2 * i + 1, j[:i.size]], r[2 * i + 2, j[:i.size]]])
    spent = 0
    for _ in range(MAX_DEPTH):
        if j.size == 0:
            break
        if spent + 2 * j.size > max_evaluations:
            break
        tm = 0.5 * (tl + tr)
        zm = region.boundary(tm)[None, :]
        rows = np.concatenate([child[j], parent[j]])
        ph = _blocked(mats, build, rows, np.concatenate([zm, zm], axis=1))[0]
        spent += rows.size
        rm = wrap_phase(ph[:j.size] - ph[j.size:])
        resolved[j[~np.isfinite(rm)]] = False
        keep = resolved[j]
        j, tl, tr, rl, rr, tm, rm = (a[keep] for a in (j, tl, tr, rl, rr, tm, rm))
        a, b = wrap_phase(rm - rl), wrap_phase(rr - rm)
        ok = (np.abs(a) < STEP) & (np.abs(b) < STEP)
        np.add.at(total, j[ok], (a + b)[ok])
        j, tl, tr, rl, rr, tm, rm = (x[~ok] for x in (j, tl, tr, rl, rr, tm, rm))
        j = np.concatenate([j, j])
        tl, tr = np.concatenate([tl, tm]), np.concatenate([tm, tr])
        rl, rr = np.concatenate([rl, rm]), np.concatenate([rm, rr])
    resolved[np.unique(j)] = False
    return np.rint(total / (2.0 * np.pi)).astype(int), resolved, spent
