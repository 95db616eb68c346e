"""``hiirs simulate`` end to end: 30 s of class C at 72 km/h on ``physical_hiirs``.

Run: ``python bench/bench_simulate_cli.py [--duration S] [--rtol R] [--repeats N]``.

Each run is a fresh process (``python -m hiirs.cli.main simulate --config physical_hiirs
--road-class C --speed 72 --duration 30 --rtol 1e-3 --atol 1e-3 --no-progress``, outputs
written to a temporary folder), one BLAS thread, the numba cache warm (a first
untimed run fills it): the compiled method and the numpy one, with the energy
quadratures on (the command's default) and off. Printed: the process's wall time, the
integrator's (``timing.json``), their real-time factors and the load: for the compiled
method the best of ``--repeats`` runs (3; their median command time printed too: on the
shared machine one run's time moves by up to half from minute to minute), one run of the
numpy path, and the compiled command's speed-up over it. Target: at most
``duration / 10`` wall seconds for the whole command with energy on.
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time
from datetime import datetime, timezone
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]


def run(method: str, energy: bool, duration: float, rtol: float) -> tuple[float, float]:
    """One command; its wall time and the integrator's, s."""
    with tempfile.TemporaryDirectory() as out:
        cmd = [sys.executable, "-W", "ignore", "-m", "hiirs.cli.main", "simulate", "--config", "physical_hiirs",
               "--road-class", "C", "--speed", "72", "--duration", str(duration), "--rtol", str(rtol),
               "--atol", str(rtol), "--method", method, "--energy" if energy else "--no-energy",
               "--no-progress", "--out", out]
        env = dict(os.environ, OPENBLAS_NUM_THREADS="1", OMP_NUM_THREADS="1", MKL_NUM_THREADS="1")
        start = time.perf_counter()
        subprocess.run(cmd, env=env, check=True, capture_output=True, cwd=ROOT)
        wall = time.perf_counter() - start
        timing = json.loads((Path(out) / "timing.json").read_text())
    return wall, float(timing["wall_time_s"])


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
    parser.add_argument("--duration", type=float, default=30.0)
    parser.add_argument("--rtol", type=float, default=1e-3)
    parser.add_argument("--repeats", type=int, default=3, help="runs of each command (default 3)")
    args = parser.parse_args(argv)
    print(f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, {os.cpu_count()} cpus, load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}; hiirs simulate physical_hiirs, class C at 72 km/h, "
          f"{args.duration:g} s, rtol = atol = {args.rtol:g}")
    run("RadauIIA-numba", True, 0.1, args.rtol)                  # the numba cache filled
    print(f"{'method':<16}{'energy':>8}{'command s':>11}{'integrator s':>14}{'x real time':>13}{'median s':>10}"
          f"{'load':>7}")
    results = {}
    for method in ("RadauIIA-numba", "RadauIIA"):
        for energy in (True, False):
            repeats = max(1, args.repeats) if method == "RadauIIA-numba" else 1     # the numpy path is slow
            runs = sorted(run(method, energy, args.duration, args.rtol) for _ in range(repeats))
            wall, integ = runs[0]
            results[method, energy] = wall
            print(f"{method:<16}{'on' if energy else 'off':>8}{wall:>11.2f}{integ:>14.2f}"
                  f"{args.duration / wall:>13.1f}{runs[len(runs) // 2][0]:>10.2f}{os.getloadavg()[0]:>7.1f}")
    fast = results["RadauIIA-numba", True]
    print(f"compiled / numpy RadauIIA command: {results['RadauIIA', True] / fast:.1f}x with energy on, "
          f"{results['RadauIIA', False] / results['RadauIIA-numba', False]:.1f}x without")
    print(f"target: the command with energy on in <= {args.duration / 10:g} s (10x real time): "
          f"{'met' if fast <= args.duration / 10 else 'MISSED'} ({fast:.2f} s)")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
