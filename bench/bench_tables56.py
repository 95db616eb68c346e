"""Timing of the whole Table 5 + Table 6 computation, vectorised vs. a scalar loop.

Run: ``python bench/bench_tables56.py``. Two suspensions x two road classes x three
speeds on a 4000-point log grid over the analysis band.  The vectorised path is
:func:`hiirs.analysis.comparison.compare` (one FRF evaluation per car, every output,
PSD peaks, weighted RMS); the reference evaluates the FRF one frequency at a time,
forms each 2x2 input matrix and quadratic form per frequency and accumulates the
trapezoidal band integral in Python.  Prints the best of ``REPEATS`` wall times of
the vectorised path, one timing of the loop, their ratio and the largest relative
difference of the RMS values (targets: ratio >= 50, vectorised < 1 s).
"""

from __future__ import annotations

import math
import time

import numpy as np

from hiirs.analysis.comparison import compare
from hiirs import defaults
from hiirs.numerics.grid import FrequencyGrid, union_band
from hiirs.road.speed import kmh_to_ms
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.config import build_system, build_traditional, load_config
from hiirs.system import frequency_response

REPEATS = 3
POINTS = 4000
CLASSES = ("B", "C")
SPEEDS_KMH = (36.0, 72.0, 108.0)


def scalar_loop(cfg, f):
    """RMS bounce / roll acceleration of every case, one frequency at a time."""
    lo, hi = cfg.analysis.band
    coh = coherence_model(cfg.road)
    spectra = {c: road_spectrum(cfg.road, c) for c in CLASSES}
    systems = {"hiirs": build_system(cfg), "traditional": build_traditional(cfg)}
    cases = [(s, c, v) for s in systems for c in CLASSES for v in SPEEDS_KMH]
    acc = {k: [0.0, 0.0] for k in cases}
    prev = {}
    for fk in f:
        s = 2j * math.pi * fk
        h = {}
        for name, system in systems.items():
            r = frequency_response(system, np.array([s]))
            h[name] = (r.displacement[0, system.mechanics.role_index("heave")] * s ** 2,
                       r.displacement[0, system.mechanics.role_index("roll")] * s ** 2)
        for key in cases:
            name, cls, v = key
            u = kmh_to_ms(v)
            sd = float(spectra[cls].spatial_psd(fk / u)) / u
            g = float(coh.coherence(np.array(fk / u)))
            smat = np.array([[sd, g * sd], [g * sd, sd]])
            vals = [float(np.real(np.conj(hh) @ smat @ hh)) for hh in h[name]]
            if key in prev and lo <= prev[key][0] and fk <= hi:
                f0, v0 = prev[key]
                for i in range(2):
                    acc[key][i] += 0.5 * (v0[i] + vals[i]) * (fk - f0)
            prev[key] = (fk, vals)
    return {k: (math.sqrt(a[0]), math.sqrt(a[1])) for k, a in acc.items()}


def main() -> int:
    cfg = load_config()
    f = FrequencyGrid.from_band(union_band(cfg.analysis.band, defaults.get("road.peak_band")), POINTS).f
    assert f[0] == cfg.analysis.band[0] and f[-1] == cfg.analysis.band[1]
    times = []
    for _ in range(REPEATS):
        t0 = time.perf_counter()
        comp = compare(cfg, CLASSES, SPEEDS_KMH, f)
        times.append(time.perf_counter() - t0)
    t_vec = min(times)
    t0 = time.perf_counter()
    ref = scalar_loop(cfg, f)
    t_loop = time.perf_counter() - t0
    worst = 0.0
    for key, (b, r) in ref.items():
        resp = comp.responses[key]
        worst = max(worst, abs(resp.heave_acc_rms / b - 1), abs(resp.roll_acc_rms / r - 1))
    ratio = t_loop / t_vec
    print(f"Tables 5+6: 2 suspensions x {len(CLASSES)} classes x {len(SPEEDS_KMH)} speeds, {f.size} frequencies")
    print(f"vectorised (best of {REPEATS}): {t_vec * 1e3:8.1f} ms")
    print(f"scalar loop:                {t_loop * 1e3:8.1f} ms")
    print(f"speed-up: {ratio:.0f}x (target >= 50x); vectorised under 1 s: {t_vec < 1.0}")
    print(f"largest relative RMS difference: {worst:.2e}")
    ok = worst < 1e-9 and t_vec < 1.0 and ratio >= 50
    print("OK" if ok else "TARGET MISSED")
    return 0 if ok else 1


if __name__ == "__main__":
    raise SystemExit(main())
