"""The reproduction report of the paper: analyses, tables, figures, HTML/Markdown/JSON."""

from hiirs.report.document import Figure, Section, Table, comparison_row
from hiirs.report.runner import ReproductionRun, reproduce

__all__ = ["Figure", "ReproductionRun", "Section", "Table", "comparison_row", "reproduce"]
