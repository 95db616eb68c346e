"""Tables of computed values beside published ones: the one table type of hiirs.

:class:`Table` is what the reproduction report (:mod:`hiirs.report`) writes as CSV,
Markdown, HTML and JSON, and what the comparison with the paper's Tables 5-6
(:mod:`hiirs.analysis.comparison`) returns. :func:`comparison_row` builds the rows of a
paper-versus-computed table (:data:`COMPARISON_COLUMNS`).
"""

from __future__ import annotations

import math
import os
from dataclasses import dataclass

__all__ = ["Table", "COMPARISON_COLUMNS", "comparison_row", "relative_difference", "format_cell"]


def format_cell(v, column: str = "") -> str:
    """Human-readable cell text.

    Parameters
    ----------
    v : object
        Cell value: None (shown as a dash), a float, or anything else (shown with ``str``).
    column : str, optional
        Column name; floats in ``rel_diff`` and ``*_rel`` columns are shown as signed
        percentages.

    Returns
    -------
    str
    """
    if v is None:
        return "–"
    if isinstance(v, float):
        if column == "rel_diff" or column.endswith("_rel"):
            return f"{100 * v:+.1f} %"
        if v == 0:
            return "0"
        a = abs(v)
        return f"{v:.4g}" if 1e-3 <= a < 1e5 else f"{v:.3e}"
    return str(v)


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
    units : tuple of (str or None), optional
        The unit of each column (pint syntax, ``"1"`` for a ratio), written into the CSV
        header as ``name [unit]``; ``None`` for a column of text or of a unit named in
        another column (``unit``). JSON records and Markdown keep the bare names.
    """

    key: str
    title: str
    columns: tuple[str, ...]
    rows: tuple[tuple, ...]
    note: str = ""
    units: tuple[str | None, ...] | None = None

    def __post_init__(self) -> None:
        if self.units is not None and len(self.units) != len(self.columns):
            raise ValueError(f"table {self.key!r}: {len(self.units)} units for {len(self.columns)} columns")

    def header(self) -> tuple[str, ...]:
        """The CSV column headers: ``name [unit]`` where the column has a unit."""
        from hiirs.output.provenance import column

        units = self.units or (None,) * len(self.columns)
        return tuple(c if u is None else column(c, u) for c, u in zip(self.columns, units))

    def to_csv(self) -> str:
        """CSV text (numbers with 10 significant digits, empty cells for None)."""
        def cell(v):
            if v is None:
                return ""
            if isinstance(v, float):
                return f"{v:.10g}"
            s = str(v)
            return f'"{s}"' if ("," in s or '"' in s) else s
        lines = [",".join(self.header())] + [",".join(cell(v) for v in r) for r in self.rows]
        return "\n".join(lines) + "\n"

    def to_records(self) -> list[dict]:
        """Rows as dictionaries (JSON)."""
        return [dict(zip(self.columns, r)) for r in self.rows]

    def write_csv(self, path: str | os.PathLike) -> None:
        """Write :meth:`to_csv` to a file, atomically (parent folders are created).

        Parameters
        ----------
        path : str or path-like
            CSV file to write.
        """
        from hiirs.output.files import atomic_write_text

        atomic_write_text(path, self.to_csv())

    def to_markdown(self) -> str:
        """GitHub-flavoured Markdown: the title, the table (cells by :func:`format_cell`), the note.

        Returns
        -------
        str
            Markdown text ending in a newline.
        """
        head = "| " + " | ".join(self.columns) + " |"
        sep = "|" + "|".join("---" for _ in self.columns) + "|"
        body = ["| " + " | ".join(format_cell(v, c).replace("|", "\\|") for v, c in zip(r, self.columns))
                + " |" for r in self.rows]
        out = [f"**{self.title}** (`{self.key}.csv`)", "", head, sep, *body]
        if self.note:
            out += ["", self.note]
        return "\n".join(out) + "\n"

    def record(self, match: dict) -> dict:
        """The first row whose cells equal ``match``, as a dictionary.

        Parameters
        ----------
        match : dict
            Column name to cell value (``{"quantity": "heave_acc_rms", "case": ...}``);
            floats are compared with :func:`math.isclose`.

        Returns
        -------
        dict
            Column name to cell value.

        Raises
        ------
        KeyError
            If no row matches, or a column is unknown.
        """
        unknown = set(match) - set(self.columns)
        if unknown:
            raise KeyError(f"unknown columns {sorted(unknown)}; known: {list(self.columns)}")
        for rec in self.to_records():
            if all(math.isclose(rec[k], v) if isinstance(v, float) and isinstance(rec[k], float)
                   else rec[k] == v for k, v in match.items()):
                return rec
        raise KeyError(match)
