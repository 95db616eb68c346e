"""``hiirs calibrate``: fit unstated parameters to target results."""

from __future__ import annotations

from hiirs.calibration import calibrate, parameter
from hiirs.calibration.targets import builtin_target, target_from_json
from hiirs.cli.common import (add_progress_option, check_outputs, load_from_args, print_json, progress_for, seed,
                               write_json)
from hiirs.errors import ConfigError
from hiirs.output import unit_text
from hiirs.output.guards import check_memory

NAME = "calibrate"
HELP = "fit unstated parameters to the paper's tables or to your own measurements"
DEFAULT_PARAMS = "ha_mean_pressure,la_mean_pressure,line_length"
#: bytes per design of one generation of the global search (its system and its modal sweep)
BYTES_PER_DESIGN = 2e5
#: bytes kept per evaluated design (its values, model values and residuals)
BYTES_PER_RECORD = 1e3


#: the options of --global alone and their defaults
GLOBAL_DEFAULTS = {"popsize": 6, "generations": 40, "seed": 0, "tolerance": 0.05}


def register(sub, parent) -> None:
    from hiirs.calibration import PARAMETERS

    names = ", ".join(p.name for p in PARAMETERS)
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Bounded least squares on relative residuals (log ratio for powers). "
                                   f"Parameters: {names}.")
    p.add_argument("--target", default="table3",
                   help="table3 (modes), table7 (powers), table3,table7, or a JSON file "
                        "{'modes': {label: {frequency_hz, damping_ratio}}, 'power': [...]} (default table3)")
    p.add_argument("--params", default=None,
                   help=f"comma-separated parameter names (default {DEFAULT_PARAMS}; with --global, all)")
    p.add_argument("--max-evaluations", type=int, default=60,
                   help="model evaluations at most, a hard cap (default 60)")
    p.add_argument("--global", dest="global_search", action="store_true",
                   help="global search (differential evolution, each generation one batched modal sweep) over "
                        "the parameters' plausible ranges, then a least-squares polish; modal targets only")
    p.add_argument("--popsize", type=int, default=None,
                   help=f"with --global: population per parameter (default {GLOBAL_DEFAULTS['popsize']})")
    p.add_argument("--generations", type=int, default=None,
                   help=f"with --global: generations at most (default {GLOBAL_DEFAULTS['generations']})")
    p.add_argument("--seed", type=seed, default=None,
                   help=f"with --global: seed of the optimiser (default {GLOBAL_DEFAULTS['seed']})")
    p.add_argument("--tolerance", type=float, default=None,
                   help="with --global: largest |relative residual| that meets the target "
                        f"(default {GLOBAL_DEFAULTS['tolerance']:g})")
    p.add_argument("--json", action="store_true", help="print the result as JSON")
    p.add_argument("--save", metavar="FILE", default=None, help="also write the result as JSON")
    add_progress_option(p)


def run(args) -> int:
    check_outputs(args, "save", stdout=("save",))
    from hiirs.calibration import PARAMETERS

    names = args.params if args.params is not None else (
        ",".join(p.name for p in PARAMETERS) if args.global_search else DEFAULT_PARAMS)
    params = tuple(parameter(n.strip()) for n in names.split(",") if n.strip())
    if args.target in ("table3", "table7") or "," in args.target and not args.target.endswith(".json"):
        target = builtin_target(args.target)
    else:
        target = target_from_json(args.target)
    if args.global_search:
        for name, value in GLOBAL_DEFAULTS.items():
            if getattr(args, name) is None:
                setattr(args, name, value)
        _check_size(args, len(params))
        return _global(args, target, params)
    given = [name for name in GLOBAL_DEFAULTS if getattr(args, name) is not None]
    if given:                                    # the local fit takes none of them: refused, not ignored
        option = f"--{given[0]}"
        raise ConfigError(option, getattr(args, given[0]), "--global with it (the local fit takes only "
                                                           "--max-evaluations)")
    cfg = load_from_args(args)
    bar = progress_for(args, args.max_evaluations, label=NAME, unit="evaluations")
    try:
        res = calibrate(target, params, cfg, max_evaluations=args.max_evaluations, progress=bar.update)
    finally:
        bar.close()
    if args.save:
        write_json(args.save, res.to_dict(), key="--save")
    if args.json:
        print_json(res.to_dict())
        return 0
    print(f"target {res.target}: {'converged' if res.success else 'stopped'} after {res.n_evaluations} "
          f"evaluations ({res.message})")
    print(f"\n{'parameter':>24} {'initial':>12} {'fitted':>12} {'± 1σ':>12}  unit")
    for p, a, v, e, b in zip(res.parameters, res.initial, res.values, res.stderr, res.at_bound):
        print(f"{p.name:>24} {a:12.5g} {v:12.5g} {e:12.3g}  {unit_text(p.unit)}{'  (at range limit)' if b else ''}")
    print(f"\n{'quantity':>38} {'target':>10} {'model':>10} {'residual':>9} {'initial':>9}")
    for l, t, m, r, r0 in zip(res.labels, res.target_values, res.model_values, res.residuals,
                               res.initial_residuals):
        ms = "missing" if m is None else f"{m:10.4g}"
        print(f"{l:>38} {t:10.4g} {ms:>10} {r:+9.3f} {r0:+9.3f}")
    print(f"\ncost ½Σr² = {res.cost:.4g}; apply with: " + " ".join(f"--set {o}" for o in res.overrides))
    return 0


def _check_size(args, n_params: int) -> None:
    """Refuse a population or a number of generations whose designs would not fit in memory."""
    designs = float(max(args.popsize, 1)) * n_params
    check_memory(designs * BYTES_PER_DESIGN, "one generation of the global search", "--popsize", args.popsize,
                 "a smaller population")
    check_memory(designs * (max(args.generations, 0) + 1) * BYTES_PER_RECORD, "the record of every design",
                 "--generations", args.generations, "fewer generations")


def _global(args, target, params) -> int:
    from hiirs.calibration.search import global_search

    cfg = load_from_args(args)
    # at most: the initial population, one per generation, then the polish
    designs = args.popsize * len(params) * (args.generations + 1) + max(args.max_evaluations, 0)
    bar = progress_for(args, designs, label=NAME, unit="designs")
    try:
        res = global_search(target, params, cfg, tolerance=args.tolerance, popsize=args.popsize,
                            generations=args.generations, seed=args.seed, polish_evaluations=args.max_evaluations,
                            progress=bar.update)
    finally:
        bar.close()
    if args.save:
        write_json(args.save, res.to_dict(), key="--save")
    if args.json:
        print_json(res.to_dict())
        return 0
    print(f"target {res.target}: global search over {len(res.parameters)} parameters, {res.n_designs} designs "
          f"in {res.n_generations} generations ({res.n_flagged} flagged), {res.seconds:.0f} s; {res.message}")
    print(f"\n{'parameter':>24} {'best':>12}  {'range':>23}  unit")
    for p, v in zip(res.parameters, res.values):
        print(f"{p.name:>24} {v:12.5g}  [{p.low:10.4g}, {p.high:10.4g}]  {unit_text(p.unit)}")
    print(f"\n{'quantity':>38} {'target':>10} {'model':>10} {'residual':>9}")
    for l, t, m, r in zip(res.labels, res.target_values, res.model_values, res.residuals):
        ms = "missing" if m is None else f"{m:10.4g}"
        print(f"{l:>38} {t:10.4g} {ms:>10} {r:+9.3f}")
    verdict = "meets" if res.meets else "does not meet"
    print(f"\ncost ½Σr² = {res.cost:.4g}; the best set {verdict} the target within ±{res.tolerance:g}; "
          "apply with: " + " ".join(f"--set {o}" for o in res.overrides))
    return 0
