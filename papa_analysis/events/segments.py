"""Each actor's movement cut into the paper's subtasks, from trial events and hand tracks.

For each side of the table the paper examines seven subtask trajectories (section 2.2.2):
rest-to-pickup, pickup-to-target, pickup-to-pass, rest-to-receive, receive-to-target,
pass-to-rest and target-to-pickup. Their ends are trial events (pick-up, release, receive,
placement) or the hand's arrival at / departure from its rest position; ``docs/events.md``
gives the rules. A subtask that cannot be delimited is listed in ``skipped`` with the
reason, never dropped silently.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.events._rest_moves import arrival_index, departure_index
from papa_analysis.events._tracks import key_tuples, trial_keys
from papa_analysis.events.movements import ONSET_FRACTION, planar_speed
from papa_analysis.events.pickups import derive_events
from papa_analysis.events.thresholds import EventThresholds
from papa_analysis.geometry import SIDES
from papa_analysis.inputs import is_finite_number, require_columns, require_dataset

#: The subtasks, in the order the paper lists them.
SUBTASKS: tuple[str, ...] = (
    "rest-to-pickup",
    "pickup-to-target",
    "pickup-to-pass",
    "rest-to-receive",
    "receive-to-target",
    "pass-to-rest",
    "target-to-pickup",
)

SEGMENT_COLUMNS: tuple[str, ...] = (
    "session_id",
    "block",
    "trial",
    "side",
    "participant_id",
    "subtask",
    "t_start",
    "t_end",
    "duration_s",
    "x_start",
    "y_start",
    "x_end",
    "y_end",
    "distance_m",
)
SKIPPED_COLUMNS: tuple[str, ...] = ("session_id", "block", "trial", "side", "subtask", "reason")


@dataclass(frozen=True)
class SubtaskSegments:
    """Result of :func:`subtask_segments`.

    Attributes
    ----------
    segments : pandas.DataFrame
        One row per subtask movement: ``session_id, block, trial, side, participant_id,
        subtask, t_start, t_end`` (s, block clock), ``duration_s``, ``x_start, y_start,
        x_end, y_end`` (the hand's table position at the two ends, m) and ``distance_m``
        (straight-line distance between them).
    skipped : pandas.DataFrame
        Subtasks that happened but could not be delimited: ``session_id, block, trial,
        side, subtask, reason``.
    events_source : str
        Where the events came from: "logged", "derived" or "given".
    """

    segments: pd.DataFrame
    skipped: pd.DataFrame
    events_source: str

    def counts(self) -> pd.DataFrame:
        """Per subtask: ``n_segments`` and ``n_skipped``, in the paper's order."""
        seg = self.segments["subtask"].value_counts()
        skip = self.skipped["subtask"].value_counts()
        return pd.DataFrame(
            {
                "subtask": list(SUBTASKS),
                "n_segments": [int(seg.get(s, 0)) for s in SUBTASKS],
                "n_skipped": [int(skip.get(s, 0)) for s in SUBTASKS],
            }
        )


class _HandTrack:
    """One side's hand over a block: at-rest samples, speed and positions, by time."""

    def __init__(
        self, frame: pd.DataFrame, rest: tuple[float, float], radius: float, fraction: float
    ) -> None:
        frame = frame.sort_values(["trial", "time"], kind="stable")
        self.trial = frame["trial"].to_numpy(dtype="int64")
        self.time = frame["time"].to_numpy(dtype="float64")
        self.x = frame["x"].to_numpy(dtype="float64", na_value=np.nan)
        self.y = frame["y"].to_numpy(dtype="float64", na_value=np.nan)
        self.fraction = fraction
        with np.errstate(invalid="ignore"):
            self.at_rest = np.hypot(self.x - rest[0], self.y - rest[1]) <= radius
        # speed per trial: frames between trials are not logged, so never difference across
        starts = np.flatnonzero(np.r_[True, self.trial[1:] != self.trial[:-1]])
        self.speed = planar_speed(self.time, self.x, self.y, starts=starts)
        valid = np.isfinite(self.x) & np.isfinite(self.y)
        self._valid_time, self._valid_x, self._valid_y = (
            self.time[valid],
            self.x[valid],
            self.y[valid],
        )
        # trials share the block's clock unless the logger restarts it every trial
        self.block_clock = bool(np.all(np.diff(self.time) > 0))

    def _slice(self, trial: int) -> slice:
        if self.block_clock:
            return slice(0, self.time.size)
        lo, hi = np.searchsorted(self.trial, [trial, trial + 1])
        return slice(int(lo), int(hi))

    def _window(self, trial: int, start: float, start_side: str, end: float) -> slice:
        """The samples of ``_slice(trial)`` from ``start`` (searched on ``start_side``) to
        before ``end`` (exclusive, ``side="left"``) when the block shares one clock, else
        the trial's samples.

        On a shared clock a departure or arrival never looks outside its two events (every
        index it returns is clamped to them), so narrowing the search to them gives the same
        sample while costing the events' span instead of the whole block per trial.
        """
        if not self.block_clock:
            return self._slice(trial)
        lo = int(np.searchsorted(self.time, start, side=start_side))
        hi = int(np.searchsorted(self.time, end, side="left"))
        return slice(lo, max(lo, hi))

    def departure(self, trial: int, before: float, after: float) -> float | None:
        """Onset of the movement that left rest for an event at ``before`` (see
        :func:`~papa_analysis.events._rest_moves.departure_index`)."""
        # (after, before]: the window ends at the first sample after ``before``
        sl = self._window(trial, after, "right", np.nextafter(before, np.inf))
        time = self.time[sl]
        at = departure_index(time, self.at_rest[sl], self.speed[sl], after, before, self.fraction)
        return None if at < 0 else float(time[at])

    def arrival(self, trial: int, after: float, before: float) -> float | None:
        """End of the movement that reached rest after an event at ``after`` (see
        :func:`~papa_analysis.events._rest_moves.arrival_index`)."""
        sl = self._window(trial, after, "left", before)
        time = self.time[sl]
        at = arrival_index(time, self.at_rest[sl], self.speed[sl], after, before, self.fraction)
        return None if at < 0 else float(time[at])

    def positions(self, trials: np.ndarray, t: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Hand (x, y) at times ``t`` of ``trials``, interpolated between valid samples."""
        if self.block_clock:
            if self._valid_time.size == 0:
                return np.full(t.size, np.nan), np.full(t.size, np.nan)
            return (
                np.interp(t, self._valid_time, self._valid_x),
                np.interp(t, self._valid_time, self._valid_y),
            )
        x, y = np.full(t.size, np.nan), np.full(t.size, np.nan)
        for trial in np.unique(trials):
            sl = self._slice(int(trial))
            ok = np.isfinite(self.x[sl]) & np.isfinite(self.y[sl])
            if ok.any():
                here = trials == trial
                times = self.time[sl][ok]
                x[here] = np.interp(t[here], times, self.x[sl][ok])
                y[here] = np.interp(t[here], times, self.y[sl][ok])
        return x, y


def subtask_segments(
    dataset: Any,
    *,
    events: pd.DataFrame | None = None,
    thresholds: EventThresholds | None = None,
    onset_fraction: float = ONSET_FRACTION,
) -> SubtaskSegments:
    """Segment each actor's hand movement into the paper's seven subtasks.

    Rules (``rest`` = the hand within ``rest_radius_m`` of its side's rest position;
    *onset*/*offset* = where the hand's speed crosses ``onset_fraction`` of the peak speed
    of the movement that leaves or reaches rest, as in :func:`movement_segments`):

    - rest-to-pickup: the first pick-up's actor, from the onset of the movement that left
      rest (after that hand's previous event) to the pick-up;
    - target-to-pickup: instead of rest-to-pickup when that actor placed the previous
      trial's disc and the hand did not come back to rest in between: from that placement;
    - pickup-to-target: pick-up to placement, in a trial without a release;
    - pickup-to-pass: pick-up to the release, when the other actor picked the disc up next;
    - pass-to-rest: that release to the offset of the passer's movement back to rest (it
      must reach rest before its next event);
    - rest-to-receive: the onset of the receiver's movement from rest to the receive;
    - receive-to-target: receive to placement.

    A trial with a drop (a release not followed by the other actor's pick-up) yields only
    its rest-to-pickup; its other subtasks are listed as skipped.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        Frames (points ``hand_A``, ``hand_B``), blocks (who stood where) and geometry.
    events : pandas.DataFrame, optional
        Trial events (the trials schema's event columns; absent ones count as missing).
        Default: the dataset's logged events when its trials have any, else
        :func:`derive_events`.
    thresholds : EventThresholds, optional
        Default ``EventThresholds.from_geometry(dataset.geometry)`` (only
        ``rest_radius_m`` is used here).
    onset_fraction : float
        Onset/offset threshold as a fraction of peak speed (default 0.05).

    Returns
    -------
    SubtaskSegments

    Raises
    ------
    InputError
        If the events lack the trial key, ``pickup_side`` or ``pickup_time`` (other event
        columns may be absent: those events did not happen), or ``onset_fraction`` is not
        in (0, 1).
    NotIdentifiableError
        If events must be derived and the frames have no disc.

    References
    ----------
    Lamb et al., section 2.2.2 (the fourteen subtask trajectories, seven per side).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> res = subtask_segments(ds)
    >>> res.segments["subtask"].value_counts().to_dict()
    {'rest-to-pickup': 12, 'pickup-to-target': 12}
    """
    require_dataset(dataset, "subtask_segments: dataset")
    if not (is_finite_number(onset_fraction) and 0 < onset_fraction < 1):
        raise InputError(f"onset_fraction must be in (0, 1), got {onset_fraction!r}")
    th = thresholds or EventThresholds.from_geometry(dataset.geometry)
    source = "given"
    if events is None:
        logged = dataset.trials
        if "pickup_side" in logged.columns and logged["pickup_side"].notna().any():
            events, source = logged, "logged"
        else:
            events, source = derive_events(dataset, thresholds=th), "derived"
    keys = trial_keys()
    require_columns(events, "events", [*keys, "pickup_side", "pickup_time"])
    optional = ["passed", "release_time", "receive_side", "receive_time", "place_side"]
    ev = pd.DataFrame(key_tuples(events), columns=keys)
    for col in ["pickup_side", "pickup_time", *optional, "place_time"]:
        # absent event columns are events that did not happen (or were not logged)
        ev[col] = events[col].to_numpy() if col in events.columns else None
    ev["dropped"] = (
        events["dropped"].to_numpy(dtype=bool)
        if "dropped" in events.columns
        else (ev["release_time"].notna() & ~ev["passed"].fillna(False).astype(bool)).to_numpy()
    )
    actors = _actors(dataset.blocks)
    frames = dataset.frames
    hands = frames[_text(frames["point"]).isin([f"hand_{s}" for s in SIDES]).to_numpy()]
    hands = hands.assign(point=_text(hands["point"]), session_id=_text(hands["session_id"]))
    by_block = dict(list(hands.groupby(["session_id", "block"], sort=False, observed=True)))
    segments: list[pd.DataFrame] = []
    skipped: list[dict[str, Any]] = []
    for (session, block), block_ev in ev.groupby(["session_id", "block"], sort=True):
        block_frames = by_block.get((session, int(block)))
        tracks = {}
        for side in SIDES:
            part = (
                None
                if block_frames is None
                else block_frames[block_frames["point"] == f"hand_{side}"]
            )
            if part is not None and len(part):
                tracks[side] = _HandTrack(
                    part, dataset.geometry.rest(side), th.rest_radius_m, onset_fraction
                )
        out = _Block(session, int(block), tracks, actors, segments, skipped)
        out.run(block_ev.sort_values("trial", kind="stable").reset_index(drop=True))
    seg = (
        pd.concat(segments, ignore_index=True)
        if segments
        else pd.DataFrame([], columns=list(SEGMENT_COLUMNS))
    )
    seg = seg.sort_values(["session_id", "block", "trial", "t_start"], kind="stable")
    return SubtaskSegments(
        segments=seg.reset_index(drop=True),
        skipped=pd.DataFrame(skipped, columns=list(SKIPPED_COLUMNS)),
        events_source=source,
    )


def _text(column: pd.Series) -> pd.Series:
    """A column as text; a categorical one stays categorical (its categories become text)
    rather than turning millions of frame rows into string objects."""
    if isinstance(column.dtype, pd.CategoricalDtype):
        return column.cat.rename_categories(column.cat.categories.astype(str))
    return column.astype(str)


def _actors(blocks: pd.DataFrame) -> dict[tuple[str, int, str], str]:
    require_columns(blocks, "blocks", ["session_id", "block", "actor_A", "actor_B"])
    out = {}
    for row in blocks.itertuples(index=False):
        for side in SIDES:
            out[(str(row.session_id), int(row.block), side)] = str(getattr(row, f"actor_{side}"))
    return out


class _Block:
    """Segments of one block; appends a table of them to the shared ``segments`` list and
    rows to the shared ``skipped`` list."""

    def __init__(
        self,
        session: str,
        block: int,
        tracks: dict[str, _HandTrack],
        actors: dict[tuple[str, int, str], str],
        segments: list[pd.DataFrame],
        skipped: list[dict[str, Any]],
    ) -> None:
        self.session, self.block, self.tracks, self.actors = session, block, tracks, actors
        self.segments, self.skipped = segments, skipped
        self.found: list[tuple[int, str, str, float, float]] = []

    def run(self, ev: pd.DataFrame) -> None:
        self.timeline = _timeline(ev)
        previous: dict[str, Any] | None = None
        for row in ev.to_dict("records"):
            if isinstance(row["pickup_side"], str):
                self._trial(row, previous)
            previous = row
        if self.found:
            self.segments.append(self._table())

    def _add(self, trial: int, side: str, subtask: str, t0: float, t1: float) -> None:
        self.found.append((trial, side, subtask, t0, t1))

    def _table(self) -> pd.DataFrame:
        """The block's segments, the hand positions at both ends interpolated per side."""
        trial, side, subtask, t0, t1 = (np.asarray(c) for c in zip(*self.found, strict=True))
        t0, t1 = t0.astype(np.float64), t1.astype(np.float64)
        ends = np.full((t0.size, 4), np.nan)
        for name in np.unique(side):
            here = side == name
            x0, y0 = self.tracks[name].positions(trial[here], t0[here])
            x1, y1 = self.tracks[name].positions(trial[here], t1[here])
            ends[here] = np.column_stack([x0, y0, x1, y1])
        return pd.DataFrame(
            {
                "session_id": self.session,
                "block": self.block,
                "trial": trial.astype(np.int64),
                "side": side.astype(object),
                "participant_id": [self.actors.get((self.session, self.block, s)) for s in side],
                "subtask": subtask.astype(object),
                "t_start": t0,
                "t_end": t1,
                "duration_s": t1 - t0,
                "x_start": ends[:, 0],
                "y_start": ends[:, 1],
                "x_end": ends[:, 2],
                "y_end": ends[:, 3],
                "distance_m": np.hypot(ends[:, 2] - ends[:, 0], ends[:, 3] - ends[:, 1]),
            },
            columns=list(SEGMENT_COLUMNS),
        )

    def _skip(self, trial: int, side: str, subtask: str, reason: str) -> None:
        self.skipped.append(
            {
                "session_id": self.session,
                "block": self.block,
                "trial": trial,
                "side": side,
                "subtask": subtask,
                "reason": reason,
            }
        )

    def _trial(self, row: dict[str, Any], previous: dict[str, Any] | None) -> None:
        trial, picker = int(row["trial"]), row["pickup_side"]
        t_pick = float(row["pickup_time"])
        placed = _finite(row["place_time"])
        passed = bool(row["passed"]) if not pd.isna(row["passed"]) else False
        if picker not in self.tracks:
            for name in _planned(row):
                self._skip(trial, picker, name, f"no hand_{picker} frames in this block")
            return
        self._approach(trial, picker, t_pick, previous)
        if row["dropped"]:
            for name in _planned(row)[1:]:
                self._skip(trial, picker, name, "trial has a drop (a release not passed on)")
            return
        if not passed:
            if placed and row["place_side"] == picker:
                self._add(trial, picker, "pickup-to-target", t_pick, float(row["place_time"]))
            else:
                self._skip(trial, picker, "pickup-to-target", "disc not placed (timeout)")
            return
        receiver, t_release = row["receive_side"], float(row["release_time"])
        t_receive = float(row["receive_time"])
        self._add(trial, picker, "pickup-to-pass", t_pick, t_release)
        back = self.tracks[picker].arrival(trial, t_release, self._next_event(picker, t_release))
        if back is None:
            self._skip(trial, picker, "pass-to-rest", "hand not back at rest before its next event")
        else:
            self._add(trial, picker, "pass-to-rest", t_release, back)
        if receiver not in self.tracks:
            for name in ("rest-to-receive", "receive-to-target"):
                self._skip(trial, receiver, name, f"no hand_{receiver} frames in this block")
            return
        start = self.tracks[receiver].departure(
            trial, t_receive, self._previous_event(receiver, t_receive)
        )
        if start is None:
            self._skip(trial, receiver, "rest-to-receive", "hand not at rest before the receive")
        else:
            self._add(trial, receiver, "rest-to-receive", start, t_receive)
        if placed and row["place_side"] == receiver:
            self._add(trial, receiver, "receive-to-target", t_receive, float(row["place_time"]))
        else:
            self._skip(trial, receiver, "receive-to-target", "disc not placed by the receiver")

    def _approach(
        self, trial: int, side: str, t_pick: float, previous: dict[str, Any] | None
    ) -> None:
        track = self.tracks[side]
        start = track.departure(trial, t_pick, self._previous_event(side, t_pick))
        if start is not None:
            self._add(trial, side, "rest-to-pickup", start, t_pick)
            return
        after_own_place = (
            previous is not None
            and previous["place_side"] == side
            and _finite(previous["place_time"])
            and track.block_clock
        )
        if after_own_place:
            self._add(trial, side, "target-to-pickup", float(previous["place_time"]), t_pick)
        else:
            self._skip(trial, side, "rest-to-pickup", "hand not at rest before the pick-up")

    def _previous_event(self, side: str, t: float) -> float:
        times = self.timeline.get(side, np.empty(0))
        i = int(np.searchsorted(times, t, side="left")) - 1
        return float(times[i]) if i >= 0 and self.tracks[side].block_clock else -np.inf

    def _next_event(self, side: str, t: float) -> float:
        times = self.timeline.get(side, np.empty(0))
        i = int(np.searchsorted(times, t, side="right"))
        return float(times[i]) if i < times.size and self.tracks[side].block_clock else np.inf


def _timeline(ev: pd.DataFrame) -> dict[str, np.ndarray]:
    """Sorted event times of each side over the block (pick-up, release, receive, place)."""
    pairs = (
        ("pickup_side", "pickup_time"),
        ("pickup_side", "release_time"),
        ("receive_side", "receive_time"),
        ("place_side", "place_time"),
    )
    out: dict[str, list[float]] = {s: [] for s in SIDES}
    for side_col, time_col in pairs:
        for side, t in zip(ev[side_col], ev[time_col], strict=True):
            if isinstance(side, str) and side in out and _finite(t):
                out[side].append(float(t))
    return {s: np.unique(np.asarray(v, dtype="float64")) for s, v in out.items()}


def _planned(row: dict[str, Any]) -> list[str]:
    """The subtasks a trial's events imply, approach first."""
    passed = bool(row["passed"]) if not pd.isna(row["passed"]) else False
    if passed:
        return ["rest-to-pickup", "pickup-to-pass", "pass-to-rest"]
    return ["rest-to-pickup", "pickup-to-target"]


def _finite(value: Any) -> bool:
    try:
        return bool(np.isfinite(float(value)))
    except (TypeError, ValueError):
        return False
