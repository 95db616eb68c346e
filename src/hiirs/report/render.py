"""Render report sections as Markdown and as one self-contained HTML file."""

from __future__ import annotations

import base64
import html
import re

from hiirs.report.document import Section, Table, format_cell

__all__ = ["to_markdown", "to_html", "format_cell"]


def _md_table(t: Table) -> str:
    return t.to_markdown().rstrip("\n")


def to_markdown(title: str, preamble: str, sections: list[Section]) -> str:
    """The whole report as Markdown; figures referenced as the PNG files beside it.

    Parameters
    ----------
    title : str
        Report title (level-1 heading).
    preamble : str
        Markdown shown under the title.
    sections : list of Section
        Sections in order; each figure is referenced as ``<key>.png``.

    Returns
    -------
    str
        Markdown text ending in a newline.
    """
    parts = [f"# {title}", "", preamble, ""]
    for s in sections:
        parts += [f"## {s.title}", ""]
        if s.error:
            parts += [f"> **This analysis failed:** {s.error}", ""]
        if s.text:
            parts += [s.text, ""]
        for t in s.tables:
            parts += [_md_table(t), ""]
        for f in s.figures:
            parts += [f"![{f.title}]({f.key}.png)", "", f"*{f.title}.* {f.caption}", ""]
    return "\n".join(parts).rstrip() + "\n"


_CSS = """
body{font-family:system-ui,-apple-system,Segoe UI,Helvetica,Arial,sans-serif;max-width:1100px;margin:2em auto;
padding:0 1em;color:#222;line-height:1.45}
table{border-collapse:collapse;margin:.6em 0 1.2em 0;font-size:.9em}
th,td{border:1px solid #ccc;padding:.25em .55em;text-align:left;vertical-align:top}
th{background:#f0f0f0} td.num{text-align:right;font-variant-numeric:tabular-nums}
.flag{color:#a40;font-size:.85em;text-align:left} .error{background:#fee;border:1px solid #c66;padding:.6em}
figure{margin:1em 0} figure img{max-width:100%} figcaption{font-size:.9em;color:#444}
code{background:#f5f5f5;padding:0 .2em}
"""


def _inline_md(text: str) -> str:
    """Minimal Markdown → HTML for the report's own text (paragraphs, lists, code, bold)."""
    out = []
    for block in re.split(r"\n\s*\n", text.strip()):
        lines = block.splitlines()
        esc = [html.escape(x) for x in lines]
        esc = [re.sub(r"`([^`]+)`", r"<code>\1</code>", x) for x in esc]
        esc = [re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", x) for x in esc]
        esc = [re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<i>\1</i>", x) for x in esc]
        if all(x.lstrip().startswith(("- ", "* ")) for x in lines):
            out.append("<ul>" + "".join(f"<li>{x.lstrip()[2:]}</li>" for x in esc) + "</ul>")
        elif all(x.startswith("|") for x in lines) and len(lines) >= 2:
            rows = [[c.strip() for c in x.strip().strip("|").split("|")] for x in esc if not set(x) <= set("|-: ")]
            head, *body = rows
            out.append("<table><tr>" + "".join(f"<th>{c}</th>" for c in head) + "</tr>"
                       + "".join("<tr>" + "".join(f"<td>{c}</td>" for c in r) + "</tr>" for r in body)
                       + "</table>")
        else:
            out.append("<p>" + " ".join(esc) + "</p>")
    return "\n".join(out)


def _inline_span(text: str) -> str:
    """Inline Markdown (code, bold, italics) of one line, escaped, without a paragraph."""
    x = html.escape(" ".join(text.split()))
    x = re.sub(r"`([^`]+)`", r"<code>\1</code>", x)
    x = re.sub(r"\*\*([^*]+)\*\*", r"<b>\1</b>", x)
    return re.sub(r"(?<![\w*])\*([^*\s][^*]*)\*(?![\w*])", r"<i>\1</i>", x)


def _html_table(t: Table) -> str:
    head = "".join(f"<th>{html.escape(c)}</th>" for c in t.columns)
    rows = []
    for r in t.rows:
        cells = []
        for v, c in zip(r, t.columns):
            cls = (' class="flag"' if c == "flag" else
                   ' class="num"' if isinstance(v, (int, float)) and not isinstance(v, bool) else "")
            cells.append(f"<td{cls}>{html.escape(format_cell(v, c))}</td>")
        rows.append("<tr>" + "".join(cells) + "</tr>")
    note = _inline_md(t.note) if t.note else ""
    return (f"<h3>{html.escape(t.title)} <small>(<code>{html.escape(t.key)}.csv</code>)</small></h3>"
            f"<table><tr>{head}</tr>{''.join(rows)}</table>{note}")


def to_html(title: str, preamble: str, sections: list[Section]) -> str:
    """One self-contained HTML page: CSS inline, figures as data URIs, no external reference.

    Parameters
    ----------
    title : str
        Page title and level-1 heading.
    preamble : str
        Markdown (inline subset) shown under the title.
    sections : list of Section
        Sections in order, listed in a table of contents; figures embedded as PNG.

    Returns
    -------
    str
        The HTML document.
    """
    body = [f"<h1>{html.escape(title)}</h1>", _inline_md(preamble)]
    body.append("<ul>" + "".join(f'<li><a href="#{s.key}">{html.escape(s.title)}</a></li>'
                                 for s in sections) + "</ul>")
    for s in sections:
        body.append(f'<h2 id="{s.key}">{html.escape(s.title)}</h2>')
        if s.error:
            body.append(f'<div class="error"><b>This analysis failed:</b> {html.escape(s.error)}</div>')
        if s.text:
            body.append(_inline_md(s.text))
        for t in s.tables:
            body.append(_html_table(t))
        for f in s.figures:
            data = base64.b64encode(f.png).decode("ascii")
            body.append(f'<figure><img alt="{html.escape(f.title)}" src="data:image/png;base64,{data}">'
                        f"<figcaption><b>{html.escape(f.title)}.</b> {_inline_span(f.caption)}</figcaption></figure>")
    return ("<!DOCTYPE html>\n<html lang=\"en\"><head><meta charset=\"utf-8\">"
            f"<title>{html.escape(title)}</title><style>{_CSS}</style></head><body>\n"
            + "\n".join(body) + "\n</body></html>\n")
