"""Where the statistical linearisation holds over the design space of ``physical_hiirs``.

Run: ``python bench/validity_map.py [--designs 64] [--seeds 4] [--duration 15] [--workers 2] [--leg-law LAW]
[--out DIR]``, or ``python bench/validity_map.py --surrogate-only --leg-law LAW`` to compare another
leg law with the ensembles already stored in ``--out``'s ``validity_map.json``.

A scrambled Sobol sample (``scipy.stats.qmc``, seed 7) of designs over the charge pressure
(both accumulators' mean pressure), both accumulators' gas volumes and pre-charge pressures,
the check valves' cracking pressure and resistance, the motor's displacement and its
electrical load; each design on Class C at 72 km/h by the statistical linearisation
(the statistical sweep's evaluation, ``hiirs.sweep.evaluate.evaluate_designs`` with
``linearisation = "statistical"``) and by a simulation ensemble (the same evaluation with
``linearisation = "simulation"``: ``--seeds`` records of ``--duration`` s after 1 s start-up,
``RadauIIA-numba``, ``rtol = atol = 1e-3``, energy off). Compared: mean harvested power,
RMS heave and roll accelerations, the mean pressures at the motor's inlet and outlet; a
design is within when every quantity is within 5 % of its ensemble mean.

Writes ``validity_map.json`` (every design's values, surrogate, ensemble means and 95 %
half-widths), ``validity_map.png`` (each quantity's relative difference against each
parameter, within 5 % in blue) and ``validity_map.md`` (the summary table) into ``--out``
(default ``docs/generated``; ``validity_map_<law>.*`` for a leg law other than the relay);
docs/validity-map.md describes them.
"""

from __future__ import annotations

import os

for _var in ("OPENBLAS_NUM_THREADS", "OMP_NUM_THREADS", "MKL_NUM_THREADS"):
    os.environ.setdefault(_var, "1")

import argparse  # noqa: E402
import json  # noqa: E402
import time  # noqa: E402
from datetime import datetime, timezone  # noqa: E402
from pathlib import Path  # noqa: E402

import numpy as np  # noqa: E402
from matplotlib.ticker import NullFormatter, ScalarFormatter  # noqa: E402
from scipy.stats import qmc  # noqa: E402

from hiirs.analysis.campaign_run import RunSettings  # noqa: E402
from hiirs.config import load_config, with_overrides  # noqa: E402
from hiirs.numerics.parallel import stop_pool, worker_pool  # noqa: E402
from hiirs.output.files import atomic_write_bytes, atomic_write_text  # noqa: E402
from hiirs.output.plotting import figure_png, subplots  # noqa: E402
from hiirs.sweep.evaluate import evaluate_designs  # noqa: E402
from hiirs.statlin.leg_laws import CIRCUIT_LEG_LAWS  # noqa: E402
from hiirs.sweep.spec import RoadCase  # noqa: E402

#: (name, configuration keys, low, high, SI unit shown, scale of the shown unit, log range)
PARAMETERS = (
    ("charge pressure", ("components.ha.mean_pressure", "components.la.mean_pressure"), 1.3e6, 2.4e6, "MPa", 1e-6, False),
    ("ha gas volume", ("components.ha.precharge_volume",), 2e-4, 1e-3, "L", 1e3, True),
    ("la gas volume", ("components.la.precharge_volume",), 2e-4, 1e-3, "L", 1e3, True),
    ("ha pre-charge", ("components.ha.precharge_pressure",), 0.5e6, 1.1e6, "MPa", 1e-6, False),
    ("la pre-charge", ("components.la.precharge_pressure",), 0.05e6, 0.5e6, "MPa", 1e-6, True),
    ("cracking pressure", ("components.check_valve.cracking_pressure",), 1e4, 1e5, "kPa", 1e-3, True),
    ("valve resistance", ("components.check_valve.resistance",), 2e8, 1e9, "1e8 Pa s/m3", 1e-8, True),
    ("motor displacement", ("components.motor.displacement",), 6e-6, 16e-6, "cm3/rev", 1e6, True),
    ("electrical load", ("components.motor.load_resistance",), 5.0, 20.0, "ohm", 1.0, True),
)
ROAD = RoadCase("C", 72.0)
QUANTITIES = ("harvested_power", "heave_acc_rms", "roll_acc_rms", "mean_pressure[motor_in]", "mean_pressure[motor_out]")
METRICS = ("harvested_power", "heave_acc_rms", "roll_acc_rms")
N_FREQ = 400
TOLERANCE = 0.05


def designs(n: int) -> np.ndarray:
    u = qmc.Sobol(len(PARAMETERS), scramble=True, seed=7).random(n)
    out = np.empty_like(u)
    for j, (_, _, lo, hi, _, _, log) in enumerate(PARAMETERS):
        out[:, j] = np.exp(np.log(lo) + u[:, j] * np.log(hi / lo)) if log else lo + u[:, j] * (hi - lo)
    return out


def _design_config(row):
    return with_overrides(load_config("physical_hiirs"),
                          [f"{k}={float(v)!r}" for (_, keys, *_), v in zip(PARAMETERS, row) for k in keys])


def _surrogate(cfg, leg_law: str) -> dict:
    """The statistical sweep's values of one design (raises where the method cannot take it)."""
    return evaluate_designs(cfg, (), np.zeros((1, 0)), METRICS, (ROAD,), linearisation="statistical",
                            n_freq=N_FREQ, band=cfg.analysis.band, leg_law=leg_law)


def _evaluate(task) -> dict:
    row, seeds, duration, leg_law = task
    cfg = _design_config(row)
    t0 = time.perf_counter()
    try:
        sur = _surrogate(cfg, leg_law)
    except Exception as exc:       # a design the method cannot take is recorded with its reason
        return {"values": list(map(float, row)), "failure": f"statistical: {type(exc).__name__}: {exc}"}
    t1 = time.perf_counter()
    settings = RunSettings(duration=duration, warmup=1.0, dt=1e-3, seeds=tuple(range(seeds)), method="RadauIIA-numba",
                           rtol=1e-3, atol=1e-3, energy=False)
    sim = evaluate_designs(cfg, (), np.zeros((1, 0)), METRICS, (ROAD,), linearisation="simulation",
                           simulation=settings, n_freq=N_FREQ, band=cfg.analysis.band)
    out = {"values": list(map(float, row)), "failure": sim["failure"][0] or None,
           "statistical_s": t1 - t0, "simulation_s": time.perf_counter() - t1}
    for q in QUANTITIES:
        out[q] = {"surrogate": float(sur[q][0]), "mean": float(sim[f"{q}_mean"][0]), "ci95": float(sim[f"{q}_ci95"][0])}
    return out


def _resurrogate(rec: dict, leg_law: str) -> dict:
    """A stored design's record with its surrogate values recomputed by ``leg_law`` (its ensemble kept)."""
    if rec.get("failure") is not None:               # no ensemble to compare with
        return {"values": rec["values"], "failure": f"the stored run: {rec['failure']}"}
    t0 = time.perf_counter()
    try:
        sur = _surrogate(_design_config(rec["values"]), leg_law)
    except Exception as exc:
        return {"values": rec["values"], "failure": f"statistical: {type(exc).__name__}: {exc}"}
    out = {"values": rec["values"], "failure": None, "statistical_s": time.perf_counter() - t0,
           "simulation_s": rec["simulation_s"]}
    for q in QUANTITIES:
        out[q] = dict(rec[q], surrogate=float(sur[q][0]))
    return out


def _difference(rec: dict, q: str) -> float:
    v = rec.get(q)
    return np.nan if v is None else (v["surrogate"] - v["mean"]) / abs(v["mean"])


def _figure(records: list[dict]) -> bytes:
    vals = np.array([r["values"] for r in records])
    fig, axes = subplots(len(QUANTITIES), len(PARAMETERS), figsize=(2.1 * len(PARAMETERS), 1.9 * len(QUANTITIES)),
                         sharey="row", squeeze=False)
    for i, q in enumerate(QUANTITIES):
        d = np.array([_difference(r, q) for r in records])
        ok = np.abs(d) <= TOLERANCE
        for j, (name, _, lo, hi, unit, scale, log) in enumerate(PARAMETERS):
            ax = axes[i][j]
            ax.axhspan(-100 * TOLERANCE, 100 * TOLERANCE, color="tab:blue", alpha=0.08)
            ax.plot(vals[ok, j] * scale, 100 * d[ok], ".", color="tab:blue", ms=4)
            ax.plot(vals[~ok, j] * scale, 100 * d[~ok], ".", color="tab:red", ms=4)
            if log:
                ax.set_xscale("log")
                ax.xaxis.set_major_formatter(ScalarFormatter())
                ax.xaxis.set_minor_formatter(NullFormatter())
            ax.grid(True, alpha=0.3)
            if i == len(QUANTITIES) - 1:
                ax.set_xlabel(f"{name} ({unit})", fontsize=7)
            if j == 0:
                ax.set_ylabel(f"{q}\n% vs ensemble", fontsize=7)
            ax.tick_params(labelsize=6)
    fig.tight_layout()
    return figure_png(fig)


def _table(records: list[dict], header: str) -> str:
    ok_all = np.ones(len(records), dtype=bool)
    lines = [header, "", "| quantity | within 5 % | median difference | 5–95 % of the differences |", "|---|---|---|---|"]
    for q in QUANTITIES:
        d = np.array([_difference(r, q) for r in records])
        good = np.isfinite(d)
        ok = np.abs(d) <= TOLERANCE
        ok_all &= ok
        p5, p50, p95 = np.percentile(100 * d[good], [5, 50, 95])
        lines.append(f"| {q} | {int(ok.sum())} of {int(good.sum())} | {p50:+.1f} % | {p5:+.1f} to {p95:+.1f} % |")
    nofix = sum(not all(np.isfinite(r[q]["surrogate"]) for q in QUANTITIES) for r in records)
    lines += ["", f"Every quantity within 5 %: {int(ok_all.sum())} of {len(records)} designs; the statistical "
              f"linearisation found no fixed point for {nofix} (left out of the counts above)."]
    return "\n".join(lines) + "\n"


def _stem(leg_law: str) -> str:
    return "validity_map" if leg_law == "relay" else f"validity_map_{leg_law}"


def _write(out: Path, stem: str, doc: dict) -> None:
    ok = [r for r in doc["designs"] if r.get("failure") is None]
    out.mkdir(parents=True, exist_ok=True)
    atomic_write_text(out / f"{stem}.json", json.dumps(doc, indent=1) + "\n")
    atomic_write_bytes(out / f"{stem}.png", _figure(ok))
    atomic_write_text(out / f"{stem}.md", _table(ok, doc["header"]))
    print(_table(ok, doc["header"]))
    for r in doc["designs"]:
        if r.get("failure"):
            print("failed:", r["values"], r["failure"])


def _surrogate_only(out: Path, leg_law: str) -> None:
    """``--surrogate-only``: the relay run's ensembles (``validity_map.json``) against ``leg_law``."""
    base = json.loads((out / "validity_map.json").read_text())
    start, t0 = datetime.now(timezone.utc), time.perf_counter()
    records = [_resurrogate(r, leg_law) for r in base["designs"]]
    header = (f"The surrogate with the leg law {leg_law!r}, by `python bench/validity_map.py --surrogate-only "
              f"--leg-law {leg_law}` on {start:%Y-%m-%d %H:%M} UTC in {time.perf_counter() - t0:.0f} s, against the "
              f"ensembles of validity_map.json. " + base["header"])
    _write(out, _stem(leg_law), dict(base, date=f"{start:%Y-%m-%dT%H:%M}Z", header=header, leg_law=leg_law,
                                     designs=records))


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--designs", type=int, default=64)
    ap.add_argument("--seeds", type=int, default=4)
    ap.add_argument("--duration", type=float, default=15.0)
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--leg-law", default="relay", choices=CIRCUIT_LEG_LAWS, help="the surrogate's rectifier legs")
    ap.add_argument("--out", default=str(Path(__file__).resolve().parents[1] / "docs" / "generated"))
    ap.add_argument("--redraw", action="store_true", help="only redraw the figure and table from --out's JSON")
    ap.add_argument("--surrogate-only", action="store_true",
                    help="recompute the surrogate with --leg-law against the ensembles of --out's validity_map.json")
    args = ap.parse_args()
    out, stem = Path(args.out), _stem(args.leg_law)
    if args.redraw:
        doc = json.loads((out / f"{stem}.json").read_text())
        ok = [r for r in doc["designs"] if r.get("failure") is None]
        atomic_write_bytes(out / f"{stem}.png", _figure(ok))
        atomic_write_text(out / f"{stem}.md", _table(ok, doc["header"]))
        return
    if args.surrogate_only:
        if args.leg_law == "relay":
            ap.error("--surrogate-only: got the relay, expected --leg-law naming another law "
                     "(the relay's is the stored run)")
        _surrogate_only(out, args.leg_law)
        return
    start, t0 = datetime.now(timezone.utc), time.perf_counter()
    load0 = os.getloadavg()
    tasks = [(row, args.seeds, args.duration, args.leg_law) for row in designs(args.designs)]
    pool = worker_pool(args.workers, ["hiirs.sweep.evaluate"])   # the project's pool: Ctrl-C stops it in one line
    try:
        records = list(pool.map(_evaluate, tasks))
    except BaseException:
        stop_pool(pool)
        raise
    pool.shutdown(wait=True)
    wall = time.perf_counter() - t0
    ok = [r for r in records if r.get("failure") is None]
    law = "" if args.leg_law == "relay" else f" --leg-law {args.leg_law}"
    header = (f"Measured by `python bench/validity_map.py --designs {args.designs} --seeds {args.seeds} --duration "
              f"{args.duration:g} --workers {args.workers}{law}` on {start:%Y-%m-%d %H:%M} UTC in {wall:.0f} s (load "
              f"average {load0[0]:.1f} at the start, {os.getloadavg()[0]:.1f} at the end): {len(records)} designs, "
              f"{len(records) - len(ok)} without a result, Class C at 72 km/h, {args.seeds} seeds × "
              f"{args.duration:g} s after 1 s start-up each.")
    _write(out, stem, {"date": f"{start:%Y-%m-%dT%H:%M}Z", "header": header, "wall_time_s": wall, "seeds": args.seeds,
                       "duration_s": args.duration, "road": ROAD.label, "tolerance": TOLERANCE, "leg_law": args.leg_law,
                       "parameters": [{"name": n, "keys": list(k), "low": lo, "high": hi}
                                      for n, k, lo, hi, *_ in PARAMETERS],
                       "designs": records})


if __name__ == "__main__":
    main()
