"""Benchmark: batched sweep metrics vs a scalar loop over designs and frequencies.

10 000 designs (high- and low-pressure accumulator mean pressures, motor load
resistance) × 512 frequencies, metrics heave_acc_rms, roll_acc_rms and harvested_power on a Class B road
at 72 km/h. The scalar loop (one frequency_response per design and frequency, 2x2
quadratic forms by hand, trapezoidal sums) runs on a subset and is extrapolated per
point. Prints points per second, the ratio, the peak memory, the cost at 1x, 4x, 16x a
base size, and the same sweep through the chunked runner on every core.

Run: .venv/bin/python bench/bench_sweep.py [--designs 10000] [--freqs 512]
"""

from __future__ import annotations

import argparse
import os
import resource
import tempfile
import time
import tracemalloc
from pathlib import Path

import numpy as np

from hiirs.config import build_system, load_config, with_overrides
from hiirs.road.coherence import input_psd_matrix
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.numerics.grid import FrequencyGrid
from hiirs.road.speed import kmh_to_ms
from hiirs.sweep import evaluate_designs
from hiirs.sweep.runner import run_sweep
from hiirs.sweep.spec import RoadCase, parse_spec
from hiirs.system import frequency_response

KEYS = ["components.ha.mean_pressure", "components.la.mean_pressure",
        "components.motor.load_resistance"]
METRICS = ["heave_acc_rms", "roll_acc_rms", "harvested_power"]
ROAD = RoadCase("B", 72.0)


def designs(n: int, seed: int = 0) -> np.ndarray:
    rng = np.random.default_rng(seed)
    return np.column_stack([np.exp(rng.uniform(np.log(1e6), np.log(4e6), n)),
                            np.exp(rng.uniform(np.log(1e5), np.log(6e5), n)),
                            np.exp(rng.uniform(np.log(2.0), np.log(50.0), n))])


def scalar_loop(cfg, values: np.ndarray, f: np.ndarray, band) -> dict[str, np.ndarray]:
    """Per design and per frequency: one FRF at one s, then the metrics by hand."""
    coh = coherence_model(cfg.road)
    spec = road_spectrum(cfg.road, ROAD.road_class)
    psd = input_psd_matrix(spec, coh, kmh_to_ms(ROAD.speed_kmh), f)
    out = {m: np.empty(values.shape[0]) for m in METRICS}
    for d, row in enumerate(values):
        system = build_system(with_overrides(cfg, [f"{k}={float(v)!r}" for k, v in zip(KEYS, row)]))
        motors = [(k, b.element) for k, b in enumerate(system.network.branches)
                  if type(b.element).__name__ == "MotorGenerator"]
        pb, pr, pw = np.empty(f.size), np.empty(f.size), np.empty(f.size)
        for i, fi in enumerate(f):
            s = 2j * np.pi * fi
            r = frequency_response(system, np.array([s]))
            hb = r.displacement[0, system.mechanics.role_index("heave")] * s ** 2
            hr = r.displacement[0, system.mechanics.role_index("roll")] * s ** 2
            S = psd[i]
            pb[i] = (hb.conj() @ S @ hb).real
            pr[i] = (hr.conj() @ S @ hr).real
            tot = 0.0
            for k, el in motors:
                q = r.branch_inlet_flow[0, k]
                tot += el.load_resistance * (el.flow_to_speed * el.speed_to_current) ** 2 * (q.conj() @ S @ q).real
            pw[i] = tot
        out["heave_acc_rms"][d] = np.sqrt(np.trapezoid(pb, f))
        out["roll_acc_rms"][d] = np.sqrt(np.trapezoid(pr, f))
        out["harvested_power"][d] = np.trapezoid(pw, f)
    return out


def batched(cfg, values, n_freq, band):
    return evaluate_designs(cfg, KEYS, values, METRICS, (ROAD,), n_freq=n_freq, band=band)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=10_000)
    ap.add_argument("--freqs", type=int, default=512)
    ap.add_argument("--loop-designs", type=int, default=2)
    ap.add_argument("--skip-runner", action="store_true")
    a = ap.parse_args()
    cfg = load_config()
    band = cfg.analysis.band
    nd, nf = a.designs, a.freqs
    f = FrequencyGrid.from_band(band, nf).f
    values = designs(nd)

    # scalar loop on a subset
    sub = values[: a.loop_designs]
    t = time.perf_counter()
    ref = scalar_loop(cfg, sub, f, band)
    t_loop = time.perf_counter() - t
    loop_pps = sub.shape[0] * nf / t_loop
    print(f"scalar loop: {sub.shape[0]} designs x {nf} freqs in {t_loop:.2f} s "
          f"= {loop_pps:,.0f} points/s ({1e3 / loop_pps:.3f} ms/point)")

    # batched, one process, full size, with peak memory
    t = time.perf_counter()
    cols = batched(cfg, values, nf, band)
    t_vec = time.perf_counter() - t
    # allocations traced on a tenth of the designs (tracing slows numpy down; the
    # working set is bounded by the block size, not by the number of designs)
    tracemalloc.start()
    batched(cfg, values[: max(1, nd // 10)], nf, band)
    _, peak = tracemalloc.get_traced_memory()
    tracemalloc.stop()
    vec_pps = nd * nf / t_vec
    rss = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024  # KiB -> MiB on Linux
    print(f"batched (1 process): {nd} designs x {nf} freqs = {nd * nf:,} points in {t_vec:.2f} s "
          f"= {vec_pps:,.0f} points/s")
    print(f"speed-up vs scalar loop: {vec_pps / loop_pps:,.0f}x (extrapolated per point)")
    print(f"peak memory: numpy/python allocations {peak / 2**20:.0f} MiB (tracemalloc, {max(1, nd // 10)} designs), "
          f"process max RSS {rss:.0f} MiB")
    rel = max(float(np.max(np.abs(cols[m][: sub.shape[0]] - ref[m]) / np.abs(ref[m]))) for m in METRICS)
    print(f"agreement batched vs loop on the subset: max relative difference {rel:.1e}")

    # linearity in designs x frequencies
    base_d, base_f = 64, 128
    print("cost vs size (one process):")
    for mult, (dd, ff) in ((1, (base_d, base_f)), (4, (base_d * 2, base_f * 2)), (16, (base_d * 4, base_f * 4))):
        v = designs(dd, seed=1)
        best = np.inf
        for _ in range(2):
            t = time.perf_counter()
            batched(cfg, v, ff, band)
            best = min(best, time.perf_counter() - t)
        print(f"  {mult:2d}x: {dd:4d} designs x {ff:4d} freqs = {dd * ff:8,d} points  {best:7.3f} s  "
              f"{1e6 * best / (dd * ff):6.2f} us/point")

    if not a.skip_runner:
        tree = {"parameters": [
            {"key": KEYS[0], "low": 1e6, "high": 4e6, "scale": "log"},
            {"key": KEYS[1], "low": 1e5, "high": 6e5, "scale": "log"},
            {"key": KEYS[2], "low": 2.0, "high": 50.0, "scale": "log"}],
            "sampling": {"method": "sobol", "n": nd, "seed": 1},
            "metrics": {"names": METRICS, "roads": [{"class": "B", "speed_kmh": 72}], "n_freq": nf},
            "output": {"chunk_size": 500}}
        with tempfile.TemporaryDirectory() as tmp:
            spec = parse_spec(tree, base_dir=tmp, config=cfg)
            t = time.perf_counter()
            res = run_sweep(spec, out=Path(tmp) / "bench.csv", quiet=True)
            dt = time.perf_counter() - t
        print(f"runner ({res.backend}, {os.cpu_count()} cores, chunks of 500): {nd} designs in {dt:.1f} s "
              f"= {nd / dt:,.0f} designs/s = {nd * nf / dt:,.0f} points/s "
              f"({nd * nf / dt / loop_pps:,.0f}x the scalar loop)")


if __name__ == "__main__":
    main()
