"""Rigorous (ball-arithmetic) certificate of the preset's modes.

Run: ``python bench/bench_rigorous.py`` (needs python-flint, ``pip install hiirs[rigorous]``).
Prints the wall time of the proof (target: under 30 s), the proven count, the number of
contour pieces, the radius of every enclosure and whether it contains the adaptive
solver's eigenvalue (target: 4 eigenvalues, radii below 1e-8). Then the same proof as
``hiirs modes --rigorous`` runs it, the small squares on a worker process while the contour
is counted here: its wall time, the ratio to the first (the baseline, this process) and
whether the two proofs are the same.
"""

from __future__ import annotations

import time

from hiirs.config import build_system, load_config
from hiirs.modal import modal_analysis
from hiirs.modal.rigorous import rigorous_certificate
from hiirs.numerics.parallel import stop_pool, worker_pool


def main() -> None:
    system = build_system(load_config())
    res = modal_analysis(system)
    t = time.perf_counter()
    proof = rigorous_certificate(system, res.certificate.contour, res.eigenvalues,
                                 [r.s for r in res.real_eigenvalues])
    seconds = time.perf_counter() - t
    rg = proof.region
    print(f"rigorous certificate: {seconds:.1f} s (target < 30 s), {'PROVEN' if proof.holds else 'NOT PROVEN'}; "
          f"count {rg.count} in the region from {rg.pieces} contour pieces, "
          f"winding in [{rg.winding_enclosure[0]:.4f}, {rg.winding_enclosure[1]:.4f}]")
    for e, m in zip(proof.enclosures, res.modes):
        print(f"  {m.label:<24} |s - ({e.center.real:.12f}{e.center.imag:+.12f}i)| <= {e.radius:.2e}: "
              f"{e.note}; contains the adaptive eigenvalue: {abs(e.center - m.eigenvalue) <= e.radius}")
    n_real = sum(e.proven for e in proof.real_enclosures)
    print(f"  real eigenvalues enclosed: {n_real} of {len(proof.real_enclosures)}")
    print(f"note: {proof.note}")
    pool = worker_pool(2, ["hiirs.modal.rigorous"])
    try:
        t = time.perf_counter()
        spread = rigorous_certificate(system, res.certificate.contour, res.eigenvalues,
                                      [r.s for r in res.real_eigenvalues], executor=pool)
        spread_s = time.perf_counter() - t
    finally:
        stop_pool(pool)
    same = ({k: v for k, v in spread.to_dict().items() if k != "seconds"}
            == {k: v for k, v in proof.to_dict().items() if k != "seconds"})
    print(f"squares on a worker process: {spread_s:.1f} s, {seconds / spread_s:.2f}x the proof in this process; "
          f"the same proof: {same}")


if __name__ == "__main__":
    main()
