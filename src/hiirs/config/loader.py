"""Load, override, validate and build configurations.

A configuration is a TOML file. Quantities may carry units (``"16 mm"``, ``"0.8 MPa"``,
``"10 cm^3/rev"``); a bare number is read in the field's SI unit. A file that starts with
``base = "paper"`` is laid over the built-in preset of that name (tables merge key by
key, arrays are replaced); a file without ``base`` must be complete. Every unknown key is
rejected, and so is every missing one.

Reading and layering trees is :mod:`hiirs.config.tree`; the hydraulic circuit is
:mod:`hiirs.config.circuit`; this module validates the rest and assembles the
:class:`~hiirs.config.model.Config`.
"""

from __future__ import annotations

import os
import tomllib
from collections.abc import Iterable, Mapping
from pathlib import Path

from hiirs.config.circuit import build_circuit, build_components, leakage_branch_name
from hiirs.config.model import AnalysisSettings, Assumption, Config, CylinderSpec, RoadSettings
from hiirs.config.schema import CYLINDER_NAMES, FIELDS
from hiirs.config.vehicle import read_traditional, read_vehicle, strut_names, traditional_mechanics, vehicle_mechanics
from hiirs.config.tables import BandError, check_band, check_keys, fields, string, subtable
from hiirs.config.tomlout import dumps
from hiirs.config.tree import PRESETS, apply_override, merge_trees, read_preset, read_toml
from hiirs.elements import Fluid
from hiirs.errors import ArgumentError, ConfigError, expect_type
from hiirs.system import CoupledSystem

__all__ = ["PRESETS", "load_config", "load_preset", "with_overrides", "read_toml", "parse_config", "apply_override", "read_preset",
           "build_system", "build_traditional"]

_TOP = {"base", "meta", "vehicle", "traditional", "fluid", "cylinders", "components",
        "circuit", "road", "analysis", "assumptions"}


def with_overrides(config: Config, overrides: Iterable[str]) -> Config:
    """A configuration with ``dotted.key=value`` assignments applied to its effective tree.

    Parameters
    ----------
    config : Config
    overrides : iterable of str

    Returns
    -------
    Config
    """
    expect_type(config, Config, "config", "a Config (hiirs.load_config)")
    tree, overrides = _overridden(tomllib.loads(config.toml), overrides)
    return _parse(tree, f"{config.name} with overrides", overrides, {a.key: a.reason for a in config.assumptions})


def load_config(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Config:
    """Load a configuration file (or the built-in paper preset) and apply overrides.

    Parameters
    ----------
    path : str or Path, optional
        A TOML file, or the name of a built-in preset (:data:`PRESETS`, when no file of
        that name exists); ``None`` loads the built-in ``paper`` preset.
    overrides : iterable of str
        ``dotted.key=value`` assignments, applied in order before validation.

    Returns
    -------
    Config

    Raises
    ------
    ConfigError
        For an unreadable file or any invalid content; the message names the key, the
        value and what was expected.
    """
    if path is not None:
        expect_type(path, (str, os.PathLike), "path", "a TOML file or a preset name")
    inherited = None
    if path is None or (isinstance(path, str) and path in PRESETS and not Path(path).exists()):
        name = "paper" if path is None else path
        tree = read_preset(name)
        source = f"preset {name}"
        inherited = tree.get("assumptions")
    else:
        if not Path(path).exists() and not Path(path).is_symlink():
            raise ConfigError("--config", str(path), f"a TOML file or a preset, one of {list(PRESETS)} "
                                                     "(no file of that name exists)")
        tree = read_toml(path, "--config")
        source = str(path)
    tree, overrides = _overridden(tree, overrides)
    return _parse(tree, source, overrides, inherited)


def _overridden(tree: dict, overrides: Iterable[str]) -> tuple[dict, tuple[str, ...]]:
    """``tree`` with each ``dotted.key=value`` of ``overrides`` applied, and the overrides as a tuple."""
    if isinstance(overrides, (str, bytes)):          # one string would be taken letter by letter
        raise ArgumentError(f"overrides: got {overrides!r}, expected a list of 'dotted.key=value' strings")
    overrides = tuple(overrides)
    for assignment in overrides:
        tree = apply_override(tree, assignment)
    return tree, overrides


def load_preset(name: str, overrides: Iterable[str] = ()) -> Config:
    """A built-in preset by name, with overrides.

    Parameters
    ----------
    name : str
        One of :data:`PRESETS` (``"paper"``, ``"full_car_hiirs"``, ``"roll_plane_his"`` …).
    overrides : iterable of str
        ``dotted.key=value`` assignments, applied in order before validation.

    Returns
    -------
    Config
    """
    tree = read_preset(name)
    inherited = tree.get("assumptions")
    tree, overrides = _overridden(tree, overrides)
    return _parse(tree, f"preset {name}", overrides, inherited)


def _parse(tree: Mapping, source: str, overrides: tuple[str, ...], inherited) -> Config:
    """:func:`parse_config`, an inverted band naming the band keys set by ``overrides``."""
    try:
        return parse_config(tree, source=source, inherited_assumptions=inherited)
    except BandError as exc:
        keys = {a.partition("=")[0].strip() for a in overrides}
        changed = [k for k in exc.keys if k in keys or k.rpartition(".")[0] in keys]
        if not changed:
            raise
        raise exc.with_changed(changed) from None


# ----------------------------------------------------------------------------- parsing


def _cylinders(tree: Mapping, struts: tuple[str, ...]) -> dict[str, CylinderSpec]:
    """One cylinder per ``[cylinders.<strut>]`` table; each must sit in a strut of the vehicle."""
    table = subtable(tree, "", "cylinders")
    check_keys(table, "cylinders", struts)
    names = CYLINDER_NAMES if set(struts) == set(CYLINDER_NAMES) else tuple(table)
    if not names:
        raise ConfigError("cylinders", {}, f"at least one [cylinders.<strut>] table, strut of {list(struts)}")
    return {name: CylinderSpec(**fields(subtable(table, "cylinders", name), f"cylinders.{name}",
                                        FIELDS["cylinder"]))
            for name in names}


def _check_chambers_joined(network, chambers, leakage: set[str]) -> None:
    """Every chamber must be joined to the circuit by something besides its piston leakage."""
    joined = {n for b in network.branches if b.name not in leakage for n in (b.inlet, b.outlet)}
    joined |= {sh.node for sh in network.shunts}
    for ch in chambers:
        if ch.node not in joined:
            raise ConfigError("circuit", ch.node, f"an element joining chamber {ch.node!r} to the circuit "
                              "(it is joined to nothing but its own piston leakage)")


def _assumptions(tree: Mapping, effective: Mapping, inherited: Mapping) -> tuple[Assumption, ...]:
    """The stated assumptions; an inherited one whose key is gone is dropped, a user's is an error."""
    table = tree.get("assumptions", {})
    if not isinstance(table, Mapping):
        raise ConfigError("assumptions", table, "a table of 'dotted.key' = 'reason'")
    out = []
    for key, reason in table.items():
        if not isinstance(reason, str) or not reason:
            raise ConfigError(f"assumptions.{key}", reason, "a non-empty reason string")
        node = effective
        for p in key.split("."):
            if isinstance(node, list) and p.isdigit() and int(p) < len(node):
                node = node[int(p)]
            elif isinstance(node, Mapping) and p in node:
                node = node[p]
            else:
                node = _MISSING
                break
        if node is _MISSING:
            if inherited.get(key) == reason:  # the preset's (or the overridden configuration's) entry
                continue
            raise ConfigError(f"assumptions.{key}", reason, "a key that exists in the configuration")
        out.append(Assumption(key, node if isinstance(node, str) else dumps({"v": node})[4:].strip(), reason))
    return tuple(out)


_MISSING = object()


def parse_config(tree: Mapping, *, source: str = "<tree>", inherited_assumptions: Mapping | None = None) -> Config:
    """Validate a raw configuration tree and build every value.

    An ``[assumptions]`` entry names a key of the configuration. One that comes from a
    lower layer — the preset of ``base``, or ``inherited_assumptions`` — and whose key
    is gone (an array of the preset replaced, e.g. ``[[circuit.chains]]``) is dropped,
    from :attr:`Config.assumptions` and from the effective TOML; one written in the
    tree's own ``[assumptions]`` that names a missing key is an error.

    Parameters
    ----------
    tree : mapping
        As read from TOML (after overrides).
    source : str
        Where it came from, for messages.
    inherited_assumptions : mapping, optional
        ``key -> reason`` of the assumptions of the layer ``tree`` was made from (the
        preset it is, or the configuration it overrides); an entry of ``tree`` equal to
        one of them is dropped when its key is gone.

    Returns
    -------
    Config

    Raises
    ------
    ConfigError
        For any invalid content (including ``analysis.band_high <= analysis.band_low``);
        the message names the key, the value and what was expected.
    """
    if not isinstance(tree, Mapping):
        raise ConfigError("<root>", tree, "a table")
    inherited = dict(inherited_assumptions or {})
    changed: list[str] = []
    if "base" in tree:
        base = tree["base"]
        if not isinstance(base, str) or base not in PRESETS:
            raise ConfigError("base", base, f"one of {list(PRESETS)}")
        user = {k: v for k, v in tree.items() if k != "base"}
        preset = read_preset(base)
        own = user.get("assumptions", {}) if isinstance(user.get("assumptions", {}), Mapping) else {}
        inherited.update({k: r for k, r in preset.get("assumptions", {}).items() if k not in own})
        analysis_user = user.get("analysis", {})
        changed = [f"analysis.{k}" for k in ("band_low", "band_high")
                   if isinstance(analysis_user, Mapping) and k in analysis_user]
        tree = merge_trees(preset, user)
    check_keys(tree, "", _TOP)
    meta = subtable(tree, "", "meta")
    check_keys(meta, "meta", ["name", "description"])
    name = string(meta, "meta", "name")
    if "description" in meta and not isinstance(meta["description"], str):
        raise ConfigError("meta.description", meta["description"], "a string")

    vehicle = read_vehicle(tree)
    trad = read_traditional(tree, vehicle)
    fluid = Fluid(**fields(subtable(tree, "", "fluid"), "fluid", FIELDS["fluid"]))
    cylinders = _cylinders(tree, strut_names(vehicle))
    built, kinds = build_components(tree, fluid)
    network, chambers = build_circuit(tree, built, kinds, fluid, cylinders)
    _check_chambers_joined(network, chambers, {leakage_branch_name(c) for c in cylinders})
    road = RoadSettings(**fields(subtable(tree, "", "road"), "road", FIELDS["road"]))
    analysis = AnalysisSettings(**fields(subtable(tree, "", "analysis"), "analysis", FIELDS["analysis"]))
    check_band(analysis.band_low, analysis.band_high, written=(tree["analysis"]["band_low"],
                                                               tree["analysis"]["band_high"]), changed=changed)
    effective = {k: v for k, v in tree.items() if k != "base"}
    assumptions = _assumptions(tree, effective, inherited)
    if len(assumptions) != len(effective.get("assumptions", {})):  # entries of a lower layer dropped
        kept = {a.key for a in assumptions}
        effective["assumptions"] = {k: r for k, r in effective["assumptions"].items() if k in kept}
    return Config(name, vehicle, trad, fluid, tuple(cylinders.items()), tuple(built.items()),
                  network, chambers, road, analysis, assumptions, dumps(effective))


def build_system(config: Config) -> CoupledSystem:
    """The HIIRS-equipped vehicle of a configuration.

    Parameters
    ----------
    config : Config
        Vehicle, hydraulic network and cylinder chambers.

    Returns
    -------
    CoupledSystem
        The vehicle of ``config.vehicle`` (the half car of paper Eq. 2, or any body on
        struts) with its own springs and dampers, coupled to ``config.network`` through
        ``config.chambers``.
    """
    return CoupledSystem(vehicle_mechanics(config.vehicle), config.network, config.chambers)


def build_traditional(config: Config) -> CoupledSystem:
    """The same car on the configuration's conventional springs and dampers.

    Parameters
    ----------
    config : Config
        Vehicle and ``traditional`` suspension (spring stiffness, damper).

    Returns
    -------
    CoupledSystem
        Purely mechanical system (``network`` is None).
    """
    return CoupledSystem(traditional_mechanics(config.vehicle, config.traditional), None)
