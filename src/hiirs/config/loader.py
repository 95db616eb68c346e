"""Load, override, validate and build configurations.

A configuration is a TOML file. Quantities may carry units (``"16 mm"``, ``"0.8 MPa"``,
``"10 cm^3/rev"``); a bare number is read in the field's SI unit. A file that starts with
``base = "paper"`` is laid over the built-in preset of that name (tables merge key by
key, arrays are replaced); a file without ``base`` must be complete. Every unknown key is
rejected, and so is every missing one.
"""

from __future__ import annotations

import copy
import math
import tomllib
from collections.abc import Iterable, Mapping
from importlib import resources
from pathlib import Path

from hiirs.config.model import (AnalysisSettings, Assumption, Config, CylinderSpec,
                                RoadSettings, TraditionalSuspension)
from hiirs.config.schema import CHAMBERS, COMPONENT_TYPES, FIELDS
from hiirs.config.tomlout import dumps
from hiirs.config.units import to_si
from hiirs.elements import Accumulator, Compliance, Fluid, Leakage, MotorGenerator, Pipeline, Resistance
from hiirs.errors import ConfigError, HiirsError
from hiirs.mechanics import HalfCar, WheelStation, half_car_model, traditional_half_car
from hiirs.network import Branch, Network, Shunt, chain
from hiirs.system import Chamber, CoupledSystem

__all__ = ["PRESETS", "load_config", "with_overrides", "read_toml", "parse_config", "apply_override", "read_preset",
           "build_system", "build_traditional"]

PRESETS = ("paper",)
_TOP = {"base", "meta", "vehicle", "traditional", "fluid", "cylinders", "components",
        "circuit", "road", "analysis", "assumptions"}
_ELEMENT_CLASSES = {"pipeline": Pipeline, "resistance": Resistance, "accumulator": Accumulator,
                    "compliance": Compliance, "motor": MotorGenerator}
_SHUNT_TYPES = {"accumulator", "compliance"}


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


def _merge(base: dict, over: Mapping) -> dict:
    out = copy.deepcopy(base)
    for k, v in over.items():
        if isinstance(v, Mapping) and isinstance(out.get(k), dict):
            out[k] = _merge(out[k], v)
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
    tree = tomllib.loads(config.toml)
    for assignment in overrides:
        tree = apply_override(tree, assignment)
    return parse_config(tree, source=f"{config.name} with overrides")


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
    try:
        text = Path(path).read_text("utf-8")
    except OSError as exc:
        raise ConfigError(key, str(path), f"a readable file ({exc.strerror})") from None
    try:
        return tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ConfigError(key, str(path), f"valid TOML ({exc})") from None


def load_config(path: str | Path | None = None, overrides: Iterable[str] = ()) -> Config:
    """Load a configuration file (or the built-in paper preset) and apply overrides.

    Parameters
    ----------
    path : str or Path, optional
        A TOML file; ``None`` loads the built-in ``paper`` preset.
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
    if path is None:
        tree = read_preset("paper")
        source = "preset paper"
    else:
        tree = read_toml(path, "--config")
        source = str(path)
    for assignment in overrides:
        tree = apply_override(tree, assignment)
    return parse_config(tree, source=source)


# ----------------------------------------------------------------------------- parsing


def _check_keys(table: Mapping, prefix: str, allowed: Iterable[str]) -> None:
    allowed = set(allowed)
    for k in table:
        if k not in allowed:
            raise ConfigError(f"{prefix}.{k}" if prefix else k, table[k],
                              f"no such key; allowed: {sorted(allowed)}")


def _quantity(table: Mapping, prefix: str, name: str, unit: str | None, bound: str) -> float | str:
    key = f"{prefix}.{name}"
    if name not in table:
        raise ConfigError(key, None, "a value" + (f" in {unit}" if unit else ""))
    value = table[name]
    if unit is None:
        options = bound.split("|")
        if value not in options:
            raise ConfigError(key, value, f"one of {options}")
        return value
    v = to_si(key, value, unit, per_revolution=unit.endswith("/revolution"))
    if bound == "positive" and not v > 0:
        raise ConfigError(key, value, "a positive value")
    if bound == "nonnegative" and not v >= 0:
        raise ConfigError(key, value, "a non-negative value")
    if bound == "fraction" and not 0 < v <= 1:
        raise ConfigError(key, value, "a value in (0, 1]")
    return v


def _fields(table: Mapping, prefix: str, spec: Mapping[str, tuple], extra: Iterable[str] = ()) -> dict:
    if not isinstance(table, Mapping):
        raise ConfigError(prefix, table, "a table")
    _check_keys(table, prefix, list(spec) + list(extra))
    return {name: _quantity(table, prefix, name, unit, bound) for name, (unit, bound) in spec.items()}


def _sub(tree: Mapping, prefix: str, name: str) -> Mapping:
    key = f"{prefix}.{name}" if prefix else name
    if name not in tree:
        raise ConfigError(key, None, "a table")
    v = tree[name]
    if not isinstance(v, Mapping):
        raise ConfigError(key, v, "a table")
    return v


def _string(table: Mapping, key: str, name: str) -> str:
    if name not in table:
        raise ConfigError(f"{key}.{name}", None, "a string")
    v = table[name]
    if not isinstance(v, str) or not v:
        raise ConfigError(f"{key}.{name}", v, "a non-empty string")
    return v


def _rekey(exc: ConfigError, prefix: str, written: Mapping) -> ConfigError:
    """The element's error re-keyed to the configuration, with the value as written."""
    field = exc.key.split(".", 1)[-1]
    return ConfigError(f"{prefix}.{field}", written.get(field, exc.value), exc.expected)


def _make_component(ctype: str, values: dict, fluid: Fluid, key: str, written: Mapping):
    cls = _ELEMENT_CLASSES[ctype]
    try:
        if ctype == "pipeline":
            return cls(fluid=fluid, **values)
        return cls(**values)
    except ConfigError as exc:
        raise _rekey(exc, key, written) from None


def _components(tree: Mapping, fluid: Fluid) -> tuple[dict, dict]:
    """Build every component; ``kinds`` maps a name to (type, SI values, table as written)."""
    comps = _sub(tree, "", "components")
    built: dict[str, object] = {}
    kinds: dict[str, tuple[str, dict]] = {}
    for name, table in comps.items():
        key = f"components.{name}"
        if not isinstance(table, Mapping):
            raise ConfigError(key, table, "a table")
        ctype = table.get("type")
        if not isinstance(ctype, str) or ctype not in COMPONENT_TYPES:
            raise ConfigError(f"{key}.type", ctype, f"one of {sorted(COMPONENT_TYPES)}")
        values = _fields(table, key, COMPONENT_TYPES[ctype], extra=("type",))
        built[name] = _make_component(ctype, values, fluid, key, table)
        kinds[name] = (ctype, values, table)
    return built, kinds


def _segment(seg, key: str, built: dict, kinds: dict, fluid: Fluid):
    if isinstance(seg, str):
        if seg not in built:
            raise ConfigError(key, seg, f"a component name, one of {sorted(built)}")
        return built[seg]
    if isinstance(seg, Mapping):
        name = seg.get("component")
        if not isinstance(name, str) or name not in built:
            raise ConfigError(f"{key}.component", name, f"a component name, one of {sorted(built)}")
        ctype, values, written = kinds[name]
        spec = COMPONENT_TYPES[ctype]
        _check_keys(seg, key, ["component", *spec])
        changed = dict(values)
        for field in seg:
            if field != "component":
                unit, bound = spec[field]
                changed[field] = _quantity(seg, key, field, unit, bound)
        return _make_component(ctype, changed, fluid, key, {**written, **seg})
    raise ConfigError(key, seg, "a component name or an inline table {component = ..., field = ...}")


def _circuit(tree: Mapping, built: dict, kinds: dict, fluid: Fluid,
             cylinders: dict[str, CylinderSpec]) -> tuple[Network, tuple[Chamber, ...]]:
    circ = _sub(tree, "", "circuit")
    _check_keys(circ, "circuit", ["nodes", "chains", "elements"])
    extra = circ.get("nodes", [])
    if not isinstance(extra, list) or not all(isinstance(n, str) and n for n in extra):
        raise ConfigError("circuit.nodes", extra, "a list of node names")
    for n in extra:
        if n in CHAMBERS:
            raise ConfigError("circuit.nodes", n, "names other than the chamber ports")
    ports = tuple(CHAMBERS)
    nodes: list[str] = list(extra)
    branches: list[Branch] = []
    shunts: list[Shunt] = []
    aliases: list[tuple[str, str]] = []
    chains = circ.get("chains", [])
    elements = circ.get("elements", [])
    if not isinstance(chains, list):
        raise ConfigError("circuit.chains", chains, "an array of tables [[circuit.chains]]")
    if not isinstance(elements, list):
        raise ConfigError("circuit.elements", elements, "an array of tables [[circuit.elements]]")
    if not chains and not elements:
        raise ConfigError("circuit", dict(circ), "at least one chain or element")
    known = set(ports) | set(extra)
    for k, ch in enumerate(chains):
        key = f"circuit.chains.{k}"
        if not isinstance(ch, Mapping):
            raise ConfigError(key, ch, "a table")
        _check_keys(ch, key, ["name", "from", "to", "segments"])
        name, a, b = _string(ch, key, "name"), _string(ch, key, "from"), _string(ch, key, "to")
        for end, label in ((a, "from"), (b, "to")):
            if end not in known:
                raise ConfigError(f"{key}.{label}", end, f"a chamber or declared node, one of {sorted(known)}")
        segs = ch.get("segments")
        if not isinstance(segs, list) or not segs:
            raise ConfigError(f"{key}.segments", segs, "a non-empty list of components")
        elems = [_segment(sg, f"{key}.segments.{j}", built, kinds, fluid) for j, sg in enumerate(segs)]
        try:
            n_, b_, s_, a_ = chain(name, a, b, elems)
        except HiirsError as exc:
            raise ConfigError(key, name, str(exc)) from None
        nodes += n_
        branches += b_
        shunts += s_
        aliases += a_
    for k, el in enumerate(elements):
        key = f"circuit.elements.{k}"
        if not isinstance(el, Mapping):
            raise ConfigError(key, el, "a table")
        name = _string(el, key, "name")
        comp = _string(el, key, "component")
        if comp not in built:
            raise ConfigError(f"{key}.component", comp, f"a component name, one of {sorted(built)}")
        ctype = kinds[comp][0]
        if ctype in _SHUNT_TYPES:
            _check_keys(el, key, ["name", "component", "at"])
            at = _string(el, key, "at")
            if at not in known:
                raise ConfigError(f"{key}.at", at, f"a chamber or declared node, one of {sorted(known)}")
            shunts.append(Shunt(name, built[comp], at))
        else:
            _check_keys(el, key, ["name", "component", "from", "to"])
            a, b = _string(el, key, "from"), _string(el, key, "to")
            for end, label in ((a, "from"), (b, "to")):
                if end not in known:
                    raise ConfigError(f"{key}.{label}", end, f"a chamber or declared node, one of {sorted(known)}")
            branches.append(Branch(name, built[comp], a, b))
    for side, cyl in cylinders.items():
        branches.append(Branch(f"leak_{side}", Leakage(cyl.leakage_resistance),
                               f"{side}_upper", f"{side}_lower"))
    try:
        net = Network(ports, tuple(nodes), tuple(branches), tuple(shunts), tuple(aliases))
    except HiirsError as exc:
        raise ConfigError("circuit", "network", str(exc)) from None
    chambers = tuple(Chamber(port, cyl, getattr(cylinders[cyl], area), orient)
                     for port, (cyl, area, orient) in CHAMBERS.items())
    return net, chambers


def _assumptions(tree: Mapping, effective: Mapping) -> tuple[Assumption, ...]:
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
                raise ConfigError(f"assumptions.{key}", reason, "a key that exists in the configuration")
        out.append(Assumption(key, node if isinstance(node, str) else dumps({"v": node})[4:].strip(), reason))
    return tuple(out)


def parse_config(tree: Mapping, *, source: str = "<tree>") -> Config:
    """Validate a raw configuration tree and build every value.

    Parameters
    ----------
    tree : mapping
        As read from TOML (after overrides).
    source : str
        Where it came from, for messages.

    Returns
    -------
    Config
    """
    if not isinstance(tree, Mapping):
        raise ConfigError("<root>", tree, "a table")
    if "base" in tree:
        base = tree["base"]
        if not isinstance(base, str) or base not in PRESETS:
            raise ConfigError("base", base, f"one of {list(PRESETS)}")
        tree = _merge(read_preset(base), {k: v for k, v in tree.items() if k != "base"})
    _check_keys(tree, "", _TOP)
    meta = _sub(tree, "", "meta")
    _check_keys(meta, "meta", ["name", "description"])
    name = _string(meta, "meta", "name")
    if "description" in meta and not isinstance(meta["description"], str):
        raise ConfigError("meta.description", meta["description"], "a string")

    veh = _sub(tree, "", "vehicle")
    body = _fields(veh, "vehicle", FIELDS["vehicle"], extra=("left", "right"))
    wheels = {}
    for side in ("left", "right"):
        w = _fields(_sub(veh, "vehicle", side), f"vehicle.{side}", FIELDS["wheel"])
        wheels[side] = WheelStation(damper=0.0, **w)
    vehicle = HalfCar(body["sprung_mass"], body["roll_inertia"], wheels["left"], wheels["right"])
    trad = TraditionalSuspension(**_fields(_sub(tree, "", "traditional"), "traditional",
                                           FIELDS["traditional"]))
    fluid = Fluid(**_fields(_sub(tree, "", "fluid"), "fluid", FIELDS["fluid"]))
    cyl_t = _sub(tree, "", "cylinders")
    _check_keys(cyl_t, "cylinders", ["left", "right"])
    cylinders = {side: CylinderSpec(**_fields(_sub(cyl_t, "cylinders", side), f"cylinders.{side}",
                                              FIELDS["cylinder"]))
                 for side in ("left", "right")}
    built, kinds = _components(tree, fluid)
    network, chambers = _circuit(tree, built, kinds, fluid, cylinders)
    road = RoadSettings(**_fields(_sub(tree, "", "road"), "road", FIELDS["road"]))
    analysis = AnalysisSettings(**_fields(_sub(tree, "", "analysis"), "analysis", FIELDS["analysis"]))
    if not analysis.band_high > analysis.band_low:
        raise ConfigError("analysis.band_high", tree["analysis"]["band_high"],
                          "a frequency above analysis.band_low")
    effective = {k: v for k, v in tree.items() if k != "base"}
    assumptions = _assumptions(tree, effective)
    return Config(name, vehicle, trad, fluid, tuple(cylinders.items()), tuple(built.items()),
                  network, chambers, road, analysis, assumptions, dumps(effective))


def build_system(config: Config) -> CoupledSystem:
    """The HIIRS-equipped half car of a configuration.

    Parameters
    ----------
    config : Config
        Vehicle, hydraulic network and cylinder chambers.

    Returns
    -------
    CoupledSystem
        Half car of ``config.vehicle`` (paper Eq. 2, with the vehicle's own wheel-station
        springs and dampers) coupled to ``config.network`` through ``config.chambers``.
    """
    return CoupledSystem(half_car_model(config.vehicle), config.network, config.chambers)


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
    t = config.traditional
    mech = traditional_half_car(config.vehicle, spring_stiffness=t.spring_stiffness, damper=t.damper)
    return CoupledSystem(mech, None)
