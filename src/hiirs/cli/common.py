"""Options and helpers shared by every command.

Every command loads its configuration through :func:`load_from_args` (which registers
the provenance stamped on its outputs), checks its output paths with
:func:`check_outputs` before computing anything, and writes through
:func:`write_json`, :func:`print_json` and :func:`write_csv` (atomic, ``-`` for
standard output, provenance and units in every file).
"""

from __future__ import annotations

import argparse
import importlib
import json
import os
import sys
import threading

import numpy as np

from hiirs.config import Config, load_config
from hiirs.errors import ConfigError, HiirsError
from hiirs.cli.bounds import distinct, parse_list
from hiirs.config.plausible import check_physical
from hiirs.config.tree import PRESETS
from hiirs.numerics.grid import FrequencyGrid
from hiirs.output import (atomic_open, check_input_path, check_output_path, column, current, from_config,
                          json_default, set_current)
from hiirs.output.guards import check_memory, set_memory_limit
from hiirs.output.progress import Progress, wanted
from hiirs.output.provenance import SCHEMA_VERSION

__all__ = ["config_parent", "load_from_args", "grid_from_args", "add_grid_options", "check_inputs", "check_outputs",
           "write_json", "print_json", "write_csv", "json_document", "parse_list", "count",
           "road_class", "road_classes", "region", "add_progress_option", "show_progress", "progress_for", "import_meanwhile"]


def count(text: str) -> int:
    """An argparse type for counts: ``4000`` or ``1e8`` (an integral number).

    Parameters
    ----------
    text : str

    Returns
    -------
    int
    """
    try:
        v = float(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}") from None
    if not np.isfinite(v) or v != int(v) or abs(v) > 1e18:
        raise argparse.ArgumentTypeError(f"expected a whole number, got {text!r}")
    return int(v)


def seed(text: str) -> int:
    """An argparse type for a random seed: a whole number >= 0 (``numpy.random.default_rng``'s).

    Parameters
    ----------
    text : str

    Returns
    -------
    int
    """
    v = count(text)
    if v < 0:
        raise argparse.ArgumentTypeError(f"expected a whole number >= 0, got {text!r}")
    return v


def region(text: str):
    """An argparse type for a search rectangle ``RE_MIN,RE_MAX,IM_MIN,IM_MAX`` of s in 1/s.

    Parameters
    ----------
    text : str

    Returns
    -------
    hiirs.modal.region.Rectangle
    """
    from hiirs.modal.region import Rectangle

    try:
        parts = [float(x) for x in text.split(",")]
        if len(parts) != 4:
            raise ValueError("four numbers")
        return Rectangle(*parts)
    except (ValueError, TypeError, HiirsError) as exc:
        raise argparse.ArgumentTypeError(f"expected RE_MIN,RE_MAX,IM_MIN,IM_MAX in 1/s "
                                         f"(e.g. -120,-0.05,1,160): {exc}") from None


def road_class(text: str) -> str:
    """An argparse type for an ISO 8608 road class: ``b`` and ``B`` are class B.

    Parameters
    ----------
    text : str

    Returns
    -------
    str

    Raises
    ------
    argparse.ArgumentTypeError
        For a letter that is no class (argparse's line then names the option: it named the
        configuration's ``road.class``, which the command line does not write).
    """
    from hiirs.road.spectrum import RoadSpectrum   # here: the road package imports scipy, which
                                                   # a command without a road (config show) need not

    c = text.strip().upper()
    if len(c) != 1 or c not in RoadSpectrum.ISO8608_CLASSES:
        raise argparse.ArgumentTypeError(f"expected an ISO 8608 road class A..H, got {text!r}")
    return c


def road_classes(text: str, key: str = "--road-class") -> list[str]:
    """Comma-separated ISO 8608 classes (``B,c``), each once.

    Parameters
    ----------
    text : str
    key : str
        The option, for the message.

    Returns
    -------
    list of str
    """
    try:
        return distinct([road_class(c) for c in parse_list(text, key, str)], key, text)
    except argparse.ArgumentTypeError:
        raise ConfigError(key, text, "ISO 8608 road classes A..H, comma-separated") from None


def config_parent() -> argparse.ArgumentParser:
    """A parent parser with ``--config FILE``, repeated ``--set key=value`` and ``--memory-limit``.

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
    p.add_argument("--memory-limit", metavar="GB", type=float, default=None,
                   help="refuse computations estimated to need more memory (default: half the RAM, "
                        "at most 8 GB; or HIIRS_MEMORY_LIMIT_GB)")
    return p


def add_progress_option(p: argparse.ArgumentParser) -> None:
    """Add ``--progress``/``--no-progress``: progress on standard error, by default on a terminal only.

    Parameters
    ----------
    p : argparse.ArgumentParser
        The command's parser.
    """
    p.add_argument("--progress", action=argparse.BooleanOptionalAction, default=None,
                   help="progress on standard error (default: when it is a terminal)")


def show_progress(args: argparse.Namespace) -> bool:
    """Whether the command shows progress: ``--progress``, or standard error a terminal, and no ``--quiet``.

    Parameters
    ----------
    args : argparse.Namespace

    Returns
    -------
    bool
    """
    return not getattr(args, "quiet", False) and wanted(getattr(args, "progress", None))


def progress_for(args: argparse.Namespace, total: float, *, label: str, unit: str, digits: int = 0):
    """The command's progress display (:class:`hiirs.output.progress.Progress`).

    Shown as :func:`show_progress` says.

    Parameters
    ----------
    args : argparse.Namespace
    total : float
        The amount of work in all.
    label, unit : str
        What runs, and the unit of the amount.
    digits : int
        Decimals of the counts.

    Returns
    -------
    Progress
    """
    return Progress(total, label=label, unit=unit, digits=digits, enabled=show_progress(args))


def load_from_args(args: argparse.Namespace) -> Config:
    """The configuration named by ``--config`` with every ``--set`` applied.

    Also registers the provenance of the command's outputs and its memory limit.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``config`` (path or None) and ``overrides`` (list of str).

    Returns
    -------
    Config
    """
    set_memory_limit(getattr(args, "memory_limit", None))
    cfg = load_config(args.config, args.overrides)
    set_current(from_config(cfg, args.overrides, config_file=args.config))
    return cfg


#: the built-in calibration targets, accepted by --target instead of a file (comma-separated)
BUILTIN_TARGETS = ("table3", "table7")
#: every option of any command that names an input file -> what it accepts instead of a file
INPUT_OPTIONS = {
    "config": ("a preset", lambda v: v in PRESETS, PRESETS),
    "spec": (None, lambda v: False, ()),
    "csv": (None, lambda v: False, ()),
    "target": ("a built-in target", lambda v: all(t.strip() in BUILTIN_TARGETS for t in v.split(",")),
               BUILTIN_TARGETS),
}


def check_inputs(args: argparse.Namespace) -> None:
    """Check every input file named on the command line before anything opens it.

    Called by :func:`hiirs.cli.main.main` for every command. Each option of
    :data:`INPUT_OPTIONS` that is set must name a regular, readable file (a FIFO would
    block the command forever, a device could be endless) or, for ``--config`` and
    ``--target``, a built-in name; an unknown name is answered with the list of names.

    Parameters
    ----------
    args : argparse.Namespace
        The parsed arguments of any command.

    Raises
    ------
    ConfigError
        Naming the option, the path and what it is.
    """
    for name, (what, builtin, names) in INPUT_OPTIONS.items():
        value = getattr(args, name, None)
        if not isinstance(value, str):
            continue
        key = "--" + name
        if not os.path.lexists(value):
            if builtin(value):
                continue
            if what is not None:
                raise ConfigError(key, value, f"a file or {what}, one of {list(names)} (no file of that name "
                                              "exists)")
        check_input_path(value, key)


def check_outputs(args: argparse.Namespace, *names: str, stdout: tuple[str, ...] = ()) -> None:
    """Check the output paths named by options ``names`` before any computation starts.

    Parameters
    ----------
    args : argparse.Namespace
    *names : str
        Attribute names of path options (``"out"``, ``"png"``); unset ones are skipped.
    stdout : tuple of str
        Those of ``names`` that accept ``-`` (standard output).
    """
    seen = {}
    for name in names:
        value = getattr(args, name, None)
        if value is None:
            continue
        key = "--" + name.replace("_", "-")
        check_output_path(value, key, allow_stdout=name in stdout)
        if value != "-" and value in seen:
            raise ConfigError(key, value, f"a path other than the one of {seen[value]}")
        seen[value] = key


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
    p.add_argument("--points", type=count, default=points, help=f"number of frequencies (default {points})")
    p.add_argument("--spacing", choices=("lin", "log"), default=spacing,
                   help=f"linear or logarithmic spacing (default {spacing})")


def grid_from_args(args: argparse.Namespace, bytes_per_point: float = 0.0) -> FrequencyGrid:
    """The frequency grid from the grid options, validated and its memory checked.

    Parameters
    ----------
    args : argparse.Namespace
        Parsed arguments with ``f_min``, ``f_max``, ``points`` and ``spacing``.
    bytes_per_point : float
        Estimated memory per frequency of what will be computed on the grid.

    Returns
    -------
    FrequencyGrid
        Log- or linearly spaced (``--spacing``).

    Raises
    ------
    ConfigError
        For a non-positive ``--f-min``, ``--f-max <= --f-min``, fewer than 2 points, or
        more points than the memory limit allows.
    """
    if not (np.isfinite(args.f_min) and args.f_min > 0):
        raise ConfigError("--f-min", args.f_min, "a positive frequency in Hz")
    if not (np.isfinite(args.f_max) and args.f_max > args.f_min):
        raise ConfigError("--f-max", args.f_max, f"a frequency above --f-min ({args.f_min} Hz)")
    check_physical("--f-max", args.f_max, "frequency")
    if args.points < 2:
        raise ConfigError("--points", args.points, "an integer of at least 2")
    check_memory(float(args.points) * max(bytes_per_point, 8.0), "the response", "--points", args.points,
                 "fewer points")
    spacing = "log" if args.spacing == "log" else "linear"
    return FrequencyGrid.from_band((args.f_min, args.f_max), args.points, spacing, key="--f-min")


def json_document(data) -> str:
    """``data`` as indented JSON with the schema version and the current provenance.

    Parameters
    ----------
    data : object
        JSON-serialisable data (numpy values included); a dict gets ``schema_version``
        and ``provenance`` keys.

    Returns
    -------
    str
        The JSON text, ending in a newline.
    """
    if isinstance(data, dict):
        data = dict(data)
        data.setdefault("schema_version", SCHEMA_VERSION)
        prov = current()
        if prov is not None:
            data.setdefault("provenance", prov.to_dict())
    return json.dumps(data, indent=2, sort_keys=True, default=json_default) + "\n"


def write_json(path, data, key: str = "--out") -> None:
    """Write ``data`` as indented JSON atomically (``-``: standard output), with provenance.

    Parameters
    ----------
    path : str or path-like
        File to write.
    data : object
        JSON-serialisable data (numpy values included).
    key : str
        The option that named the path.
    """
    with atomic_open(path, "w", key=key) as f:
        f.write(json_document(data))


def print_json(data) -> None:
    """Print ``data`` as indented JSON on standard output, with provenance.

    Parameters
    ----------
    data : object
        JSON-serialisable data (numpy values included).
    """
    sys.stdout.write(json_document(data))


def write_csv(path, columns, key: str = "--out", rows_per_block: int = 65536) -> None:
    """Write columns as CSV: provenance comments, ``name [unit]`` headers, streamed rows.

    Parameters
    ----------
    path : str or path-like
        File to write (``-``: standard output), atomically.
    columns : sequence of (str, str, array_like)
        Name, unit (pint syntax) and values of each column, all of one length.
    key : str
        The option that named the path.
    rows_per_block : int
        Rows formatted at once (bounds the memory of the text).
    """
    prov = current()
    header = ",".join(column(n, u) for n, u, _ in columns)
    arrays = [np.asarray(v) for _, _, v in columns]
    n = arrays[0].shape[0] if arrays else 0
    with atomic_open(path, "w", key=key) as f:
        if prov is not None:
            f.write(prov.csv_comment())
        f.write(header + "\n")
        for a in range(0, n, rows_per_block):
            block = np.column_stack([x[a:a + rows_per_block] for x in arrays])
            f.write("".join(",".join(f"{v:.12g}" for v in row) + "\n" for row in block))


def import_meanwhile(name: str) -> threading.Thread:
    """Import a module in a thread while the command computes; the thread, to join.

    For a module the command needs only at its end (the plotting of ``hiirs simulate``:
    matplotlib, about a second) while the main thread runs compiled code that releases the
    interpreter (the integrator's loop). The command's own import of the module takes what
    the thread has imported, or waits for it to finish (Python's per-module import lock),
    or, if the thread's import failed, imports it again and fails there.

    Parameters
    ----------
    name : str
        The module, e.g. ``"hiirs.output.plotting"``.

    Returns
    -------
    threading.Thread
        Started (a daemon); join it before the command returns.
    """
    def target() -> None:
        try:
            importlib.import_module(name)
        except Exception:  # noqa: BLE001 - raised again by the command's own import, where it needs it
            pass

    thread = threading.Thread(target=target, name=f"hiirs-import-{name}", daemon=True)
    thread.start()
    return thread
