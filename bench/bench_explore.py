"""Benchmark: latency of ``hiirs explore`` in the browser, from a control changed to the plots redrawn.

Serves each case's preset with ``hiirs explore`` (a subprocess), loads the page in the system's
headless Chromium (Playwright), waits for the first drawing, then moves the slider of
``--key`` (default ``vehicle.sprung_mass``) ``--changes`` times (to a new value each time) and, after each, waits
until every plot is redrawn. The page times each update itself (``window.hiirsExplore.timings``):

* total: ``performance.now()`` from the change to two animation frames after the last plot;
* computation: the server's span for the update, from the first of its requests in to the last
  answer out (``served_s`` in each answer, the server's clock);
* transfer: from the change to the last answer arrived in full (the browser's Resource Timing),
  less the computation: the requests' trips, JSON, and waiting;
* drawing: the rest (plotly.js redrawing and the modes table after the last answer).

The three add up to the total. An update asks for the linear views (response; road and power) as
two answers at once, and for the modes when the first has arrived (the server starts them once it
has computed that first view, `explore/ahead.py`); the linear views are drawn when they arrive
(*linear*: the time to the linear views drawn; *linear_compute*: their computation in the server;
*linear_draw*: the page's drawing of them; *modes_wait*: the modes request's wait for the modes).
Prints the median and the range of each part over the changes, the load average before and after,
and whether the targets hold: the half car's (``paper``) linear views drawn in a median under
0.3 s, the full car's (``full_car_hiirs``) every view, the modes too, in a median total under 1 s.
The baseline, run in this process for each case: the same views computed one after the other by the functions the server
calls (``hiirs.explore.views``: both cars, the linear views and the modes, no server, no browser),
median over as many designs; the ratio *total / baseline* says what serving and drawing cost or
what running the halves at once gains. A missed target is reported,
not a failure; without Playwright or /usr/bin/chromium the benchmark says so and is skipped.

Run: .venv/bin/python bench/bench_explore.py [--changes 10] [--key components.line.length]
"""

from __future__ import annotations

import argparse
import os
import signal
import socket
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

SRC = Path(__file__).resolve().parents[1] / "src"
#: case -> (preset, the part whose median is held to the target, the target in s): the half car's
#: linear views (response, road, power) drawn, the full car's every view (the modes too)
CASES = {"half car (paper)": ("paper", "linear_ms", 0.3), "full car (full_car_hiirs)": ("full_car_hiirs", "total_ms", 1.0)}
ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
        "--disable-background-networking", "--disable-component-update", "--disable-sync"]
CHROMIUM = "/usr/bin/chromium"
PARTS = ("total_ms", "compute_ms", "transfer_ms", "draw_ms", "linear_ms", "linear_compute_ms", "linear_draw_ms", "modes_wait_ms")


def _serve(preset: str):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    env = dict(os.environ, PYTHONPATH=os.pathsep.join([str(SRC), *filter(None, [os.environ.get("PYTHONPATH")])]))
    proc = subprocess.Popen([sys.executable, "-m", "hiirs.cli.main", "explore", "--config", preset, "--no-browser",
                             "--port", str(port)], env=env, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    line = proc.stdout.readline()
    if " on http://" not in line:
        proc.kill()
        raise SystemExit(f"hiirs explore did not start: {line!r}")
    return proc, line.split(" on ")[1].split()[0]


def baseline(preset: str, changes: int, key: str = "vehicle.sprung_mass") -> float:
    """Median seconds of one design's views computed here one after the other (``key`` varied)."""
    sys.path.insert(0, str(SRC))
    from hiirs.explore.app import DEFAULT_SPEEDS
    from hiirs.explore.design import Design
    from hiirs.explore.views import frf_grid, frf_view, modes_view, road_view, systems

    design = Design(preset, [])
    base = design.controls[key].value
    times = []
    for k in range(changes + 1):   # the first warms up: left out
        t0 = time.perf_counter()
        cfg, _ = design.config({key: base * (1.0 + 0.011 * (k + 1))})
        cars = systems(cfg)
        frf_view(cars, frf_grid())
        road_view(cfg, cars, "B", list(DEFAULT_SPEEDS))
        modes_view(cars)
        times.append(time.perf_counter() - t0)
    return statistics.median(times[1:])


def measure(ctx, preset: str, changes: int, key: str = "vehicle.sprung_mass") -> list[dict]:
    """The page's timings of ``changes`` moves of ``key``'s slider on ``preset``."""
    proc, url = _serve(preset)
    try:
        page = ctx.new_page()
        page.goto(url)
        page.wait_for_function("window.hiirsExplore && window.hiirsExplore.updates >= 1", timeout=300_000)
        slider = page.locator(f'input[type=range][data-key="{key}"]')
        for k in range(changes + 1):   # the first change warms up: left out
            n = page.evaluate("window.hiirsExplore.updates")
            slider.fill(str(440 + 11 * k))   # a new design each time: nothing is reused
            page.wait_for_function(f"window.hiirsExplore.updates > {n}", timeout=300_000)
            time.sleep(0.2)
        errors = page.inner_text("#errors").strip()
        if errors:
            raise SystemExit(f"{preset}: the page shows an error: {errors}")
        timings = page.evaluate("window.hiirsExplore.timings")[-changes:]
        page.close()
        return timings
    finally:
        proc.send_signal(signal.SIGINT)
        proc.communicate(timeout=60)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--changes", type=int, default=10, help="control changes per case (default 10)")
    ap.add_argument("--key", default="vehicle.sprung_mass",
                    help="the control moved (default vehicle.sprung_mass; e.g. components.line.length, a hydraulic one)")
    args = ap.parse_args()
    try:
        from playwright.sync_api import sync_playwright
    except ImportError:
        print("bench_explore: skipped: Playwright for Python is not installed (pip install 'hiirs[test]')")
        return 0
    if not os.access(CHROMIUM, os.X_OK):
        print(f"bench_explore: skipped: no Chromium at {CHROMIUM} (apt-get install chromium)")
        return 0

    load0 = os.getloadavg()
    print(f"{time.strftime('%Y-%m-%d %H:%M UTC', time.gmtime())}, {os.cpu_count()} cores, "
          f"load average before {load0[0]:.2f} {load0[1]:.2f} {load0[2]:.2f}")
    results = {}
    with sync_playwright() as p:
        ctx = p.chromium.launch_persistent_context(tempfile.mkdtemp(prefix="hiirs-bench-"),
                                                   executable_path=CHROMIUM, headless=True, args=ARGS,
                                                   viewport={"width": 1400, "height": 1000})
        for name, (preset, _, _) in CASES.items():
            results[name] = measure(ctx, preset, args.changes, args.key)
        ctx.close()
    load1 = os.getloadavg()
    print(f"median (min-max) over {args.changes} changes, ms:")
    print(f"{'case':<28}" + "".join(f"{p.removesuffix('_ms'):>22}" for p in PARTS))
    for name, rows in results.items():
        cells = []
        for part in PARTS:
            xs = [r[part] for r in rows]
            cells.append(f"{statistics.median(xs):8.0f} ({min(xs):4.0f}-{max(xs):4.0f})")
        print(f"{name:<28}" + "".join(f"{c:>22}" for c in cells))
    for name, rows in results.items():
        preset, part, target = CASES[name]
        med = statistics.median(r[part] for r in rows) / 1e3
        total = statistics.median(r["total_ms"] for r in rows) / 1e3
        base = baseline(preset, args.changes, args.key)
        print(f"{name}: median {part.removesuffix('_ms')} {med:.3f} s, target < {target:g} s: "
              f"{'met' if med < target else 'NOT met'}; baseline in this process {base:.3f} s, "
              f"ratio total / baseline {total / base:.2f}")
    print(f"load average after {load1[0]:.2f} {load1[1]:.2f} {load1[2]:.2f}")
    return 0


if __name__ == "__main__":
    sys.exit(main())
