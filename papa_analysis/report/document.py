"""The parts a report is made of: sections holding text, figures, tables and comparisons.

Analyses never write files; a report section returns these objects and
:mod:`papa_analysis.report.render` turns them into HTML, Markdown, PNG/SVG and CSV.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import Literal

import pandas as pd
from matplotlib.figure import Figure as MplFigure


@dataclass(frozen=True)
class Text:
    """A paragraph (Markdown inline syntax: ``*emphasis*``, ```code```)."""

    text: str


@dataclass(frozen=True)
class Code:
    """Preformatted text (a tree in Weka's layout, a log), shown as is."""

    text: str


@dataclass(frozen=True)
class Figure:
    """A matplotlib figure; ``name`` becomes ``figures/<name>.png`` and ``.svg``."""

    name: str
    figure: MplFigure
    caption: str


@dataclass(frozen=True)
class DrawnFigure:
    """A :class:`Figure` already drawn to PNG and SVG (the stage's worker draws its own
    figures, so that drawing runs side by side and no figure object is sent back)."""

    name: str
    png: bytes
    svg: bytes
    caption: str


@dataclass(frozen=True)
class Table:
    """A table; ``name`` becomes ``tables/<name>.csv``. ``caption`` says what a row is.

    A long table is folded on the page (its CSV linked) unless ``fold`` is False: for the
    few tables that are the point of their section, such as the verdicts.
    """

    name: str
    data: pd.DataFrame
    caption: str
    float_format: str = "{:.3g}"
    fold: bool = True


@dataclass(frozen=True)
class Missing:
    """A part that could not be computed on this dataset, and why."""

    what: str
    why: str


Block = Text | Code | Figure | DrawnFigure | Table | Missing


@dataclass(frozen=True)
class Comparison:
    """One row of the "paper vs this dataset" table.

    Attributes
    ----------
    statistic : str
        What is compared (e.g. "HHI pass rate, mean %").
    paper_ref : str
        Where the paper reports it.
    published : str
        The published value as printed.
    value : str
        The value on this dataset, formatted.
    verdict : {"same", "differs", "n/a"}
        Whether this dataset leads to the same conclusion (direction and significance
        decision at alpha = .05), computed by the section.
    note : str
        What the verdict rests on.
    from_data : bool
        Whether the value is computed from this dataset; a statement about the model alone
        (e.g. its critical drive) is listed but never counted in the headline.
    """

    statistic: str
    paper_ref: str
    published: str
    value: str
    verdict: Literal["same", "differs", "n/a"]
    note: str = ""
    from_data: bool = True


@dataclass
class Section:
    """One section of the report, in the paper's order."""

    key: str
    title: str
    paper_ref: str
    blocks: list[Block] = field(default_factory=list)
    comparisons: list[Comparison] = field(default_factory=list)

    def add(self, *blocks: Block) -> Section:
        """Append blocks; returns the section for chaining."""
        self.blocks.extend(blocks)
        return self
