"""The hydraulic circuit of a configuration: ``[components]`` and ``[circuit]``.

Components are built from the element declarations (:data:`hiirs.elements.ELEMENT_TYPES`:
the configuration type name, the fields, series or shunt, whether the element takes the
circuit's fluid). The circuit joins them between the chamber ports of the cylinders
(:func:`hiirs.config.schema.chamber_ports`) and the declared internal nodes, and adds
the piston leakage of every cylinder as a branch between its two chambers, named by
:func:`leakage_branch_name`.
"""

from __future__ import annotations

from collections.abc import Mapping

from hiirs.config.model import CylinderSpec
from hiirs.config.schema import COMPONENT_TYPES, chamber_ports
from hiirs.config.tables import check_keys, fields, quantity, rekey, string, subtable
from hiirs.elements import ELEMENT_TYPES, Fluid, Leakage
from hiirs.errors import ConfigError, HiirsError
from hiirs.network import Branch, Network, Shunt, chain
from hiirs.system import Chamber

__all__ = ["leakage_branch_name", "leakage_branches", "make_component", "build_components",
           "build_circuit"]


def leakage_branch_name(cylinder: str) -> str:
    """The name of the branch that carries a cylinder's piston leakage.

    Parameters
    ----------
    cylinder : str
        Cylinder name (a key of ``[cylinders]``).

    Returns
    -------
    str
        ``"leak_<cylinder>"``.
    """
    return f"leak_{cylinder}"


def leakage_branches(cylinders: Mapping[str, CylinderSpec]) -> tuple[Branch, ...]:
    """The piston leakage of every cylinder, a :class:`~hiirs.elements.Leakage` between its chambers.

    Parameters
    ----------
    cylinders : mapping of str to CylinderSpec
        Cylinders by name, in order.

    Returns
    -------
    tuple of Branch
        One branch per cylinder, named :func:`leakage_branch_name`, from its upper to its
        lower chamber port.
    """
    out = []
    for name, cyl in cylinders.items():
        upper, lower = chamber_ports((name,))
        out.append(Branch(leakage_branch_name(name), Leakage(cyl.leakage_resistance), upper, lower))
    return tuple(out)


def make_component(ctype: str, values: Mapping, fluid: Fluid, key: str, written: Mapping):
    """Build one element of a configuration type from its SI values.

    Parameters
    ----------
    ctype : str
        Configuration type name, a key of :data:`hiirs.elements.ELEMENT_TYPES`.
    values : mapping
        Field name -> SI value.
    fluid : Fluid
        The circuit's fluid, given to the types that declare ``uses_fluid``.
    key : str
        Dotted key of the table, for error messages.
    written : mapping
        The table as written (its values appear in error messages).

    Returns
    -------
    object
        The element.
    """
    cls = ELEMENT_TYPES[ctype]
    kwargs = dict(values)
    if cls.TYPE.uses_fluid:
        kwargs["fluid"] = fluid
    try:
        return cls(**kwargs)
    except ConfigError as exc:
        raise rekey(exc, key, written) from None


def build_components(tree: Mapping, fluid: Fluid) -> tuple[dict, dict]:
    """Every component of ``[components]``.

    Parameters
    ----------
    tree : mapping
        The configuration tree.
    fluid : Fluid
        The circuit's fluid.

    Returns
    -------
    built : dict
        Component name -> element, in file order.
    kinds : dict
        Component name -> ``(type, SI values, table as written)`` (for inline overrides).
    """
    comps = subtable(tree, "", "components")
    built: dict[str, object] = {}
    kinds: dict[str, tuple[str, dict, Mapping]] = {}
    for name, table in comps.items():
        key = f"components.{name}"
        if not isinstance(table, Mapping):
            raise ConfigError(key, table, "a table")
        ctype = table.get("type")
        if not isinstance(ctype, str) or ctype not in COMPONENT_TYPES:
            raise ConfigError(f"{key}.type", ctype, f"one of {sorted(COMPONENT_TYPES)}")
        values = fields(table, key, COMPONENT_TYPES[ctype], extra=("type",))
        built[name] = make_component(ctype, values, fluid, key, table)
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
        check_keys(seg, key, ["component", *spec])
        changed = dict(values)
        for field in seg:
            if field != "component":
                unit, bound = spec[field]
                changed[field] = quantity(seg, key, field, unit, bound)
        return make_component(ctype, changed, fluid, key, {**written, **seg})
    raise ConfigError(key, seg, "a component name or an inline table {component = ..., field = ...}")


def _ends(table: Mapping, key: str, labels: tuple[str, ...], known: set[str]) -> list[str]:
    out = [string(table, key, label) for label in labels]
    for end, label in zip(out, labels):
        if end not in known:
            raise ConfigError(f"{key}.{label}", end, f"a chamber or declared node, one of {sorted(known)}")
    return out


def build_circuit(tree: Mapping, built: dict, kinds: dict, fluid: Fluid,
                  cylinders: Mapping[str, CylinderSpec]) -> tuple[Network, tuple[Chamber, ...]]:
    """The network of ``[circuit]`` and the chambers that join it to the cylinders.

    Parameters
    ----------
    tree : mapping
        The configuration tree.
    built, kinds : dict
        As returned by :func:`build_components`.
    fluid : Fluid
        The circuit's fluid (for inline overrides of components that use it).
    cylinders : mapping of str to CylinderSpec
        Cylinders by name, in order; their chamber ports are the network's ports.

    Returns
    -------
    network : Network
        Ports the chambers, in cylinder order (upper before lower); the piston leakage
        of every cylinder is a branch between its chambers.
    chambers : tuple of Chamber
    """
    circ = subtable(tree, "", "circuit")
    check_keys(circ, "circuit", ["nodes", "chains", "elements"])
    ports_spec = chamber_ports(cylinders)
    ports = tuple(ports_spec)
    extra = circ.get("nodes", [])
    if not isinstance(extra, list) or not all(isinstance(n, str) and n for n in extra):
        raise ConfigError("circuit.nodes", extra, "a list of node names")
    for n in extra:
        if n in ports_spec:
            raise ConfigError("circuit.nodes", n, "names other than the chamber ports")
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
        check_keys(ch, key, ["name", "from", "to", "segments"])
        name = string(ch, key, "name")
        a, b = _ends(ch, key, ("from", "to"), known)
        if a == b:
            raise ConfigError(f"{key}.to", b, f"a node other than its start {a!r} (a chain from a node "
                                              "to itself carries no flow)")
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
        name = string(el, key, "name")
        comp = string(el, key, "component")
        if comp not in built:
            raise ConfigError(f"{key}.component", comp, f"a component name, one of {sorted(built)}")
        if ELEMENT_TYPES[kinds[comp][0]].TYPE.kind == "shunt":
            check_keys(el, key, ["name", "component", "at"])
            (at,) = _ends(el, key, ("at",), known)
            shunts.append(Shunt(name, built[comp], at))
        else:
            check_keys(el, key, ["name", "component", "from", "to"])
            a, b = _ends(el, key, ("from", "to"), known)
            branches.append(Branch(name, built[comp], a, b))
    branches += leakage_branches(cylinders)
    try:
        net = Network(ports, tuple(nodes), tuple(branches), tuple(shunts), tuple(aliases))
    except HiirsError as exc:
        raise ConfigError("circuit", "network", str(exc)) from None
    chambers = tuple(Chamber(port, cyl, getattr(cylinders[cyl], area), orient)
                     for port, (cyl, area, orient) in ports_spec.items())
    return net, chambers
