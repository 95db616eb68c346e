"""Options and helpers shared by every command."""

from __future__ import annotations

import argparse
import json
import sys

import numpy as np

from hiirs.config import Config, load_config
from hiirs.errors import ConfigError
from hiirs.io import atomic_write_text, json_default

__all__ = ["config_parent", "load_from_args", "frequency_grid", "add_grid_options",
           "write_json", "print_json", "parse_list"]


def config_parent() -> argparse.ArgumentParser:
    """A parent parser with ``--config FILE`` and repeated ``--set key=value``.

    Returns
    -------
    argparse.ArgumentParser
    """
    p = argparse.ArgumentParser(add_help=False)
    p.add_argument("--config", metavar="FILE", default=None,
                   help="TOML configuration (default: the built-in paper preset)")
    p.add_argument("--set", metavar="KEY=VALUE", action="append", default=[], dest="overrides",
                   help="override a configuration value, e.g. --set components.ha.mean_pressure='1.2 MPa'"
                        " (repeatable)")
    return p


def load_from_args(args: argparse.Namespace) -> Config:
    """The configuration named by ``--config`` with every ``--set`` applied.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``config`` (path or None) and ``overrides`` (list of str).

    Returns
    -------
    Config
    """
    return load_config(args.config, args.overrides)


def add_grid_options(p: argparse.ArgumentParser, *, f_min: float, f_max: float, points: int,
                     spacing: str) -> None:
    """Add ``--f-min``, ``--f-max``, ``--points`` and ``--spacing`` (defaults shown in help).

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    f_min, f_max : float
        Default band edges in Hz.
    points : int
        Default number of frequencies.
    spacing : {"lin", "log"}
        Default spacing.
    """
    p.add_argument("--f-min", type=float, default=f_min, help=f"lowest frequency in Hz (default {f_min})")
    p.add_argument("--f-max", type=float, default=f_max, help=f"highest frequency in Hz (default {f_max})")
    p.add_argument("--points", type=int, default=points, help=f"number of frequencies (default {points})")
    p.add_argument("--spacing", choices=("lin", "log"), default=spacing,
                   help=f"linear or logarithmic spacing (default {spacing})")


def frequency_grid(args: argparse.Namespace) -> np.ndarray:
    """The frequency grid in Hz from the grid options, validated.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``f_min``, ``f_max``, ``points`` and ``spacing``.

    Returns
    -------
    numpy.ndarray
        Frequencies in Hz.

    Raises
    ------
    ConfigError
        For a non-positive ``--f-min``, ``--f-max <= --f-min`` or fewer than 2 points.
    """
    if not (np.isfinite(args.f_min) and args.f_min > 0):
        raise ConfigError("--f-min", args.f_min, "a positive frequency in Hz")
    if not (np.isfinite(args.f_max) and args.f_max > args.f_min):
        raise ConfigError("--f-max", args.f_max, f"a frequency above --f-min ({args.f_min} Hz)")
    if args.points < 2:
        raise ConfigError("--points", args.points, "an integer of at least 2")
    if args.spacing == "log":
        return np.geomspace(args.f_min, args.f_max, args.points)
    return np.linspace(args.f_min, args.f_max, args.points)


def parse_list(text: str, key: str, cast=float) -> list:
    """Split ``"36,72,108"`` into values; a bad item raises :class:`ConfigError`.

    Parameters
    ----------
    text : str
        Comma-separated values.
    key : str
        The option, for the message (``"--speed"``).
    cast : callable
        Converts one item (default :class:`float`).

    Returns
    -------
    list
    """
    out = []
    for item in text.split(","):
        item = item.strip()
        try:
            out.append(cast(item))
        except ValueError:
            raise ConfigError(key, text, f"a comma-separated list of {cast.__name__} values") from None
    return out


def write_json(path, data) -> None:
    """Write ``data`` as indented JSON atomically.

    Parameters
    ----------
    path : str or path-like
        File to write.
    data : object
        JSON-serialisable data (numpy values included).
    """
    atomic_write_text(path, json.dumps(data, indent=2, sort_keys=True, default=json_default) + "\n")


def print_json(data) -> None:
    """Print ``data`` as indented JSON on standard output.

    Parameters
    ----------
    data : object
        JSON-serialisable data (numpy values included).
    """
    sys.stdout.write(json.dumps(data, indent=2, sort_keys=True, default=json_default) + "\n")
