"""HTML summaries of results for notebooks: compact escaped tables and inline figures.

Every result's ``_repr_html_`` is built from these few functions, so all of them look
alike and escape alike: :func:`table` (rows of cells, every cell escaped), :func:`number`
(one spelling of a value), :func:`figure` (a figure of :func:`hiirs.output.plotting.new_figure`
embedded as a base64 PNG, no pyplot state) and :func:`block` (a title and its parts).
"""

from __future__ import annotations

import base64
import html
import math
from collections.abc import Iterable, Sequence

import numpy as np

__all__ = ["number", "table", "figure", "block"]

#: one style sheet per block, scoped to its class (the cells carry no style of their own)
_STYLE = ("<style>.hiirs-result table{border-collapse:collapse;font-size:90%;margin:0.2em 0}"
          ".hiirs-result td,.hiirs-result th{padding:0.1em 0.6em;text-align:left;"
          "border-bottom:1px solid #ddd}.hiirs-result caption{text-align:left;font-weight:bold}"
          ".hiirs-result .part{display:inline-block;vertical-align:top;margin-right:1em}</style>")


def number(value: object, digits: int = 6) -> str:
    """One spelling of a value in a table: ``6`` significant digits, arrays summarised.

    Parameters
    ----------
    value : object
        A number, a string, ``None`` (written ``—``), a sequence or an array.
    digits : int
        Significant digits of a float.

    Returns
    -------
    str
        Not yet escaped (:func:`table` escapes every cell).
    """
    if value is None:
        return "—"
    if isinstance(value, (bool, np.bool_)):
        return "yes" if value else "no"
    if isinstance(value, (int, np.integer)):
        return str(int(value))
    if isinstance(value, (float, np.floating)):
        v = float(value)
        return "NaN" if math.isnan(v) else f"{v:.{digits}g}"
    if isinstance(value, (complex, np.complexfloating)):
        c = complex(value)
        return f"{c.real:.{digits}g}{c.imag:+.{digits}g}j"
    if isinstance(value, str):
        return value
    if isinstance(value, (np.ndarray, list, tuple)):
        a = np.asarray(value)
        if a.dtype.kind in "biufc" and a.size <= 8:
            return "[" + ", ".join(number(v, digits) for v in a.reshape(-1).tolist()) + "]"
        if a.dtype.kind in "biufc":
            return f"array {a.shape}, {number(np.nanmin(a.real), 4)} .. {number(np.nanmax(a.real), 4)}"
        return ", ".join(str(v) for v in value)
    return str(value)


def table(rows: Iterable[Sequence[object]], *, header: Sequence[str] | None = None,
          caption: str | None = None) -> str:
    """A compact HTML table; every cell is spelled by :func:`number` and escaped.

    Parameters
    ----------
    rows : iterable of sequences
        The cells of each row.
    header : sequence of str, optional
        Column headings.
    caption : str, optional
        A caption above the table.

    Returns
    -------
    str
    """
    parts = ["<table>"]
    if caption:
        parts.append(f"<caption>{html.escape(caption)}</caption>")
    if header:
        parts.append("<tr>" + "".join(f"<th>{html.escape(str(h))}</th>" for h in header) + "</tr>")
    for row in rows:
        parts.append("<tr>" + "".join(f"<td>{html.escape(number(c))}</td>" for c in row) + "</tr>")
    parts.append("</table>")
    return "".join(parts)


def figure(fig, alt: str = "figure") -> str:
    """A figure as an inline ``<img>`` (base64 PNG; the figure is not registered with pyplot).

    Parameters
    ----------
    fig : matplotlib.figure.Figure
        Made with :func:`hiirs.output.plotting.new_figure` or :func:`hiirs.output.plotting.subplots`.
    alt : str
        Alternative text.

    Returns
    -------
    str
    """
    from hiirs.output.plotting import figure_png

    data = base64.b64encode(figure_png(fig)).decode("ascii")
    return (f'<img alt="{html.escape(alt)}" style="max-width:36em" '
            f'src="data:image/png;base64,{data}"/>')


def block(title: str, *parts: str) -> str:
    """A titled block: the escaped title, then the parts (already HTML) side by side.

    Parameters
    ----------
    title : str
        Shown in bold (escaped).
    *parts : str
        HTML fragments (tables of :func:`table`, images of :func:`figure`).

    Returns
    -------
    str
    """
    body = "".join(f'<div class="part">{p}</div>' for p in parts if p)
    return f'<div class="hiirs-result">{_STYLE}<strong>{html.escape(title)}</strong><br/>{body}</div>'
