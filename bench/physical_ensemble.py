"""The simulation ensemble of ``physical_hiirs`` on the six roads: the surrogate's reference.

Run: ``python bench/physical_ensemble.py [--seeds N] [--duration S] [--out PATH]``
(default: 8 seeds, 30 s compared, ``tests/data/physical_ensemble.json``).

For every road of the validity table (:mod:`hiirs.analysis.validity`: ISO 8608 Class B
and C at 36, 72 and 108 km/h) the nonlinear simulation of the charged preset is run
exactly as ``hiirs validate-linear --seeds N`` runs it (the road synthesised with seeds
1 … N over ``warmup + duration``, started from the charged operating point, the first
``warmup`` = 2 s left out, ``rtol = atol = 1e-4``, 1 ms output step), but with the
compiled engine (``RadauIIA-numba``, the same steps as the default integrator). Of
each run it keeps the compared quantities (mean harvested power, band RMS heave and
roll accelerations, the mean pressure of every node) and, for the rectifier legs,
each valve's mean flow, the node flow's σ and ``E[q⁺]/σ_q``, and the fraction of time
the node is more than 20 kPa inside the dead band. The file holds every seed's value
and each quantity's mean with its Student t 95 % half-width
(:func:`hiirs.analysis.ensemble.ensemble`). It is rewritten (atomically) after every
road, so an interrupted run keeps the finished roads.
"""

from __future__ import annotations

import argparse
import datetime
import json
import platform
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

import hiirs
from hiirs.analysis.ensemble import ensemble, ensemble_document, summary_values
from hiirs.analysis.time_summary import summarize
from hiirs.analysis.validity import CLASSES, SPEEDS_KMH
from hiirs.config import build_model, load_config
from hiirs.output.files import atomic_write_text, json_default
from hiirs.road.settings import coherence_model, road_spectrum
from hiirs.road.speed import kmh_to_ms
from hiirs.road.wheels import synthesize_wheel_tracks
from hiirs.simulation.simulate import RoadInput, simulate

ROOT = Path(__file__).resolve().parents[1]
#: the node is "in the dead band" when more than this inside both valves' cracking, Pa
DEAD_BAND_MARGIN = 20e3
#: SI units of the legs' statistics
LEG_UNITS = {"leg_mean_flow": "m**3/s", "leg_flow_std": "m**3/s", "leg_flow_positive_ratio": "1",
             "leg_dead_band_fraction": "1"}


def legs(system) -> list[tuple[str, str, str, str, str]]:
    """Each rectifier leg: (valve out, valve in, node, high node, low node)."""
    branches = system.network.branches
    out = []
    for b in branches:
        if not b.name.endswith("_hp"):
            continue
        into = next(c for c in branches if c.outlet == b.inlet and c.element == b.element and c is not b)
        out.append((b.name, into.name, b.inlet, b.outlet, into.inlet))
    return out


def leg_values(system, sim, warmup: float) -> dict[str, float]:
    """The legs' flow statistics of one run (see the module docstring)."""
    keep = sim.t >= warmup - 1e-9
    pressure = {n: sim.node_pressure[keep, k] for k, n in enumerate(sim.node_names)}
    flow = {n: sim.branch_flow[keep, k] for k, n in enumerate(sim.branch_names)}
    values = {}
    for out, into, node, high, low in legs(system):
        crack = float(system.network.branches[system.network.branch_index(out)].element.cracking_pressure)
        margin = crack - DEAD_BAND_MARGIN
        dead = (pressure[node] - pressure[high] < margin) & (pressure[low] - pressure[node] < margin)
        q = flow[out] - flow[into]
        sd = float(q.std())
        values[f"leg_mean_flow[{out}]"] = float(flow[out].mean())
        values[f"leg_mean_flow[{into}]"] = float(flow[into].mean())
        values[f"leg_flow_std[{node}]"] = sd
        values[f"leg_flow_positive_ratio[{node}]"] = float(np.maximum(q, 0.0).mean() / sd)
        values[f"leg_dead_band_fraction[{node}]"] = float(dead.mean())
    return values


def run(model, cfg, road_class: str, speed_kmh: float, seed: int, *, warmup: float, duration: float,
        dt: float, rtol: float, method: str) -> tuple[dict[str, float], dict[str, float], float]:
    """One realisation's summary values, its legs' values and its wall time."""
    system = model.system
    band = tuple(cfg.analysis.band)
    spectrum, coherence = road_spectrum(cfg.road, road_class), coherence_model(cfg.road)
    span = warmup + duration
    tracks = synthesize_wheel_tracks(spectrum, coherence, system.mechanics.wheel_positions,
                                     kmh_to_ms(speed_kmh, "speed"), span, dt, seed, band=band)
    t_eval = np.minimum(dt * np.arange(int(round(span / dt)) + 1), span)
    t0 = time.perf_counter()
    sim = simulate(model, RoadInput.from_tracks(tracks), (0.0, span), t_eval, method=method, rtol=rtol, atol=rtol)
    wall = time.perf_counter() - t0
    values = summary_values(summarize(sim, system, discard=warmup, band=band, linear=False))
    return values, leg_values(system, sim, warmup), wall


def _git_commit() -> str:
    try:
        return subprocess.run(["git", "-C", str(ROOT), "rev-parse", "HEAD"], capture_output=True, text=True,
                              check=True).stdout.strip()
    except (OSError, subprocess.CalledProcessError):
        return "unknown"


def _versions() -> dict[str, str]:
    import numba
    import scipy

    return {"hiirs": hiirs.__version__, "python": platform.python_version(), "numpy": np.__version__,
            "scipy": scipy.__version__, "numba": numba.__version__}


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=8, help="road realisations (seeds 1 … N)")
    ap.add_argument("--duration", type=float, default=30.0, help="compared window, s")
    ap.add_argument("--warmup", type=float, default=2.0, help="start-up left out, s")
    ap.add_argument("--method", default="RadauIIA-numba", help="integrator")
    ap.add_argument("--out", default=str(ROOT / "tests" / "data" / "physical_ensemble.json"))
    args = ap.parse_args(argv)
    cfg = load_config("physical_hiirs", ())
    model = build_model(cfg)
    seeds = list(range(1, args.seeds + 1))
    doc = {"description": "nonlinear simulation ensemble of physical_hiirs on the validity table's roads",
           "source": {"command": "python bench/physical_ensemble.py " + " ".join(argv or sys.argv[1:]),
                      "date": datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%dT%H:%MZ"),
                      "git_commit": _git_commit(), "versions": _versions()},
           "configuration": "physical_hiirs", "charge_pressure": model.charge_pressure,
           "warmup_s": args.warmup, "duration_s": args.duration, "dt_s": 1e-3, "rtol": 1e-4, "atol": 1e-4,
           "method": args.method, "band_hz": list(cfg.analysis.band), "roads": []}
    for cls in CLASSES:
        for v in SPEEDS_KMH:
            rows, leg_rows, walls = [], [], []
            for seed in seeds:
                values, leg, wall = run(model, cfg, cls, v, seed, warmup=args.warmup, duration=args.duration,
                                   dt=1e-3, rtol=1e-4, method=args.method)
                rows.append(values)
                leg_rows.append(leg)
                walls.append(wall)
                print(f"Class {cls} at {v:g} km/h, seed {seed}: {wall:.1f} s, "
                      f"{values['harvested_power']:.2f} W, heave {values['heave_acc_rms']:.4f} m/s2",
                      flush=True)
            road = {"road_class": cls, "speed_kmh": v, "wall_time_s": walls}
            road.update(ensemble_document(ensemble(rows), seeds))
            road["legs"] = {k: {"mean": x["mean"], "ci95": x["ci95"], "n": x["n"], "samples": x["samples"]}
                            for k, x in ensemble(leg_rows).items()}
            road["legs_units"] = {k: LEG_UNITS[k.split("[")[0]] for k in road["legs"]}
            doc["roads"].append(road)
            atomic_write_text(args.out, json.dumps(doc, indent=1, default=json_default) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())
