"""``hiirs export statespace``: the linear model as an LTI state space (``.npz``, ``.mat``, ``.json``).

Inputs the road elevations (and the rates of those whose tyre has damping), outputs the
body accelerations, travels, tyre loads, node pressures and motor speeds, chamber
compliance included (docs/export.md). ``--order N`` writes the balanced truncation to
``N`` states and prints its Hankel singular values and error bound.
"""

from __future__ import annotations

from hiirs.cli.common import check_outputs, load_from_args
from hiirs.errors import ConfigError

NAME = "export"
HELP = "export the linear model (state space) for other tools"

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


def run(args) -> int:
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
