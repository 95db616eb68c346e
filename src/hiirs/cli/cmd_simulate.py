"""``hiirs simulate``: the coupled system in the time domain (time series, PNG traces, summary)."""

from __future__ import annotations

import argparse
import math
from pathlib import Path

import numpy as np

from hiirs import defaults
from hiirs.cli.bounds import speed_kmh
from hiirs.config.plausible import check_physical
from hiirs.cli.common import count, import_meanwhile, json_document, load_from_args, road_class, seed
from hiirs.cli.simulate_ensemble import check_seeds
from hiirs.config.units import to_si
from hiirs.elements import element_type
from hiirs.errors import ConfigError, renamed
from hiirs.numerics.kernel_cache import compile_notice
from hiirs.output import remove_stale
from hiirs.output.folders import check_output_folder
from hiirs.output.guards import check_memory, format_bytes
from hiirs.output.progress import Progress, wanted
from hiirs.road.speed import kmh_to_ms
from hiirs.numerics.ode.driver import check_tolerances
from hiirs.numerics.ode.methods import METHODS, default_method

NAME = "simulate"
HELP = "time-domain simulation: time series, PNG traces and a JSON summary"
#: default duration of a road or sine run, s
DEFAULT_DURATION = 30.0
#: a bump run lasts until the last wheel has left the bump and this long more, s
BUMP_SETTLE = 3.0
#: default start-up interval left out of the summary: this fraction of the run, at most MAX_DISCARD
DISCARD_FRACTION, MAX_DISCARD = 0.2, 2.0
#: bytes per sample and state or column: the integrator's output, the results, the table
BYTES_PER_STATE_SAMPLE = 24.0
#: characters per CSV cell
CELL_CHARS = 19.0
#: bytes per sample and wheel of a synthesised road record (the spectrum, the FFT, the tracks)
SYNTHESIS_BYTES_PER_SAMPLE = 240.0
FILES = ("summary.json", "timing.json", "timeseries.csv", "timeseries.parquet", "acceleration.png", "pressure.png",
         "motor_speed.png", "electrical_power.png")


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Integrates the vehicle, the chambers and every element's time-domain law "
                                   "(docs/time-domain.md) over a road input: a synthesised ISO 8608 road "
                                   "under every wheel (--road-class), a sine (--sine), a half-cosine bump "
                                   "(--bump) or wheel elevations from a CSV file (--csv). Writes into --out: "
                                   "timeseries.csv (and timeseries.parquet with pyarrow), PNG traces, "
                                   "timing.json (the wall time) and summary.json (RMS and ISO 2631-1 weighted "
                                   "accelerations, mean powers "
                                   "and pressures, valve switches, cavitation and reverse-rotation time), "
                                   "all at the end: an interrupted run leaves the folder as it was.")
    src = p.add_mutually_exclusive_group(required=True)
    src.add_argument("--road-class", metavar="CLASS", type=road_class, help="ISO 8608 road class A..H")
    src.add_argument("--sine", nargs=2, metavar=("FREQ", "AMP"),
                     help="sine under every wheel: frequency (Hz) and amplitude (m), units allowed ('2 Hz' '1 cm')")
    src.add_argument("--bump", nargs=2, metavar=("HEIGHT", "LENGTH"),
                     help="half-cosine bump across the road: height and length (m), met at --speed")
    src.add_argument("--csv", metavar="FILE",
                     help="wheel elevations: a time column t and one column per wheel (the vehicle's names)")
    p.add_argument("--speed", default="72", metavar="KMH", help="vehicle speed in km/h (default 72; or with a unit: '20 m/s')")
    p.add_argument("--duration", type=float, default=None, metavar="S",
                   help=f"simulated time in s (default {DEFAULT_DURATION:g}; a bump: until {BUMP_SETTLE:g} s "
                        "after the last wheel leaves it; a CSV: its last time)")
    p.add_argument("--seed", type=seed, default=0, help="seed of the synthesised road (default 0)")
    p.add_argument("--seeds", type=count, default=1, metavar="N",
                   help="road realisations (seeds --seed, --seed + 1, ...): the summary adds each statistic's "
                        "mean with its Student t 95 %% interval over them (default 1; --road-class only)")
    p.add_argument("--phase", choices=("in", "anti"), default="in",
                   help="sine: all wheels in phase, or the two sides in anti-phase (default in)")
    step = float(defaults.get("simulation.output_step"))
    p.add_argument("--dt", type=float, default=step, metavar="S",
                   help=f"output and road-record step in s (default {step:g})")
    p.add_argument("--discard", type=float, default=None, metavar="S",
                   help=f"start-up interval left out of the summary, s (default {DISCARD_FRACTION:g} of the "
                        f"run, at most {MAX_DISCARD:g} s; 0 for a bump)")
    p.add_argument("--linear", action="store_true", help="the linearised laws (pressures are deviations)")
    p.add_argument("--charge-pressure", metavar="P", default=None,
                   help="charge pressure of the nonlinear laws, absolute (e.g. '1.77 MPa'; default: the "
                        "accumulators' common mean pressure); the run starts from the static operating point")
    p.add_argument("--start", choices=("road", "level"), default="road",
                   help="initial state: static over the road's elevation at t = 0 (default road: no tyre "
                        "transient), or static over a level road (the library's simulate default)")
    p.add_argument("--energy", action=argparse.BooleanOptionalAction, default=True,
                   help="integrate the energy balance with the states (default on)")
    p.add_argument("--vapour-pressure", metavar="P", default=None,
                   help="oil vapour pressure for the cavitation time, absolute (default 1 kPa)")
    p.add_argument("--rtol", type=float, default=1e-5, help="relative tolerance (default 1e-5)")
    p.add_argument("--atol", type=float, default=1e-5,
                   help="absolute tolerance relative to each state's typical size (default 1e-5)")
    p.add_argument("--method", choices=METHODS, default=None,
                   help="integrator (default RadauIIA-numba where numba is installed: Radau IIA on the Jacobian's "
                        "split form, compiled; RadauIIA, the same steps in numpy, otherwise)")
    p.add_argument("--max-output", metavar="GB", type=float, default=2.0,
                   help="refuse runs whose time-series CSV would exceed this size (default 2 GB)")
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress bar on standard error (default: when it is a terminal)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")


def _positive(key: str, text: str, unit: str, kind: str) -> float:
    """A positive quantity with units, within the plausibility bounds of ``kind`` (hiirs.cli.bounds)."""
    v = to_si(key, text, unit)
    if not (math.isfinite(v) and v > 0):
        raise ConfigError(key, text, f"a positive quantity in {unit}")
    return check_physical(key, v, kind, text)


def _road_input(args, cfg, mech, speed: float):
    """The input, its natural duration and its description for the summary."""
    from hiirs.simulation.inputs import BumpInput, SineInput, SynthesisedRoad
    from hiirs.simulation.wheel_series import read_wheel_csv

    if args.road_class is not None:
        from hiirs.road.settings import road_spectrum

        road_spectrum(cfg.road, args.road_class)   # its waviness checked before anything runs
        duration = DEFAULT_DURATION if args.duration is None else args.duration
        n = duration / args.dt
        if not (math.isfinite(n) and n >= 4 and abs(n - round(n)) <= 1e-9 * n):
            raise ConfigError("--duration", args.duration, f"a whole number (>= 4) of --dt = {args.dt:g} s steps")
        with renamed("duration", "--duration", duration):    # a record too short for the band
            road = SynthesisedRoad.from_config(cfg, mech, args.road_class, speed, duration, args.seed, args.dt)
        return road, duration, {"kind": "road", "road_class": args.road_class, "speed_m_s": speed,
                                "seed": args.seed, "band_hz": list(road.band), "coherence": cfg.road.coherence}
    if args.sine is not None:
        f, a = _positive("--sine", args.sine[0], "Hz", "frequency"), _positive("--sine", args.sine[1], "m", "amplitude")
        road = SineInput.pattern(f, a, mech, args.phase)
        return road, DEFAULT_DURATION, {"kind": "sine", "frequency_hz": f, "amplitude_m": a, "phase": args.phase,
                                        "phases_rad": dict(zip(road.wheel_names, road.phases))}
    if args.bump is not None:
        h, length = (_positive("--bump", args.bump[0], "m", "amplitude"),
                     _positive("--bump", args.bump[1], "m", "bump_length"))
        road = BumpInput.at_speed(h, length, speed, mech)
        return road, road.end + BUMP_SETTLE, {"kind": "bump", "shape": "half-cosine", "height_m": h,
                                              "length_m": length, "speed_m_s": speed, "start_s": road.start,
                                              "delays_s": dict(zip(road.wheel_names, road.delays))}
    road = read_wheel_csv(args.csv, mech.road_names)
    return road, road.span[1], {"kind": "csv", "file": args.csv, "span_s": list(road.span)}


def _check(args) -> None:
    for key, v in (("--dt", args.dt), ("--rtol", args.rtol), ("--atol", args.atol), ("--max-output", args.max_output)):
        if not (math.isfinite(v) and v > 0):
            raise ConfigError(key, v, "a positive number")
    check_tolerances(args.rtol, args.atol, keys=("--rtol", "--atol"))   # every integrator's range
    if args.duration is not None and not (math.isfinite(args.duration) and args.duration > 0):
        raise ConfigError("--duration", args.duration, "a positive time in s")
    if args.discard is not None and not (math.isfinite(args.discard) and args.discard >= 0):
        raise ConfigError("--discard", args.discard, "a time >= 0 in s")
    if args.linear and args.charge_pressure is not None:
        raise ConfigError("--charge-pressure", args.charge_pressure, "no charge pressure with --linear")


def run(args) -> int:
    out = check_output_folder(args.out, "--out", suffixes=(), names=FILES)
    _check(args)
    check_seeds(args)
    asked = args.method
    args = argparse.Namespace(**{**vars(args), "method": asked or default_method()})
    from hiirs.cli.simulate_ensemble import ensemble_section
    from hiirs.simulation.simulate import simulate
    from hiirs.analysis.campaign_run import start_state
    from hiirs.analysis.time_summary import DEFAULT_VAPOUR_PRESSURE, summarize

    cfg = load_from_args(args)
    p_vap = DEFAULT_VAPOUR_PRESSURE if args.vapour_pressure is None else \
        _positive("--vapour-pressure", args.vapour_pressure, "Pa", "pressure")
    speed = kmh_to_ms(speed_kmh(args.speed, "--speed"), "--speed")
    model = _model(args, cfg)
    system = model.system
    if args.csv is None and args.bump is None:   # the duration is known: check before synthesising a road
        _check_size(args, model, DEFAULT_DURATION if args.duration is None else args.duration)
    road, natural, described = _road_input(args, cfg, system.mechanics, speed)
    t, duration, discard = _times(args, natural, described["kind"])
    _check_size(args, model, duration)
    op = model.operating_point
    show = wanted(args.progress)
    # one bar over every seed's run (simulated seconds of all of them)
    bar = Progress(float(t[-1]) * args.seeds, label=NAME, unit="s", digits=2) if show else None
    notice = compile_notice(args.method, linear=args.linear) if show else ""
    if notice:   # before the bar: it stands still while the engine compiles
        bar.note(f"{NAME}: {notice}")
    plotting = import_meanwhile("hiirs.output.plotting")   # the traces' matplotlib, while the engine runs
    try:
        sim = simulate(model, road, (0.0, float(t[-1])), t, method=args.method, rtol=args.rtol, atol=args.atol,
                       max_step=road.max_step, progress=None if bar is None else bar.advance_to, energy=args.energy,
                       initial_state=start_state(model, road, args.start))
        summary = summarize(sim, system, discard=discard, band=tuple(cfg.analysis.band), linear=args.linear,
                            vapour_pressure=p_vap)
        doc = summary.to_dict()
        if args.seeds > 1:
            doc["ensemble"] = ensemble_section(args, cfg, model, (sim, road), t, discard, p_vap,
                                               progress=None if bar is None else bar.advance_to)
    finally:
        plotting.join()
        if bar is not None:
            bar.close()
    doc["run"] = {"input": described, "laws": "linear" if args.linear else "nonlinear",
                  "charge_pressure_pa": model.charge_pressure, "duration_s": float(t[-1]), "dt_s": args.dt,
                  "discard_s": discard, "start": args.start, "method": args.method, "engine": sim.engine,
                  "engine_fallback": sim.fallback, "rtol": args.rtol, "atol": args.atol,
                  "rhs_evaluations": sim.n_rhs, "jacobian_evaluations": sim.n_jac,
                  "wheels": list(system.mechanics.road_names),
                  "operating_point": None if op is None else op.to_dict()}
    written, removed = _write(out, args, cfg, sim, system, road, doc, described["kind"])
    v = summary.values
    print(f"simulated {t[-1]:g} s in {sim.wall_time:.1f} s ({sim.n_rhs} RHS evaluations); "
          f"heave_acc_rms {v.get('heave_acc_rms', math.nan):.4g} m/s^2, harvested_power "
          f"{v['harvested_power']:.4g} W over {summary.window[0]:g}-{summary.window[1]:g} s")
    if sim.fallback and asked is not None:    # the default falls back without a word
        print(f"--method {args.method}: ran {sim.engine} instead ({sim.fallback})")
    print(f"wrote {len(written)} files to {args.out}/")
    if removed:
        print(f"removed {', '.join(Path(p).name for p in removed)} of an earlier run (not written by this one)")
    return 0


def _times(args, natural: float, kind: str) -> tuple[np.ndarray, float, float]:
    """The output times, the duration asked for and the start-up interval left out of the summary."""
    duration = natural if args.duration is None else args.duration
    n = int(math.floor(duration / args.dt + 1e-9))
    if n < 4:
        raise ConfigError("--duration", duration, f"at least 4 steps of --dt = {args.dt:g} s")
    if args.discard is not None:
        discard = args.discard
    else:   # a bump meets a car at rest: no start-up transient to leave out
        discard = 0.0 if kind == "bump" else min(MAX_DISCARD, DISCARD_FRACTION * duration)
    if not discard < 0.9 * duration:
        raise ConfigError("--discard", discard, f"a start-up interval shorter than the run ({duration:g} s)")
    return args.dt * np.arange(n + 1), duration, discard


def _check_size(args, model, duration: float) -> None:
    """Refuse a run whose CSV or simulated states would be too large, before it is run.

    The error names ``--dt`` when it is below its default, else ``--duration``.
    """
    n_float = duration / args.dt
    key, value = ("--dt", args.dt) if args.dt < defaults.get("simulation.output_step") else ("--duration", duration)
    system = model.system
    mech, net = system.mechanics, system.network
    n_states = model.assembly().z0.size
    motors = sum(element_type(b.element).harvests for b in net.branches)
    n_cols = (4 + len(mech.road_names) + len(mech.cylinders) + 2 * mech.n_dof + len(net.all_nodes)
              + len(net.branches) + len(net.shunts) + 2 * motors)
    csv_bytes = (n_float + 1) * n_cols * CELL_CHARS
    if not csv_bytes <= args.max_output * 1e9:
        raise ConfigError(key, value, f"a shorter run or a larger --dt: the CSV would be about "
                                      f"{format_bytes(csv_bytes)}, above --max-output {args.max_output:g} GB")
    per_sample = (n_states + n_cols) * BYTES_PER_STATE_SAMPLE + SYNTHESIS_BYTES_PER_SAMPLE * len(mech.road_names)
    check_memory((n_float + 1) * per_sample, "the simulated states", key, value, "a shorter run or a larger --dt")


def _write(out: Path, args, cfg, sim, system, road, doc: dict, kind: str) -> list:
    """summary.json, timing.json, the time series (CSV, Parquet when it can) and the PNG traces, all at
    once; then the files of :data:`FILES` that an earlier run left and this one did not write are removed.
    Returns the paths written and those removed."""
    from hiirs.analysis.time_traces import csv_text, parquet_bytes, time_series_columns, trace_figures, write_outputs
    from hiirs.numerics.parallel import Forked

    # the traces drawn in a forked child while this process formats the tables
    with Forked(lambda: trace_figures(sim, system, title=f"{cfg.name}: {kind}", absolute=not args.linear)) as figures:
        columns = time_series_columns(sim, system, road)
        # the wall time apart from the results, so that two identical runs give identical summaries
        files = {"summary.json": json_document(doc), "timing.json": json_document({"wall_time_s": sim.wall_time}),
                 "timeseries.csv": csv_text(columns)}
        frame = _parquet(columns)
        if frame is not None:
            files["timeseries.parquet"] = parquet_bytes(*frame)
        files.update(figures.result())
    written = write_outputs(out, files, key="--out")
    return written, remove_stale(out, FILES, files)


def _model(args, cfg):
    """The physical model: linear, or charged to ``--charge-pressure`` (else the configuration's;
    its bounds are checked there, as for ``hiirs export fmu`` and the explorer)."""
    from hiirs.config.physical import model_from_options

    return model_from_options(cfg, linear=args.linear, charge_pressure=args.charge_pressure)


def _parquet(columns):
    """The Parquet table when pyarrow is importable, else None."""
    from hiirs.output.frames import MissingDependencyError, require

    try:
        require("pyarrow", "the Parquet time series")
        from hiirs.analysis.time_traces import parquet_frame

        return parquet_frame(columns)
    except MissingDependencyError:
        return None
