"""Vectorised versus per-frequency frequency response of the paper system.

Run: ``python bench/bench_frf.py`` (or ``make bench``). Builds the HIIRS half car of the
built-in preset (``load_config()`` + ``build_system``), evaluates ``frequency_response``
on ``N_FREQ`` frequencies in one call and, in the same run, one frequency per call on an
evenly spread subset of ``N_LOOP`` of them; the loop time is extrapolated to ``N_FREQ``
(the subset is said in the output). Prints both timings, the speed ratio against the
target, the peak memory of the vectorised call (tracemalloc) and the largest relative
difference between the two results. Exits with status 1 if they differ by more than
``RTOL``.
"""

from __future__ import annotations

import sys
import time
import tracemalloc

import numpy as np

from hiirs.config import build_system, load_config
from hiirs.system import frequency_response

N_FREQ = 10_000
N_LOOP = 500
REPEATS = 3
RTOL = 1e-10
TARGET_RATIO = 60.0


def _rel_diff(a: np.ndarray, b: np.ndarray) -> float:
    """Largest difference per frequency relative to the size of that frequency's block."""
    a = a.reshape(a.shape[0], -1)
    b = b.reshape(b.shape[0], -1)
    scale = np.max(np.abs(b), axis=1)
    scale[scale == 0] = 1.0
    return float(np.max(np.max(np.abs(a - b), axis=1) / scale))


def main() -> int:
    system = build_system(load_config())
    f = np.geomspace(0.1, 100.0, N_FREQ)
    s = 2j * np.pi * f

    frequency_response(system, s[:10])  # warm up imports and caches
    t_vec = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        full = frequency_response(system, s)
        t_vec.append(time.perf_counter() - t0)
    tracemalloc.start()
    frequency_response(system, s)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()

    idx = np.unique(np.linspace(0, N_FREQ - 1, N_LOOP).round().astype(int))
    t_loop = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        singles = [frequency_response(system, s[k]) for k in idx]
        t_loop.append(time.perf_counter() - t0)
    disp = np.concatenate([r.displacement for r in singles])
    pres = np.concatenate([r.node_pressure for r in singles])
    flow = np.concatenate([r.branch_inlet_flow for r in singles])
    err = max(_rel_diff(disp, full.displacement[idx]), _rel_diff(pres, full.node_pressure[idx]),
              _rel_diff(flow, full.branch_inlet_flow[idx]))

    tv = min(t_vec)
    per_point = min(t_loop) / idx.size
    t_loop_full = per_point * N_FREQ
    ratio = t_loop_full / tv
    print(f"paper system: {system.mechanics.n_dof} DOF, {len(system.network.all_nodes)} nodes, "
          f"{len(system.network.branches)} branches, {len(system.network.shunts)} shunts")
    print(f"vectorised : {N_FREQ} frequencies in {tv * 1e3:.1f} ms "
          f"({tv / N_FREQ * 1e6:.1f} us/frequency; best of {REPEATS})")
    print(f"loop       : {per_point * 1e3:.3f} ms/frequency measured on {idx.size} of the "
          f"{N_FREQ} frequencies, extrapolated to {t_loop_full:.2f} s for all {N_FREQ}")
    print(f"speed ratio: {ratio:.1f}x (target >= {TARGET_RATIO:.0f}x: "
          f"{'met' if ratio >= TARGET_RATIO else 'NOT met'})")
    print(f"peak memory: {peak / 2**20:.1f} MiB traced during the vectorised call")
    print(f"agreement  : max relative difference {err:.2e} (tolerance {RTOL:g}) on "
          f"displacements, node pressures and branch flows")
    if not err <= RTOL:
        print("FAIL: vectorised and per-frequency results disagree", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())
