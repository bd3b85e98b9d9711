"""Time-normalised speed profiles of subtask movements, and their group means (Figure 5 right).

A segment (one subtask movement, see ``papa_analysis.events``) is the hand of the actor on
``side`` (tracked point ``hand_<side>``) between ``t_start`` and ``t_end`` on the block's
clock. Its samples are the frames of that session, block and point with
``t_start <= time <= t_end`` (frames are matched by block and time, not by trial, because
movements such as target-to-pickup run into the next trial). Everything below is computed
from those samples: the speed at each sample (:func:`papa_analysis.kinematics.speed`), the
peak (the largest sampled speed) and its time relative to the segment's first and last
sample, the straight-line distance between the first and last position, the duration
between them, and the speed profile linearly interpolated at ``n_samples`` evenly spaced
fractions of that duration (the paper normalised to 512 samples).
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy import stats

from papa_analysis.coverage import warn_left_out
from papa_analysis.differentiate import central_difference
from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES
from papa_analysis.inputs import check_dims, is_finite_number, is_integer, require_columns
from papa_analysis.kinematics.speed import Smooth, check_smooth, smooth_positions

#: Segments needed columns (the others of the segments table are carried along).
SEGMENT_KEYS: tuple[str, ...] = ("session_id", "block", "side", "t_start", "t_end")
#: Frame times and segment bounds closer than this (s) count as equal (CSV round-off).
TIME_TOLERANCE_S = 1e-9
#: Segments interpolated per vectorised step (bounds memory: ~40 MB per array).
_CHUNK_SEGMENTS = 4096
_PROFILE_COLUMNS = (
    "segment",
    "n_frames",
    "duration_s",
    "distance_m",
    "peak_speed_m_s",
    "peak_time_rel",
    "note",
)


@dataclass(frozen=True)
class SegmentProfiles:
    """Speed profiles of many segments, as a table plus an aligned array.

    Attributes
    ----------
    segments : pandas.DataFrame
        The input segments (all their columns) plus, per segment, the columns below; they
        replace same-named input columns (the ``duration_s`` and ``distance_m`` of
        :func:`papa_analysis.events.subtask_segments` come from the event times and the
        planar end positions, these from the samples in ``dims``):

        - ``segment`` : row number, 0 .. n-1, the row of ``profiles``.
        - ``n_frames`` : samples of the hand inside ``[t_start, t_end]``.
        - ``duration_s`` : last minus first sample time (s).
        - ``distance_m`` : straight-line distance between first and last position (m).
        - ``peak_speed_m_s`` : largest sampled speed (m/s).
        - ``peak_time_rel`` : time of that sample as a fraction of the duration (0 .. 1).
        - ``note`` : empty, or why the segment has no profile (then its numbers are NaN):
          no frames, fewer than 3 samples, a tracking drop-out, shorter than the smoothing
          window.
    profiles : numpy.ndarray, shape (n_segments, n_samples)
        Speed (m/s) at ``rel_time``; row i belongs to ``segments`` row i (NaN rows for
        segments with a note). An array because that is what means and bands are taken of;
        :meth:`long` gives the tidy form for plotting.
    rel_time : numpy.ndarray, shape (n_samples,)
        Fractions of the duration, ``0, 1/(n-1), ..., 1``.
    """

    segments: pd.DataFrame
    profiles: np.ndarray
    rel_time: np.ndarray

    def long(self, columns: Sequence[str] = ("subtask", "side", "participant_id")) -> pd.DataFrame:
        """Tidy long form: one row per segment and profile sample.

        Parameters
        ----------
        columns : sequence of str
            Segment columns to repeat on every row (besides ``segment``), those present.

        Returns
        -------
        pandas.DataFrame
            ``segment``, the chosen columns, ``rel_time``, ``speed_m_s``; segments with a
            note are left out. Large: n_segments x n_samples rows.

        Examples
        --------
        >>> seg = pd.DataFrame({"segment": [0], "subtask": ["pass-to-rest"], "note": [""]})
        >>> sp = SegmentProfiles(seg, np.array([[0.0, 1.0]]), np.array([0.0, 1.0]))
        >>> sp.long()["speed_m_s"].tolist()
        [0.0, 1.0]
        """
        keep = self.segments["note"] == ""
        table = self.segments.loc[keep, ["segment", *[c for c in columns if c in self.segments]]]
        n = len(self.rel_time)
        out = table.loc[table.index.repeat(n)].reset_index(drop=True)
        out["rel_time"] = np.tile(self.rel_time, len(table))
        out["speed_m_s"] = self.profiles[keep.to_numpy()].ravel()
        return out


def segment_profiles(
    frames: pd.DataFrame,
    segments: pd.DataFrame,
    *,
    n_samples: int = 512,
    smooth: Smooth = None,
    dims: Sequence[str] = ("x", "y", "z"),
) -> SegmentProfiles:
    """Speed profile, peak speed and timing, distance and duration of every segment.

    Parameters
    ----------
    frames : pandas.DataFrame
        The frames table (``session_id, block, time, point`` and the ``dims`` columns);
        only ``hand_A`` and ``hand_B`` rows are used.
    segments : pandas.DataFrame
        Subtask segments with at least ``session_id, block, side, t_start, t_end`` (usually
        also ``trial, participant_id, subtask``, carried along). Frames within
        :data:`TIME_TOLERANCE_S` of a bound are inside.
    n_samples : int, default 512
        Points of the time-normalised profile (the paper: 512).
    smooth : None or ("savgol", window_s, polyorder)
        Position smoothing before differentiation (see :func:`~papa_analysis.kinematics.speed`);
        applied segment by segment.
    dims : sequence of str, default ("x", "y", "z")
        Coordinates entering speed and distance (``("x", "y")`` for movement in the table
        plane only).

    Returns
    -------
    SegmentProfiles
        Table and aligned profile array (see :class:`SegmentProfiles`).

    Raises
    ------
    InputError
        If a column is missing, a segment has an unknown side or ``t_start >= t_end``, the
        frame times of a hand are not strictly increasing within a block, or an argument is
        out of range.

    Examples
    --------
    >>> t = np.linspace(0, 1, 71)
    >>> frames = pd.DataFrame({"session_id": "S1", "block": 1, "time": t, "point": "hand_A",
    ...                        "x": 0.5 * t**2, "y": 0.0, "z": 0.0})
    >>> segs = pd.DataFrame({"session_id": ["S1"], "block": [1], "side": ["A"],
    ...                      "t_start": [0.0], "t_end": [1.0]})
    >>> res = segment_profiles(frames, segs, n_samples=5)
    >>> res.profiles.round(3).tolist()
    [[0.0, 0.25, 0.5, 0.75, 1.0]]
    >>> res.segments[["peak_speed_m_s", "peak_time_rel", "distance_m"]].round(3).values.tolist()
    [[1.0, 1.0, 0.5]]
    """
    dims = _check_args(frames, segments, n_samples, smooth, dims)
    times, coords, group_start, group_code = _hand_samples(frames, dims)
    seg_code = _segment_codes(segments, group_code)
    lo, hi = _sample_ranges(segments, seg_code, times, group_start)

    n_seg = len(segments)
    counts = hi - lo
    missing_rows = np.concatenate([[0], np.cumsum(np.isnan(coords).any(axis=1))])
    n_missing = missing_rows[hi] - missing_rows[lo]
    notes = np.full(n_seg, "", dtype=object)
    notes[n_missing > 0] = [
        f"tracking drop-out: {m} of {c} samples missing"
        for m, c in zip(n_missing[n_missing > 0], counts[n_missing > 0], strict=True)
    ]
    notes[counts < 3] = [f"{c} sample(s): at least 3 are needed" for c in counts[counts < 3]]
    notes[seg_code < 0] = "no frames of this hand in this session and block"

    valid = np.flatnonzero(notes == "")
    idx = _ragged_range(lo[valid], counts[valid])
    t_cat, f_cat = times[idx], coords[idx]
    lengths = counts[valid]
    # empty when no segment has frames: every segment then carries its note
    starts = (np.cumsum(lengths) - lengths).astype(np.intp)
    distance = np.linalg.norm(f_cat[starts + lengths - 1] - f_cat[starts], axis=1)
    if smooth is not None:
        failed = _smooth_in_place(t_cat, f_cat, starts, lengths, smooth)
        for j, message in failed.items():
            notes[valid[j]] = message
    velocity = central_difference(t_cat, f_cat, starts, lengths)
    v = np.sqrt((velocity**2).sum(axis=1))

    t0 = t_cat[starts]
    duration = t_cat[starts + lengths - 1] - t0
    peak = np.maximum.reduceat(v, starts) if len(starts) else np.empty(0)
    seg_of_sample = np.repeat(np.arange(len(starts)), lengths)
    at_peak = np.flatnonzero(v == peak[seg_of_sample])
    _, first = np.unique(seg_of_sample[at_peak], return_index=True)
    peak_time = (t_cat[at_peak[first]] - t0) / duration

    rel_time = np.linspace(0.0, 1.0, n_samples)
    profiles = np.full((n_seg, n_samples), np.nan)
    profiles[valid] = _resample(t_cat, v, starts, lengths, t0, duration, rel_time)

    table = segments.reset_index(drop=True).copy()
    table["segment"] = np.arange(n_seg)
    table["n_frames"] = counts
    for name, values in (
        ("duration_s", duration),
        ("distance_m", distance),
        ("peak_speed_m_s", peak),
        ("peak_time_rel", peak_time),
    ):
        column = np.full(n_seg, np.nan)
        column[valid] = values
        table[name] = column
    table["note"] = notes.astype(str)
    failed_rows = table["note"] != ""
    table.loc[failed_rows, ["duration_s", "distance_m", "peak_speed_m_s", "peak_time_rel"]] = np.nan
    profiles[failed_rows.to_numpy()] = np.nan
    _warn_units_without_profile(table)
    return SegmentProfiles(segments=table, profiles=profiles, rel_time=rel_time)


def _warn_units_without_profile(table: pd.DataFrame) -> None:
    """Warn of each participant (or session side) none of whose segments has a profile."""
    named = "participant_id" in table and table["participant_id"].notna().all()
    who = "participant_id" if named else "side"
    unit = table["session_id"].astype(str) + "/" + table[who].astype(str)
    noted = table["note"] != ""
    gone = noted.groupby(unit).all()
    gone = gone.index[gone.to_numpy()]
    if len(gone):
        example = table.loc[unit.isin(gone), "note"].iloc[0]
        warn_left_out(
            "speed profiles",
            who.removesuffix("_id"),
            gone,
            f"no segment with a profile, e.g. {example!r}",
            stacklevel=4,
        )


def participant_profiles(
    profiles: SegmentProfiles, *, by: Sequence[str] = ("subtask",)
) -> pd.DataFrame:
    """Mean speed profile of each participant within each group of segments.

    Parameters
    ----------
    profiles : SegmentProfiles
        From :func:`segment_profiles`; segments with a note are left out.
    by : sequence of str, default ("subtask",)
        Segment columns defining the groups (e.g. ``("subtask", "side")``).

    Returns
    -------
    pandas.DataFrame
        Long: the ``by`` columns, ``participant_id``, ``n_segments``, ``rel_time``,
        ``mean_speed_m_s`` (mean over the participant's segments).

    Raises
    ------
    InputError
        If ``participant_id`` or a ``by`` column is missing.

    Examples
    --------
    >>> seg = pd.DataFrame({"subtask": ["a", "a"], "participant_id": ["P1", "P1"],
    ...                     "note": ["", ""]})
    >>> sp = SegmentProfiles(seg, np.array([[0.0, 1.0], [1.0, 2.0]]), np.array([0.0, 1.0]))
    >>> participant_profiles(sp)["mean_speed_m_s"].tolist()
    [0.5, 1.5]
    """
    keys = _group_keys(profiles, by)
    table, values = _valid(profiles)
    return _mean_profiles(table, values, [*keys, "participant_id"], profiles.rel_time)


def group_profiles(
    profiles: SegmentProfiles, *, by: Sequence[str] = ("subtask",), confidence: float = 0.95
) -> pd.DataFrame:
    """Across-participant mean speed profile with a t-based confidence band (Figure 5 right).

    Each participant's segments are averaged first (:func:`participant_profiles`), so every
    participant weighs the same; then, at each ``rel_time``, the mean over participants and
    the pointwise band ``mean ± t_{(1 + confidence)/2, n - 1} * sd / sqrt(n)`` (Student t,
    ``n`` participants, ``sd`` with ``n - 1`` denominator).

    Parameters
    ----------
    profiles : SegmentProfiles
        From :func:`segment_profiles`.
    by : sequence of str, default ("subtask",)
        Segment columns defining the groups.
    confidence : float, default 0.95
        Coverage of the band, in (0, 1).

    Returns
    -------
    pandas.DataFrame
        Long: the ``by`` columns, ``rel_time``, ``n_participants``, ``n_segments``,
        ``mean_speed_m_s``, ``sd_speed_m_s``, ``ci_low``, ``ci_high`` (NaN band for a single
        participant).

    Raises
    ------
    InputError
        If a column is missing or ``confidence`` is not in (0, 1).

    Examples
    --------
    >>> seg = pd.DataFrame({"subtask": ["a"] * 3, "participant_id": ["P1", "P2", "P3"],
    ...                     "note": [""] * 3})
    >>> sp = SegmentProfiles(seg, np.array([[1.0], [2.0], [3.0]]), np.array([0.5]))
    >>> g = group_profiles(sp)
    >>> float(g["mean_speed_m_s"].iloc[0]), round(float(g["ci_high"].iloc[0]), 4)
    (2.0, 4.4841)
    """
    if not (is_finite_number(confidence) and 0 < confidence < 1):
        raise InputError(f"group_profiles: confidence must be in (0, 1), got {confidence!r}")
    keys = _group_keys(profiles, by)
    per_person = participant_profiles(profiles, by=keys)
    rows = []
    for key, g in per_person.groupby(keys, sort=True) if keys else [((), per_person)]:
        wide = g.pivot(index="participant_id", columns="rel_time", values="mean_speed_m_s")
        n = len(wide)
        mean = wide.mean(axis=0).to_numpy()
        sd = wide.std(axis=0, ddof=1).to_numpy() if n > 1 else np.full(wide.shape[1], np.nan)
        half = stats.t.ppf((1 + confidence) / 2, n - 1) * sd / np.sqrt(n) if n > 1 else sd
        n_segments = g.drop_duplicates("participant_id")["n_segments"].sum()
        part = pd.DataFrame(
            {
                "rel_time": wide.columns.to_numpy(dtype=float),
                "n_participants": n,
                "n_segments": int(n_segments),
                "mean_speed_m_s": mean,
                "sd_speed_m_s": sd,
                "ci_low": mean - half,
                "ci_high": mean + half,
            }
        )
        for name, value in zip(keys, key if isinstance(key, tuple) else (key,), strict=True):
            part.insert(keys.index(name), name, value)
        rows.append(part)
    columns = [*keys, "rel_time", "n_participants", "n_segments", "mean_speed_m_s",
               "sd_speed_m_s", "ci_low", "ci_high"]  # fmt: skip
    return pd.concat(rows, ignore_index=True) if rows else pd.DataFrame(columns=columns)


def _check_args(
    frames: pd.DataFrame,
    segments: pd.DataFrame,
    n_samples: int,
    smooth: Smooth,
    dims: Sequence[str],
) -> list[str]:
    dims = list(check_dims(dims, "segment_profiles: dims"))
    require_columns(
        frames, "segment_profiles: frames", ("session_id", "block", "time", "point", *dims)
    )
    require_columns(segments, "segment_profiles: segments", SEGMENT_KEYS)
    if segments.empty:
        raise InputError("segment_profiles: segments has no row; there is nothing to profile")
    if not (is_integer(n_samples) and n_samples >= 2):
        raise InputError(f"segment_profiles: n_samples must be an integer >= 2, got {n_samples!r}")
    check_smooth(smooth)
    bad_side = ~segments["side"].isin(SIDES)
    if bad_side.any():
        values = segments["side"][bad_side].unique()[:5].tolist()
        raise InputError(
            f"segment_profiles: segments column 'side' must be A or B; rows "
            f"{np.flatnonzero(bad_side)[:10].tolist()} have {values}"
        )
    start = pd.to_numeric(segments["t_start"], errors="coerce").to_numpy(dtype=float)
    end = pd.to_numeric(segments["t_end"], errors="coerce").to_numpy(dtype=float)
    bad = ~(np.isfinite(start) & np.isfinite(end)) | ~(start < end)
    if bad.any():
        rows = np.flatnonzero(bad)[:10]
        raise InputError(
            f"segment_profiles: segments need finite t_start < t_end; rows {rows.tolist()} have "
            f"(t_start, t_end) = {list(zip(start[rows].tolist(), end[rows].tolist(), strict=True))}"
        )
    return dims


def _hand_samples(
    frames: pd.DataFrame, dims: list[str]
) -> tuple[np.ndarray, np.ndarray, np.ndarray, pd.DataFrame]:
    """Hand samples sorted by (session, block, point, time), with each group's first row."""
    hands = frames[frames["point"].isin([f"hand_{s}" for s in SIDES])]
    code = hands.groupby(["session_id", "block", "point"], sort=False, observed=True).ngroup()
    code = code.to_numpy()
    times = pd.to_numeric(hands["time"], errors="coerce").to_numpy(dtype=float)
    order = np.lexsort((times, code))
    code, times = code[order], times[order]
    coords = hands[dims].to_numpy(dtype=float)[order]
    keys = hands[["session_id", "block", "point"]].iloc[order]
    if not np.isfinite(times).all():
        row = keys.iloc[int(np.flatnonzero(~np.isfinite(times))[0])]
        raise InputError(
            f"segment_profiles: frames has a missing time for {_plain(row)}; times are required"
        )
    same = code[1:] == code[:-1]
    repeat = np.flatnonzero(same & (np.diff(times) <= 0))
    if repeat.size:
        row = keys.iloc[int(repeat[0])]
        raise InputError(
            f"segment_profiles: frames times of (session_id, block, point) = {_plain(row)} "
            f"repeat at time {float(times[repeat[0]])!r}; each hand's samples must have strictly "
            "increasing times within a block"
        )
    group_start = np.flatnonzero(np.concatenate([[True], ~same, [True]]))
    table = keys.iloc[group_start[:-1]].reset_index(drop=True)
    table["code"] = np.arange(len(table))
    return times, coords, group_start, table


def _plain(row: pd.Series) -> tuple:
    """A row's values as plain Python scalars, for messages."""
    return tuple(v.item() if isinstance(v, np.generic) else v for v in row)


def _segment_codes(segments: pd.DataFrame, group_code: pd.DataFrame) -> np.ndarray:
    wanted = pd.DataFrame(
        {
            "session_id": segments["session_id"].to_numpy(),
            "block": segments["block"].to_numpy(),
            "point": ("hand_" + segments["side"].astype(str)).to_numpy(),
        }
    )
    merged = wanted.merge(group_code, on=["session_id", "block", "point"], how="left")
    return merged["code"].fillna(-1).to_numpy(dtype=np.intp)


def _sample_ranges(
    segments: pd.DataFrame, seg_code: np.ndarray, times: np.ndarray, group_start: np.ndarray
) -> tuple[np.ndarray, np.ndarray]:
    """Index range [lo, hi) of each segment's samples in the sorted arrays."""
    start = segments["t_start"].to_numpy(dtype=float) - TIME_TOLERANCE_S
    end = segments["t_end"].to_numpy(dtype=float) + TIME_TOLERANCE_S
    lo = np.zeros(len(segments), dtype=np.intp)
    hi = np.zeros(len(segments), dtype=np.intp)
    order = np.argsort(seg_code, kind="stable")
    codes, first = np.unique(seg_code[order], return_index=True)
    for code, rows in zip(codes, np.split(order, first[1:]), strict=True):
        if code < 0:
            continue
        g0, g1 = group_start[code], group_start[code + 1]
        block_times = times[g0:g1]
        lo[rows] = g0 + np.searchsorted(block_times, start[rows], side="left")
        hi[rows] = g0 + np.searchsorted(block_times, end[rows], side="right")
    return lo, hi


def _ragged_range(starts: np.ndarray, counts: np.ndarray) -> np.ndarray:
    """Concatenation of ``arange(s, s + c)`` for every (s, c)."""
    if len(counts) == 0:
        return np.empty(0, dtype=np.intp)
    offsets = np.cumsum(counts) - counts
    return np.repeat(starts - offsets, counts) + np.arange(counts.sum())


def _smooth_in_place(
    t: np.ndarray, f: np.ndarray, starts: np.ndarray, lengths: np.ndarray, smooth: Smooth
) -> dict[int, str]:
    """Smooth each segment's positions; returns {segment: reason} for those too short."""
    failed = {}
    for j, (s, n) in enumerate(zip(starts, lengths, strict=True)):
        try:
            f[s : s + n] = smooth_positions(t[s : s + n], f[s : s + n], smooth)
        except InputError as exc:
            failed[j] = str(exc)
    return failed


def _resample(
    t: np.ndarray,
    v: np.ndarray,
    starts: np.ndarray,
    lengths: np.ndarray,
    t0: np.ndarray,
    duration: np.ndarray,
    rel_time: np.ndarray,
) -> np.ndarray:
    """Linear interpolation of every segment's speed at ``rel_time`` (fractions of duration)."""
    n_seg, m = len(starts), len(rel_time)
    out = np.empty((n_seg, m))
    seg_of_sample = np.repeat(np.arange(n_seg), lengths)
    tau = (t - t0[seg_of_sample]) / duration[seg_of_sample]
    # grid points before each sample; the differences count the grid points falling in each
    # sample interval, so no per-grid-point search is needed
    below = np.searchsorted(rel_time, tau, side="left")
    with np.errstate(divide="ignore", invalid="ignore"):  # across segment ends: never used
        slope = np.append(np.diff(v) / np.diff(tau), np.nan)
    for c0 in range(0, n_seg, _CHUNK_SEGMENTS):
        c1 = min(c0 + _CHUNK_SEGMENTS, n_seg)
        s0, s1 = starts[c0], starts[c1 - 1] + lengths[c1 - 1]
        last = starts[c0:c1] + lengths[c0:c1] - 1 - s0
        b = below[s0:s1]
        counts = np.empty_like(b)
        counts[:-1] = b[1:] - b[:-1]
        counts[last - 1] = m - b[last - 1]  # the last interval also takes rel_time = 1
        counts[last] = 0
        left = np.repeat(np.arange(s0, s1), counts)
        grid = np.tile(rel_time, c1 - c0)
        out[c0:c1] = (v[left] + slope[left] * (grid - tau[left])).reshape(c1 - c0, m)
    return out


def _group_keys(profiles: SegmentProfiles, by: Sequence[str]) -> list[str]:
    if not isinstance(profiles, SegmentProfiles):
        raise InputError(
            f"profiles must be the SegmentProfiles of segment_profiles, got "
            f"{type(profiles).__name__}"
        )
    keys = [by] if isinstance(by, str) else list(by)
    require_columns(
        profiles.segments, "profiles.segments (grouped by them)", [*keys, "participant_id"]
    )
    return keys


def _valid(profiles: SegmentProfiles) -> tuple[pd.DataFrame, np.ndarray]:
    keep = (profiles.segments["note"] == "").to_numpy()
    return profiles.segments.loc[keep].reset_index(drop=True), profiles.profiles[keep]


def _mean_profiles(
    table: pd.DataFrame, values: np.ndarray, keys: list[str], rel_time: np.ndarray
) -> pd.DataFrame:
    """Mean profile per group of ``keys`` rows, long."""
    columns = [*keys, "n_segments", "rel_time", "mean_speed_m_s"]
    if table.empty:
        return pd.DataFrame(columns=columns)
    codes = table.groupby(keys, sort=True, observed=True, dropna=False).ngroup().to_numpy()
    order = np.argsort(codes, kind="stable")
    counts = np.bincount(codes)
    first = np.concatenate([[0], np.cumsum(counts)[:-1]])
    means = np.add.reduceat(values[order], first, axis=0) / counts[:, None]
    heads = table.iloc[order[first]][keys].reset_index(drop=True)  # row g is group g
    n_groups = len(counts)
    out = heads.loc[heads.index.repeat(len(rel_time))].reset_index(drop=True)
    out["n_segments"] = np.repeat(counts, len(rel_time))
    out["rel_time"] = np.tile(rel_time, n_groups)
    out["mean_speed_m_s"] = means.ravel()
    return out[columns]
