"""``hiirs report``: the design report of any configuration (modes, FRF, road, power, cornering)."""

from __future__ import annotations

import sys

from hiirs.cli.bounds import speeds_kmh
from hiirs.cli.common import add_progress_option, load_from_args, road_classes, show_progress
from hiirs.cli.leg_law import add_leg_law_option, leg_law_of
from hiirs.output import current
from hiirs.output.folders import check_output_folder
from hiirs.report.design import LINEARISATIONS, ROLL_ARM, TURN_DURATION, design_steps
from hiirs.report.front_section import front_step, read_front
from hiirs.report.runner import write_report

NAME = "report"
HELP = "design report of any configuration against its traditional car"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Certified modes, frequency response, random road response "
                                   "(ISO 8608, lateral coherence, wheelbase delay; ISO 2631-1 "
                                   "vibration total value), harvested power and energy balance, "
                                   f"roll gradient (CG {ROLL_ARM:g} m above the roll axis, "
                                   f"{TURN_DURATION:g} s turn) and sensitivities of the "
                                   "configuration, each against its traditional car: report.html "
                                   "(self-contained), report.md, results.json, CSVs and PNGs.")
    p.add_argument("--out", required=True, metavar="DIR", help="output folder")
    p.add_argument("--road-class", default="B,C", metavar="CLASSES",
                   help="ISO 8608 classes, comma-separated (default B,C)")
    p.add_argument("--speed", default="36,72,108", metavar="KMH",
                   help="speeds in km/h, comma-separated (default 36,72,108; or with a unit: '20 m/s')")
    p.add_argument("--linearisation", choices=LINEARISATIONS, default="linear",
                   help="linear: every element about its configured operating point (default); statistical: "
                        "the road, power and sensitivity sections take the HIIRS circuit at the fixed point of "
                        "its statistical linearisation on each road (docs/statistical-linearisation.md)")
    add_leg_law_option(p)
    p.add_argument("--front", metavar="DIR", default=None,
                   help="add the comfort-energy front of this hiirs optimise output folder (docs/optimise.md)")
    p.add_argument("--quiet", action="store_true", help="no progress output (as --no-progress)")
    add_progress_option(p)


def run(args) -> int:
    check_output_folder(args.out, "--out")   # every file of the folder, before anything is computed
    front = None if args.front is None else read_front(args.front)
    classes = road_classes(args.road_class)
    speeds = speeds_kmh(args.speed, "--speed")
    cfg = load_from_args(args)
    from hiirs.road.settings import road_spectrum

    for c in classes:
        road_spectrum(cfg.road, c)  # an unknown class is rejected before anything runs
    statistical, law = args.linearisation == "statistical", leg_law_of(args)
    if statistical:
        from hiirs.statlin.fixedpoint import supported_charge

        supported_charge(cfg)  # a circuit without one charge pressure is rejected as by `hiirs road`
    intro = (f"Design report of the configuration `{cfg.name}` produced by `hiirs report`: every "
             "analysis for this vehicle and circuit, against the same vehicle on the conventional "
             "suspension of its `[traditional]` table. Stated assumptions of the configuration are "
             "listed by `hiirs config assumptions`; the equations are in `docs/model.md` and "
             "`docs/full-car.md`.")
    if statistical:
        intro += (" **Linearisation: statistical.** The road, power and sensitivity sections take the HIIRS "
                  "circuit at the fixed point of its statistical linearisation on each road "
                  "(`docs/statistical-linearisation.md`); the modes, the frequency response and the cornering "
                  "are those of the configured linear model.")
        if law != "relay":
            intro += f" The rectifier legs take the `{law}` law."
    steps = design_steps(classes, speeds, args.linearisation, leg_law=law)
    if front is not None:
        steps += (("front", "Comfort–energy front", front_step(front)),)
    result = write_report(cfg, args.out, steps=steps,
                          title=f"hiirs design report: {cfg.name}", intro=intro, quiet=not show_progress(args),
                          provenance=current())
    if not args.quiet:
        print(f"wrote {len(result.files)} files to {args.out}/ in {result.elapsed:.1f} s")
    if result.failed:
        sys.stderr.write(f"hiirs report: {len(result.failed)} analysis(es) failed: "
                         f"{', '.join(result.failed)} (see the report)\n")
        return 1
    return 0
