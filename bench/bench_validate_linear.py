"""``hiirs validate-linear`` on the compiled engine: the wall time of the six default roads.

Run: ``python bench/bench_validate_linear.py [--with-numpy]``.

The command's defaults (``physical_hiirs``, Class B and C at 36, 72 and 108 km/h, 16 s
compared after a 2 s start-up, ``rtol = 1e-4``) with ``--method RadauIIA-numba``, in this
process after a short run has compiled the engine (or loaded it from numba's cache), one
BLAS thread. Printed: the date, the load average, the wall time of the whole command and
each road's simulation time; with ``--with-numpy`` also the default ``RadauIIA`` (slow)
and the largest relative difference of the two tables' simulated values.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import contextlib  # noqa: E402
import io  # noqa: E402
import json  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
import time  # noqa: E402
from datetime import datetime, timezone  # noqa: E402
from pathlib import Path  # noqa: E402

from hiirs.analysis.validity import validate_linear  # noqa: E402
from hiirs.cli.main import main as cli  # noqa: E402
from hiirs.config import build_model, load_config  # noqa: E402


def _command(method: str, folder: Path, workers: int = 1) -> tuple[float, dict]:
    """The command's wall time with ``method`` on ``workers`` processes and its JSON."""
    out = folder / f"{method}-{workers}.json"
    start = time.perf_counter()
    with contextlib.redirect_stdout(io.StringIO()):         # the command prints its table
        code = cli(["validate-linear", "--method", method, "--quiet", "--json", str(out), "--workers", str(workers)])
    wall = time.perf_counter() - start
    if code != 0:
        raise SystemExit(f"validate-linear --method {method} exited with {code}")
    return wall, json.loads(out.read_text())


def _largest_difference(a: dict, b: dict) -> float:
    worst = 0.0
    for ca, cb in zip(a["cases"], b["cases"]):
        for key, va in ca["time"].items():
            vb = cb["time"][key]
            worst = max(worst, abs(va - vb) / max(abs(vb), 1e-300))
    return worst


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
    parser.add_argument("--with-numpy", action="store_true", help="also time the default RadauIIA")
    args = parser.parse_args(argv)
    cfg = load_config("physical_hiirs")
    start = time.perf_counter()
    validate_linear(build_model(cfg), cfg.road, cfg.analysis.band, classes=("C",), speeds_kmh=(72.0,),
                    duration=0.05, warmup=0.0, windows=2, method="RadauIIA-numba")
    print(f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, {os.cpu_count()} cpus, load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}; compile or cache load and a 0.05 s road: "
          f"{time.perf_counter() - start:.1f} s")
    with tempfile.TemporaryDirectory() as tmp:
        methods = ["RadauIIA-numba"] + (["RadauIIA"] if args.with_numpy else [])
        runs = {m: _command(m, Path(tmp)) for m in methods}
        pooled = _command("RadauIIA-numba", Path(tmp), workers=2)
    for method, (wall, data) in runs.items():
        roads = ", ".join(f"{c['road_class']} {c['speed_kmh']:g}: {c['wall_time_s']:.2f}" for c in data["cases"])
        print(f"validate-linear --method {method}: {wall:.2f} s wall for {len(data['cases'])} roads "
              f"(simulations, s: {roads}); load {os.getloadavg()[0]:.1f}")
    wall, data = pooled
    print(f"validate-linear --method RadauIIA-numba --workers 2: {wall:.2f} s wall "
          f"({runs['RadauIIA-numba'][0] / wall:.2f}x the one-process run; workers started, the engine loaded "
          f"from numba's cache, in each); largest relative difference of its simulated values from the "
          f"one-process table: {_largest_difference(data, runs['RadauIIA-numba'][1]):.1e}; load "
          f"{os.getloadavg()[0]:.1f}")
    if args.with_numpy:
        print(f"largest relative difference of the simulated values: "
              f"{_largest_difference(runs['RadauIIA-numba'][1], runs['RadauIIA'][1]):.1e}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
