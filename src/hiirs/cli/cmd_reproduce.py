"""``hiirs reproduce``: the paper's reproduction report in one command."""

from __future__ import annotations

import dataclasses
import sys

from hiirs.cli.common import add_progress_option, load_from_args, show_progress
from hiirs.output import current, set_current
from hiirs.output.folders import check_output_folder
from hiirs.report import reproduce

NAME = "reproduce"
HELP = "run every analysis of the paper and write the reproduction report"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Write report.html (self-contained), report.md, results.json, one "
                                   "CSV per table and one PNG per figure into --out.")
    p.add_argument("--out", default="report", metavar="DIR", help="output folder (default ./report)")
    p.add_argument("--quiet", action="store_true", help="no progress output (as --no-progress)")
    add_progress_option(p)


def run(args) -> int:
    check_output_folder(args.out, "--out")   # every file of the folder, before anything is computed
    cfg = load_from_args(args)
    # the output folder is left out of the recorded command line, so that runs of one
    # configuration into two folders give byte-identical results.json
    prov = current()
    cmd = list(prov.command)
    if "--out" in cmd[:-1]:
        i = cmd.index("--out")
        del cmd[i:i + 2]
    cmd = [c for c in cmd if not c.startswith("--out=")]
    prov = dataclasses.replace(prov, command=tuple(cmd))
    set_current(prov)
    result = reproduce(cfg, args.out, quiet=not show_progress(args), provenance=prov)
    if not args.quiet:
        print(f"wrote {len(result.files)} files to {args.out}/ (report.html, report.md, results.json) "
              f"in {result.elapsed:.1f} s")
    if result.failed:
        sys.stderr.write(f"hiirs reproduce: {len(result.failed)} analysis(es) failed: "
                         f"{', '.join(result.failed)} (see the report)\n")
        return 1
    return 0
