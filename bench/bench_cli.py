"""Benchmark: how long the command line takes to start, against Python's own start.

Times, in fresh subprocesses, ``hiirs --help``, ``hiirs --version`` and ``hiirs config
show`` (the console script is ``python -m hiirs.cli.main``), and as baselines in the same
run ``python -c pass``, ``python -c "import numpy"`` and ``python -c "import pint"``.
The runs are interleaved (one of each case per round, so that the machine's load falls
on all cases alike) after one warm-up round (byte code and pint's definition cache
written); prints the median and the spread of each case's wall time, the median of its
processor time (user + system, which the machine's load hardly changes), the ratio of
each hiirs case to each baseline, the load average before and after, and whether the
targets (on the median wall time) hold:
``hiirs --help`` under 0.3 s, ``hiirs config show`` under 0.8 s. A missed target is
reported, not a failure.

Run: .venv/bin/python bench/bench_cli.py [--repeats 15]
"""

from __future__ import annotations

import argparse
import os
import resource
import statistics
import subprocess
import sys
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
BASELINES = {
    "python -c pass": ["-c", "pass"],
    "python -c 'import numpy'": ["-c", "import numpy"],
    "python -c 'import pint'": ["-c", "import pint"],
}
CASES = {
    "hiirs --help": ["-m", "hiirs.cli.main", "--help"],
    "hiirs --version": ["-m", "hiirs.cli.main", "--version"],
    "hiirs config show": ["-m", "hiirs.cli.main", "config", "show"],
}
#: seconds each case should stay under
TARGETS = {"hiirs --help": 0.3, "hiirs config show": 0.8}


def _env() -> dict[str, str]:
    env = dict(os.environ)
    env["PYTHONPATH"] = os.pathsep.join([str(SRC), *filter(None, [env.get("PYTHONPATH")])])
    env.pop("MPLBACKEND", None)
    return env


def _cpu() -> float:
    use = resource.getrusage(resource.RUSAGE_CHILDREN)
    return use.ru_utime + use.ru_stime


def time_once(args: list[str], env: dict[str, str]) -> tuple[float, float]:
    """Wall and processor time of one fresh interpreter running ``args``, s (it must succeed)."""
    c0, t0 = _cpu(), time.perf_counter()
    proc = subprocess.run([sys.executable, *args], env=env, stdout=subprocess.DEVNULL,
                          stderr=subprocess.PIPE, text=True)
    dt, dc = time.perf_counter() - t0, _cpu() - c0
    if proc.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed ({proc.returncode}): {proc.stderr.strip()}")
    return dt, dc


def measure(repeats: int) -> dict[str, list[tuple[float, float]]]:
    """(wall, processor) times of every case, ``repeats`` interleaved rounds after one warm-up round."""
    env = _env()
    every = {**BASELINES, **CASES}
    for args in every.values():
        time_once(args, env)
    times: dict[str, list[tuple[float, float]]] = {name: [] for name in every}
    for _ in range(repeats):
        for name, args in every.items():
            times[name].append(time_once(args, env))
    return times


def report(times: dict[str, list[tuple[float, float]]], load: tuple[tuple[float, ...], tuple[float, ...]]) -> bool:
    """Print medians, spreads, ratios and targets; return whether every target holds."""
    wall = {name: [w for w, _ in ts] for name, ts in times.items()}
    med = {name: statistics.median(ts) for name, ts in wall.items()}
    cpu = {name: statistics.median(c for _, c in ts) for name, ts in times.items()}
    print(f"load average (1, 5, 15 min): before {', '.join(f'{x:.2f}' for x in load[0])}; "
          f"after {', '.join(f'{x:.2f}' for x in load[1])}; {os.cpu_count()} cores")
    print(f"{'case':26s} {'wall':>8s} {'min':>8s} {'max':>8s} {'cpu':>8s}   wall ratios to the baselines")
    for name, ts in wall.items():
        ratios = "" if name in BASELINES else "  " + "  ".join(
            f"{med[name] / med[b]:5.2f}x {b.split(' ', 1)[1]}" for b in BASELINES)
        print(f"{name:26s} {med[name]:7.3f}s {min(ts):7.3f}s {max(ts):7.3f}s {cpu[name]:7.3f}s{ratios}")
    ok = True
    for name, limit in TARGETS.items():
        met = med[name] < limit
        ok &= met
        print(f"target {name} < {limit:g} s: {'met' if met else 'MISSED'} (median {med[name]:.3f} s)")
    return ok


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=15, help="interleaved rounds (default 15)")
    args = parser.parse_args()
    before = os.getloadavg()
    times = measure(args.repeats)
    report(times, (before, os.getloadavg()))


if __name__ == "__main__":
    main()
