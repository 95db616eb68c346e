"""The design the explorer edits: the sweepable keys of a configuration and their values.

The controls of the page are the keys a sweep may vary (:func:`hiirs.sweep.keys.sweepable_fields`),
each with its SI unit, its bound and its configured value; a design is the base configuration
with some of them changed, checked as a sweep checks them (:func:`hiirs.sweep.keys.si_value`) and
applied as ``--set`` does (:func:`hiirs.config.with_overrides`), so that its TOML loads in every
command with ``--config``.
"""

from __future__ import annotations

import math
import threading
import tomllib
from collections import OrderedDict
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

from hiirs.config import Config, load_config, with_overrides
from hiirs.config.tomlout import dumps
from hiirs.config.tree import leaves
from hiirs.errors import ConfigError
from hiirs.output import from_config, unit_text
from hiirs.sweep.keys import si_value, sweepable_fields

__all__ = ["Control", "Design", "BOUND_TEXT"]

#: configurations of the latest designs kept (a design's linear views and modes are asked for one after the other)
KEPT = 16
#: what each bound of a sweepable key allows, as the page shows it
BOUND_TEXT = {"positive": "> 0", "nonnegative": ">= 0", "fraction": "in (0, 1]"}


@dataclass(frozen=True)
class Control:
    """One sweepable key of the configuration.

    Attributes
    ----------
    key : str
        Dotted configuration key (``"components.ha.mean_pressure"``).
    unit : str
        SI unit (pint syntax).
    bound : str
        ``"positive"``, ``"nonnegative"`` or ``"fraction"``.
    value : float
        The configured value in SI units.
    """

    key: str
    unit: str
    bound: str
    value: float

    def to_dict(self) -> dict:
        """The control as the page reads it (unit as text, bound in words and as limits)."""
        low = 0.0
        return {"key": self.key, "unit": unit_text(self.unit), "bound": self.bound,
                "bound_text": BOUND_TEXT.get(self.bound, self.bound), "low": low,
                "low_inclusive": self.bound == "nonnegative",
                "high": 1.0 if self.bound == "fraction" else None, "value": self.value}


class Design:
    """The base configuration of an explorer and the designs made from it.

    Parameters
    ----------
    config : str or None
        A TOML file or a preset name (``None``: the ``paper`` preset), as ``--config``.
    overrides : sequence of str
        ``--set`` assignments applied to it.
    """

    def __init__(self, config: str | None = None, overrides=()) -> None:
        self.source = config
        self.base_sets = tuple(overrides)
        self.base: Config = load_config(config, self.base_sets)
        self.controls: dict[str, Control] = _controls(self.base)
        self._built: OrderedDict[tuple[str, ...], Config] = OrderedDict()
        self._lock = threading.Lock()

    def overrides(self, values: Mapping) -> list[str]:
        """``key=value`` assignments (SI floats) of the values that differ from the configured ones.

        Parameters
        ----------
        values : mapping
            Key -> value (a number in SI units, or text with a unit such as ``"1.2 MPa"``).

        Returns
        -------
        list of str

        Raises
        ------
        ConfigError
            Naming the key for an unknown key, a malformed value or one outside its bound.
        """
        if not isinstance(values, Mapping):
            raise ConfigError("values", values, "a table of configuration key -> value")
        out = []
        for key, given in values.items():
            control = self.controls.get(key)
            if control is None:
                raise ConfigError(str(key), given, "a sweepable configuration key of "
                                                   f"{self.base.name} (see the controls)")
            if isinstance(given, bool) or not isinstance(given, (int, float, str)):
                raise ConfigError(key, given, f"a number in {unit_text(control.unit)}")
            v = si_value(key, given, control.unit, control.bound)
            if not math.isfinite(v):
                raise ConfigError(key, given, f"a finite number in {unit_text(control.unit)}")
            if v != control.value:
                out.append(f"{key}={v!r}")
        return out

    def config(self, values: Mapping) -> tuple[Config, list[str]]:
        """The configuration of a design and the assignments that made it.

        Parameters
        ----------
        values : mapping
            As :meth:`overrides`.

        Returns
        -------
        (Config, list of str)
            The configuration (parsed once for each of the latest :data:`KEPT` designs:
            a Config is immutable) and the assignments.
        """
        sets = self.overrides(values)
        if not sets:
            return self.base, sets
        key = tuple(sets)
        with self._lock:
            cfg = self._built.get(key)
            if cfg is not None:
                self._built.move_to_end(key)
                return cfg, sets
        cfg = with_overrides(self.base, sets)
        with self._lock:
            self._built[key] = cfg
            while len(self._built) > KEPT:
                self._built.popitem(last=False)
        return cfg, sets

    def provenance(self, cfg: Config, sets: list[str]):
        """The provenance stamped on what is computed for a design.

        Parameters
        ----------
        cfg : Config
            The design's configuration.
        sets : list of str
            The assignments that made it from the base (:meth:`config`).

        Returns
        -------
        Provenance
        """
        src = self.source if self.source is not None and Path(self.source).is_file() else None
        return from_config(cfg, (*self.base_sets, *sets), config_file=src, command_line=("hiirs", "explore"))

    def toml(self, values: Mapping) -> str:
        """The design as a complete TOML configuration (every command loads it with ``--config``).

        Parameters
        ----------
        values : mapping
            As :meth:`overrides`.

        Returns
        -------
        str
        """
        cfg, sets = self.config(values)
        head = f"# hiirs explore: {self.base.name}" + (f" with {', '.join(sets)}" if sets else "") + "\n"
        return head + dumps(tomllib.loads(cfg.toml))


def _controls(cfg: Config) -> dict[str, Control]:
    """Every sweepable key of ``cfg`` with its configured value in SI units."""
    written = leaves(tomllib.loads(cfg.toml))
    out = {}
    for key, (unit, bound) in sweepable_fields(cfg).items():
        if key not in written:
            continue
        out[key] = Control(key, unit, bound, si_value(key, written[key], unit, bound))
    return out
