"""``hiirs frf``: frequency response of the coupled system, as CSV (and PNG).

The response is computed and written in blocks of frequencies, so the memory stays
bounded whatever ``--points``; the size of the CSV is checked before anything is
computed (``--max-output``).
"""

from __future__ import annotations

import re

import numpy as np

from hiirs import defaults
from hiirs.cli.common import add_grid_options, check_outputs, grid_from_args, load_from_args
from hiirs.config import build_system, build_traditional
from hiirs.numerics.arrays import check_finite_response
from hiirs.errors import ConfigError
from hiirs.output import atomic_open, column, current
from hiirs.output.guards import format_bytes
from hiirs.outputs import output_name, unit_of
from hiirs.output.plotting import plot_frf
from hiirs.numerics.grid import hz_to_s
from hiirs.system import frequency_response

#: body roles whose DOFs are rotations (plotted in rad per m of road)
ROTATION_ROLES = ("roll", "pitch")
#: frequencies computed and written together
BLOCK = 2048
#: bytes of one CSV cell, for the size estimate (12 significant digits, sign, exponent, comma)
CELL_BYTES = 19
_POWER = {"displacement": "", "velocity": "/s", "acceleration": "/s^2"}

NAME = "frf"
HELP = "frequency response to every road input"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="Transfer functions of every degree of freedom, node pressure and "
                                   "branch flow per unit road displacement (magnitude and phase); "
                                   "columns 'name/road_abs [unit]' and 'name/road_deg [deg]'.")
    f_min, f_max = defaults.get("cli.frf_band")
    add_grid_options(p, f_min=f_min, f_max=f_max, points=defaults.get("cli.frf_points"),
                     spacing=defaults.get("cli.frf_spacing"))
    p.add_argument("--suspension", choices=("hiirs", "traditional"), default="hiirs",
                   help="which car (default hiirs)")
    p.add_argument("--out", required=True, metavar="CSV", help="CSV file to write ('-': standard output)")
    p.add_argument("--png", metavar="PNG", default=None, help="also plot the DOF magnitudes")
    p.add_argument("--kind", choices=("displacement", "velocity", "acceleration"), default="displacement",
                   help="response of the DOFs in the CSV and plot (default displacement)")
    p.add_argument("--outputs", metavar="NAMES", default=None,
                   help="comma-separated outputs to write: DOF names, pressure[<node>], flow[<branch>]; '*' "
                        "matches any text, e.g. 'y_b,pressure[*]' (default: all)")
    p.add_argument("--max-output", metavar="GB", type=float, default=10.0,
                   help="refuse to write a CSV estimated larger than this (default 10 GB)")


def _catalogue(system, kind: str) -> list[tuple[str, str, str, int]]:
    """(name, unit, family, index) of every output of the system."""
    mech = system.mechanics
    rot = {mech.dof_names[i] for role in ROTATION_ROLES for i in mech.role_indices(role)}
    out = [(n, ("rad/m" if n in rot else "m/m") + _POWER[kind], "dof", i) for i, n in enumerate(mech.dof_names)]
    net = system.network
    if net is not None:
        resp = frequency_response(system, hz_to_s([1.0]))
        out += [(output_name("pressure", n), f"{unit_of('pressure[x]')}/m", "p", k)
                for k, n in enumerate(resp.node_names)]
        out += [(output_name("flow", n), f"{unit_of('flow[x]')}/m", "q", k)
                for k, n in enumerate(resp.branch_names)]
    return out


def _select(catalogue, text: str | None):
    if text is None:
        return catalogue
    chosen = []
    for item in (t.strip() for t in text.split(",")):
        if not item:
            continue
        pattern = re.compile("^" + ".*".join(re.escape(p) for p in item.split("*")) + "$")
        hits = [c for c in catalogue if pattern.match(c[0]) and c not in chosen]
        if not hits and not any(pattern.match(c[0]) for c in catalogue):
            raise ConfigError("--outputs", item, f"an output name or pattern; known: "
                                                 f"{', '.join(c[0] for c in catalogue[:12])}"
                                                 + (" ..." if len(catalogue) > 12 else ""))
        chosen += hits
    if not chosen:
        raise ConfigError("--outputs", text, "at least one output")
    return chosen


def _block_columns(resp, chosen, kind: str) -> list[np.ndarray]:
    cols = [resp.frequency_hz]
    for name, _, family, k in chosen:
        if family == "dof":
            h = resp.dof(name, kind)
        elif family == "p":
            h = resp.node_pressure[:, k, :]
        else:
            h = resp.branch_inlet_flow[:, k, :]
        for j in range(len(resp.road_names)):
            cols += [np.abs(h[:, j]), np.degrees(np.angle(h[:, j]))]
    return cols


def run(args) -> int:
    check_outputs(args, "out", "png", stdout=("out",))
    cfg = load_from_args(args)
    system = build_system(cfg) if args.suspension == "hiirs" else build_traditional(cfg)
    chosen = _select(_catalogue(system, args.kind), args.outputs)
    roads = system.mechanics.road_names
    n_cols = 1 + 2 * len(roads) * len(chosen)
    if not (isinstance(args.max_output, float) and args.max_output > 0):
        raise ConfigError("--max-output", args.max_output, "a positive size in GB")
    size = float(args.points) * n_cols * CELL_BYTES
    if size > args.max_output * 1e9:
        raise ConfigError("--points", args.points,
                          f"fewer points or --outputs: the CSV would be about {format_bytes(size)}, above "
                          f"the limit of {args.max_output:g} GB (--max-output)")
    grid = grid_from_args(args)
    f = grid.f
    header = [column("f_hz", "Hz")]
    suffix = "" if args.kind == "displacement" else f"_{args.kind[:3]}"
    for name, unit, family, _ in chosen:
        shown = name + suffix if family == "dof" else name
        for road in roads:
            header += [column(f"{shown}/{road}_abs", unit), column(f"{shown}/{road}_deg", "deg")]
    prov = current()
    with atomic_open(args.out, "w") as fh:
        fh.write(prov.csv_comment() + ",".join(header) + "\n")
        for a in range(0, f.size, BLOCK):
            with np.errstate(all="ignore"):       # a response that overflows is refused below, in one line
                resp = frequency_response(system, grid.s[a:a + BLOCK])
                block = np.column_stack(_block_columns(resp, chosen, args.kind))
            check_finite_response(block, f[a:a + BLOCK])    # before the block is written: no NaN rows
            fh.write("".join(",".join(f"{v:.12g}" for v in row) + "\n" for row in block))
    if args.png:
        mech = system.mechanics
        rotations = tuple(mech.dof_names[i] for role in ROTATION_ROLES for i in mech.role_indices(role))
        most = defaults.get("cli.frf_plot_points")   # a plot needs no more
        sp = grid.s if f.size <= most else grid.s[np.linspace(0, f.size - 1, most).astype(int)]
        plot_frf(frequency_response(system, sp), args.png, kind=args.kind,
                 title=f"{prov.label}: {args.suspension} FRF", rotations=rotations)
    if args.out != "-":
        print(f"wrote {args.out}" + (f" and {args.png}" if args.png else ""))
    return 0
