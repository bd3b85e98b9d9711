"""A dataset at a glance: what ``papa info`` prints."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.io.checks import trial_spans
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.load import file_rates, median_rate_hz, scan_dataset
from papa_analysis.io.problems import DatasetError
from papa_analysis.schema import TABLES


@dataclass(frozen=True)
class DatasetSummary:
    """Counts and timing of a dataset.

    Attributes
    ----------
    name : str
        Dataset name.
    simulated : bool
        Whether it came from the simulator.
    rows : pandas.DataFrame
        ``table, rows`` for each table present.
    conditions : pandas.DataFrame
        ``condition, sessions, blocks, trials``.
    duration_s : float
        Sum over blocks of the time spanned by the block's frames.
    median_rate_hz : float
        Median over sessions of each session's sampling rate, measured from the median
        interval between consecutive time stamps of a trial and point.
    nominal_rate_hz : float
        The rate the metadata declares.
    session_rates_hz : pandas.Series
        Each session's measured rate (the spread ``papa info`` prints), by ``session_id``.
    """

    name: str
    simulated: bool
    rows: pd.DataFrame
    conditions: pd.DataFrame
    duration_s: float
    median_rate_hz: float
    nominal_rate_hz: float
    session_rates_hz: pd.Series

    def rate_spread(self) -> str:
        """``"68.2 to 71.5 Hz over 12 sessions (quartiles 69.0, 70.8)"``, or one session's."""
        rates = self.session_rates_hz.dropna()
        if len(rates) < 2:
            return "one session" if len(rates) else "no session with two samples"
        q1, q3 = np.quantile(rates, [0.25, 0.75])
        low, high = rates.min(), rates.max()
        if round(low, 1) == round(high, 1):
            return f"{low:.1f} Hz in each of {len(rates)} sessions"
        return (
            f"{low:.1f} to {high:.1f} Hz over {len(rates)} sessions, slowest {rates.idxmin()}, "
            f"fastest {rates.idxmax()} (quartiles {q1:.1f}, {q3:.1f})"
        )

    def to_text(self) -> str:
        """Human-readable multi-line summary."""
        kind = "simulated" if self.simulated else "recorded"
        lines = [f"dataset {self.name} ({kind})", "", "tables:"]
        lines += [f"  {r.table:<14}{r.rows:>12,d} rows" for r in self.rows.itertuples()]
        lines += ["", "conditions:"]
        lines += [
            f"  {r.condition:<14}{r.sessions:>4} sessions {r.blocks:>4} blocks {r.trials:>6} trials"
            for r in self.conditions.itertuples()
        ]
        minutes = self.duration_s / 60
        lines += [
            "",
            f"duration: {self.duration_s:,.1f} s ({minutes:,.1f} min) of frames",
            f"sampling: {self.median_rate_hz:.1f} Hz median measured, "
            f"{self.nominal_rate_hz:g} Hz nominal",
            f"  measured per session: {self.rate_spread()}",
        ]
        return "\n".join(lines)


def summarize(dataset: Dataset) -> DatasetSummary:
    """Summarise an in-memory ``dataset`` (see :class:`DatasetSummary`).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> s = summarize(load_dataset("tests/data/example-dataset"))
    >>> int(s.conditions["trials"].sum())
    12
    """
    rows = {name: len(t) for name, t in dataset.tables().items()}
    frames = dataset.frames
    rates = [
        ("", str(session), median_rate_hz(part))
        for session, part in frames.groupby("session_id", observed=True)
    ]
    return _summary(dataset.meta, dataset.tables(), rows, trial_spans(frames), file_rates(rates))


def summarize_folder(path: str | Path, *, fast: bool = False) -> DatasetSummary:
    """Validate a dataset folder and summarise it, reading frames one session at a time.

    Memory is bounded by the largest session, however many sessions the dataset has.

    Raises
    ------
    DatasetError
        When the dataset is invalid.

    Examples
    --------
    >>> round(summarize_folder("tests/data/example-dataset").median_rate_hz, 1)
    70.0
    """
    scan = scan_dataset(path, fast=fast)
    if any(p.severity == "error" for p in scan.problems):
        raise DatasetError(str(path), scan.problems)
    assert scan.meta is not None  # no errors means the descriptor was read
    return _summary(scan.meta, scan.tables, scan.rows, scan.spans, scan.rates)


def _summary(
    meta: DatasetMeta,
    tables: Mapping[str, pd.DataFrame],
    rows: Mapping[str, int],
    spans: pd.DataFrame,
    rates: pd.DataFrame,
) -> DatasetSummary:
    counts = pd.DataFrame(
        {"table": [t for t in TABLES if t in rows], "rows": [rows[t] for t in TABLES if t in rows]}
    )
    sessions = tables["sessions"]
    trials = tables["trials"].merge(sessions, on="session_id")
    conditions = (
        trials.groupby("condition", observed=True)
        .agg(sessions=("session_id", "nunique"), trials=("trial", "size"))
        .join(
            tables["blocks"]
            .merge(sessions, on="session_id")
            .groupby("condition", observed=True)
            .size()
            .rename("blocks")
        )
        .reset_index()[["condition", "sessions", "blocks", "trials"]]
    )
    block_span = spans.groupby(["session_id", "block"], observed=True).agg(
        start=("t_min", "min"), end=("t_max", "max")
    )
    duration = float((block_span["end"] - block_span["start"]).sum())
    # sessions, not files: an unpartitioned frames file holds every session at once
    per_session = rates.groupby("session_id")["rate_hz"].median()
    rate = float(np.nanmedian(per_session)) if per_session.notna().any() else float("nan")
    return DatasetSummary(
        meta.name,
        meta.simulated,
        counts,
        conditions,
        duration,
        rate,
        meta.nominal_rate_hz,
        per_session,
    )
