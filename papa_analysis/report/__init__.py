"""The study reproduced as one report: HTML, Markdown, figures, tables and provenance."""

from papa_analysis.report.document import Code, Comparison, Figure, Missing, Section, Table, Text
from papa_analysis.report.runner import Context, ReportResult, Stage, build_report, dataset_hash

__all__ = [
    "Code",
    "Comparison",
    "Context",
    "Figure",
    "Missing",
    "ReportResult",
    "Section",
    "Stage",
    "Table",
    "Text",
    "build_report",
    "dataset_hash",
]
