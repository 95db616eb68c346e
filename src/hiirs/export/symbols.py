"""The symbols of a circuit schematic, in the style of ISO 1219-1, drawn on a matplotlib Axes in inches.

Every function draws one symbol centred at ``(x, y)`` on a horizontal line whose flow
direction is ``sign`` (+1: to the right, the element's inlet on the left) and returns the
artists it made; :func:`tag` gives them the group id of their element.
"""

from __future__ import annotations

import numpy as np
from matplotlib import patches
from matplotlib.lines import Line2D

__all__ = ["tag", "wire", "label", "line", "orifice", "check", "gas_accumulator", "capacity",
           "motor_generator", "cylinder", "box"]

FONT = 6.5


def tag(artists, gid: str) -> list:
    """Give the artists the group id ``gid`` (numbered ``gid~k``; grouped in the SVG afterwards).

    Parameters
    ----------
    artists : list of matplotlib.artist.Artist
    gid : str

    Returns
    -------
    list
    """
    for k, a in enumerate(artists):
        a.set_gid(f"{gid}~{k}")
    return list(artists)


def wire(ax, xs, ys, lw: float = 1.0, ls="-", color="black") -> Line2D:
    """A working line through the points.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    xs, ys : sequence of float
    lw : float
        Line width in points.
    ls : str or tuple
        Line style.
    color : str

    Returns
    -------
    matplotlib.lines.Line2D
    """
    line = Line2D(xs, ys, lw=lw, ls=ls, color=color, solid_capstyle="butt")
    ax.add_line(line)
    return line


def label(ax, x, y, text, fontsize: float = FONT, color="black", rotation: float = 0.0, va="center",
          fontweight="normal"):
    """Plain text (no mathtext) centred at ``(x, y)`` (``va`` may move it vertically).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
    text : str
    fontsize : float
    color : str
    rotation : float
        Degrees.
    va : {"center", "top", "bottom"}
    fontweight : str

    Returns
    -------
    matplotlib.text.Text
    """
    return ax.text(x, y, text, fontsize=fontsize, color=color, rotation=rotation, va=va, ha="center",
                   fontweight=fontweight, parse_math=False)


def line(ax, x, y, sign, half=0.45) -> list:
    """A line: a heavier working line over the slot with a wave mark (its distributed inertia).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
    sign : int
    half : float
        Half length, in.

    Returns
    -------
    list
    """
    t = np.linspace(-0.18, 0.18, 40)
    return [wire(ax, [x - half, x + half], [y, y], lw=2.2),
            wire(ax, x + t, y + 0.07 + 0.035 * np.sin(t / 0.18 * 2 * np.pi), lw=0.7)]


def orifice(ax, x, y, sign, dashed=False) -> list:
    """A fixed restrictor: two arcs pinching the line ``)(`` (dashed for a leakage path).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
    sign : int
    dashed : bool

    Returns
    -------
    list
    """
    ls = (0, (2, 1.5)) if dashed else "-"
    out = [wire(ax, [x - 0.3, x + 0.3], [y, y], ls=ls)]
    for cx, t1, t2 in ((x - 0.2, -50, 50), (x + 0.2, 130, 230)):
        arc = patches.Arc((cx, y), 0.3, 0.3, theta1=t1, theta2=t2, lw=1.0, color="black")
        ax.add_patch(arc)
        out.append(arc)
    return out


def check(ax, x, y, sign) -> list:
    """A ball against its seat (ISO 1219-1): the seat's apex upstream, free flow pushes the ball
    off the seat, ``sign`` the free-flow direction (also shown by an arrow above).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
    sign : int

    Returns
    -------
    list
    """
    r = 0.08
    apex = x - sign * 0.12
    mouth = x + sign * 0.03
    out = [wire(ax, [x - 0.3, apex], [y, y]), wire(ax, [x + sign * r + sign * 0.03, x + 0.3 * sign], [y, y]),
           wire(ax, [mouth, apex, mouth], [y + 0.12, y, y - 0.12])]
    ball = patches.Circle((x + sign * 0.05, y), r, fill=False, lw=1.0, color="black")
    ax.add_patch(ball)
    arrow = patches.FancyArrowPatch((x - sign * 0.15, y + 0.2), (x + sign * 0.15, y + 0.2), arrowstyle="-|>",
                                    mutation_scale=6, lw=0.6, color="black")
    ax.add_patch(arrow)
    return out + [ball, arrow]


def gas_accumulator(ax, x, y, height=0.62) -> list:
    """A gas-loaded accumulator (ISO 1219-1): an upright capsule with its separator and the
    gas triangle above it, its port at the bottom at ``(x, y)``.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
        Port (bottom), in.
    height : float

    Returns
    -------
    list
    """
    w = 0.26
    body = patches.FancyBboxPatch((x - w / 2, y + 0.1), w, height - 0.1, boxstyle=f"round,pad=0,rounding_size={w / 2}",
                                  fill=False, lw=1.0, color="black")
    ax.add_patch(body)
    mid = y + 0.1 + (height - 0.1) / 2
    tri = patches.Polygon([(x - 0.06, mid + 0.05), (x + 0.06, mid + 0.05), (x, mid + 0.15)], closed=True,
                          color="black")
    ax.add_patch(tri)
    return [wire(ax, [x, x], [y, y + 0.1]), body, wire(ax, [x - w / 2, x + w / 2], [mid, mid]), tri]


def capacity(ax, x, y) -> list:
    """A lumped volume (hose or chamber compliance): a small closed tank on its port.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
        Port (bottom), in.

    Returns
    -------
    list
    """
    tank = patches.Rectangle((x - 0.14, y + 0.15), 0.28, 0.2, fill=False, lw=1.0, color="black")
    ax.add_patch(tank)
    return [wire(ax, [x, x], [y, y + 0.15]), tank]


def motor_generator(ax, x, y, sign, load: str) -> list:
    """A fixed-displacement hydraulic motor (circle, filled triangle at the inlet pointing in),
    its shaft (double line) up to the generator ``G`` and the generator's electrical load.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
    sign : int
    load : str
        Text of the load (``"R_e = 10 ohm"``).

    Returns
    -------
    list
    """
    r = 0.16
    out = [wire(ax, [x - 0.4, x - r], [y, y]), wire(ax, [x + r, x + 0.4], [y, y])]
    for c in (patches.Circle((x, y), r, fill=False, lw=1.0, color="black"),
              patches.Polygon([(x - sign * r, y + 0.07), (x - sign * r, y - 0.07), (x - sign * (r - 0.1), y)],
                              closed=True, color="black"),
              patches.Circle((x, y + 0.85), 0.14, fill=False, lw=1.0, color="black")):
        ax.add_patch(c)
        out.append(c)
    out += [wire(ax, [x - 0.02, x - 0.02], [y + r, y + 0.71]), wire(ax, [x + 0.02, x + 0.02], [y + r, y + 0.71]),
            label(ax, x, y + 0.85, "G", fontsize=7)]
    res = patches.Rectangle((x + 0.35, y + 0.78), 0.24, 0.14, fill=False, lw=1.0, color="black")
    ax.add_patch(res)
    out += [res, wire(ax, [x + 0.14, x + 0.35], [y + 0.85, y + 0.85], lw=0.7),
            label(ax, x + 0.47, y + 1.03, load, fontsize=5.5)]
    return out


def cylinder(ax, x_upper, x_lower, y, name: str) -> list:
    """A double-acting cylinder between two columns: the barrel, the piston and its rod up to the
    body; the upper chamber's port leaves on the left at ``x_upper``, the lower one's on the right.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x_upper, x_lower : float
        Columns of the chamber ports, in.
    y : float
        Bottom of the barrel, in.
    name : str

    Returns
    -------
    list
    """
    left, right = min(x_upper, x_lower) + 0.12, max(x_upper, x_lower) - 0.12
    h = 0.9
    barrel = patches.Rectangle((left, y), right - left, h, fill=False, lw=1.2, color="black")
    ax.add_patch(barrel)
    mid = 0.5 * (left + right)
    yp = y + 0.5 * h
    out = [barrel, wire(ax, [left, right], [yp, yp], lw=3.0), wire(ax, [mid, mid], [yp, y + h + 0.35], lw=2.0),
           label(ax, mid, y + h + 0.5, f"strut {name}", fontsize=7, fontweight="bold")]
    out += [wire(ax, [x_upper, left], [y + 0.72 * h] * 2), wire(ax, [x_upper, x_upper], [y + 0.72 * h, 0.0]),
            wire(ax, [x_lower, right], [y + 0.25 * h] * 2), wire(ax, [x_lower, x_lower], [y + 0.25 * h, 0.0])]
    return out


def box(ax, x, y, w, h, text) -> list:
    """A labelled box (an element type without its own symbol).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
    x, y : float
        Centre, in.
    w, h : float
    text : str

    Returns
    -------
    list
    """
    rect = patches.Rectangle((x - w / 2, y - h / 2), w, h, fill=False, lw=1.0, color="black")
    ax.add_patch(rect)
    return [wire(ax, [x - 0.4, x - w / 2], [y, y]), wire(ax, [x + w / 2, x + 0.4], [y, y]), rect,
            label(ax, x, y, text, fontsize=5.5)]
