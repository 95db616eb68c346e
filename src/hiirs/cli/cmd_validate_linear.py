"""``hiirs validate-linear``: the frequency model against the nonlinear simulation, side by side."""

from __future__ import annotations

import math
from pathlib import Path

from hiirs import defaults
from hiirs.cli.bounds import speeds_kmh
from hiirs.config.plausible import check_physical
from hiirs.cli.common import (add_progress_option, count, load_from_args, print_json, progress_for,
                               road_classes, seed, write_json)
from hiirs.config import build_model
from hiirs.config.units import to_si
from hiirs.errors import ConfigError
from hiirs.numerics.kernel_cache import compile_notice
from hiirs.numerics.ode.methods import METHODS, default_method
from hiirs.output import atomic_open, check_output_path, current
from hiirs.output.guards import check_memory
from hiirs.analysis.time_summary import check_window
from hiirs.analysis.validity import CLASSES, SPEEDS_KMH, validate_linear

NAME = "validate-linear"
HELP = "where the linear model holds: frequency model against the nonlinear time-domain simulation"

#: bytes per output sample of one road: the states, the traces, the synthesised tracks and the summary
BYTES_PER_SAMPLE = 8.0e3
#: the configuration used when --config is not given
DEFAULT_CONFIG = "physical_hiirs"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="For each ISO 8608 class and speed: the frequency-domain model (check valves "
                                   "linearised at their operating pressure drop, accumulators at their assumed mean "
                                   "pressures) and the simulation of the same configuration with the nonlinear laws "
                                   "(one-way valves, polytropic gas) from the charged operating point, side by side: "
                                   "harvested power, RMS heave and roll accelerations over the analysis band, mean "
                                   "accumulator and chamber pressures, with the differences; also the lowest motor "
                                   "speed, whether the mean pressures settled and the cavitation time. Without "
                                   f"--config the '{DEFAULT_CONFIG}' preset (two four-valve rectifiers) is used.")
    p.add_argument("--road-class", "--classes", dest="classes", default=",".join(CLASSES), metavar="CLASSES",
                   help=f"ISO 8608 classes, comma-separated (default {','.join(CLASSES)}; --classes is the "
                        "old spelling)")
    p.add_argument("--speed", "--speeds", dest="speeds", default=",".join(f"{v:g}" for v in SPEEDS_KMH),
                   metavar="KMH", help="speeds in km/h, comma-separated (default 36,72,108; or with a unit: '20 m/s'; --speeds is the old "
                                       "spelling)")
    p.add_argument("--duration", type=float, default=16.0, metavar="S",
                   help="simulated window compared, s (default 16)")
    p.add_argument("--warmup", type=float, default=2.0, metavar="S",
                   help="start-up simulated first and left out, s (default 2)")
    p.add_argument("--rtol", type=float, default=1e-4, help="integrator tolerance (default 1e-4)")
    p.add_argument("--method", choices=METHODS, default=None,
                   help="integrator of the simulations (default RadauIIA-numba, the same steps as RadauIIA compiled, "
                        "where numba is installed; RadauIIA otherwise)")
    p.add_argument("--seed", type=seed, default=1, help="seed of the road synthesis (default 1)")
    p.add_argument("--seeds", type=count, default=1, metavar="N",
                   help="road realisations (seeds --seed, --seed + 1, ...): each simulated value is their mean and "
                        "its statistical error their Student t 95 %% interval (default 1)")
    p.add_argument("--windows", type=count, default=4, metavar="K",
                   help="with one seed, the statistical error comes from K windows of the record (batch means; "
                        "default 4)")
    p.add_argument("--workers", type=count, default=1, metavar="N",
                   help="local processes the roads are simulated on (default 1: this process); the table is the same")
    p.add_argument("--charge-pressure", default=None, metavar="P",
                   help="charge pressure, e.g. '1.77 MPa' (default: the accumulators' common mean pressure)")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--out", default=None, metavar="DIR",
                     help="write DIR/validity.json and DIR/validity.txt (the table)")
    out.add_argument("--json", default=None, metavar="FILE", help="write the JSON to FILE ('-': standard output)")
    p.add_argument("--quiet", action="store_true", help="no progress (as --no-progress)")
    add_progress_option(p)


def _paths(args) -> tuple[Path | None, Path | None]:
    if args.out is not None:
        json_path, text_path = Path(args.out) / "validity.json", Path(args.out) / "validity.txt"
        check_output_path(json_path, "--out")
        check_output_path(text_path, "--out")
        return json_path, text_path
    if args.json is not None:
        check_output_path(args.json, "--json", allow_stdout=True)
        return args.json, None
    return None, None


def _check_size(args, n_cases: int) -> None:
    """Refuse a --duration or --warmup whose samples would not fit, before anything runs."""
    for key, value in (("--duration", args.duration), ("--warmup", args.warmup)):
        if not math.isfinite(value):
            raise ConfigError(key, value, "a finite time in s")
    dt = float(defaults.get("simulation.output_step"))     # validate_linear's step
    check_window("--duration", args.duration, dt)
    samples = (max(args.duration, 0.0) + max(args.warmup, 0.0)) / dt + 1
    key, value = ("--duration", args.duration) if args.duration >= args.warmup else ("--warmup", args.warmup)
    at_once = max(1, min(args.workers, n_cases))
    check_memory(samples * BYTES_PER_SAMPLE * at_once, f"the simulated states of {at_once} road(s) at once", key,
                 value, "a shorter --duration and --warmup" + (", or fewer --workers" if at_once > 1 else ""))


def run(args) -> int:
    if args.config is None:
        args.config = DEFAULT_CONFIG
    json_path, text_path = _paths(args)
    classes = road_classes(args.classes)
    speeds = speeds_kmh(args.speeds, "--speed")
    _check_size(args, len(classes) * len(speeds))
    charge = None
    if args.charge_pressure is not None:
        charge = check_physical("--charge-pressure", to_si("--charge-pressure", args.charge_pressure, "Pa"),
                                "pressure", args.charge_pressure)
    cfg = load_from_args(args)
    model = build_model(cfg, charge_pressure=charge)
    bar = progress_for(args, len(classes) * len(speeds), label=NAME, unit="roads")
    method = args.method or default_method()
    notice = compile_notice(method)
    if notice:   # before the first road: its bar stands still while the engine compiles
        bar.note(f"{NAME}: {notice}")

    def progress(line: str) -> None:
        bar.note(line)
        bar.update(1)

    try:
        table = validate_linear(model, cfg.road, cfg.analysis.band, classes=classes, speeds_kmh=speeds,
                                duration=args.duration, warmup=args.warmup, seed=args.seed, rtol=args.rtol,
                                progress=progress, seeds=args.seeds, windows=args.windows,
                                method=method, workers=args.workers)
    finally:
        bar.close()
    data = table.to_dict()
    if json_path == "-":
        print_json(data)
        return 0
    if json_path is not None:
        write_json(json_path, data, "--out" if args.out is not None else "--json")
    if text_path is not None:
        prov = current()
        with atomic_open(text_path, "w", key="--out") as f:
            if prov is not None:
                f.write(prov.csv_comment())
            f.write(table.table() + "\n")
    print(table.table())
    return 0
