"""Trial events from frames alone: pick-up, release, pass, receive, placement, drops.

The task's mechanics (paper, section 2.1.3) decide what the frames mean: a hand sphere that
touches the disc picks it up and the disc then moves with it; lifting the hand away from the
table releases it; a pass is a release by one actor followed by a pick-up by the other; the
trial ends when the disc reaches the target of its colour. ``docs/events.md`` lists every
threshold and how it follows from the dataset's geometry.
"""

from __future__ import annotations

import itertools
from typing import Any, Literal

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.events._tracks import (
    CODE_SIDE,
    FrameTracks,
    TrialTracks,
    align,
    key_tuples,
    trial_keys,
)
from papa_analysis.events.thresholds import EventThresholds
from papa_analysis.geometry import TaskGeometry
from papa_analysis.inputs import require_columns, require_dataset
from papa_analysis.schema import table_schema

HolderSource = Literal["auto", "logged", "derived"]
PickupRule = Literal["contact", "motion"]

#: Columns :func:`derive_trial_events` adds beyond the trials schema's event columns.
EXTRA_COLUMNS = ("n_pickups", "n_releases", "dropped", "holder_source", "note")


def event_columns() -> list[str]:
    """The trials table's event columns (``"role": "event"`` in the schema), in schema order.

    Returns
    -------
    list of str
        Column names, read from ``data_schema/trials.json``.

    Examples
    --------
    >>> event_columns()[:3]
    ['outcome', 'pickup_side', 'pickup_time']
    """
    return [f.name for f in table_schema("trials").fields if f.role == "event"]


def derive_events(
    dataset: Any,
    *,
    thresholds: EventThresholds | None = None,
    holder: HolderSource = "auto",
    pickup_rule: PickupRule = "contact",
) -> pd.DataFrame:
    """Derive every trial's events from a dataset's frames (see :func:`derive_trial_events`).

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The dataset; its ``meta.geometry`` and ``meta.nominal_rate_hz`` are used.
    thresholds : EventThresholds, optional
        Default ``EventThresholds.from_geometry(dataset.geometry)``.
    holder : {"auto", "logged", "derived"}
        Where the disc's holder comes from (see :func:`derive_trial_events`).
    pickup_rule : {"contact", "motion"}
        When a derived pick-up happens (see :func:`derive_trial_events`).

    Returns
    -------
    pandas.DataFrame
        As :func:`derive_trial_events`.

    Raises
    ------
    NotIdentifiableError
        If the frames have no ``disc`` point.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> ev = derive_events(ds)
    >>> ev[["pickup_side", "outcome"]].iloc[0].tolist()
    ['A', 'placed']
    """
    require_dataset(dataset, "derive_events: dataset")
    return derive_trial_events(
        dataset.frames,
        dataset.trials,
        dataset.geometry,
        thresholds=thresholds,
        holder=holder,
        pickup_rule=pickup_rule,
        nominal_rate_hz=dataset.meta.nominal_rate_hz,
    )


def derive_trial_events(
    frames: pd.DataFrame,
    trials: pd.DataFrame,
    geometry: TaskGeometry,
    *,
    thresholds: EventThresholds | None = None,
    holder: HolderSource = "auto",
    pickup_rule: PickupRule = "contact",
    nominal_rate_hz: float = 70.0,
) -> pd.DataFrame:
    """Derive pick-up, release, pass, receive and placement of each trial from its frames.

    Only disc samples at or after the trial's ``appear_time`` are used. A *hold* is a run of
    disc samples with the same holder. The holder is the logger's ``frames.holder`` (read
    from the disc's rows, else from any point's rows at the same time) or, when there is
    none, derived from co-movement: a hand touches the disc (hand-centre to disc-centre
    distance in the table plane <= ``contact_distance_m``, the hand no higher than
    ``lift_height_m``) and the disc moves more than ``move_threshold_m`` while the touch
    lasts. The pick-up is the touch's first sample (``pickup_rule="contact"``, the task's
    definition) or its last sample with the disc still where it lay (``"motion"``, for
    loggers that attach the disc only when the hand arrives on it); a touch already in
    progress when the disc became free (a receiver's hand resting where the disc was
    released, or a disc appearing under a hand) has no moment of contact and always uses
    the second rule. The hold ends when the
    hand is lifted, or, when the touch ends without a lift, at the first sample from which
    the disc stays still. A tracking drop-out neither starts nor ends a touch. Only one
    actor holds the disc at a time; if both start touching at the same sample, the hand
    whose displacement the disc follows wins. Placement is the first sample, after the
    first pick-up, with the disc centre within ``place_radius_m`` of its target. A trial
    whose colour is empty (a log that does not name the target, e.g. a motion-capture
    export) still gets its holds; its target is the one the disc ends the trial on (within
    ``place_radius_m`` of its last position: a disc carried over another target does not
    stay there), or none (``outcome`` "timeout"), and ``note`` says so.

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames table (``session_id, block, trial, time, point, x, y, z``, optional
        ``holder``); points ``disc``, ``hand_A``, ``hand_B`` are used.
    trials : pandas.DataFrame
        Trials table; ``color`` (the target; may be empty, see above) and ``appear_time``
        are used.
    geometry : TaskGeometry
        Target positions and the default thresholds.
    thresholds : EventThresholds, optional
        Default ``EventThresholds.from_geometry(geometry)``.
    holder : {"auto", "logged", "derived"}
        ``"logged"`` uses ``frames.holder`` (an error if it is empty), ``"derived"`` ignores
        it, ``"auto"`` uses it when any row has a holder.
    pickup_rule : {"contact", "motion"}
        Derived pick-up at first touch or when the disc starts to move (see above).
    nominal_rate_hz : float
        Nominal sampling rate; hand samples are matched to disc samples within 1.5 periods.

    Returns
    -------
    pandas.DataFrame
        One row per row of ``trials``, in its order: ``session_id, block, trial``, then the
        trials schema's event columns — ``outcome`` ("placed", or "timeout" when the disc
        never reached its target), ``pickup_side``/``pickup_time`` (first hold),
        ``passed`` (the first release was followed by a pick-up by the other actor),
        ``release_time``/``release_x``/``release_y`` (end of the first hold before placement
        and the disc's position there), ``receive_side``/``receive_time`` (the next hold
        after the first release, by either actor), ``place_side``/``place_time`` — and
        ``n_pickups`` (holds before placement), ``n_releases`` (holds ended before placement
        or the trial's end), ``dropped`` (a release not followed by the other actor's
        pick-up: a drop, a re-grasp or a disc left lying), ``holder_source`` ("logged" or
        "derived") and ``note`` (why a trial has no events, or how its placement was found
        without a logged colour; else empty).

    Raises
    ------
    InputError
        If a table lacks a needed column, ``holder`` or ``pickup_rule`` is not a known
        choice, or ``"logged"`` is asked for frames without holders.
    NotIdentifiableError
        If the frames have no ``disc`` point: pick-ups, passes and placements then cannot
        be derived (use :func:`papa_analysis.events.movement_segments` for hand movements).

    References
    ----------
    Lamb et al., "A hierarchical behavioral dynamic approach for naturally adaptive
    human-agent pick-and-place interactions", section 2.1.3 (task mechanics).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> ev = derive_trial_events(ds.frames, ds.trials, ds.geometry, holder="derived")
    >>> bool((ev["pickup_side"] == ds.trials["pickup_side"]).all())
    True
    """
    keys = trial_keys()
    require_columns(trials, "trials", [*keys, "color"])
    if not isinstance(frames, pd.DataFrame) or frames.empty:
        raise InputError("frames is empty: events are derived from the frames of each trial")
    if holder not in ("auto", "logged", "derived"):
        raise InputError(f"holder must be 'auto', 'logged' or 'derived', got {holder!r}")
    if pickup_rule not in ("contact", "motion"):
        raise InputError(f"pickup_rule must be 'contact' or 'motion', got {pickup_rule!r}")
    if not (np.isfinite(nominal_rate_hz) and nominal_rate_hz > 0):
        raise InputError(f"nominal_rate_hz must be a positive number, got {nominal_rate_hz!r}")
    th = thresholds if thresholds is not None else EventThresholds.from_geometry(geometry)
    tracks = FrameTracks(frames)
    if "disc" not in tracks.point_names:
        raise NotIdentifiableError(
            "frames have no 'disc' point: pick-ups, passes and placements cannot be derived "
            "without a tracked disc (hand movements can still be segmented with "
            "papa_analysis.events.movement_segments)"
        )
    if holder == "logged" and not tracks.has_holder:
        raise InputError(
            "holder='logged' but frames.holder is empty in every row; use holder='derived'"
        )
    use_logged = holder == "logged" or (holder == "auto" and tracks.has_holder)
    source = "logged" if use_logged else "derived"
    position = {key: i for i, key in enumerate(tracks.key_tuples)}
    appear = (
        trials["appear_time"].to_numpy(dtype="float64", na_value=np.nan)
        if "appear_time" in trials.columns
        else np.full(len(trials), np.nan)
    )
    colors = trials["color"].astype(object).to_numpy()
    max_dt = 1.5 / nominal_rate_hz
    rows = []
    for r, key in enumerate(key_tuples(trials)):
        i = position.get(key)
        if i is None:
            rows.append(_empty("no frames for this trial"))
            continue
        color = colors[r]
        if pd.isna(color):
            # not logged (e.g. a motion-capture export): holds are still derived, and the
            # target is the one the disc ends the trial on (see _events_from_holder)
            target = None
        elif color in geometry.targets:
            target = geometry.target(color)
        else:
            rows.append(_empty(f"unknown target colour {color!r}"))
            continue
        event = _trial_events(
            tracks.trial(i), target, appear[r], th, use_logged, pickup_rule, max_dt, geometry
        )
        event["holder_source"] = source
        rows.append(event)
    out = pd.concat(
        [trials[keys].reset_index(drop=True), pd.DataFrame(rows, columns=_columns())], axis=1
    )
    return _typed(out)


def with_derived_events(
    dataset: Any,
    *,
    replace: bool = False,
    thresholds: EventThresholds | None = None,
    holder: HolderSource = "auto",
    pickup_rule: PickupRule = "contact",
) -> Any:
    """A copy of ``dataset`` whose trials carry derived events.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The dataset.
    replace : bool
        ``False`` fills only event columns that are absent or empty in every trial (logged
        values are never mixed with derived ones within a column); ``True`` replaces every
        event column by its derived value.
    thresholds, holder, pickup_rule
        As :func:`derive_trial_events`.

    Returns
    -------
    papa_analysis.io.Dataset
        The dataset with a new trials table (the schema's columns only).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> with_derived_events(ds, replace=True).trials["outcome"].tolist()[:2]
    ['placed', 'placed']
    """
    derived = derive_events(dataset, thresholds=thresholds, holder=holder, pickup_rule=pickup_rule)
    trials = dataset.trials.reset_index(drop=True).copy()
    for col in event_columns():
        empty = col not in trials.columns or trials[col].isna().all()
        if replace or empty:
            trials[col] = derived[col].to_numpy()
    order = [f for f in table_schema("trials").field_names if f in trials.columns]
    return dataset.with_tables(trials=trials[order])


def _columns() -> list[str]:
    return [*event_columns(), *EXTRA_COLUMNS]


def _empty(note: str) -> dict[str, Any]:
    row: dict[str, Any] = dict.fromkeys(_columns())
    row.update(n_pickups=0, n_releases=0, dropped=False, note=note)
    return row


def _typed(out: pd.DataFrame) -> pd.DataFrame:
    schema = table_schema("trials")
    for col in event_columns():
        kind = schema.field(col).type
        if kind == "number":
            out[col] = out[col].astype("float64")
        elif kind == "boolean":
            out[col] = out[col].astype("boolean")
        else:
            out[col] = out[col].astype(object).where(out[col].notna(), None)
    out["n_pickups"] = out["n_pickups"].astype("int64")
    out["n_releases"] = out["n_releases"].astype("int64")
    out["dropped"] = out["dropped"].astype(bool)
    out["note"] = out["note"].fillna("").astype(str)
    return out


def _trial_events(
    tt: TrialTracks,
    target: tuple[float, float] | None,
    appear_time: float,
    th: EventThresholds,
    use_logged: bool,
    pickup_rule: PickupRule,
    max_dt: float,
    geometry: TaskGeometry,
) -> dict[str, Any]:
    disc = tt.points.get("disc")
    if disc is None or not np.isfinite(disc.xyz[:, :2]).all(axis=1).any():
        return _empty("no disc samples in this trial")
    keep = disc.time >= appear_time if np.isfinite(appear_time) else np.ones(disc.size, bool)
    if not keep.any():
        return _empty("no disc samples at or after appear_time")
    t, xyz = disc.time[keep], disc.xyz[keep]
    if use_logged:
        codes = _logged_holder(tt, keep)
    else:
        codes = _derive_holder(t, xyz, tt, th, pickup_rule, max_dt)
    notes = []
    if target is None:
        # no colour logged: the target is the one the disc ends the trial on, if any (a
        # disc ending on no target did not reach its own, whichever that was)
        name = _final_target(xyz, geometry, th.place_radius_m)
        target = None if name is None else geometry.target(name)
        where = "no target" if name is None else f"the {name} target"
        notes.append(f"target colour not logged (trials.color is empty): the disc ends on {where}")
    row = _events_from_holder(t, xyz, codes, target, th.place_radius_m)
    moved = _travel(xyz)
    if not use_logged and row["pickup_side"] is None and moved > th.contact_distance_m:
        # no hold although the disc travelled: the usual cause is a hand point that sits
        # off the grasp point (a wrist or hand-back marker), farther from the disc at contact
        notes.append(
            f"the disc moved {moved:.2f} m but no hand came within contact_distance_m "
            f"({th.contact_distance_m:.3f} m) of it while it moved: if the hand point is "
            "off the grasp point, raise hand_radius_m in the geometry ([geometry] in a mapping)"
        )
    elif notes and row["outcome"] == "placed":
        notes.append("the placement is there")
    if notes:
        row["note"] = "; ".join(notes)
    return row


def _travel(disc: np.ndarray) -> float:
    """Largest distance (table plane) of the disc from where it was first seen."""
    ok = np.isfinite(disc[:, :2]).all(axis=1)
    if not ok.any():
        return 0.0
    xy = disc[ok, :2]
    return float(np.hypot(*(xy - xy[0]).T).max())


def _final_target(disc: np.ndarray, geometry: TaskGeometry, radius: float) -> str | None:
    """The target within ``radius`` of the disc's last valid position, if any.

    Only the end position counts: a disc carried over another target on its way does not
    stay there, and in the task the trial ends when the disc reaches its own target.
    """
    ok = np.flatnonzero(np.isfinite(disc[:, :2]).all(axis=1))
    if ok.size == 0:
        return None
    x, y = disc[ok[-1], :2]
    near = [
        (float(np.hypot(x - tx, y - ty)), name)
        for name, (tx, ty) in geometry.targets.items()
        if np.hypot(x - tx, y - ty) <= radius
    ]
    return min(near)[1] if near else None


def _logged_holder(tt: TrialTracks, keep: np.ndarray) -> np.ndarray:
    disc = tt.points["disc"]
    codes = disc.holder[keep].copy()
    if codes.any():
        return codes
    t = disc.time[keep]
    for track in tt.points.values():
        if not track.holder.any():
            continue
        pos = np.clip(np.searchsorted(track.time, t), 0, track.size - 1)
        same = track.time[pos] == t
        codes[same] = np.maximum(codes[same], track.holder[pos[same]])
    return codes


def _derive_holder(
    t: np.ndarray,
    disc: np.ndarray,
    tt: TrialTracks,
    th: EventThresholds,
    pickup_rule: PickupRule,
    max_dt: float,
) -> np.ndarray:
    """Holder code per disc sample (0 nobody, 1 A, 2 B) from touch and co-movement."""
    n = t.size
    hands, starts, ends = {}, {}, {}
    for code, side in CODE_SIDE.items():
        track = tt.points.get(f"hand_{side}")
        hands[code] = np.full((n, 3), np.nan) if track is None else align(track, t, max_dt)
        # hysteresis: a touch starts within the contact distance and lasts until the hand
        # is clearly away, so a disc held right at the contact distance does not flicker
        touch = _touching(hands[code], disc, th.contact_distance_m, th)
        keep = _touching(hands[code], disc, th.contact_distance_m + th.move_threshold_m, th)
        starts[code] = np.flatnonzero(touch & ~np.r_[False, touch[:-1]])
        ends[code] = np.flatnonzero(~keep)
    codes = np.zeros(n, dtype=np.int8)
    i = 0
    while i < n:
        found = [
            (hit, code)
            for code in CODE_SIDE
            if (hit := _next_touch(i, starts[code], ends[code], disc, th))
        ]
        if not found:
            break
        first = min(hit[0] for hit, _ in found)
        tied = [(hit, code) for hit, code in found if hit[0] == first]
        (_, end, moved), code = min(tied, key=lambda hc: _follow_error(hc, disc, hands))
        # a touch that began while the disc was not free (held by the other hand, or
        # before it appeared) has no moment of contact: the pick-up is when it moves
        fresh = bool(np.isin(first, starts[code])) and first > 0
        pickup = (
            first
            if pickup_rule == "contact" and fresh
            else _last_still(disc, first, moved, th.still_tolerance_m)
        )
        release = _release_index(disc, hands[code], pickup, end, th)
        codes[pickup:release] = code
        i = max(release, pickup + 1)
    return codes


def _touching(
    hand: np.ndarray, disc: np.ndarray, distance: float, th: EventThresholds
) -> np.ndarray:
    dist = np.hypot(hand[:, 0] - disc[:, 0], hand[:, 1] - disc[:, 1])
    state = np.where(np.isnan(dist), np.nan, (dist <= distance) & ~_lifted(hand, th))
    # a drop-out keeps the last known state: it neither starts nor ends a touch
    filled = pd.Series(state).ffill().fillna(0.0).to_numpy()
    return filled > 0.5


def _lifted(hand: np.ndarray, th: EventThresholds) -> np.ndarray:
    return np.nan_to_num(hand[:, 2], nan=-np.inf) > th.lift_height_m


def _next_touch(
    i: int, starts: np.ndarray, ends: np.ndarray, disc: np.ndarray, th: EventThresholds
) -> tuple[int, int, int] | None:
    """First touch at or after ``i`` during which the disc moves: (start, end, moved_at).

    ``starts`` are the samples where a touch begins; ``ends`` every sample where the hand
    is away from the disc (a touch lasts until the next of these).
    """
    n = disc.shape[0]
    j = i
    while True:
        # the touch in progress at j, or the next one to begin
        away = int(np.searchsorted(ends, j))
        if away < ends.size and ends[away] == j:
            nxt = int(np.searchsorted(starts, j))
            if nxt >= starts.size:
                return None
            j = int(starts[nxt])
            away = int(np.searchsorted(ends, j))
        end = int(ends[away]) if away < ends.size else n
        moved = np.hypot(disc[j:end, 0] - disc[j, 0], disc[j:end, 1] - disc[j, 1])
        hits = np.flatnonzero(moved > th.move_threshold_m)
        if hits.size:
            return j, end, j + int(hits[0])
        if end >= n:
            return None
        j = end


def _follow_error(
    hit_code: tuple[tuple[int, int, int], int], disc: np.ndarray, hands: dict[int, np.ndarray]
) -> float:
    """How far the disc's displacement differs from the hand's while it starts moving."""
    (j, _, k), code = hit_code
    hand = hands[code]
    value = float(np.hypot(*((disc[k, :2] - disc[j, :2]) - (hand[k, :2] - hand[j, :2]))))
    return value if np.isfinite(value) else np.inf


def _last_still(disc: np.ndarray, start: int, moved: int, tol: float) -> int:
    """Last sample in ``[start, moved)`` with the disc still where it lay at ``start``."""
    shift = np.hypot(disc[start:moved, 0] - disc[start, 0], disc[start:moved, 1] - disc[start, 1])
    return start + int(np.flatnonzero(~(shift > tol))[-1])


def _release_index(
    disc: np.ndarray, hand: np.ndarray, pickup: int, end: int, th: EventThresholds
) -> int:
    """First sample no longer held, for a touch of samples ``[pickup, end)``.

    A lifted hand releases at once (the task's gesture). A touch that ends because the hand
    moved away (e.g. logs without heights) released the disc where it came to rest: the
    first sample from which it stays still until the touch ends.
    """
    n = disc.shape[0]
    if end >= n or _lifted(hand[end : end + 1], th)[0]:
        return end
    valid = np.flatnonzero(np.isfinite(disc[pickup : end + 1, :2]).all(axis=1)) + pickup
    if valid.size == 0:
        return end
    moving = np.flatnonzero(
        np.hypot(*(disc[valid, :2] - disc[valid[-1], :2]).T) > th.still_tolerance_m
    )
    # the last valid sample is still by definition, so moving[-1] + 1 is a valid index
    return end if moving.size == 0 else int(valid[moving[-1] + 1])


def _events_from_holder(
    t: np.ndarray,
    disc: np.ndarray,
    codes: np.ndarray,
    target: tuple[float, float] | None,
    place_radius_m: float,
) -> dict[str, Any]:
    """Trial events from a holder code series (0 nobody, 1 A, 2 B) over disc samples
    (``target`` None: the disc was never placed)."""
    n = t.size
    change = np.flatnonzero(np.r_[True, codes[1:] != codes[:-1]])
    bounds = np.r_[change, n]
    holds = [(int(codes[s]), int(s), int(e)) for s, e in itertools.pairwise(bounds) if codes[s] > 0]
    row = _empty("")
    if not holds:
        row.update(outcome="timeout", passed=False)
        return row
    if target is None:
        near = np.zeros(n, dtype=bool)
    else:
        near = np.hypot(disc[:, 0] - target[0], disc[:, 1] - target[1]) <= place_radius_m
    placed_at = np.flatnonzero(near[holds[0][1] :])
    place = holds[0][1] + int(placed_at[0]) if placed_at.size else None
    limit = n if place is None else place
    holds = [(c, s, min(e, limit)) for c, s, e in holds if s < limit]
    if place is not None:
        # the disc can only travel to its target held: a hold that seems to end just
        # before (the disc slowing below the still tolerance) ended by placing it
        code, s, _ = holds[-1]
        holds[-1] = (code, s, limit)
    released = [h for h in holds if h[2] < limit]
    first_code, first_start, first_end = holds[0]
    row.update(
        outcome="timeout" if place is None else "placed",
        pickup_side=CODE_SIDE[first_code],
        pickup_time=float(t[first_start]),
        passed=False,
        n_pickups=len(holds),
        n_releases=len(released),
    )
    if first_end < limit:
        x, y = _position_at(disc, first_end)
        row.update(release_time=float(t[first_end]), release_x=x, release_y=y)
    if len(holds) > 1:
        row.update(receive_side=CODE_SIDE[holds[1][0]], receive_time=float(t[holds[1][1]]))
        row["passed"] = holds[1][0] != first_code
    row["dropped"] = any(
        k + 1 >= len(holds) or holds[k + 1][0] == code
        for k, (code, _, end) in enumerate(holds)
        if end < limit
    )
    if place is not None:
        code = int(codes[place]) or holds[-1][0]
        row.update(place_side=CODE_SIDE[code], place_time=float(t[place]))
    return row


def _position_at(disc: np.ndarray, i: int) -> tuple[float, float]:
    """Disc (x, y) at sample ``i``, or at the nearest earlier valid sample in a drop-out."""
    ok = np.flatnonzero(np.isfinite(disc[: i + 1, :2]).all(axis=1))
    if ok.size == 0:
        return float("nan"), float("nan")
    j = int(ok[-1])
    return float(disc[j, 0]), float(disc[j, 1])
