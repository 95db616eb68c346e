"""The pieces of a report: tables with paper-vs-computed cells, figures, sections.

The table type is :class:`hiirs.tables.Table` (re-exported here), shared with the
comparison of Tables 5-6 (:mod:`hiirs.analysis.comparison`).
"""

from __future__ import annotations

from dataclasses import dataclass, field

from hiirs.tables import COMPARISON_COLUMNS, Table, comparison_row, format_cell, relative_difference

__all__ = ["Table", "Figure", "Section", "COMPARISON_COLUMNS", "comparison_row",
           "relative_difference", "format_cell"]


@dataclass(frozen=True)
class Figure:
    """A PNG figure: ``key`` is its file stem."""

    key: str
    title: str
    png: bytes
    caption: str = ""


@dataclass(frozen=True)
class Section:
    """One analysis of the report.

    Attributes
    ----------
    key, title : str
    text : str
        Markdown.
    tables, figures : tuple
    numbers : dict
        Every number of the section for results.json.
    error : str or None
        Set when the analysis failed; the other sections are still produced.
    """

    key: str
    title: str
    text: str = ""
    tables: tuple[Table, ...] = ()
    figures: tuple[Figure, ...] = ()
    numbers: dict = field(default_factory=dict)
    error: str | None = None
