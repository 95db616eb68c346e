"""``hiirs validate-linear``: the frequency model against the nonlinear simulation, side by side."""

from __future__ import annotations

import sys
from pathlib import Path

from hiirs.cli.common import load_from_args, parse_list, print_json, road_class, write_json
from hiirs.config import build_model
from hiirs.config.units import to_si
from hiirs.errors import ConfigError
from hiirs.output import atomic_open, check_output_path, current
from hiirs.analysis.validity import CLASSES, SPEEDS_KMH, validate_linear

NAME = "validate-linear"
HELP = "where the linear model holds: frequency model against the nonlinear time-domain simulation"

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
    p.add_argument("--classes", default=",".join(CLASSES), metavar="LIST",
                   help=f"ISO 8608 classes, comma-separated (default {','.join(CLASSES)})")
    p.add_argument("--speeds", default=",".join(f"{v:g}" for v in SPEEDS_KMH), metavar="KMH",
                   help="speeds in km/h, comma-separated (default 36,72,108)")
    p.add_argument("--duration", type=float, default=16.0, metavar="S",
                   help="simulated window compared, s (default 16)")
    p.add_argument("--warmup", type=float, default=2.0, metavar="S",
                   help="start-up simulated first and left out, s (default 2)")
    p.add_argument("--rtol", type=float, default=1e-4, help="integrator tolerance (default 1e-4)")
    p.add_argument("--seed", type=int, default=1, help="seed of the road synthesis (default 1)")
    p.add_argument("--charge-pressure", default=None, metavar="P",
                   help="charge pressure, e.g. '1.77 MPa' (default: the accumulators' common mean pressure)")
    out = p.add_mutually_exclusive_group()
    out.add_argument("--out", default=None, metavar="DIR",
                     help="write DIR/validity.json and DIR/validity.txt (the table)")
    out.add_argument("--json", default=None, metavar="FILE", help="write the JSON to FILE ('-': standard output)")
    p.add_argument("--quiet", action="store_true", help="no progress lines")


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


def run(args) -> int:
    if args.config is None:
        args.config = DEFAULT_CONFIG
    json_path, text_path = _paths(args)
    classes = [road_class(c) for c in args.classes.split(",")]
    speeds = parse_list(args.speeds, "--speeds")
    if not speeds or any(not v > 0 for v in speeds):
        raise ConfigError("--speeds", args.speeds, "positive speeds in km/h")
    charge = None
    if args.charge_pressure is not None:
        charge = to_si("--charge-pressure", args.charge_pressure, "Pa")
    cfg = load_from_args(args)
    model = build_model(cfg, charge_pressure=charge)
    progress = None if (args.quiet or json_path == "-") else (lambda line: print(line, file=sys.stderr))
    table = validate_linear(model, cfg.road, cfg.analysis.band, classes=classes, speeds_kmh=speeds,
                            duration=args.duration, warmup=args.warmup, seed=args.seed, rtol=args.rtol,
                            progress=progress)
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
