"""What several sections share: joining per-session results, and plain formatting."""

from __future__ import annotations

from typing import Any

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.axes import Axes
from matplotlib.figure import Figure

from papa_analysis.coverage import one_person_sessions
from papa_analysis.errors import NotIdentifiableError
from papa_analysis.io.dataset import Dataset
from papa_analysis.report.render import PAGE_WIDTH_IN

ALPHA = 0.05


def by_session(results: list[tuple[str, Any]]) -> list[Any]:
    """Per-session results in session-id order, the order whole-dataset tables sort in."""
    return [value for _, value in sorted(results, key=lambda item: item[0])]


def join_tables(tables: list[pd.DataFrame]) -> pd.DataFrame:
    """Per-session tables, one after the other, renumbered."""
    return pd.concat(tables, ignore_index=True) if len(tables) > 1 else tables[0]


def sessions_of(dataset: Dataset, *conditions: str) -> list[str]:
    """Session ids in the given conditions."""
    s = dataset.sessions
    return s.loc[s["condition"].isin(conditions), "session_id"].astype(str).tolist()


def require_two_actors(dataset: Dataset) -> None:
    """Stop an analysis of pairs on a dataset whose every session has one actor."""
    alone = one_person_sessions(dataset.blocks)
    if alone and len(alone) == dataset.blocks["session_id"].nunique():
        raise NotIdentifiableError(
            "needs two actors: every session of the dataset has one (blocks.actor_B is empty)"
        )


def new_axes(
    ncols: int = 1, width: float = PAGE_WIDTH_IN, height: float = 3.0
) -> tuple[Figure, list[Axes]]:
    """A figure ``width`` inches wide (the text column by default) with ``ncols`` axes."""
    fig, axes = plt.subplots(1, ncols, figsize=(width, height), squeeze=False, layout="constrained")
    return fig, list(axes[0])


def fmt_p(p: float) -> str:
    """A p-value as APA prints it."""
    if pd.isna(p):
        return "n/a"
    return "p < .001" if p < 0.001 else f"p = {p:.3f}".replace("0.", ".", 1)


def verdict(same: bool) -> str:
    """The comparison table's verdict word."""
    return "same" if same else "differs"
