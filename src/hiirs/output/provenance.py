"""Provenance of every output: version, configuration, its hash, overrides, command line.

A :class:`Provenance` is made once per command (:func:`from_config`) and registered as
the current one (:func:`set_current`); the output layer then stamps it on every file:
the ``provenance`` object of a JSON document, ``#`` comment lines at the top of a CSV,
a text chunk of a PNG, the top of a report. Nothing in it depends on the time or the
machine, so two runs of the same command give byte-identical files.
"""

from __future__ import annotations

import hashlib
import json
import re
import struct
import zlib
from dataclasses import dataclass

__all__ = ["SCHEMA_VERSION", "Provenance", "from_config", "set_current", "current", "set_command",
           "command", "unit_text", "column", "split_column", "png_with_provenance"]

#: version of the layout of every JSON and CSV hiirs writes (schemas/ in the repository)
SCHEMA_VERSION = "1.0"

_COMMAND: tuple[str, ...] = ()
_CURRENT: Provenance | None = None


@dataclass(frozen=True)
class Provenance:
    """Where an output came from.

    Attributes
    ----------
    hiirs_version : str
    configuration : str
        The configuration's ``meta.name``.
    config_file : str or None
        The ``--config`` file (``None``: the built-in preset).
    config_sha256 : str
        SHA-256 of the effective configuration (as ``hiirs config show`` prints it).
    overrides : tuple of str
        The ``--set`` assignments applied, in order.
    command : tuple of str
        The command line (``hiirs`` and its arguments).
    schema_version : str
    """

    hiirs_version: str
    configuration: str
    config_file: str | None
    config_sha256: str
    overrides: tuple[str, ...]
    command: tuple[str, ...]
    schema_version: str = SCHEMA_VERSION

    def to_dict(self) -> dict:
        """The provenance as a JSON-ready dict.

        Returns
        -------
        dict
        """
        return {"schema_version": self.schema_version, "hiirs_version": self.hiirs_version,
                "configuration": self.configuration, "config_file": self.config_file,
                "config_sha256": self.config_sha256, "overrides": list(self.overrides),
                "command": list(self.command)}

    @property
    def label(self) -> str:
        """Short name for titles: ``paper`` or ``paper + vehicle.sprung_mass=1500``."""
        if not self.overrides:
            return self.configuration
        text = self.configuration + " + " + ", ".join(self.overrides)
        return text if len(text) <= 90 else text[:87] + "..."

    def csv_comment(self) -> str:
        """``#`` comment lines for the top of a CSV (ending in a newline).

        Returns
        -------
        str
        """
        return "".join(f"# {k}: {json.dumps(v)}\n" for k, v in self.to_dict().items())


def from_config(cfg, overrides=(), *, config_file=None, command_line=None) -> Provenance:
    """The provenance of outputs computed from a configuration.

    Parameters
    ----------
    cfg : Config
        The effective configuration (``cfg.name``, ``cfg.toml``).
    overrides : sequence of str
        The ``--set`` assignments applied.
    config_file : str, optional
        The configuration file (``None`` for the built-in preset).
    command_line : sequence of str, optional
        Default: the one registered by :func:`set_command`.

    Returns
    -------
    Provenance
    """
    from hiirs import __version__

    sha = hashlib.sha256(cfg.toml.encode("utf-8")).hexdigest()
    cmd = tuple(command_line) if command_line is not None else _COMMAND
    return Provenance(__version__, cfg.name, None if config_file is None else str(config_file), sha,
                      tuple(overrides), cmd)


def set_current(prov: Provenance | None) -> None:
    """Register the provenance stamped on the outputs of the running command.

    Parameters
    ----------
    prov : Provenance or None
        ``None`` clears it.
    """
    global _CURRENT
    _CURRENT = prov


def current() -> Provenance | None:
    """The provenance registered by :func:`set_current`.

    Returns
    -------
    Provenance or None
    """
    return _CURRENT


def set_command(argv) -> None:
    """Register the command line (``["hiirs", "frf", ...]``) recorded in provenance.

    Parameters
    ----------
    argv : sequence of str
    """
    global _COMMAND
    _COMMAND = tuple(str(a) for a in argv)


def command() -> tuple[str, ...]:
    """The command line registered by :func:`set_command`.

    Returns
    -------
    tuple of str
    """
    return _COMMAND


def unit_text(unit: str) -> str:
    """One spelling of a unit: powers with ``^``, no spaces (``Pa*s/m**3`` -> ``Pa*s/m^3``).

    Parameters
    ----------
    unit : str
        A unit in pint syntax; ``""`` is dimensionless (written ``1``).

    Returns
    -------
    str
    """
    u = re.sub(r"\s+", "", str(unit)).replace("**", "^")
    return u or "1"


def column(name: str, unit: str) -> str:
    """A CSV column header with its unit: ``heave_acc_rms [m/s^2]``.

    Parameters
    ----------
    name : str
    unit : str

    Returns
    -------
    str
    """
    return f"{name} [{unit_text(unit)}]"


def split_column(header: str) -> tuple[str, str | None]:
    """The name and the unit of a column header written by :func:`column`.

    Parameters
    ----------
    header : str

    Returns
    -------
    name : str
    unit : str or None
        ``None`` for a header without a unit.
    """
    m = re.fullmatch(r"\s*(.*?)\s*\[([^\[\]]*)\]\s*", header)
    return (m.group(1), m.group(2)) if m else (header.strip(), None)


_PNG = b"\x89PNG\r\n\x1a\n"


def png_with_provenance(data: bytes, prov: Provenance) -> bytes:
    """A PNG with a ``hiirs-provenance`` text chunk (JSON) before its end; other data unchanged.

    Parameters
    ----------
    data : bytes
    prov : Provenance

    Returns
    -------
    bytes
    """
    if not data.startswith(_PNG) or len(data) < 20 or data[-8:-4] != b"IEND" or b"hiirs-provenance" in data:
        return data
    body = b"tEXt" + b"hiirs-provenance\x00" + json.dumps(prov.to_dict(), sort_keys=True).encode("latin-1",
                                                                                                   "replace")
    chunk = struct.pack(">I", len(body) - 4) + body + struct.pack(">I", zlib.crc32(body) & 0xFFFFFFFF)
    return data[:-12] + chunk + data[-12:]
