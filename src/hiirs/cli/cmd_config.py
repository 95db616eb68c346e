"""``hiirs config show``: print the effective configuration as TOML."""

from __future__ import annotations

import sys

from hiirs.cli.common import load_from_args

NAME = "config"
HELP = "show the effective configuration"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, help=HELP, description="Print the configuration after every --set, as TOML.")
    p.add_argument("action", choices=("show", "assumptions"),
                   help="show: the full configuration; assumptions: each unstated value and why")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="TOML configuration (default: the built-in paper preset)")
    p.add_argument("--set", metavar="KEY=VALUE", action="append", default=[], dest="overrides",
                   help="override a configuration value (repeatable)")


def run(args) -> int:
    cfg = load_from_args(args)
    if args.action == "show":
        sys.stdout.write(cfg.toml)
    else:
        for a in cfg.assumptions:
            sys.stdout.write(f"{a.key} = {a.value}\n    {a.reason}\n")
    return 0
