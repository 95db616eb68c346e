"""Configuration trees: reading TOML, the built-in presets, layering and overrides.

A tree is a TOML document as parsed by :mod:`tomllib`, units still as written. A file
that starts with ``base = "paper"`` is laid over the built-in preset of that name
(:func:`merge_trees`: tables merge key by key, arrays are replaced); ``--set
dotted.key=value`` assignments are applied by :func:`apply_override`.
"""

from __future__ import annotations

import copy
import tomllib
from collections.abc import Mapping
from importlib import resources
from pathlib import Path

from hiirs.errors import ConfigError

__all__ = ["PRESETS", "read_preset", "read_toml", "merge_trees", "apply_override", "leaves"]

PRESETS = ("paper", "full_car_hiirs", "full_car_shared_motor", "roll_plane_his", "pitch_plane_his",
           "physical_hiirs", "full_car_physical")


def read_preset(name: str) -> dict:
    """The raw tree of a built-in preset (``"paper"``).

    Parameters
    ----------
    name : str
        One of :data:`PRESETS`.

    Returns
    -------
    dict
        The preset's TOML document as parsed by :mod:`tomllib` (units still as written).

    Raises
    ------
    ConfigError
        For an unknown preset.
    """
    if name not in PRESETS:
        raise ConfigError("base", name, f"one of {list(PRESETS)}")
    text = resources.files("hiirs.presets").joinpath(f"{name}.toml").read_text("utf-8")
    return tomllib.loads(text)


def read_toml(path: str | Path, key: str) -> dict:
    """Read a TOML file; an unreadable or invalid file raises :class:`ConfigError`.

    Parameters
    ----------
    path : str or Path
        The file.
    key : str
        What names the file in error messages (``"--config"``, ``"--spec"``).

    Returns
    -------
    dict
        The parsed tree.
    """
    from hiirs.output.files import check_input_path

    check_input_path(path, key)  # a FIFO or a device would block or never end
    try:
        data = Path(path).read_bytes()
    except OSError as exc:
        raise ConfigError(key, str(path), f"a readable file ({exc.strerror})") from None
    try:
        text = data.decode("utf-8-sig")  # a byte-order mark is allowed and dropped
    except UnicodeDecodeError as exc:
        line = data[:exc.start].count(b"\n") + 1
        raise ConfigError(key, str(path), f"a UTF-8 text file (byte 0x{data[exc.start]:02x} on line {line} "
                                          "is not UTF-8; save the file as UTF-8)") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(key, str(path), f"valid TOML ({exc})") from None


def merge_trees(base: Mapping, over: Mapping) -> dict:
    """``over`` laid over ``base``: tables merge key by key, every other value is replaced.

    Parameters
    ----------
    base : mapping
        The lower layer (not modified).
    over : mapping
        The upper layer (not modified).

    Returns
    -------
    dict
        A new tree (deep copies of both layers' values).
    """
    out = copy.deepcopy(dict(base))
    for k, v in over.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), dict):
            out[k] = merge_trees(out[k], v)
        else:
            out[k] = copy.deepcopy(v)
    return out


def _parse_value(text: str):
    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def apply_override(tree: dict, assignment: str) -> dict:
    """Return a copy of ``tree`` with ``dotted.key=value`` set.

    The value is read as a TOML value when it is one (``1.5``, ``"0.8 MPa"``, ``[1, 2]``)
    and as a string otherwise (``0.8 MPa``). Integers index arrays
    (``circuit.chains.0.segments``).

    Parameters
    ----------
    tree : dict
        Configuration tree (as read by :mod:`tomllib`); not modified.
    assignment : str
        ``dotted.key=value``; missing tables along the key are created, array indices
        must exist.

    Returns
    -------
    dict
        A deep copy of ``tree`` with the value set.

    Raises
    ------
    ConfigError
        For a malformed assignment, an index out of range or a key below a non-table value.
    """
    if "=" not in assignment:
        raise ConfigError("--set", assignment, "dotted.key=value")
    key, _, text = assignment.partition("=")
    key = key.strip()
    parts = key.split(".")
    if not key or any(not p for p in parts):
        raise ConfigError("--set", assignment, "dotted.key=value with a non-empty key")
    out = copy.deepcopy(tree)
    node = out
    for depth, p in enumerate(parts[:-1]):
        where = ".".join(parts[: depth + 1])
        if isinstance(node, list):
            if not p.isdigit() or int(p) >= len(node):
                raise ConfigError(key, text, f"an index below {len(node)} at {where!r}")
            node = node[int(p)]
        elif isinstance(node, dict):
            if p not in node:
                node[p] = {}
            node = node[p]
        else:
            raise ConfigError(key, text, f"a table at {where!r}")
    last = parts[-1]
    value = _parse_value(text.strip())
    if isinstance(node, list):
        if not last.isdigit() or int(last) >= len(node):
            raise ConfigError(key, text, f"an index below {len(node)}")
        node[int(last)] = value
    elif isinstance(node, dict):
        node[last] = value
    else:
        raise ConfigError(key, text, "a key inside a table")
    return out


def leaves(tree, prefix: str = "") -> dict:
    """Every leaf of a tree by dotted key; arrays of tables are indexed (``circuit.chains.0.name``).

    Parameters
    ----------
    tree : mapping or list
        A configuration tree (or part of one).
    prefix : str
        Dotted key of ``tree``.

    Returns
    -------
    dict
        Dotted key -> value as written (a list of values stays one leaf).
    """
    out = {}
    items = tree.items() if isinstance(tree, Mapping) else enumerate(tree)
    for k, v in items:
        key = f"{prefix}.{k}" if prefix else str(k)
        if isinstance(v, Mapping) or (isinstance(v, list) and v and all(isinstance(x, Mapping) for x in v)):
            out.update(leaves(v, key))
        else:
            out[key] = v
    return out
