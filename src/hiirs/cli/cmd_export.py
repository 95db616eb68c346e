"""``hiirs export statespace``: the linear model as an LTI state space (``.npz``, ``.mat``, ``.json``).

Inputs the road elevations (and the rates of those whose tyre has damping), outputs the
body accelerations, travels, tyre loads, node pressures and motor speeds, chamber
compliance included (docs/export.md). ``--order N`` writes the balanced truncation to
``N`` states and prints its Hankel singular values and error bound.

``hiirs export fmu``: the physical model (nonlinear laws by default, ``--linear`` for the
linearised ones) as an FMI 2.0 Model Exchange FMU, compiled with gcc (docs/export.md).
"""

from __future__ import annotations

from hiirs.cli.common import check_outputs, load_from_args
from hiirs.errors import ConfigError

NAME = "export"
HELP = "export the linear model (state space) or the physical model (FMU) for other tools"

#: Hankel singular values printed at most
SHOWN = 12


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, help=HELP, description="Export a model of the configured car for other tools.")
    kinds = p.add_subparsers(dest="export_kind", metavar="WHAT")
    kinds.required = True
    s = kinds.add_parser("statespace", parents=[parent], help="the linear model x' = A x + B u, y = C x + D u",
                         description="The linear model (linear laws, rational line model, chamber compliance) "
                                     "as x' = A x + B u, y = C x + D u: inputs the road elevations, outputs "
                                     "the body accelerations, suspension travels, tyre loads, node pressures "
                                     "and motor speeds. The format follows the suffix of --out.")
    s.add_argument("--out", required=True, metavar="FILE", help="model.npz, model.mat or model.json")
    s.add_argument("--order", type=int, default=None, metavar="N",
                   help="write the balanced truncation to N states (default: the full model)")
    s.add_argument("--line-segments", type=int, default=None, metavar="K",
                   help="pi-sections per line in the rational line model (default 2)")
    _register_fmu(kinds, parent)


def _register_fmu(kinds, parent) -> None:
    f = kinds.add_parser("fmu", parents=[parent], help="the physical model as an FMI 2.0 Model Exchange FMU",
                         description="The physical model (vehicle, chambers, every element's time-domain law, "
                                     "the line models) as an FMI 2.0 Model Exchange FMU with C sources and a "
                                     "linux64 binary built by gcc: inputs the road elevations and rates under "
                                     "the wheels, outputs the body accelerations, suspension travels, tyre "
                                     "loads, node pressures, motor speeds and electrical powers; it starts at "
                                     "the static operating point. By default the NONLINEAR laws at the "
                                     "configuration's charge pressure (as hiirs simulate); --linear exports the "
                                     "linearised laws (pressures are deviations).")
    f.add_argument("--out", required=True, metavar="FILE", help="the FMU file, car.fmu")
    f.add_argument("--linear", action="store_true", help="the linearised laws (pressures are deviations)")
    f.add_argument("--charge-pressure", metavar="P", default=None,
                   help="charge pressure of the nonlinear laws, absolute (e.g. '1.77 MPa'; default: the "
                        "accumulators' common mean pressure)")
    f.add_argument("--outputs", metavar="NAMES", default=None,
                   help="comma-separated outputs or groups (heave_acc, travel, pressure[hp], "
                        "harvested_power, ...; default all)")


def _fmu(args) -> int:
    from hiirs.export.fmu import export_fmu_from_config

    check_outputs(args, "out")
    names = None
    if args.outputs is not None:
        names = [n.strip() for n in args.outputs.split(",")]
        if not all(names):
            raise ConfigError("--outputs", args.outputs, "comma-separated output names")
    info = export_fmu_from_config(load_from_args(args), args.out, linear=args.linear,
                                  charge_pressure=args.charge_pressure, outputs=names)
    print(f"wrote {info.path}: FMI 2.0 Model Exchange, {info.laws} laws, {info.n_states} states, "
          f"{info.n_inputs} inputs, {info.n_outputs} outputs")
    return 0


def run(args) -> int:
    if args.export_kind == "fmu":
        return _fmu(args)
    from hiirs.export.files import _format, write_statespace

    check_outputs(args, "out")
    _format(args.out, "--out")
    if args.order is not None and args.order < 1:
        raise ConfigError("--order", args.order, "a positive number of states")
    if args.line_segments is not None and args.line_segments < 1:
        raise ConfigError("--line-segments", args.line_segments, "a positive number of sections")
    from hiirs.export.balanced import balanced_truncation
    from hiirs.export.statespace import statespace_from_config
    from hiirs.laws.line import LineModel

    cfg = load_from_args(args)
    line = LineModel() if args.line_segments is None else LineModel(segments=args.line_segments)
    model = statespace_from_config(cfg, line)
    full = model.a.shape[0]
    if args.order is not None:
        if args.order > full:
            raise ConfigError("--order", args.order, f"at most the full order {full}")
        model = balanced_truncation(model, args.order)
    write_statespace(model, args.out)
    meta = model.metadata
    print(f"wrote {args.out}: {len(model.states)} states, {len(model.inputs)} inputs, {len(model.outputs)} "
          f"outputs; stable: {meta['stable']} (max Re(eig) = {meta['max_real_eigenvalue']:.3g} 1/s)")
    if meta["eliminated_states"]:
        print(f"conserved quantity removed with state(s) {', '.join(meta['eliminated_states'])}")
    red = meta.get("reduction")
    if red:
        hsv = red["hankel_singular_values"]
        print(f"balanced truncation {red['full_order']} -> {red['order']} states; error bound "
              f"2*sum(sigma_k, k > {red['order']}) = {red['error_bound']:.3g} (weighted outputs)")
        print("Hankel singular values: " + ", ".join(f"{v:.3g}" for v in hsv[:SHOWN])
              + (" ..." if len(hsv) > SHOWN else ""))
    return 0
