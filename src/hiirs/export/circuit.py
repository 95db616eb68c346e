"""The schematic of a configuration's hydraulic circuit and strut layout (SVG or PNG).

Drawn from the configuration alone (:mod:`hiirs.export.circuit_layout` places it, the
symbols are :mod:`hiirs.export.symbols`): the cylinders with their chamber ports at the
top, every terminal node a vertical bus, every run of branches a horizontal lane with its
elements (lines, restrictors, leakage, check valves along their free flow, motor-generators
with their load), the shunts standing on their nodes, every node and element named; a
plan view of the vehicle shows which strut carries which cylinder. In the SVG the names
are ``<text>`` and each element, node, cylinder and strut is one group
``<g id="element:NAME">``, ``node:NAME``, ``cylinder:NAME``, ``strut:NAME``.
"""

from __future__ import annotations

import io
import json
import math
import re
import xml.etree.ElementTree as ET
from pathlib import Path

from matplotlib import patches

from hiirs.errors import ConfigError
from hiirs.elements import element_type
from hiirs.export import symbols as sym
from hiirs.export.circuit_layout import layout
from hiirs.output import atomic_write_bytes, atomic_write_text, current
from hiirs.output.plotting import new_figure

__all__ = ["FORMATS", "draw_circuit", "write_circuit"]

#: file suffix -> format
FORMATS = {".svg": "svg", ".png": "png"}
_TOP = 0.35            # bottom of the cylinders above the lanes, in
_PLAN = 2.3            # height of the vehicle's plan view, in
_SVG = "http://www.w3.org/2000/svg"


def _series(ax, net, lay, k: int, y: float) -> None:
    """One lane: its wire, its elements in their slots, the nodes between them and their shunts."""
    path = lay.paths[k]
    x0, x1 = lay.span(k)
    sign = 1 if x1 >= x0 else -1
    centres, between = lay.slots(k)
    sym.tag([sym.wire(ax, [x0, x1], [y, y], lw=0.6, color="0.35")], f"lane:{path.start}:{path.end}:{k}")
    branches = {b.name: b for b in net.branches}
    for xc, (name, forward) in zip(centres, path.branches):
        _branch(ax, branches[name], xc, y, sign if forward else -sign)
    shunts = {}
    for s in net.shunts:
        shunts.setdefault(s.node, []).append(s)
    for xn, node in zip(between, path.nodes):
        dot = ax.plot([xn], [y], "o", ms=2.5, color="black")[0]
        sym.tag([dot, sym.label(ax, xn, y - 0.13, node, fontsize=5.5, color="0.25")], f"node:{node}")
        for i, s in enumerate(shunts.get(node, ())):
            _shunt(ax, s, xn + 0.36 * i, y, i)


def _branch(ax, b, x: float, y: float, sign: int) -> None:
    etype = element_type(b.element)
    symbol, el = etype.symbol, b.element
    if symbol == "line":
        arts = sym.line(ax, x, y, sign)
    elif symbol in ("orifice", "leak"):
        arts = sym.orifice(ax, x, y, sign, dashed=symbol == "leak")
    elif symbol == "check":
        arts = sym.check(ax, x, y, sign)
    elif symbol == "motor_generator":
        r = float(el.load_resistance)
        arts = sym.motor_generator(ax, x, y, sign, "open circuit" if math.isinf(r) else f"R_e = {r:.3g} ohm")
    else:
        arts = sym.box(ax, x, y, 0.4, 0.22, etype.name)
    dy = 0.34 if symbol == "check" else 0.22
    # a motor's name sits beside its shaft, centred
    shift = 0.3 + 0.025 * len(b.name) if symbol == "motor_generator" else 0.0
    arts.append(sym.label(ax, x - shift, y + (0.45 if symbol == "motor_generator" else dy), b.name))
    arts.append(sym.label(ax, x, y - 0.25, etype.name.replace("_", " "), fontsize=5, color="0.4"))
    sym.tag(arts, f"element:{b.name}")


def _shunt(ax, s, x: float, y: float, level: int = 0) -> None:
    """A shunt standing on its node at ``(x, y)``; ``level`` staggers the labels of neighbours."""
    etype = element_type(s.element)
    kind = etype.name
    if etype.symbol == "gas_accumulator":
        arts = sym.gas_accumulator(ax, x, y + 0.12)
    elif etype.symbol == "capacity":
        arts = sym.capacity(ax, x, y + 0.12)
    else:
        arts = sym.box(ax, x, y + 0.4, 0.3, 0.2, kind)
    top = y + 0.74
    top += 0.3 * level
    arts += [sym.wire(ax, [x, x], [y, y + 0.12]), sym.label(ax, x, top + 0.1, s.name),
             sym.label(ax, x, top + 0.22, kind, fontsize=5, color="0.4")]
    sym.tag(arts, f"element:{s.name}")


def _terminals(ax, net, chambers, lay) -> None:
    """Each terminal's bus down to its lowest lane; cylinders over their ports, shunts over junctions."""
    low = {}
    for k, p in enumerate(lay.paths):
        for t in (p.start, p.end):
            low[t] = min(low.get(t, 0.0), lay.lane[k])
    ports = {c.node: c for c in chambers}
    shunts = {}
    for s in net.shunts:
        shunts.setdefault(s.node, []).append(s)
    for t, x in lay.column.items():
        bus = sym.wire(ax, [x, x], [0.0, low.get(t, 0.0)])
        arts = [bus]
        for k, p in enumerate(lay.paths):
            if t in (p.start, p.end):
                arts.append(ax.plot([x], [lay.lane[k]], "o", ms=2.5, color="black")[0])
        if t in ports:
            arts.append(sym.label(ax, x + 0.08, -0.05, t, rotation=90, va="top", fontsize=5.5))
        else:
            arts.append(sym.label(ax, x + 0.05 + 0.028 * len(t), 0.05, t, va="bottom", fontsize=6, fontweight="bold"))
            for i, s in enumerate(shunts.get(t, ())):
                _shunt(ax, s, x - 0.3 - 0.36 * i, 0.0, i)
                arts.append(sym.wire(ax, [x - 0.3 - 0.36 * i, x], [0.0, 0.0]))
        sym.tag(arts, f"node:{t}")
    cyl = {}
    for c in chambers:
        cyl.setdefault(c.cylinder, {})[c.orientation] = lay.column[c.node]
    for name, cols in cyl.items():
        sym.tag(sym.cylinder(ax, cols.get(1, cols.get(-1)), cols.get(-1, cols.get(1)), _TOP, name),
                f"cylinder:{name}")


def _plan(fig, rect, mech, cylinders: set[str]) -> None:
    """A plan view of the vehicle (x forward to the right, y left upwards): its struts and cylinders."""
    ax = fig.add_axes(rect)
    ax.set_axis_off()
    pos = dict(zip(mech.road_names, mech.wheel_positions))
    xs = [p[0] for p in pos.values()] + [0.0]
    ys = [p[1] for p in pos.values()] + [0.0]
    body = patches.Rectangle((min(xs) - 0.35, min(ys) - 0.25), max(xs) - min(xs) + 0.7, max(ys) - min(ys) + 0.5,
                             fill=False, lw=0.8, color="0.3")
    sym.tag([ax.add_patch(body), ax.plot([0], [0], "+", color="0.3", ms=6)[0]], "vehicle:body")
    for name, (x, y) in pos.items():
        has = name in cylinders
        wheel = patches.Rectangle((x - 0.22, y - 0.09), 0.44, 0.18, color="black" if has else "0.6")
        text = f"{name}: " + (f"cylinder {name}" if has else "no cylinder")
        sym.tag([ax.add_patch(wheel), sym.label(ax, x, y + (0.28 if y >= 0 else -0.28), text, fontsize=6.5)],
                f"strut:{name}")
    ax.set_xlim(min(xs) - 1.8, max(xs) + 1.8)
    ax.set_ylim(min(ys) - 0.7, max(ys) + 0.7)
    ax.set_aspect("equal", adjustable="box")
    ax.set_title("strut layout (plan view, front to the right)", fontsize=7)


def draw_circuit(cfg):
    """The schematic of a configuration as a matplotlib Figure (its own Agg canvas).

    Parameters
    ----------
    cfg : Config

    Returns
    -------
    matplotlib.figure.Figure
    """
    from hiirs.config import build_system

    net, chambers = cfg.network, cfg.chambers
    mech = build_system(cfg).mechanics
    pos = dict(zip(mech.road_names, mech.wheel_positions))
    tall = {b.name for b in net.branches if element_type(b.element).harvests}
    lay = layout(net, chambers, {k: v[1] for k, v in pos.items()}, {k: v[0] for k, v in pos.items()}, tall)
    margin = 0.9
    width = max(lay.width + 2 * margin, 6.5)
    top = _TOP + 2.0
    height = top + lay.depth + 0.8
    fig = new_figure((width, height + _PLAN))
    ax = fig.add_axes((0, 0, 1, height / (height + _PLAN)))
    ax.set_axis_off()
    x_mid = 0.5 * lay.width
    ax.set_xlim(x_mid - width / 2, x_mid + width / 2)
    ax.set_ylim(-(lay.depth + 0.8), top)
    _terminals(ax, net, chambers, lay)
    for k, y in enumerate(lay.lane):
        _series(ax, net, lay, k, y)
    label = current().label if current() is not None else cfg.name
    fig.text(0.01, 0.995, f"hydraulic circuit: {label}", fontsize=9, va="top", parse_math=False)
    plan_w = min(1.0, 6.0 / width)
    _plan(fig, (0.5 - plan_w / 2, height / (height + _PLAN) + 0.02 * _PLAN / (height + _PLAN), plan_w,
                0.85 * _PLAN / (height + _PLAN)), mech, {c.name for c in mech.cylinders})
    return fig


def _grouped_svg(text: str) -> str:
    """The SVG with the artists of one id (``gid~k``) gathered in one ``<g id="gid">``, and provenance."""
    ET.register_namespace("", _SVG)
    ET.register_namespace("xlink", "http://www.w3.org/1999/xlink")
    root = ET.fromstring(text)
    parent = {c: p for p in root.iter() for c in p}
    groups: dict[str, ET.Element] = {}
    for el in list(root.iter()):
        gid = el.get("id", "")
        m = re.fullmatch(r"(.+)~\d+", gid)
        if not m:
            continue
        name = m.group(1)
        host = parent[el]
        if name not in groups:
            g = ET.Element(f"{{{_SVG}}}g", {"id": name, "class": name.split(":", 1)[0]})
            host.insert(list(host).index(el), g)
            parent[g] = host
            groups[name] = g
        host.remove(el)
        del el.attrib["id"]
        groups[name].append(el)
    prov = current()
    if prov is not None:
        desc = ET.Element(f"{{{_SVG}}}desc", {"id": "hiirs-provenance"})
        desc.text = json.dumps(prov.to_dict(), sort_keys=True)
        root.insert(0, desc)
    return ET.tostring(root, encoding="unicode") + "\n"


def write_circuit(cfg, path, key: str = "--out") -> None:
    """Draw the schematic and write it atomically as SVG (names as text, grouped ids) or PNG.

    Parameters
    ----------
    cfg : Config
    path : str or path-like
        ``.svg`` or ``.png``.
    key : str
        The option that named the path (for messages).
    """
    suffix = Path(str(path)).suffix.lower()
    if suffix not in FORMATS:
        raise ConfigError(key, str(path), f"a file ending in one of {', '.join(FORMATS)}")
    fig = draw_circuit(cfg)
    if suffix == ".png":
        from hiirs.output.plotting import figure_png

        atomic_write_bytes(path, figure_png(fig), key=key)
        return
    import matplotlib

    buf = io.StringIO()
    with matplotlib.rc_context({"svg.fonttype": "none", "svg.hashsalt": "hiirs"}):
        fig.savefig(buf, format="svg", metadata={"Date": None, "Creator": None})
    atomic_write_text(path, _grouped_svg(buf.getvalue()), key=key)
