"""``hiirs optimise``: the comfort–energy front of a circuit, searched on the statistical
linearisation and verified by simulation ensembles (docs/optimise.md)."""

from __future__ import annotations

import csv
import importlib.util
import io
from pathlib import Path

from hiirs.cli.common import add_progress_option, json_document, load_from_args, progress_for
from hiirs.errors import ConfigError
from hiirs.output import current
from hiirs.output.files import atomic_write_bytes, atomic_write_text
from hiirs.output.folders import atomic_folder, check_output_folder
from hiirs.output.frames import MissingDependencyError
from hiirs.output.plotting import figure_png
from hiirs.output.provenance import column, png_with_provenance
from hiirs.sweep.assemble import column_unit

NAME = "optimise"
HELP = "comfort–energy front of the circuit: NSGA-II on the statistical linearisation, verified by simulation"
#: the specification taken without --spec, for the configuration of the same name
SPECS = Path(__file__).resolve().parents[1] / "optimise" / "specs"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Search the configuration's design (the [[parameters]] of a specification) "
                                   "for the front of ride comfort against harvested power with NSGA-II (pymoo) "
                                   "on the statistical linearisation, under constraints on suspension travel "
                                   "and dynamic tyre load; simulate every front point as a seed ensemble and "
                                   "mark those where the surrogate misses the ensemble mean by more than the "
                                   "tolerance. Writes front.json, front.csv, designs.csv and front.png into "
                                   "--out. Needs pymoo: pip install 'hiirs[optimise]'.")
    p.add_argument("--spec", metavar="FILE", default=None,
                   help="search specification (TOML, docs/optimise.md; default: the built-in one of the "
                        "configuration, where it has one)")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    for name, kind, what in (("population", int, "NSGA-II population"), ("generations", int, "generations"),
                             ("seed", int, "seed of the search"), ("points", int, "front points verified")):
        p.add_argument(f"--{name}", type=kind, default=None, metavar="N", help=f"{what} (default: the spec's)")
    p.add_argument("--verify-seeds", type=int, default=None, metavar="N",
                   help="road realisations of each verification (default: the spec's simulation.seeds)")
    p.add_argument("--verify-duration", type=float, default=None, metavar="S",
                   help="seconds simulated per verification run (default: the spec's simulation.duration)")
    p.add_argument("--quiet", action="store_true", help="no progress output (as --no-progress)")
    add_progress_option(p)


def _spec_path(args, cfg_name: str) -> Path:
    if args.spec is not None:
        return Path(args.spec)
    path = SPECS / f"{cfg_name}.toml"
    if not path.is_file():
        known = sorted(p.stem for p in SPECS.glob("*.toml"))
        raise ConfigError("--spec", None, f"a search specification (built in only for {known})")
    return path


#: the specification's entry each option replaces -> the option
_OPTIONS = {"optimise.population": "--population", "optimise.generations": "--generations", "optimise.seed": "--seed",
            "optimise.points": "--points", "simulation.seeds": "--verify-seeds",
            "simulation.duration": "--verify-duration"}


def _changes(args) -> dict:
    opt = {k: getattr(args, k) for k in ("population", "generations", "seed", "points") if getattr(args, k) is not None}
    sim = {}
    if args.verify_seeds is not None:
        sim["seeds"] = args.verify_seeds
    if args.verify_duration is not None:
        sim["duration"] = args.verify_duration
    return {"optimise": opt, "simulation": sim}


def _csv(rows, header) -> str:
    buf = io.StringIO()
    prov = current()
    if prov is not None:
        buf.write(prov.csv_comment())
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(header)
    w.writerows(rows)
    return buf.getvalue()


def _front_csv(doc: dict) -> str:
    units, keys = doc["units"], [p["key"] for p in doc["search"]["parameters"]]
    metrics = list(doc["base"]["metrics"])
    header = ["design", "rank [1]", "verified [1]", "simulated_feasible [1]"] + [column(k, units[k]) for k in keys]
    for m in metrics:
        for r in doc["roads"]:
            header += [column(f"{m}_{what}@{r}", units[m] if what != "difference" else "1")
                       for what in ("surrogate", "simulated_mean", "simulated_ci95", "difference")]
    rows = []
    for p in doc["points"]:
        row = [p["design"], p["rank"], int(p["verified"]), int(p["simulated_feasible"])]
        row += [repr(p["values"][k]) for k in keys]
        for m in metrics:
            for r in doc["roads"]:
                v = p["metrics"][m][r]
                row += [repr(float(v[w])) for w in ("surrogate", "simulated_mean", "simulated_ci95", "difference")]
        rows.append(row)
    return _csv(rows, header)


def _designs_csv(res) -> str:
    s = res.spec.search
    cols = list(res.search.columns)
    header = ["design", "generation [1]", "feasible [1]"] + [column(p.key, p.unit) for p in s.parameters]
    header += [column(c, column_unit(s, c) or "1") for c in cols]
    rows = [[k, int(res.search.generation[k]), int(res.search.feasible[k])]
            + [repr(float(v)) for v in res.search.values[k]] + [repr(float(res.search.columns[c][k])) for c in cols]
            for k in range(res.search.values.shape[0])]
    return _csv(rows, header)


def _summary(doc: dict) -> str:
    v, sr = doc["verification"], doc["search"]
    return (f"{sr['evaluations']} designs searched ({sr['feasible']} feasible) in {sr['wall_time_s']:.1f} s; "
            f"{v['points']} front points simulated ({v['seeds']} seeds x {v['duration_s']:g} s) in "
            f"{v['wall_time_s']:.1f} s, {v['verified']} within {100 * v['tolerance']:g} % of the ensemble")


def run(args) -> int:
    check_output_folder(args.out, "--out")   # before anything is computed
    if importlib.util.find_spec("pymoo") is None:
        raise MissingDependencyError("hiirs optimise needs pymoo, which is not installed; install it with: "
                                     "pip install 'hiirs[optimise]'")
    from hiirs.optimise.front import front_document, verify_front
    from hiirs.optimise.figure import plot_front
    from hiirs.optimise.search import run_search
    from hiirs.optimise.spec import load_optimise_spec

    cfg = load_from_args(args)
    changes = _changes(args)
    try:
        spec = load_optimise_spec(_spec_path(args, cfg.name), config=cfg, changes=changes)
    except ConfigError as exc:   # a value given on the command line is named by its option
        option = _OPTIONS.get(exc.key)
        table, _, entry = exc.key.partition(".")
        if option is None or entry not in changes.get(table, {}):
            raise
        raise ConfigError(option, exc.value, exc.expected) from None
    bar = progress_for(args, spec.population * (spec.generations + 1) + spec.points + 1, label=NAME,
                       unit="designs")
    try:
        search = run_search(spec, on_evaluated=bar.update)
        bar.note("verifying the front by simulation")
        res = verify_front(spec, search, progress=bar.update)
    finally:
        bar.close()
    doc = front_document(res)
    png = figure_png(plot_front(doc))
    prov = current()
    with atomic_folder(args.out, "--out") as tmp:
        atomic_write_text(tmp / "front.json", json_document(doc))
        atomic_write_text(tmp / "front.csv", _front_csv(doc))
        atomic_write_text(tmp / "designs.csv", _designs_csv(res))
        atomic_write_bytes(tmp / "front.png", png_with_provenance(png, prov) if prov is not None else png)
    if not args.quiet:
        print(_summary(doc) + f" -> {args.out}/")
    return 0
