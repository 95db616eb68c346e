"""``hiirs config show|assumptions|diff``: the effective configuration, its assumptions, its changes."""

from __future__ import annotations

import sys
import tomllib

from hiirs.cli.common import load_from_args
from hiirs.config.tree import leaves, read_preset, read_toml

NAME = "config"
HELP = "show the effective configuration"


def register(sub, parent) -> None:
    p = sub.add_parser(NAME, help=HELP, description="Print the configuration after every --set, as TOML; "
                                                    "or its assumptions; or how it differs from the preset.")
    p.add_argument("action", choices=("show", "assumptions", "diff"),
                   help="show: the full configuration; assumptions: each unstated value and why; "
                        "diff: every value that differs from the preset it is based on")
    p.add_argument("--config", metavar="FILE", default=None,
                   help="TOML configuration (default: the built-in paper preset)")
    p.add_argument("--set", metavar="KEY=VALUE", action="append", default=[], dest="overrides",
                   help="override a configuration value (repeatable)")


def _show(v) -> str:
    return repr(v) if isinstance(v, str) else str(v)


def diff_lines(effective: dict, preset: dict) -> list[str]:
    """Lines ``key: preset -> effective`` for every leaf that differs (``+`` added, ``-`` removed).

    Parameters
    ----------
    effective : dict
        The effective configuration tree.
    preset : dict
        The preset's tree.

    Returns
    -------
    list of str
    """
    a, b = leaves(preset), leaves(effective)
    lines = []
    for key in sorted(set(a) | set(b)):
        if key not in b:
            lines.append(f"- {key} = {_show(a[key])}")
        elif key not in a:
            lines.append(f"+ {key} = {_show(b[key])}")
        elif a[key] != b[key]:
            lines.append(f"  {key}: {_show(a[key])} -> {_show(b[key])}")
    return lines


def run(args) -> int:
    cfg = load_from_args(args)
    if args.action == "show":
        sys.stdout.write(cfg.toml)
    elif args.action == "assumptions":
        for a in cfg.assumptions:
            sys.stdout.write(f"{a.key} = {a.value}\n    {a.reason}\n")
    else:
        base = "paper"
        if args.config is not None:
            base = read_toml(args.config, "--config").get("base", "paper")
        lines = diff_lines(tomllib.loads(cfg.toml), read_preset(base))
        sys.stdout.write(f"# effective configuration against the preset {base!r}: "
                         f"{len(lines)} difference(s)\n" + "".join(line + "\n" for line in lines))
    return 0
