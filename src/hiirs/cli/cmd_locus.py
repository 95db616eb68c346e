"""``hiirs locus``: root locus of the certified modes over one configuration parameter (PNG and CSV)."""

from __future__ import annotations

import io
import sys
from pathlib import Path

import numpy as np

from hiirs.cli.common import add_progress_option, check_outputs, count, load_from_args, progress_for, region
from hiirs.config import build_system, with_overrides
from hiirs.errors import ConfigError, renamed
from hiirs.modal import DEFAULT_MODAL_REGION
from hiirs.modal.locus import root_locus
from hiirs.output import atomic_write_text, check_output_path, column, current
from hiirs.output.guards import check_memory
from hiirs.sweep.keys import si_value, sweepable_fields

NAME = "locus"
HELP = "root locus: the certified modes tracked as one parameter varies"
#: default number of parameter steps
DEFAULT_POINTS = 40
#: bytes per parameter step: its system (about 50 kB), its modes and its rows
BYTES_PER_STEP = 1e5


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Eigenvalues of the vehicle modes in the modal region as one configuration "
                                   "parameter varies over a range: a certified modal analysis at the first "
                                   "step, then continuation (Newton from the previous step) checked by an "
                                   "argument-principle count at every step, re-solved where the count "
                                   "disagrees. Writes a PNG and a CSV beside it. Exit code 1 if a step is "
                                   "not certified.")
    p.add_argument("--param", required=True, metavar="KEY",
                   help="sweepable configuration key, e.g. components.ha.mean_pressure")
    p.add_argument("--range", required=True, nargs=2, metavar=("LOW", "HIGH"),
                   help="parameter range with units, e.g. '0.8 MPa' '4 MPa' (or bare SI numbers)")
    p.add_argument("--points", type=count, default=DEFAULT_POINTS,
                   help=f"number of parameter steps (default {DEFAULT_POINTS})")
    p.add_argument("--out", required=True, metavar="PNG", help="PNG file to write; the CSV goes beside it")
    p.add_argument("--region", type=region, default=DEFAULT_MODAL_REGION, metavar="RE_MIN,RE_MAX,IM_MIN,IM_MAX",
                   help="search rectangle of s in 1/s (default: the modal region)")
    add_progress_option(p)


def _csv_path(out: str) -> str:
    return str(Path(out).with_suffix(".csv"))


def _csv_text(locus) -> str:
    head = [column("step", "1"), column(locus.key, locus.unit), column("mode", "1"), "label",
            column("eigenvalue_re", "1/s"), column("eigenvalue_im", "1/s"), column("frequency_hz", "Hz"),
            column("damping_ratio", "1"), column("certified", "1")]
    buf = io.StringIO()
    prov = current()
    if prov is not None:
        buf.write(prov.csv_comment())
    buf.write(",".join(head) + "\n")
    for k, v, j, lab, re, im, f, z, c in locus.rows():
        buf.write(f"{k},{v:.12g},{j},{lab},{re:.12g},{im:.12g},{f:.12g},{z:.12g},{c}\n")
    return buf.getvalue()


def run(args) -> int:
    if args.out == "-":
        raise ConfigError("--out", args.out, "a PNG file (not standard output)")
    check_outputs(args, "out")
    csv_path = _csv_path(args.out)
    if csv_path == args.out:
        raise ConfigError("--out", args.out, "a file name ending in .png")
    check_output_path(csv_path, "--out")
    cfg = load_from_args(args)
    fields = sweepable_fields(cfg)
    if args.param not in fields:
        raise ConfigError("--param", args.param, "a sweepable configuration key, one of " + ", ".join(sorted(fields)))
    unit, bound = fields[args.param]
    low = si_value("--range", args.range[0], unit, bound)
    high = si_value("--range", args.range[1], unit, bound)
    if not high > low:
        raise ConfigError("--range", " ".join(args.range), f"LOW < HIGH (in {unit})")
    for v, given in ((low, args.range[0]), (high, args.range[1])):   # the configuration's own bounds, before
        with renamed(args.param, "--range", given):                   # any step is built: the steps lie between
            with_overrides(cfg, [f"{args.param}={float(v)!r}"])
    if args.points < 2:
        raise ConfigError("--points", args.points, "an integer of at least 2")
    check_memory(args.points * BYTES_PER_STEP, "the systems and modes of every step", "--points", args.points,
                 "fewer points")
    values = np.linspace(low, high, args.points)
    systems = [build_system(with_overrides(cfg, [f"{args.param}={float(v)!r}"])) for v in values]
    bar = progress_for(args, len(systems), label=NAME, unit="steps")
    try:
        locus = root_locus(systems, values, key=args.param, unit=unit, region=args.region, progress=bar.advance_to)
    finally:
        bar.close()
    from hiirs.modal.locus_plot import plot_root_locus

    plot_root_locus(locus, args.out, title=f"{cfg.name}: root locus over {args.param}")
    atomic_write_text(csv_path, _csv_text(locus), key="--out")
    n_cont = locus.methods.count("continuation")
    print(f"{locus.n_steps} steps ({n_cont} by continuation, {locus.n_steps - n_cont} by a full modal analysis), "
          f"{locus.n_tracks} modes, {len(locus.crossings)} crossing step(s), {len(locus.label_changes)} label "
          f"change(s), {locus.seconds:.2f} s")
    print(f"wrote {args.out} and {csv_path}")
    if not locus.all_certified:
        bad = [int(k) for k in np.flatnonzero(~locus.certified)]
        sys.stderr.write(f"hiirs locus: WARNING: steps {bad} are NOT certified (count and modes found disagree)\n")
        return 1
    return 0
