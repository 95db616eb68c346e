"""``hiirs circuit``: the schematic of the configured hydraulic circuit and strut layout (SVG or PNG).

Drawn from the configuration (:mod:`hiirs.export.circuit`; symbols in docs/circuit.md):
in the SVG every name is text and every element and node one group with an id.
"""

from __future__ import annotations

from hiirs.cli.common import check_outputs, load_from_args

NAME = "circuit"
HELP = "draw the configured hydraulic circuit (SVG or PNG)"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, parents=[parent], help=HELP,
                       description="A schematic of the configuration's hydraulic circuit in the style of "
                                   "ISO 1219-1 (cylinders, lines, restrictors, leakage, check valves along "
                                   "their free flow, accumulators, motor-generators and their load), every "
                                   "node and element named, and the vehicle's strut layout. The format "
                                   "follows the suffix of --out.")
    p.add_argument("--out", required=True, metavar="FILE", help="circuit.svg or circuit.png")


def run(args) -> int:
    from hiirs.export.circuit import FORMATS, write_circuit
    from pathlib import Path

    from hiirs.errors import ConfigError

    check_outputs(args, "out")
    if Path(args.out).suffix.lower() not in FORMATS:
        raise ConfigError("--out", args.out, f"a file ending in one of {', '.join(FORMATS)}")
    cfg = load_from_args(args)
    write_circuit(cfg, args.out)
    net = cfg.network
    print(f"wrote {args.out}: {len(net.all_nodes)} nodes, {len(net.branches)} branches, {len(net.shunts)} shunts")
    return 0
