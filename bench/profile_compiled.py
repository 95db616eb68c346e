"""Where the compiled engine's time goes: ``perf`` samples of its loop, by compiled function.

Run: ``python bench/profile_compiled.py [--preset NAME] [--span S] [--runs N] [--energy]``.

``perf`` sees numba's machine code as anonymous memory. This script compiles the engine
afresh in a temporary numba cache (about a minute: cached code does not give its
functions' addresses), asks every compiled function of hiirs for its address, then runs
``--runs`` simulations of ``--span`` s (``physical_hiirs`` on ISO class C at 72 km/h,
``rtol = atol = 1e-3``, one BLAS thread) under ``perf record -p`` of its own process and
prints each function's share of the samples in compiled code, and the shares of the other
objects (Python, libc, the kernel). A sample is given to the function with the nearest
entry below it (within 64 kB; numba's own runtime, the reference counts among it, is
apart). Without ``perf`` it says so and exits with status 0.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import bisect  # noqa: E402
import collections  # noqa: E402
import shutil  # noqa: E402
import signal  # noqa: E402
import subprocess  # noqa: E402
import sys  # noqa: E402
import tempfile  # noqa: E402
from datetime import datetime, timezone  # noqa: E402
from pathlib import Path  # noqa: E402


#: a sample this far above a function's entry or more is not taken for that function's
REACH = 0x10000


def addresses() -> list[tuple[int, str]]:
    """The entry address and name of every compiled overload of a hiirs module, sorted."""
    from numba.core.registry import CPUDispatcher

    rows = set()
    for name, module in list(sys.modules.items()):
        if not name.startswith("hiirs"):
            continue
        for attr, obj in list(vars(module).items()):
            if isinstance(obj, CPUDispatcher) and obj.__module__ == name:
                for cres in obj.overloads.values():
                    rows.add((cres.library.get_pointer_to_function(cres.fndesc.llvm_func_name),
                              f"{name.removeprefix('hiirs.')}.{attr}"))
    return sorted(rows)


def samples(data: Path) -> list[tuple[int, str, str]]:
    """``(count, object, symbol)`` of each sampled symbol in ``perf report``'s listing."""
    out = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--sort", "dso,sym", "-n",
                          "--stdio"], capture_output=True, text=True, check=True).stdout
    rows = []
    for line in out.splitlines():
        parts = line.split()
        marks = [i for i, p in enumerate(parts) if p in ("[.]", "[k]")]
        if len(parts) >= 4 and parts[0].endswith("%") and parts[1].isdigit() and marks:
            rows.append((int(parts[1]), " ".join(parts[2:marks[0]]), " ".join(parts[marks[0] + 1:])))
    return rows


def table(rows: list[tuple[int, str, str]], funcs: list[tuple[int, str]]) -> tuple[collections.Counter, collections.Counter]:
    """Samples of compiled code by function, and of everything else by object."""
    starts = [a for a, _ in funcs]
    compiled, other = collections.Counter(), collections.Counter()
    for count, dso, sym in rows:
        if dso.startswith("[JIT]") and sym.startswith("0x"):
            address = int(sym, 16)
            k = bisect.bisect_right(starts, address) - 1
            near = k >= 0 and address - starts[k] < REACH
            compiled[funcs[k][1] if near else "(other compiled code: numba's runtime)"] += count
        else:
            other["[JIT] " + sym if dso.startswith("[JIT]") else dso] += count
    return compiled, other


def main(argv: list[str]) -> int:
    """Print the profile (see the module docstring).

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
    parser.add_argument("--preset", default="physical_hiirs")
    parser.add_argument("--span", type=float, default=30.0)
    parser.add_argument("--runs", type=int, default=3)
    parser.add_argument("--energy", action="store_true", help="with the energy balance's quadratures")
    args = parser.parse_args(argv)
    if shutil.which("perf") is None:
        print("perf is not installed: nothing to profile")
        return 0
    with tempfile.TemporaryDirectory(prefix="hiirs-profile-") as tmp:
        os.environ["NUMBA_CACHE_DIR"] = tmp              # compiled here: the addresses are known
        sys.path.insert(0, str(Path(__file__).resolve().parent))
        import bench_compiled as bench
        from hiirs.simulation.simulate import simulate

        model, road = bench.setup(args.preset)
        t_eval = bench.np.linspace(0.0, args.span, int(round(args.span / bench.DT)) + 1)

        def run(span: float, times) -> object:
            return simulate(model, road, (0.0, span), times, method="RadauIIA-numba", rtol=bench.RTOL,
                            atol=bench.RTOL, energy=args.energy)

        run(0.05, t_eval[:51])                          # compiled, and every function loaded
        funcs = addresses()
        data = Path(tmp) / "perf.data"
        rec = subprocess.Popen(["perf", "record", "-F", "2000", "-p", str(os.getpid()), "-o", str(data)],
                               stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)
        try:
            walls = [run(args.span, t_eval).wall_time for _ in range(args.runs)]
        finally:
            rec.send_signal(signal.SIGINT)
            rec.wait()
        compiled, other = table(samples(data), funcs)
    total, in_code = sum(compiled.values()) + sum(other.values()), sum(compiled.values())
    print(f"{datetime.now(timezone.utc):%Y-%m-%d %H:%M} UTC, load average "
          f"{', '.join(f'{x:.1f}' for x in os.getloadavg())}; {args.preset}, class C at 72 km/h, "
          f"{args.runs} x {args.span:g} s, energy {'on' if args.energy else 'off'}; "
          f"runs {', '.join(f'{w:.2f}' for w in walls)} s; {total} samples, {in_code} in compiled code")
    for name, count in compiled.most_common():
        print(f"{100 * count / in_code:6.1f} %  {name}")
    print("outside the compiled functions (share of all samples):")
    for name, count in other.most_common(8):
        print(f"{100 * count / total:6.1f} %  {name}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
