"""A dataset at a glance: what ``papa info`` prints."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.io.dataset import Dataset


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
        Median sampling rate measured from consecutive time stamps of each trial and point.
    nominal_rate_hz : float
        The rate the metadata declares.
    """

    name: str
    simulated: bool
    rows: pd.DataFrame
    conditions: pd.DataFrame
    duration_s: float
    median_rate_hz: float
    nominal_rate_hz: float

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
        ]
        return "\n".join(lines)


def summarize(dataset: Dataset) -> DatasetSummary:
    """Summarise ``dataset`` (see :class:`DatasetSummary`).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> s = summarize(load_dataset("tests/data/example-dataset"))
    >>> int(s.conditions["trials"].sum())
    12
    """
    rows = pd.DataFrame(
        {"table": list(dataset.tables()), "rows": [len(t) for t in dataset.tables().values()]}
    )
    trials = dataset.trials.merge(dataset.sessions, on="session_id")
    conditions = (
        trials.groupby("condition", observed=True)
        .agg(sessions=("session_id", "nunique"), trials=("trial", "size"))
        .join(
            dataset.blocks.merge(dataset.sessions, on="session_id")
            .groupby("condition", observed=True)
            .size()
            .rename("blocks")
        )
        .reset_index()[["condition", "sessions", "blocks", "trials"]]
    )
    frames = dataset.frames
    span = frames.groupby(["session_id", "block"], observed=True)["time"].agg(["min", "max"])
    duration = float((span["max"] - span["min"]).sum())
    keys = [frames[c].to_numpy() for c in ("session_id", "block", "trial", "point")]
    same = np.ones(len(frames) - 1, dtype=bool) if len(frames) > 1 else np.zeros(0, dtype=bool)
    for k in keys:
        same &= k[1:] == k[:-1]
    dt = np.diff(frames["time"].to_numpy())[same]
    rate = float(1 / np.median(dt)) if dt.size else float("nan")
    return DatasetSummary(
        dataset.meta.name,
        dataset.meta.simulated,
        rows,
        conditions,
        duration,
        rate,
        dataset.meta.nominal_rate_hz,
    )
