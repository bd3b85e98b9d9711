"""Movement segmentation from a tracked point's speed alone (no disc, no events needed).

For reaching data from any tabletop task: a movement is a stretch of samples whose planar
speed stays at or above an onset/offset threshold around a speed peak. The default threshold
is 5 % of that movement's peak speed, a common convention in reaching studies; a fixed speed
(m/s) can be given instead. Peaks below ``min_peak_speed_m_s`` are tracker jitter or
posture drift, not movements. ``docs/events.md`` documents the defaults.
"""

from __future__ import annotations

from collections.abc import Iterator, Sequence

import numpy as np
import pandas as pd

from papa_analysis.differentiate import central_difference, segment_moving_average
from papa_analysis.errors import InputError
from papa_analysis.events._tracks import key_tuples, trial_keys
from papa_analysis.inputs import check_dims, check_positive, require_columns

#: Onset / offset threshold as a fraction of the movement's peak speed.
ONSET_FRACTION = 0.05
#: A speed peak lower than this (m/s) is not a movement.
MIN_PEAK_SPEED_M_S = 0.2
#: Width of the centred moving average applied to the speed (s).
SMOOTH_S = 0.05

MOVEMENT_COLUMNS = (
    "session_id",
    "block",
    "trial",
    "point",
    "side",
    "participant_id",
    "movement",
    "t_start",
    "t_end",
    "duration_s",
    "t_peak",
    "peak_speed_m_s",
    "peak_fraction",
    "x_start",
    "y_start",
    "x_end",
    "y_end",
    "distance_m",
    "threshold_m_s",
    "dims",
    "truncated",
)
#: The table plane: the default coordinates of a movement's speed.
PLANAR = ("x", "y")


def planar_speed(
    time: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    *,
    smooth_s: float = SMOOTH_S,
    starts: np.ndarray | None = None,
) -> np.ndarray:
    """Speed in the table plane at each sample (m/s): :func:`track_speed` of ``(x, y)``.

    Parameters
    ----------
    time, x, y : numpy.ndarray
        Sample times (s, strictly increasing within each segment) and positions (m).
    smooth_s : float
        Width of the moving average; 0 disables smoothing.
    starts : numpy.ndarray of int, optional
        First index of each independent segment (see :func:`track_speed`).

    Returns
    -------
    numpy.ndarray
        Speed per sample (NaN in segments of fewer than three samples).

    Examples
    --------
    >>> t = np.arange(5) / 10
    >>> planar_speed(t, 0.5 * t, 0 * t, smooth_s=0).round(6).tolist()
    [0.5, 0.5, 0.5, 0.5, 0.5]
    """
    try:
        x, y = (np.asarray(a, dtype="float64") for a in (x, y))
    except (TypeError, ValueError) as exc:
        raise InputError(f"time, x and y must be arrays of numbers: {exc}") from None
    if not (x.ndim == y.ndim == 1 and x.size == y.size):
        raise InputError(
            f"time, x and y must be non-empty 1-D arrays of one length, got shapes "
            f"{np.shape(time)}, {x.shape} and {y.shape}"
        )
    return track_speed(time, np.column_stack([x, y]), smooth_s=smooth_s, starts=starts)


def track_speed(
    time: np.ndarray,
    coords: np.ndarray,
    *,
    smooth_s: float = SMOOTH_S,
    starts: np.ndarray | None = None,
) -> np.ndarray:
    """Speed at each sample (m/s) over the given coordinates, from the recorded (uneven) times.

    Velocity is the second-order finite difference against the actual sample times
    (:func:`papa_analysis.differentiate.central_difference`), smoothed by a centred moving
    average over ``smooth_s`` seconds (a whole, odd number of samples at the median step);
    the speed is its norm. Samples at a drop-out, and their neighbours, are NaN.

    Parameters
    ----------
    time : numpy.ndarray, shape (n,)
        Sample times (s, strictly increasing within each segment).
    coords : numpy.ndarray, shape (n, d)
        Positions (m), one column per coordinate: ``(x, y)`` for speed in the table plane,
        ``(x, y, z)`` for reaches with a large vertical part.
    smooth_s : float
        Width of the moving average; 0 disables smoothing.
    starts : numpy.ndarray of int, optional
        First index of each independent segment (e.g. each trial): nothing is differenced
        or averaged across a segment boundary. Default: one segment.

    Returns
    -------
    numpy.ndarray
        Speed per sample (NaN in segments of fewer than three samples).

    Examples
    --------
    >>> t = np.arange(5) / 10
    >>> track_speed(t, np.column_stack([0.3 * t, 0 * t, 0.4 * t]), smooth_s=0).round(6).tolist()
    [0.5, 0.5, 0.5, 0.5, 0.5]
    """
    try:
        time, coords = np.asarray(time, dtype="float64"), np.asarray(coords, dtype="float64")
    except (TypeError, ValueError) as exc:
        raise InputError(f"time and coords must be arrays of numbers: {exc}") from None
    if not (time.ndim == 1 and coords.ndim == 2 and time.size == coords.shape[0] > 0):
        raise InputError(
            f"time must be a non-empty 1-D array and coords an array of one row per time, "
            f"got shapes {time.shape} and {coords.shape}"
        )
    n = time.size
    starts = np.array([0]) if starts is None else np.asarray(starts, dtype=np.int64)
    lengths = np.diff(np.append(starts, n))
    short = lengths < 3
    keep = ~np.repeat(short, lengths)
    speed = np.full(n, np.nan)
    if not keep.any():
        return speed
    # differentiate only the segments long enough for the three-point stencil
    kept_starts = np.cumsum(np.r_[0, lengths[~short][:-1]])
    t = time[keep]
    velocity = central_difference(t, coords[keep], kept_starts, lengths[~short])
    if smooth_s > 0:
        gaps = np.diff(t)
        within = np.ones(gaps.size, dtype=bool)
        within[kept_starts[1:] - 1] = False
        step = float(np.median(gaps[within])) if within.any() else 0.0
        width = max(1, round(smooth_s / step)) | 1 if step > 0 else 1
        if width > 1:
            # average the velocity, not the speed: noise then cancels instead of adding up
            smoothed = segment_moving_average(velocity, kept_starts, lengths[~short], width)
            velocity = np.where(np.isnan(velocity), np.nan, smoothed)
    speed[keep] = np.sqrt((velocity**2).sum(axis=1))
    return speed


def speed_stretch(speed: np.ndarray, peak: int, threshold: float) -> tuple[int, int]:
    """First and last sample of the run with ``speed >= threshold`` around ``peak``.

    NaN counts as below the threshold (a drop-out ends a movement).

    Parameters
    ----------
    speed : numpy.ndarray
        Speed per sample.
    peak : int
        A sample inside the run (usually its fastest).
    threshold : float
        The onset / offset speed.

    Returns
    -------
    tuple of int
        ``(start, end)`` sample indices, both inclusive.

    Examples
    --------
    >>> speed_stretch(np.array([0.0, 0.2, 1.0, 0.5, np.nan, 1.0]), 2, 0.1)
    (1, 3)
    """
    below = np.flatnonzero(~(speed >= threshold))
    i = int(np.searchsorted(below, peak))
    start = int(below[i - 1]) + 1 if i > 0 else 0
    end = int(below[i]) - 1 if i < below.size else speed.size - 1
    return start, end


def movement_segments(
    frames: pd.DataFrame,
    *,
    points: list[str] | None = None,
    blocks: pd.DataFrame | None = None,
    onset_fraction: float = ONSET_FRACTION,
    threshold_m_s: float | None = None,
    min_peak_speed_m_s: float = MIN_PEAK_SPEED_M_S,
    smooth_s: float = SMOOTH_S,
    dims: Sequence[str] = PLANAR,
) -> pd.DataFrame:
    """Segment tracked points' movements from their speed, trial by trial.

    Every run of samples with speed >= ``min_peak_speed_m_s`` holds a candidate peak (its
    fastest sample). The movement around it extends, both ways, while the speed stays at
    or above the threshold: ``onset_fraction`` times that peak speed, or ``threshold_m_s``
    when given. Candidates whose extents overlap are one movement.

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames table (any task; no disc or events needed).
    points : list of str, optional
        Points to segment; default every ``hand_*`` point present.
    blocks : pandas.DataFrame, optional
        Blocks table; when given, ``participant_id`` names who moved a ``hand_A``/``hand_B``.
    onset_fraction : float
        Threshold as a fraction of the movement's peak speed (default 0.05).
    threshold_m_s : float, optional
        A fixed threshold in m/s instead of the relative one.
    min_peak_speed_m_s : float
        Smallest peak speed of a movement (default 0.2 m/s).
    smooth_s : float
        Moving-average width for the speed (default 0.05 s; see :func:`track_speed`).
    dims : sequence of str, default ("x", "y")
        Coordinates the speed is taken over: the table plane by default; ``("x", "y",
        "z")`` for reaches that are mostly vertical (lifting, placing on a shelf).

    Returns
    -------
    pandas.DataFrame
        One row per movement: ``session_id, block, trial, point``, ``side`` (A/B for
        ``hand_A``/``hand_B``, else missing), ``participant_id`` (missing without
        ``blocks``), ``movement`` (1, 2, ... within trial and point), ``t_start, t_end``
        (first and last sample at or above the threshold, s), ``duration_s``, ``t_peak``,
        ``peak_speed_m_s``, ``peak_fraction`` (share of the duration elapsed at the peak),
        ``x_start, y_start, x_end, y_end`` (m), ``distance_m`` (straight line between the
        ends, over ``dims``), ``threshold_m_s`` (the threshold used), ``dims`` (the
        coordinates of the speed, joined by ``+``) and ``truncated``: ``""`` for a whole
        movement, else the end that was cut, ``"start"``, ``"end"`` or ``"both"`` (it
        reaches the trial's first or last sample or a drop-out there, so its true extent
        is unknown; velocity-profile analyses usually leave these out).

    Raises
    ------
    InputError
        If a column is missing, a requested point is absent, there are no hand points to
        default to, or a threshold is not positive.

    Examples
    --------
    >>> import numpy as np, pandas as pd
    >>> t = np.arange(0, 2, 1 / 70)
    >>> tau = np.clip((t - 0.5) / 0.8, 0, 1)
    >>> x = 0.2 + 0.6 * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)
    >>> f = pd.DataFrame({"session_id": "S1", "block": 1, "trial": 1, "time": t,
    ...                   "point": "hand_A", "x": x, "y": 0.3})
    >>> m = movement_segments(f)
    >>> len(m), round(float(m["peak_speed_m_s"].iloc[0]), 2)
    (1, 1.4)
    """
    keys = trial_keys()
    dims = check_dims(dims, "dims")
    require_columns(
        frames, "frames", list(dict.fromkeys([*keys, "time", "point", "x", "y", *dims]))
    )
    check_positive(onset_fraction, "onset_fraction")
    check_positive(min_peak_speed_m_s, "min_peak_speed_m_s")
    if threshold_m_s is not None:
        check_positive(threshold_m_s, "threshold_m_s")
    check_positive(smooth_s, "smooth_s", allow_zero=True)
    points = _chosen_points(frames, points)
    actors = _block_actors(blocks)
    rows = []
    for (session, block, trial), pt, t, xyz in _tracks(frames, points, keys, dims):
        side = pt.removeprefix("hand_") if pt in ("hand_A", "hand_B") else None
        who = actors.get((session, block, side)) if side else None
        px, py, coords = xyz[:, 0], xyz[:, 1], xyz[:, 2:]
        speed = track_speed(t, coords, smooth_s=smooth_s)
        found = _movements(speed, onset_fraction, threshold_m_s, min_peak_speed_m_s)
        for number, (s, e, p, thr) in enumerate(found, start=1):
            duration = t[e] - t[s]
            rows.append(
                (
                    session,
                    block,
                    trial,
                    pt,
                    side,
                    who,
                    number,
                    t[s],
                    t[e],
                    duration,
                    t[p],
                    speed[p],
                    (t[p] - t[s]) / duration if duration > 0 else np.nan,
                    px[s],
                    py[s],
                    px[e],
                    py[e],
                    float(np.linalg.norm(coords[e] - coords[s])),
                    thr,
                    "+".join(dims),
                    _cut_end(speed, s, e),
                )
            )
    return pd.DataFrame(rows, columns=list(MOVEMENT_COLUMNS))


def _chosen_points(frames: pd.DataFrame, points: Sequence[str] | None) -> list[str]:
    """The tracked points to segment: ``points``, or every ``hand_*`` point in ``frames``."""
    present = sorted(set(frames["point"].astype(str)))
    if points is None:
        points = [p for p in present if p.startswith("hand_")]
        if not points:
            raise InputError(
                f"frames have no hand_* point to segment; points present: {present}; "
                "pass points=[...]"
            )
    absent = [p for p in points if p not in present]
    if absent:
        raise InputError(f"point(s) {absent} not in frames; points present: {present}")
    return list(points)


def _block_actors(blocks: pd.DataFrame | None) -> dict[tuple[str, int, str], str]:
    """Who stood on each side of each block, keyed by (session, block, side)."""
    if blocks is None:
        return {}
    require_columns(blocks, "blocks", ["session_id", "block", "actor_A", "actor_B"])
    return {
        (str(row.session_id), int(row.block), side): str(getattr(row, f"actor_{side}"))
        for row in blocks.itertuples(index=False)
        for side in ("A", "B")
    }


def _tracks(
    frames: pd.DataFrame, points: list[str], keys: list[str], dims: tuple[str, ...]
) -> Iterator[tuple[tuple, str, np.ndarray, np.ndarray]]:
    """Each (trial, point) track of ``points`` in time order: key, point, t, and positions
    as columns ``x, y`` then ``dims``."""
    sub = frames[frames["point"].astype(str).isin(points).to_numpy()]
    codes = sub.groupby([*keys, "point"], sort=True, observed=True).ngroup().to_numpy()
    time = sub["time"].to_numpy(dtype="float64")
    order = np.lexsort((time, codes))
    codes, time = codes[order], time[order]
    xyz = np.column_stack(
        [sub[c].to_numpy(dtype="float64", na_value=np.nan)[order] for c in ("x", "y", *dims)]
    )
    starts = np.flatnonzero(np.r_[True, codes[1:] != codes[:-1]])
    stops = np.r_[starts[1:], codes.size]
    firsts = sub.iloc[order[starts]]
    names = zip(key_tuples(firsts), firsts["point"].astype(str), strict=True)
    for a, b, (key, pt) in zip(starts, stops, names, strict=True):
        yield key, pt, time[a:b], xyz[a:b]


def _cut_end(speed: np.ndarray, start: int, end: int) -> str:
    """Which end of a movement touches its track's edge or a drop-out (extent unknown)."""
    cut_start = start == 0 or bool(np.isnan(speed[start - 1]))
    cut_end = end == speed.size - 1 or bool(np.isnan(speed[end + 1]))
    return {(False, False): "", (True, False): "start", (False, True): "end"}.get(
        (cut_start, cut_end), "both"
    )


def _movements(
    speed: np.ndarray, fraction: float, fixed: float | None, min_peak: float
) -> list[tuple[int, int, int, float]]:
    """(start, end, peak, threshold) of each movement, in time order, overlaps merged."""
    fast = np.nan_to_num(speed, nan=0.0) >= min_peak
    edges = np.diff(np.r_[0, fast.astype(np.int8), 0])
    found: list[tuple[int, int, int, float]] = []
    for a, b in zip(np.flatnonzero(edges == 1), np.flatnonzero(edges == -1), strict=True):
        peak = a + int(np.nanargmax(speed[a:b]))
        thr = fixed if fixed is not None else fraction * float(speed[peak])
        start, end = speed_stretch(speed, peak, thr)
        if found and start <= found[-1][1]:
            s0, e0, p0, t0 = found[-1]
            best, best_thr = (p0, t0) if speed[p0] >= speed[peak] else (peak, thr)
            found[-1] = (min(s0, start), max(e0, end), best, best_thr)
        else:
            found.append((start, end, peak, thr))
    return found
