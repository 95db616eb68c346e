"""Certified modal solver against the paper's Nelder-Mead |det| search, on the preset.

Run: ``python bench/bench_modes.py``. Prints the best of ``REPEATS`` wall times of

* ``modal_analysis`` (complex modes only, and with the real-axis search),
* the unoptimised route (``solve_nep`` on ``CoupledSystem.augmented_matrix``),
* the baseline of the paper (section 3.1): ``scipy.optimize.minimize(method="Nelder-Mead")``
  on ``|det(A(s) - sI)| = |det B(s)| / det M`` (the paper's objective) from a grid of
  starting points across the modal region, then the paper's "test" step: converged points
  are de-duplicated and accepted where the smallest singular value of ``B(s)`` is small,

and how many of the certified modes each one found.
"""

from __future__ import annotations

import time

import numpy as np
from scipy.optimize import minimize

from hiirs.config import build_system, load_config
from hiirs.modal import DEFAULT_MODAL_REGION, modal_analysis, solve_nep

REPEATS = 3
#: starting grid of the baseline (Re x Im)
GRID = (6, 6)
#: accept a converged point if sigma_min(B) / ||B|| is below this
ACCEPT = 1e-6
#: two points are one root if closer than this (relative)
DEDUP = 1e-4


def best(fn, repeats=REPEATS):
    times, out = [], None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        times.append(time.perf_counter() - t)
    return min(times), out


def nelder_mead(system, region=DEFAULT_MODAL_REGION):
    det_m = float(np.linalg.det(system.mechanics.mass))

    def objective(x, scale):
        b = system.dynamic_stiffness(np.array([complex(x[0], x[1])]))[0]
        v = abs(np.linalg.det(b)) / det_m / scale
        return v if np.isfinite(v) else 1e300

    res_r = np.linspace(region.re_min, region.re_max, GRID[0] + 2)[1:-1]
    res_i = np.linspace(region.im_min, region.im_max, GRID[1] + 2)[1:-1]
    found = []
    n_eval = 0
    for x0 in ((a, b) for a in res_r for b in res_i):
        # objective scaled to 1 at the start, so that fatol is relative
        scale = objective(x0, 1.0)
        r = minimize(objective, x0, args=(scale,), method="Nelder-Mead",
                     options={"xatol": 1e-6, "fatol": 1e-6, "maxiter": 1000})
        n_eval += r.nfev
        s = complex(r.x[0], r.x[1])
        if not region.contains(s):
            continue
        if all(abs(s - t) > DEDUP * max(abs(t), 1.0) for t in found):
            found.append(s)
    # test step: smallest singular value of the fixed matrix
    accepted = []
    for s in found:
        sv = np.linalg.svd(system.dynamic_stiffness(np.array([s]))[0], compute_uv=False)
        if sv[-1] / sv[0] < ACCEPT:
            accepted.append(s)
    return np.array(accepted), n_eval, len(found)


def matched(found, reference, rtol=1e-4):
    return sum(1 for z in reference if found.size and np.min(np.abs(found - z)) <= rtol * abs(z))


def main() -> None:
    system = build_system(load_config())
    t_modes, res = best(lambda: modal_analysis(system, real_interval=None))
    t_full, full = best(lambda: modal_analysis(system))
    t_old, old = best(lambda: solve_nep(system.augmented_matrix, DEFAULT_MODAL_REGION))
    t_nm, (nm, n_eval, n_conv) = best(lambda: nelder_mead(system), repeats=1)
    ref = res.eigenvalues
    print(f"certified solver (complex modes): {t_modes * 1e3:7.1f} ms, {len(res.modes)} modes, "
          f"certificate {'holds' if res.holds else 'FAILS'} ({res.certificate.found}/{res.certificate.expected})")
    print(f"  + real-axis search:              {t_full * 1e3:7.1f} ms, {len(full.real_eigenvalues)} real eigenvalues")
    print(f"unoptimised solve_nep(augmented): {t_old * 1e3:7.1f} ms, {old.eigenvalues.size} eigenvalues, "
          f"{old.n_evaluations} evaluations")
    print(f"Nelder-Mead baseline ({GRID[0]}x{GRID[1]} starts): {t_nm * 1e3:7.1f} ms, {n_eval} evaluations, "
          f"{n_conv} distinct points, {nm.size} accepted, {matched(nm, ref)} of {ref.size} modes found")
    print(f"time ratio baseline / solver: {t_nm / t_modes:.1f}x (with real axis {t_nm / t_full:.1f}x); "
          f"speed-up over the unoptimised solve: {t_old / t_modes:.1f}x")
    for z in ref:
        d = np.min(np.abs(nm - z)) / abs(z) if nm.size else np.inf
        print(f"  mode {z.real:9.4f}{z.imag:+9.4f}i   nearest Nelder-Mead point: relative distance {d:.1e}")
    try:
        import flint  # noqa: F401
    except ModuleNotFoundError:
        print("rigorous certificate: skipped (python-flint not installed: pip install 'hiirs[rigorous]')")
        return
    t_rig, rig = best(lambda: modal_analysis(system, rigorous=True), repeats=1)
    print(f"rigorous certificate (ball arithmetic, incl. the adaptive solve): {t_rig:.1f} s, "
          f"{'PROVEN' if rig.rigorous.holds else 'NOT PROVEN'}: {rig.rigorous.region.count} eigenvalues, "
          f"largest enclosure radius {max(e.radius for e in rig.rigorous.enclosures):.1e}")


if __name__ == "__main__":
    main()
