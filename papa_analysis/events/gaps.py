"""Tracking gaps: find them, optionally interpolate short ones, flag and exclude the rest.

Nothing here changes data unless asked: :func:`find_gaps` only reports,
:func:`interpolate_gaps` is the explicit opt-in repair (and logs what it filled), and
:func:`exclude_gap_trials` returns the rows it kept together with the counts it removed, so
every analysis can report them.
"""

from __future__ import annotations

import logging
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.events._tracks import key_tuples, trial_keys
from papa_analysis.inputs import is_finite_number, require_columns

log = logging.getLogger(__name__)


def _positive(name: str, value: float) -> None:
    if not (is_finite_number(value) and value > 0):
        raise InputError(f"{name} must be a positive number, got {value!r}")


@dataclass(frozen=True)
class _Sorted:
    """Frames sorted by track (session, block, trial, point) and time, with validity."""

    order: np.ndarray
    track: np.ndarray
    time: np.ndarray
    valid: np.ndarray
    keys: pd.DataFrame


def _sorted(frames: pd.DataFrame) -> _Sorted:
    require_columns(frames, "frames", [*trial_keys(), "point", "time", "x", "y"])
    cols = [*trial_keys(), "point"]
    track = frames.groupby(cols, sort=True, observed=True).ngroup().to_numpy()
    time = frames["time"].to_numpy(dtype="float64", na_value=np.nan)
    if np.isnan(time).any():
        rows = (np.flatnonzero(np.isnan(time))[:5] + 1).tolist()
        raise InputError(f"frames: column 'time' is missing in row(s) {rows}")
    order = np.lexsort((time, track))
    xy = np.isfinite(frames["x"].to_numpy(dtype="float64", na_value=np.nan)) & np.isfinite(
        frames["y"].to_numpy(dtype="float64", na_value=np.nan)
    )
    valid = xy
    if "z" in frames.columns:
        z = np.isfinite(frames["z"].to_numpy(dtype="float64", na_value=np.nan))
        # a point whose height is never logged (2-D loggers) is not missing its z
        has_z = pd.Series(z).groupby(track).transform("any").to_numpy()
        valid = xy & (z | ~has_z)
    first = order[np.r_[True, track[order][1:] != track[order][:-1]]]
    keys = frames[cols].iloc[first].reset_index(drop=True)
    keys[cols[:-1]] = pd.DataFrame(key_tuples(keys), columns=cols[:-1])
    keys["point"] = keys["point"].astype(str)
    return _Sorted(order, track[order], time[order], valid[order], keys)


def find_gaps(frames: pd.DataFrame, nominal_rate_hz: float, *, k: float = 1.5) -> pd.DataFrame:
    """Runs of missing samples, per trial and tracked point.

    A sample is missing when its ``x`` or ``y`` is NaN, or its ``z`` is NaN in a track
    that logs heights. A gap lies between two consecutive valid samples of a track that
    are either separated by missing samples or more than ``k`` nominal periods apart (a
    logger that skipped frames). Missing samples at the start or end of a track are gaps
    too (``edge``), as is a track with no valid sample.

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames table.
    nominal_rate_hz : float
        The logger's nominal rate (``dataset.meta.nominal_rate_hz``).
    k : float
        A time step longer than ``k`` nominal periods is a gap (default 1.5: at least one
        frame skipped, while tolerating the jitter of uneven loggers).

    Returns
    -------
    pandas.DataFrame
        One row per gap: ``session_id, block, trial, point``; ``t_start`` (time of the last
        valid sample before the gap, or of the first missing one at a track's start),
        ``t_end`` (first valid sample after, or last missing one at a track's end),
        ``duration_s`` (``t_end - t_start``), ``n_missing`` (missing rows inside),
        ``kind`` ("missing" when rows are missing, "time_step" for a long step without
        rows) and ``edge`` ("", "start", "end" or "all"). Sorted by trial, point, time.

    Raises
    ------
    InputError
        If a needed column is absent, a time is missing, or ``nominal_rate_hz``/``k`` is
        not positive.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> f = pd.DataFrame({"session_id": "S1", "block": 1, "trial": 1, "point": "hand_A",
    ...                   "time": np.arange(6) / 10, "x": [0, 0, np.nan, np.nan, 0, 0],
    ...                   "y": 0.0})
    >>> find_gaps(f, 10)[["t_start", "t_end", "n_missing"]].to_numpy().tolist()
    [[0.1, 0.4, 2.0]]
    """
    _positive("nominal_rate_hz", nominal_rate_hz)
    _positive("k", k)
    return _find(_sorted(frames), k / nominal_rate_hz).drop(columns="_track")


def _find(s: _Sorted, max_step: float) -> pd.DataFrame:
    """Gaps of the sorted frames; ``_track`` numbers the track of each gap."""
    rows = []
    starts = np.flatnonzero(np.r_[True, s.track[1:] != s.track[:-1]])
    stops = np.r_[starts[1:], s.track.size]
    for track_no, (a, b) in enumerate(zip(starts, stops, strict=True)):
        t, ok = s.time[a:b], s.valid[a:b]
        good = np.flatnonzero(ok)
        if good.size == 0:
            rows.append((track_no, t[0], t[-1], b - a, "missing", "all"))
            continue
        if good[0] > 0:
            rows.append((track_no, t[0], t[good[0]], good[0], "missing", "start"))
        missing_between = np.diff(good) - 1
        step = np.diff(t[good])
        for i in np.flatnonzero((missing_between > 0) | (step > max_step)):
            n_miss = int(missing_between[i])
            kind = "missing" if n_miss else "time_step"
            rows.append((track_no, t[good[i]], t[good[i + 1]], n_miss, kind, ""))
        if good[-1] < t.size - 1:
            rows.append((track_no, t[good[-1]], t[-1], t.size - 1 - good[-1], "missing", "end"))
    table = pd.DataFrame(rows, columns=["_track", "t_start", "t_end", "n_missing", "kind", "edge"])
    out = s.keys.iloc[table["_track"].to_numpy(dtype="int64")].reset_index(drop=True)
    out["t_start"] = table["t_start"].astype("float64")
    out["t_end"] = table["t_end"].astype("float64")
    out["duration_s"] = out["t_end"] - out["t_start"]
    out["n_missing"] = table["n_missing"].astype("int64")
    out["kind"] = table["kind"].astype(str)
    out["edge"] = table["edge"].astype(str)
    out["_track"] = table["_track"].astype("int64")
    return out


@dataclass(frozen=True)
class GapRepair:
    """Result of :func:`interpolate_gaps`.

    Attributes
    ----------
    frames : pandas.DataFrame
        A copy of the frames with the short gaps filled (same rows and order as the input).
    filled : pandas.DataFrame
        The gaps that were filled (columns of :func:`find_gaps`).
    max_gap_s : float
        The longest gap that was filled.
    """

    frames: pd.DataFrame
    filled: pd.DataFrame
    max_gap_s: float

    @property
    def n_samples(self) -> int:
        """Number of samples that received interpolated coordinates."""
        return int(self.filled["n_missing"].sum())


def interpolate_gaps(frames: pd.DataFrame, max_gap_s: float) -> GapRepair:
    """Fill drop-outs no longer than ``max_gap_s`` by linear interpolation in time.

    Only gaps with valid samples on both sides and missing rows inside are filled
    (``kind == "missing"``, ``edge == ""``); a long time step has no rows to fill and a gap
    at a track's edge would need extrapolation, so both stay. ``x``, ``y`` and — when both
    neighbours have it — ``z`` are interpolated against the recorded times. The repair is
    logged (``logging`` at INFO level) and returned, so an analysis can report it.

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames table.
    max_gap_s : float
        Longest gap to fill, measured as :func:`find_gaps`'s ``duration_s`` (time between
        the valid samples around it).

    Returns
    -------
    GapRepair

    Raises
    ------
    InputError
        If ``max_gap_s`` is not positive or the frames lack a needed column.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> f = pd.DataFrame({"session_id": "S1", "block": 1, "trial": 1, "point": "hand_A",
    ...                   "time": np.arange(5) / 10, "x": [0, 1, np.nan, 3, 4], "y": 0.0})
    >>> rep = interpolate_gaps(f, max_gap_s=0.25)
    >>> rep.frames["x"].tolist(), rep.n_samples
    ([0.0, 1.0, 2.0, 3.0, 4.0], 1)
    """
    _positive("max_gap_s", max_gap_s)
    s = _sorted(frames)
    gaps = _find(s, np.inf)
    fill = (gaps["kind"] == "missing") & (gaps["edge"] == "") & (gaps["duration_s"] <= max_gap_s)
    chosen = gaps[fill.to_numpy()].reset_index(drop=True)
    out = frames.copy()
    coords = [c for c in ("x", "y", "z") if c in frames.columns]
    values = {c: out[c].to_numpy(dtype="float64", na_value=np.nan).copy() for c in coords}
    track_start = np.searchsorted(s.track, chosen["_track"].to_numpy(), side="left")
    track_stop = np.searchsorted(s.track, chosen["_track"].to_numpy(), side="right")
    for g, (a, b) in enumerate(zip(track_start, track_stop, strict=True)):
        t = s.time[a:b]
        lo = a + int(np.searchsorted(t, chosen.at[g, "t_start"]))
        hi = a + int(np.searchsorted(t, chosen.at[g, "t_end"]))
        rows, ends = s.order[lo + 1 : hi], s.order[[lo, hi]]
        w = (s.time[lo + 1 : hi] - s.time[lo]) / (s.time[hi] - s.time[lo])
        for c in coords:
            v0, v1 = values[c][ends]
            if np.isfinite(v0) and np.isfinite(v1):
                current = values[c][rows]
                values[c][rows] = np.where(np.isnan(current), v0 + (v1 - v0) * w, current)
    for c in coords:
        out[c] = values[c]
    if len(chosen):
        log.info(
            "interpolate_gaps: filled %d sample(s) in %d gap(s) of at most %.3f s "
            "(longest filled %.3f s); %d longer or edge gap(s) left as they are",
            int(chosen["n_missing"].sum()),
            len(chosen),
            max_gap_s,
            float(chosen["duration_s"].max()),
            int((~fill).sum()),
        )
    return GapRepair(out, chosen.drop(columns="_track"), float(max_gap_s))


def flag_gap_trials(
    gaps: pd.DataFrame,
    max_gap_s: float,
    *,
    trials: pd.DataFrame | None = None,
    points: list[str] | None = None,
) -> pd.DataFrame:
    """Per trial: its gaps and whether it must be excluded (a gap longer than ``max_gap_s``).

    Parameters
    ----------
    gaps : pandas.DataFrame
        Output of :func:`find_gaps` (after any :func:`interpolate_gaps`, run it again).
    max_gap_s : float
        Longest gap an analysis tolerates.
    trials : pandas.DataFrame, optional
        All trials; those without gaps then appear with zero counts.
    points : list of str, optional
        Consider only gaps of these points (e.g. ``["hand_A", "hand_B"]`` for hand
        kinematics); default all.

    Returns
    -------
    pandas.DataFrame
        One row per trial: ``session_id, block, trial, n_gaps, n_missing`` (missing samples),
        ``longest_gap_s`` (0 without gaps), ``excluded`` (``longest_gap_s > max_gap_s``) and
        ``max_gap_s``.

    Raises
    ------
    InputError
        If ``max_gap_s`` is not positive or a table lacks a needed column.

    Examples
    --------
    >>> import pandas as pd
    >>> gaps = pd.DataFrame({"session_id": ["S1"], "block": [1], "trial": [2],
    ...                      "point": ["hand_A"], "duration_s": [0.3], "n_missing": [20]})
    >>> flag_gap_trials(gaps, 0.1)["excluded"].tolist()
    [True]
    """
    _positive("max_gap_s", max_gap_s)
    keys = trial_keys()
    require_columns(gaps, "gaps", [*keys, "point", "duration_s", "n_missing"])
    if points is not None:
        gaps = gaps[gaps["point"].astype(str).isin(points).to_numpy()]
    g = pd.DataFrame(key_tuples(gaps), columns=keys)
    g["duration_s"] = gaps["duration_s"].to_numpy(dtype="float64")
    g["n_missing"] = gaps["n_missing"].to_numpy(dtype="int64")
    per = (
        g.groupby(keys, sort=True)
        .agg(
            n_gaps=("duration_s", "size"),
            n_missing=("n_missing", "sum"),
            longest_gap_s=("duration_s", "max"),
        )
        .reset_index()
    )
    if trials is not None:
        require_columns(trials, "trials", keys)
        every = pd.DataFrame(key_tuples(trials), columns=keys)
        per = every.merge(per, on=keys, how="left")
    per["n_gaps"] = per["n_gaps"].fillna(0).astype("int64")
    per["n_missing"] = per["n_missing"].fillna(0).astype("int64")
    per["longest_gap_s"] = per["longest_gap_s"].fillna(0.0).astype("float64")
    per["excluded"] = per["longest_gap_s"] > max_gap_s
    per["max_gap_s"] = float(max_gap_s)
    return per


@dataclass(frozen=True)
class Exclusion:
    """Result of :func:`exclude_gap_trials`: what was kept and what was left out, and why.

    Attributes
    ----------
    kept : pandas.DataFrame
        Rows of the input table whose trial is not excluded (input order and index kept).
    excluded : pandas.DataFrame
        The excluded trials present in the table: ``session_id, block, trial,
        longest_gap_s``.
    n_trials, n_excluded, n_kept : int
        Trials in the input table, excluded, kept.
    max_gap_s : float
        The tolerated gap length.
    """

    kept: pd.DataFrame
    excluded: pd.DataFrame
    n_trials: int
    n_excluded: int
    n_kept: int
    max_gap_s: float

    def summary(self) -> str:
        """One line for a report: how many trials were excluded and why."""
        return (
            f"excluded {self.n_excluded} of {self.n_trials} trials with a tracking gap "
            f"longer than {self.max_gap_s:g} s ({self.n_kept} kept)"
        )

    def counts(self) -> dict[str, int | float]:
        """The counts as a dictionary, to store beside an analysis's output."""
        return {
            "n_trials": self.n_trials,
            "n_excluded_gaps": self.n_excluded,
            "n_kept": self.n_kept,
            "max_gap_s": self.max_gap_s,
        }


def exclude_gap_trials(table: pd.DataFrame, flags: pd.DataFrame) -> Exclusion:
    """Drop the rows of trials flagged by :func:`flag_gap_trials`, and count them.

    Parameters
    ----------
    table : pandas.DataFrame
        Any table with ``session_id, block, trial`` (trials, frames, segments, ...).
    flags : pandas.DataFrame
        Output of :func:`flag_gap_trials`.

    Returns
    -------
    Exclusion

    Raises
    ------
    InputError
        If a table lacks the trial key or ``flags`` lacks ``excluded``/``max_gap_s``.

    Examples
    --------
    >>> import pandas as pd
    >>> trials = pd.DataFrame({"session_id": "S1", "block": 1, "trial": [1, 2, 3]})
    >>> flags = pd.DataFrame({"session_id": "S1", "block": 1, "trial": [2],
    ...                       "longest_gap_s": [0.4], "excluded": [True], "max_gap_s": 0.1})
    >>> ex = exclude_gap_trials(trials, flags)
    >>> ex.kept["trial"].tolist(), ex.summary()
    ([1, 3], 'excluded 1 of 3 trials with a tracking gap longer than 0.1 s (2 kept)')
    """
    keys = trial_keys()
    require_columns(table, "table", keys)
    require_columns(flags, "flags", [*keys, "excluded", "max_gap_s", "longest_gap_s"])
    bad = flags[flags["excluded"].to_numpy(dtype=bool)]
    bad_keys = set(key_tuples(bad))
    row_keys = key_tuples(table)
    drop = np.array([k in bad_keys for k in row_keys], dtype=bool)
    present = set(row_keys)
    excluded = pd.DataFrame(key_tuples(bad), columns=keys)
    excluded["longest_gap_s"] = bad["longest_gap_s"].to_numpy(dtype="float64")
    excluded = excluded[[k in present for k in key_tuples(excluded)]].reset_index(drop=True)
    max_gap = float(flags["max_gap_s"].iloc[0]) if len(flags) else float("nan")
    n_trials = len(present)
    return Exclusion(
        kept=table[~drop],
        excluded=excluded,
        n_trials=n_trials,
        n_excluded=len(excluded),
        n_kept=n_trials - len(excluded),
        max_gap_s=max_gap,
    )
