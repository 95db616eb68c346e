"""The compiled engine (``RadauIIA-numba``) against the numpy ``RadauIIA`` and ``solve_ivp``'s ``Radau``.

Run: ``python bench/bench_compiled.py [--preset NAME] [--target R] [--span S] [--numpy-span S] [--radau-span S]
[--repeats N]``.

``physical_hiirs`` (two four-valve rectifiers, one-way valves, polytropic gas; or
``--preset NAME``, e.g. ``full_car_physical``, the same circuit on each axle of the full car)
from its charged operating point on ISO class C at 72 km/h, ``rtol = atol = 1e-3``, one core (the
BLAS threads held to one). Printed, in one run:

* compile time: the first call in a fresh process with an empty numba cache (the
  engine compiled), and in a fresh process with that cache (loaded from it);
* simulated seconds per wall-clock second (and per CPU second of the process) of the
  compiled engine over ``--span`` (30 s), the best of ``--repeats`` runs (3; the median
  printed too: on a shared host the slower runs measure the other jobs),
  of the numpy ``RadauIIA`` over ``--numpy-span`` and of ``solve_ivp``'s ``Radau`` over
  ``--radau-span`` (shorter by default: they are slow), their steps' agreement, the
  ratios, and the peak resident memory of the process after each run.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import resource  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from datetime import datetime, timezone  # noqa: E402

import numpy as np  # noqa: E402

from hiirs.config import build_model, load_config  # noqa: E402
from hiirs.road import RoadSpectrum  # noqa: E402
from hiirs.road.settings import coherence_model  # noqa: E402
from hiirs.road.wheels import synthesize_wheel_tracks  # noqa: E402
from hiirs.simulation.simulate import RoadInput, simulate  # noqa: E402

SPEED = 72.0 / 3.6
RTOL = 1e-3
DT = 1e-3
RECORD = 30.0


def setup(preset: str = "physical_hiirs") -> tuple:
    """The preset's physical model (from its charged operating point) and a 30 s class C road at 72 km/h."""
    cfg = load_config(preset)
    model = build_model(cfg)
    tracks = synthesize_wheel_tracks(RoadSpectrum.iso8608("C"), coherence_model(cfg.road),
                                     model.system.mechanics.wheel_positions, SPEED, RECORD, DT, 1,
                                     band=cfg.analysis.band)
    return model, RoadInput.from_tracks(tracks)


def run(setup_: tuple, method: str, span: float):
    """One simulation of ``span`` s, outputs every ms; the simulation, its wall time and
    the process's CPU time during it (less sensitive to other jobs than the wall time)."""
    model, road = setup_
    t_eval = np.linspace(0.0, span, int(round(span / DT)) + 1)
    start, cpu = time.perf_counter(), time.process_time()
    sim = simulate(model, road, (0.0, span), t_eval, method=method, rtol=RTOL, atol=RTOL)
    return sim, time.perf_counter() - start, time.process_time() - cpu


def first_call(cache_dir: str, preset: str) -> float:
    """The wall time of the first compiled run (0.01 s) in a fresh process with ``cache_dir``."""
    code = ("import time; t = time.perf_counter(); import sys; sys.path.insert(0, 'bench'); "
            f"import bench_compiled as b; s = b.setup({preset!r}); t1 = time.perf_counter(); "
            "b.run(s, 'RadauIIA-numba', 0.01); print(time.perf_counter() - t1)")
    env = dict(os.environ, NUMBA_CACHE_DIR=cache_dir)
    out = subprocess.run([sys.executable, "-W", "ignore", "-c", code], env=env, capture_output=True, text=True,
                         check=True, cwd=os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    return float(out.stdout.split()[-1])


def _peak_mib() -> float:
    return resource.getrusage(resource.RUSAGE_SELF).ru_maxrss / 1024.0


def main(argv: list[str]) -> int:
    """Print the benchmark (see the module docstring).

    Parameters
    ----------
    argv : list of str
        Command-line arguments.

    Returns
    -------
    int
        0.
    """
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--preset", default="physical_hiirs", help="a preset with nonlinear laws (default physical_hiirs)")
    parser.add_argument("--target", type=float, default=30.0, help="simulated s per wall s sought (default 30)")
    parser.add_argument("--span", type=float, default=30.0)
    parser.add_argument("--numpy-span", type=float, default=10.0)
    parser.add_argument("--radau-span", type=float, default=3.0)
    parser.add_argument("--repeats", type=int, default=3, help="runs of the compiled engine (default 3)")
    args = parser.parse_args(argv)
    from hiirs.numerics.ode import compiled
    if not compiled.AVAILABLE:
        print("numba is not installed (pip install hiirs[fast]): RadauIIA-numba would be the numpy path; skipped")
        return 0
    print(f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, {os.cpu_count()} cpus, load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}; {args.preset}, class C at 72 km/h, "
          f"rtol = atol = {RTOL:g}, one BLAS thread")
    with tempfile.TemporaryDirectory() as cache:
        cold = first_call(cache, args.preset)
        warm = first_call(cache, args.preset)
    print(f"compile: first call {cold:.1f} s with an empty cache, {warm:.2f} s from the cache (fresh processes; "
          f"a 0.01 s run)")
    setup_ = setup(args.preset)
    run(setup_, "RadauIIA-numba", 0.01)                       # this process's cache loads
    rates = {}
    print(f"{'method':<16}{'span s':>8}{'wall s':>9}{'sim s / wall s':>16}{'cpu s':>8}{'sim s / cpu s':>15}"
          f"{'rhs':>9}{'peak MiB':>10}{'load':>6}")
    for method, span in (("RadauIIA-numba", args.span), ("RadauIIA", args.numpy_span), ("Radau", args.radau_span)):
        walls, best = [], None
        for _ in range(max(1, args.repeats) if method == "RadauIIA-numba" else 1):
            result = run(setup_, method, span)           # the best kept: at most two runs held at once
            walls.append(result[1])
            best = result if best is None or result[1] < best[1] else best
            del result
        sim, wall, cpu = best
        rates[method] = span / wall
        print(f"{method:<16}{span:>8.1f}{wall:>9.2f}{rates[method]:>16.2f}{cpu:>8.2f}{span / cpu:>15.2f}"
              f"{sim.n_rhs:>9d}{_peak_mib():>10.0f}{os.getloadavg()[0]:>6.1f}")
        if len(walls) > 1:
            walls.sort()
            print(f"{'':<16}best of {len(walls)} runs; their median {span / walls[len(walls) // 2]:.2f} simulated s "
                  f"per wall s, the slowest {span / walls[-1]:.2f}")
    fast = rates["RadauIIA-numba"]
    print(f"compiled / numpy RadauIIA: {fast / rates['RadauIIA']:.1f}x; compiled / solve_ivp Radau: "
          f"{fast / rates['Radau']:.1f}x; target {args.target:g} simulated s per wall s: "
          f"{'met' if fast >= args.target else 'MISSED'} ({fast:.1f})")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
