"""Time stamps of a mapped import: read or made, checked in row order, put on the block clock.

Rows are never re-sorted: a time stamp going backwards within a trial is an error naming the
rows, and a repeated one is dropped only when ``[time] duplicates`` says which copy to keep.
A clock that restarts every trial (``[time] restarts = "trial"``) is mapped onto one clock per
block by adding each trial's offset, which the import records in its provenance.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.importers.mapping import TIME_UNITS, Mapping

#: Rows quoted at most in one message.
SHOW = 10


def raw_time(table: pd.DataFrame, path: Path, m: Mapping) -> np.ndarray:
    """Seconds on the logger's clock: the time column, a frame column / rate, or row / rate."""
    if m.time_column is None:
        assert m.rate_hz is not None
        return np.arange(len(table), dtype="float64") / m.rate_hz
    values = table[m.time_column].to_numpy(dtype="float64")
    if np.isnan(values).any():
        rows = np.flatnonzero(np.isnan(values)) + 1
        raise InputError(
            f"{path}: time column {m.time_column!r} is empty in {rows.size} row(s): {_rows(rows)}"
        )
    if m.rate_hz is not None:
        return values / m.rate_hz  # the column counts frames
    return values * TIME_UNITS[m.time_unit]


def _rows(rows: np.ndarray) -> str:
    shown = ", ".join(str(int(r)) for r in rows[:SHOW])
    return shown + (", ..." if rows.size > SHOW else "")


def order_rows(
    time: np.ndarray, trial: np.ndarray, path: Path, m: Mapping, what: str
) -> tuple[np.ndarray, str | None]:
    """``(keep, note)``: the rows kept under ``[time] duplicates``, and what was dropped.

    ``trial`` holds each row's trial code; steps are compared between consecutive rows of a
    trial, in file order. ``what`` names the point(s) the file holds, for messages.

    Raises
    ------
    InputError
        When a time stamp goes backwards (file, rows, the two values, how many steps), or
        repeats while ``duplicates = "error"``.
    """
    n = time.size
    same = np.zeros(n, dtype=bool)
    same[1:] = trial[1:] == trial[:-1]
    step = np.full(n, np.nan)
    step[1:] = time[1:] - time[:-1]
    back = np.flatnonzero(same & (step < 0))
    if back.size:
        r = int(back[0])
        raise InputError(
            f"{path}: time goes backwards {back.size} time(s) within a trial ({what}): row "
            f"{r + 1} reads {time[r]:g} s after row {r} read {time[r - 1]:g} s; rows "
            f"{_rows(back + 1)}. Rows are never re-sorted: fix the log's order, or map the "
            "trial column if these rows belong to another trial"
        )
    repeat = np.flatnonzero(same & (step == 0))
    if repeat.size == 0:
        return np.ones(n, dtype=bool), None
    if m.duplicates == "error":
        r = int(repeat[0])
        raise InputError(
            f"{path}: {repeat.size} repeated time stamp(s) within a trial ({what}): row "
            f"{r + 1} repeats {time[r]:g} s of row {r}; rows {_rows(repeat + 1)}. Set [time] "
            'duplicates = "keep-first" or "keep-last" to keep one sample of each'
        )
    keep = np.ones(n, dtype=bool)
    dropped = repeat if m.duplicates == "keep-first" else repeat - 1
    keep[dropped] = False
    note = (
        f"{path.name}: dropped {dropped.size} row(s) repeating a time stamp ({m.duplicates}): "
        f"rows {_rows(dropped + 1)}"
    )
    return keep, note


def clock_offsets(spans: pd.DataFrame, files: pd.Series, m: Mapping) -> pd.Series:
    """Seconds to add to each trial's times so that a block's trials follow one another.

    ``spans`` has ``session_id, block, trial, t_min, t_max, step`` (step: the trial's median
    sample interval), sorted by trial; ``files`` the file of each row. Without ``[time]
    restarts`` the offsets are 0 and a trial starting before its predecessor ended is an
    error.
    """
    offsets = np.zeros(len(spans))
    prev = None
    for i, row in enumerate(spans.itertuples(index=False)):
        block = (row.session_id, row.block)
        if prev is not None and prev[0] == block:
            if m.restarts:
                offsets[i] = prev[1] + row.step - row.t_min
            elif row.t_min <= prev[1]:
                raise InputError(
                    f"{files.iloc[i]}: trial {int(row.trial)} of session {row.session_id} "
                    f"block {int(row.block)} starts at {row.t_min:g} s, before trial "
                    f"{int(prev[2])} ({files.iloc[prev[3]]}) ended at {prev[1]:g} s: a clock "
                    'that restarts every trial? Set [time] restarts = "trial"'
                )
        prev = (block, row.t_max + offsets[i], row.trial, i)
    return pd.Series(
        offsets, index=pd.MultiIndex.from_frame(spans[["session_id", "block", "trial"]])
    )
