"""``--leg-law``: the rectifier legs' law of ``--linearisation statistical`` (``hiirs road``,
``hiirs power``, ``hiirs report``)."""

from __future__ import annotations

import argparse

from hiirs.errors import ConfigError
from hiirs.statlin.leg_laws import CIRCUIT_LEG_LAWS

__all__ = ["add_leg_law_option", "leg_law_of"]


def add_leg_law_option(p: argparse.ArgumentParser) -> None:
    """Add ``--leg-law`` (one of :data:`hiirs.statlin.leg_laws.CIRCUIT_LEG_LAWS`).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    p.add_argument("--leg-law", choices=CIRCUIT_LEG_LAWS, default=None,
                   help="with --linearisation statistical: the rectifier legs' law (default relay; relay-pulsation "
                        "is the closest to the simulation, docs/statistical-linearisation.md Section 8)")


def leg_law_of(args: argparse.Namespace) -> str:
    """The leg law asked for, ``"relay"`` by default.

    Parameters
    ----------
    args : argparse.Namespace
        With ``leg_law`` and ``linearisation``.

    Returns
    -------
    str

    Raises
    ------
    ConfigError
        For a ``--leg-law`` without ``--linearisation statistical``.
    """
    if args.leg_law is not None and args.linearisation != "statistical":
        raise ConfigError("--leg-law", args.leg_law, "no leg law without --linearisation statistical "
                          "(it names the statistical fixed point's rectifier legs)")
    return args.leg_law or "relay"
