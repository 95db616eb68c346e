"""``hiirs frf``: frequency response of the coupled system, as CSV (and PNG)."""

from __future__ import annotations

import numpy as np

from hiirs.cli.common import add_grid_options, frequency_grid, load_from_args
from hiirs.config import build_system, build_traditional
from hiirs.plotting import plot_frf
from hiirs.system import frequency_response

#: body roles whose DOFs are rotations (plotted in rad per m of road)
ROTATION_ROLES = ("roll", "pitch")

NAME = "frf"
HELP = "frequency response to every road input"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Transfer functions of every degree of freedom, node pressure and "
                                   "branch flow per unit road displacement (magnitude and phase).")
    add_grid_options(p, f_min=0.1, f_max=50.0, points=1000, spacing="log")
    p.add_argument("--suspension", choices=("hiirs", "traditional"), default="hiirs",
                   help="which car (default hiirs)")
    p.add_argument("--out", required=True, metavar="CSV", help="CSV file to write")
    p.add_argument("--png", metavar="PNG", default=None, help="also plot the DOF magnitudes")
    p.add_argument("--kind", choices=("displacement", "velocity", "acceleration"), default="displacement",
                   help="response of the DOFs in the CSV and plot (default displacement)")


def run(args) -> int:
    cfg = load_from_args(args)
    f = frequency_grid(args)
    system = build_system(cfg) if args.suspension == "hiirs" else build_traditional(cfg)
    resp = frequency_response(system, 2j * np.pi * f)
    resp.to_csv(args.out, kinds=(args.kind,))
    if args.png:
        mech = system.mechanics
        rotations = tuple(mech.dof_names[i] for role in ROTATION_ROLES for i in mech.role_indices(role))
        plot_frf(resp, args.png, kind=args.kind, title=f"{cfg.name}: {args.suspension} FRF",
                 rotations=rotations)
    print(f"wrote {args.out}" + (f" and {args.png}" if args.png else ""))
    return 0
