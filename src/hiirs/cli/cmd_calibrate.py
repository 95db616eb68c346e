"""``hiirs calibrate``: fit unstated parameters to target results."""

from __future__ import annotations

from hiirs.calibration import calibrate, parameter
from hiirs.calibration.targets import builtin_target, target_from_json
from hiirs.cli.common import check_outputs, load_from_args, print_json, write_json

NAME = "calibrate"
HELP = "fit unstated parameters to the paper's tables or to your own measurements"
DEFAULT_PARAMS = "ha_mean_pressure,la_mean_pressure,line_length"


def register(sub, parent) -> None:
    from hiirs.calibration import PARAMETERS

    names = ", ".join(p.name for p in PARAMETERS)
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Bounded least squares on relative residuals (log ratio for powers). "
                                   f"Parameters: {names}.")
    p.add_argument("--target", default="table3",
                   help="table3 (modes), table7 (powers), table3,table7, or a JSON file "
                        "{'modes': {label: {frequency_hz, damping_ratio}}, 'power': [...]} (default table3)")
    p.add_argument("--params", default=DEFAULT_PARAMS,
                   help=f"comma-separated parameter names (default {DEFAULT_PARAMS})")
    p.add_argument("--max-evaluations", type=int, default=60,
                   help="model evaluations at most, a hard cap (default 60)")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--save", metavar="FILE", default=None, help="also write the result as JSON")


def run(args) -> int:
    check_outputs(args, "save", stdout=("save",))
    params = tuple(parameter(n.strip()) for n in args.params.split(",") if n.strip())
    if args.target in ("table3", "table7") or "," in args.target and not args.target.endswith(".json"):
        target = builtin_target(args.target)
    else:
        target = target_from_json(args.target)
    res = calibrate(target, params, load_from_args(args), max_evaluations=args.max_evaluations)
    if args.save:
        write_json(args.save, res.to_dict(), key="--save")
    if args.json:
        print_json(res.to_dict())
        return 0
    print(f"target {res.target}: {'converged' if res.success else 'stopped'} after {res.n_evaluations} "
          f"evaluations ({res.message})")
    print(f"\n{'parameter':>24} {'initial':>12} {'fitted':>12} {'± 1σ':>12}  unit")
    for p, a, v, e, b in zip(res.parameters, res.initial, res.values, res.stderr, res.at_bound):
        print(f"{p.name:>24} {a:12.5g} {v:12.5g} {e:12.3g}  {p.unit}{'  (at range limit)' if b else ''}")
    print(f"\n{'quantity':>38} {'target':>10} {'model':>10} {'residual':>9} {'initial':>9}")
    for l, t, m, r, r0 in zip(res.labels, res.target_values, res.model_values, res.residuals,
                               res.initial_residuals):
        ms = "missing" if m is None else f"{m:10.4g}"
        print(f"{l:>38} {t:10.4g} {ms:>10} {r:+9.3f} {r0:+9.3f}")
    print(f"\ncost ½Σr² = {res.cost:.4g}; apply with: " + " ".join(f"--set {o}" for o in res.overrides))
    return 0
