"""Cut every human hand's frames into movements from standstill to standstill, with goals.

The estimators of :mod:`papa_analysis.fit.movement` need, for each movement, the samples
of the hand in the table plane and the point the hand was steering to (the goal of
equations 1-2). A movement is a maximal run of sampling intervals over which the hand
moves faster than :data:`STILL_SPEED_MPS`. Its goal is

- ``"disc"``: the disc, when the movement ends in this hand's pick-up (or receive) of it —
  the disc's own position, known exactly, where the hand stops on contact;
- ``"target"``: when the movement ends in this hand's placement of the disc, the point that
  puts the disc on the centre of its target: the target minus the disc's offset from the
  hand while held (the model's hand steers there, and a human aims the disc at the target),
  known exactly;
- ``"arrival"``: otherwise (pass point, rest), the point one arrival tolerance beyond where
  the hand stopped, along its last direction of motion: the model's hand stops as soon as it
  is within that tolerance of its goal. This goal is off by several millimetres (more when
  the hand circled it), so its users leave out the last part of such movements.

A movement also records the trial event that may have started it (the disc's appearance
or the coactor's release, with the hand still since then), for the reaction delay, and who
the coactor was and how far the coactor's hand was from this movement's goal at that event
(to tell a clear-cut decision to move from a close call).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.events.pickups import derive_events
from papa_analysis.geometry import SIDES

#: A hand moving slower than this over a sampling interval is standing still (m/s).
STILL_SPEED_MPS: float = 1e-3
#: Fewest samples a movement needs to be used.
MIN_SAMPLES: int = 10
#: A movement ends at a pick-up or receive when the event lies within this many sampling
#: intervals of its last sample.
EVENT_SLACK: float = 2.5

MOVEMENT_COLUMNS: tuple[str, ...] = (
    "participant_id",
    "session_id",
    "block",
    "side",
    "movement",
    "goal_kind",
    "goal_x",
    "goal_y",
    "t_start",
    "t_end",
    "event_time",
    "coactor_id",
    "coactor_distance",
    "start",
    "stop",
)


@dataclass(frozen=True)
class Movements:
    """Every usable movement of the fitted participants.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per movement (:data:`MOVEMENT_COLUMNS`): who, where, ``goal_kind``
        (``"disc"``, ``"target"`` or ``"arrival"``), the goal ``goal_x, goal_y`` (m),
        ``t_start`` (last still sample) and ``t_end`` (first still sample), ``event_time``
        (the trial event that may have triggered it, NaN if none), ``coactor_id`` (the
        actor on the other side), ``coactor_distance`` (m: the coactor's hand's distance
        from the goal at ``event_time``, NaN without an event or a tracked coactor hand)
        and its samples ``start:stop`` in the arrays below.
    t, x, y : numpy.ndarray
        Concatenated samples of all movements (s, m).
    """

    table: pd.DataFrame
    t: np.ndarray
    x: np.ndarray
    y: np.ndarray

    def samples(self, row: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """Times and positions of movement ``row`` (a position in ``table``)."""
        lo, hi = int(self.table["start"].iat[row]), int(self.table["stop"].iat[row])
        return self.t[lo:hi], self.x[lo:hi], self.y[lo:hi]


def trial_events(dataset: object) -> pd.DataFrame:
    """The dataset's logged trial events, or events derived from its frames."""
    trials = dataset.trials
    if "pickup_side" in trials.columns and trials["pickup_side"].notna().any():
        return trials
    return derive_events(dataset)


@dataclass(frozen=True)
class _Events:
    """A block's trial events as arrays, read once for all of its movements."""

    side: dict[str, np.ndarray]  # side columns present: "A", "B" or None
    time: dict[str, np.ndarray]  # time columns present, NaN where missing
    color: np.ndarray | None

    @classmethod
    def of(cls, ev: pd.DataFrame) -> _Events:
        sides = ("pickup_side", "receive_side", "place_side")
        times = ("appear_time", "pickup_time", "receive_time", "place_time", "release_time")
        return cls(
            {
                c: ev[c].astype("string").to_numpy(dtype=object, na_value=None)
                for c in sides
                if c in ev.columns
            },
            {c: ev[c].to_numpy(dtype=float, na_value=np.nan) for c in times if c in ev.columns},
            ev["color"].to_numpy(dtype=object) if "color" in ev.columns else None,
        )


def hand_movements(
    dataset: object, participants: list[str], arrival_tolerance_m: float
) -> Movements:
    """Cut the hands of ``participants`` into movements (see the module's description).

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        Frames with points ``hand_A``/``hand_B`` (and ``disc``), blocks and trials.
    participants : list of str
        Whose hands to cut.
    arrival_tolerance_m : float
        The model's arrival tolerance (m), which places an ``"arrival"`` goal.

    Returns
    -------
    Movements
    """
    events = trial_events(dataset)
    missing = [c for c in ("color", "appear_time") if c not in events.columns]
    if missing:
        # events derived from the frames carry neither colours nor appearance times: take
        # them from the trials
        keys = ["session_id", "block", "trial"]
        extra = dataset.trials[[*keys, *missing]].astype({"session_id": "string"})
        events = events.astype({"session_id": "string"}).merge(extra, on=keys, how="left")
    targets = dataset.geometry.targets
    frames = dataset.frames
    point = frames["point"].astype("string")
    frames = frames.assign(point=point, session_id=frames["session_id"].astype("string"))
    by_block = dict(list(frames.groupby(["session_id", "block"], sort=True, observed=True)))
    ev_by_block = dict(
        list(
            events.assign(session_id=events["session_id"].astype("string")).groupby(
                ["session_id", "block"], sort=True
            )
        )
    )
    wanted = set(participants)
    rows: list[dict] = []
    parts: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = []
    n = 0
    for blk in dataset.blocks.itertuples(index=False):
        key = (str(blk.session_id), int(blk.block))
        fr = by_block.get(key)
        block_events = ev_by_block.get(key)
        if fr is None or block_events is None:
            continue
        ev = _Events.of(block_events)
        disc = _track(fr[fr["point"] == "disc"])
        hands = {side: _track(fr[fr["point"] == f"hand_{side}"]) for side in SIDES}
        for side in SIDES:
            pid = str(getattr(blk, f"actor_{side}"))
            if pid not in wanted:
                continue
            other = SIDES[1 - SIDES.index(side)]
            t, x, y = hands[side]
            for lo, hi, still_since in _runs(t, x, y):
                row = _describe(
                    t, x, y, lo, hi, side, ev, disc, targets, arrival_tolerance_m, still_since
                )
                row.update(
                    coactor_id=str(getattr(blk, f"actor_{other}")),
                    coactor_distance=_distance_at(
                        hands[other], row["event_time"], row["goal_x"], row["goal_y"]
                    ),
                    participant_id=pid,
                    session_id=key[0],
                    block=key[1],
                    side=side,
                    start=n,
                    stop=n + hi - lo,
                )
                rows.append(row)
                parts.append((t[lo:hi], x[lo:hi], y[lo:hi]))
                n += hi - lo
    table = pd.DataFrame(rows, columns=[c for c in MOVEMENT_COLUMNS if c != "movement"])
    table.insert(4, "movement", np.arange(len(table), dtype=np.int64))
    cat = (lambda k: np.concatenate([p[k] for p in parts])) if parts else (lambda k: np.empty(0))
    return Movements(table=table, t=cat(0), x=cat(1), y=cat(2))


def _track(part: pd.DataFrame) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    part = part.sort_values("time", kind="stable")
    t = part["time"].to_numpy(dtype=float)
    x = part["x"].to_numpy(dtype=float, na_value=np.nan)
    y = part["y"].to_numpy(dtype=float, na_value=np.nan)
    ok = np.isfinite(t) & np.isfinite(x) & np.isfinite(y)
    return t[ok], x[ok], y[ok]


def _runs(t: np.ndarray, x: np.ndarray, y: np.ndarray) -> list[tuple[int, int, float]]:
    """The movements' sample ranges ``[lo, hi)`` (still sample, moving ones, still sample)
    and the time since when the hand had stood still before each."""
    if t.size < 2:
        return []
    dt = np.diff(t)
    period = float(np.median(dt))
    with np.errstate(divide="ignore", invalid="ignore"):
        speed = np.hypot(np.diff(x), np.diff(y)) / dt
    # a gap in the samples (e.g. between trials of a logger restarting its clock) ends a run
    moving = (speed > STILL_SPEED_MPS) & (dt > 0) & (dt < 3.0 * period)
    edges = np.diff(np.r_[0, moving.astype(np.int8), 0])
    starts, ends = np.flatnonzero(edges == 1), np.flatnonzero(edges == -1)
    runs = []
    still_since = float(t[0])
    for a, b in zip(starts, ends, strict=True):
        # interval a is the first moving one: sample a is the last still sample, b the first
        # still one; a run touching the ends of the track did not start or stop still
        if a > 0 and b < t.size - 1 and b + 1 - a >= MIN_SAMPLES:
            runs.append((int(a), int(b) + 1, still_since))
        still_since = float(t[b])
    return runs


def _describe(
    t: np.ndarray,
    x: np.ndarray,
    y: np.ndarray,
    lo: int,
    hi: int,
    side: str,
    ev: _Events,
    disc: tuple[np.ndarray, np.ndarray, np.ndarray],
    targets: dict[str, tuple[float, float]],
    tolerance: float,
    still_since: float,
) -> dict:
    t_start, t_end = float(t[lo]), float(t[hi - 1])
    slack = EVENT_SLACK * float(np.median(np.diff(t[lo:hi])))
    ends_at_disc = False
    for side_col, time_col in (("pickup_side", "pickup_time"), ("receive_side", "receive_time")):
        ends_at_disc |= _ends_at(ev, side_col, time_col, side, t_end, slack).size > 0
    placed = _ends_at(ev, "place_side", "place_time", side, t_end, slack)
    color = None
    if placed.size and ev.color is not None:
        value = ev.color[int(placed[0])]
        color = value if isinstance(value, str) and value in targets else None
    if ends_at_disc and disc[0].size:
        gx = float(np.interp(t_end, disc[0], disc[1]))
        gy = float(np.interp(t_end, disc[0], disc[2]))
        kind = "disc"
    elif color is not None and disc[0].size:
        # the disc's offset from the hand halfway through the carry (after the placement the
        # disc stays where it touched the target while the hand may still move)
        mid = (lo + hi - 1) // 2
        ox = float(np.interp(t[mid], disc[0], disc[1])) - x[mid]
        oy = float(np.interp(t[mid], disc[0], disc[2])) - y[mid]
        gx, gy = targets[color][0] - ox, targets[color][1] - oy
        kind = "target"
    else:
        ux, uy = x[hi - 1] - x[hi - 2], y[hi - 1] - y[hi - 2]
        norm = float(np.hypot(ux, uy))
        gx = float(x[hi - 1] + tolerance * ux / norm)
        gy = float(y[hi - 1] + tolerance * uy / norm)
        kind = "arrival"
    return {
        "goal_kind": kind,
        "goal_x": gx,
        "goal_y": gy,
        "t_start": t_start,
        "t_end": t_end,
        "event_time": _trigger(float(t[lo + 1]), still_since, side, ev),
    }


def _distance_at(
    track: tuple[np.ndarray, np.ndarray, np.ndarray], time: float, gx: float, gy: float
) -> float:
    """Distance of a tracked hand from ``(gx, gy)`` at ``time`` (NaN if unknown)."""
    t, x, y = track
    if not np.isfinite(time) or t.size == 0 or not t[0] <= time <= t[-1]:
        return float("nan")
    return float(np.hypot(np.interp(time, t, x) - gx, np.interp(time, t, y) - gy))


def _ends_at(
    ev: _Events, side_col: str, time_col: str, side: str, t_end: float, slack: float
) -> np.ndarray:
    """Rows of ``ev`` whose event of this side lies within ``slack`` of ``t_end``."""
    if side_col not in ev.side or time_col not in ev.time:
        return np.empty(0, dtype=np.int64)
    mine = ev.side[side_col] == side
    return np.flatnonzero(mine & (np.abs(ev.time[time_col] - t_end) <= slack))


def _trigger(t_onset: float, still_since: float, side: str, ev: _Events) -> float:
    """The latest disc appearance or coactor release while the hand stood still before
    ``t_onset``, else NaN."""
    candidates = [ev.time["appear_time"]]
    if "release_time" in ev.time and "pickup_side" in ev.side:
        other = ev.side["pickup_side"] != side
        candidates.append(np.where(other, ev.time["release_time"], np.nan))
    times = np.concatenate(candidates)
    ok = np.isfinite(times) & (times >= still_since) & (times <= t_onset)
    return float(times[ok].max()) if ok.any() else float("nan")
