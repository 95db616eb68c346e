"""``hiirs sweep``: a design study over many parameter values (chunked, resumable)."""

from __future__ import annotations

from hiirs.cli.common import add_progress_option, show_progress
from hiirs.output import from_config, set_current
from hiirs.output.frames import check_parquet
from hiirs.output.guards import set_memory_limit
from hiirs.sweep.runner import run_sweep
from hiirs.sweep.spec import load_spec

NAME = "sweep"
HELP = "evaluate many designs from a sweep specification (TOML) into a CSV"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Vary configuration parameters over a grid, a Latin hypercube or "
                                   "a Sobol sequence, compute RMS responses, harvested power and modal "
                                   "metrics of every design (batched over designs and frequencies), "
                                   "and write one CSV row per design with its Pareto flags. Work is "
                                   "checkpointed per chunk in <out>.parts/ so an interrupted run can "
                                   "be resumed. --config/--set replace or amend the specification's "
                                   "base configuration.")
    p.add_argument("--spec", required=True, metavar="FILE", help="sweep specification (TOML)")
    p.add_argument("--out", metavar="PATH", default=None,
                   help="output CSV (default: the specification's output.path)")
    p.add_argument("--scheduler", metavar="tcp://HOST:PORT", default=None,
                   help="run the chunks on this Dask scheduler (default: local processes)")
    p.add_argument("--workers", type=int, default=None,
                   help="local worker processes (default: every core; 1 runs in this process)")
    p.add_argument("--resume", action="store_true",
                   help="keep the finished chunks of an interrupted run of the same sweep")
    p.add_argument("--quiet", action="store_true", help="no progress (as --no-progress)")
    add_progress_option(p)
    p.add_argument("--pareto", metavar="PNG", default=None, help="plot the Pareto fronts")
    p.add_argument("--keep-parts", action="store_true", help="keep the chunk files after assembling")
    p.add_argument("--parquet", metavar="PATH", default=None,
                   help="also write the table as Parquet (needs pyarrow: pip install 'hiirs[io]')")


def run(args) -> int:
    set_memory_limit(args.memory_limit)
    if args.parquet is not None:
        check_parquet(args.parquet)  # pyarrow and the path, before anything is computed
    spec = load_spec(args.spec, config_path=args.config, overrides=tuple(args.overrides))
    set_current(from_config(spec.config, spec.overrides, config_file=spec.config_path))
    res = run_sweep(spec, out=args.out, scheduler=args.scheduler, workers=args.workers,
                    resume=args.resume, quiet=not show_progress(args), pareto_png=args.pareto,
                    keep_parts=args.keep_parts)
    if args.parquet is not None:
        res.to_parquet(args.parquet)
    fronts = ", ".join(f"{k}: {v}" for k, v in res.pareto.items()) or "none"
    print(f"{res.n_design} designs in {res.n_chunks} chunks ({res.computed} computed, "
          f"{res.skipped} resumed, {res.backend}) in {res.seconds:.1f} s -> {res.path}; "
          f"Pareto rows {fronts}" + (f"; Parquet -> {args.parquet}" if args.parquet else ""))
    return 0
