"""The pieces of a report: tables with paper-vs-computed cells, figures, sections."""

from __future__ import annotations

import math
from dataclasses import dataclass, field

__all__ = ["Table", "Figure", "Section", "comparison_row", "relative_difference"]


def relative_difference(computed: float | None, paper: float | None) -> float | None:
    """``(computed − paper) / |paper|``; ``None`` when either is missing or paper is 0.

    Also ``None`` when ``computed`` is not finite (NaN or infinite).

    Parameters
    ----------
    computed : float or None
        Value from the model.
    paper : float or None
        Published value, same unit.

    Returns
    -------
    float or None
        Signed relative difference (0.05 means 5 % above the paper).
    """
    if computed is None or paper is None or paper == 0 or not math.isfinite(computed):
        return None
    return (computed - paper) / abs(paper)


def comparison_row(label: str, quantity: str, unit: str, paper: float | None,
                   computed: float | None, flag: str = "") -> tuple:
    """A row ``(label, quantity, unit, paper, computed, relative difference, flag)``.

    Parameters
    ----------
    label : str
        Case (first column, ``"case"`` in :data:`COMPARISON_COLUMNS`).
    quantity : str
        What is compared.
    unit : str
        Unit of ``paper`` and ``computed``.
    paper : float or None
        Published value.
    computed : float or None
        Value from the model.
    flag : str, optional
        Remark shown in the last column (default empty).

    Returns
    -------
    tuple
        Seven cells in the order of :data:`COMPARISON_COLUMNS`; the relative difference
        is :func:`relative_difference` of ``computed`` and ``paper``.
    """
    return (label, quantity, unit, paper, computed, relative_difference(computed, paper), flag)


COMPARISON_COLUMNS = ("case", "quantity", "unit", "paper", "computed", "rel_diff", "flag")


@dataclass(frozen=True)
class Table:
    """A table of the report.

    Attributes
    ----------
    key : str
        File stem and JSON key (``"table3"``).
    title : str
    columns : tuple of str
    rows : tuple of tuple
        Cells are str, float, int or None.
    note : str
        Markdown shown under the table.
    """

    key: str
    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple, ...]
    note: str = ""

    def to_csv(self) -> str:
        """CSV text (numbers with 10 significant digits, empty cells for None)."""
        def cell(v):
            if v is None:
                return ""
            if isinstance(v, float):
                return f"{v:.10g}"
            s = str(v)
            return f'"{s}"' if ("," in s or '"' in s) else s
        lines = [",".join(self.columns)] + [",".join(cell(v) for v in r) for r in self.rows]
        return "\n".join(lines) + "\n"

    def to_records(self) -> list[dict]:
        """Rows as dictionaries (JSON)."""
        return [dict(zip(self.columns, r)) for r in self.rows]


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
