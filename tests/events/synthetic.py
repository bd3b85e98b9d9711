"""Synthetic pick-and-place blocks with Unity-like logger mechanics, for tests and benchmarks.

Hands follow minimum-jerk moves between planned waypoints, sampled at a jittered ~70 Hz with
tracker noise. A separate forward pass plays the task's rules the way a logger would: a hand
sphere that touches the disc (planar centre distance <= contact distance, hand not lifted)
parents it with the offset it had at contact; lifting the hand above the lift height drops
it; the disc is placed when its centre comes within the place radius of its target. The
events the forward pass records are the "logged" events, independent of
``papa_analysis.events``, which must recover them from the frames.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.geometry import TaskGeometry
from papa_analysis.io import Dataset, DatasetMeta

RATE = 70.0
TABLE_Z = 0.03  # hand-sphere centre height when resting on the table
LIFT_Z = 0.12
PLACE_RADIUS = 0.02  # the logger places a disc whose centre is this close to its target
APPROACH_GAP = 0.07  # the approach stops with the hand centre this far from the disc centre


def point_track(
    x: np.ndarray,
    time: np.ndarray,
    *,
    trial: int = 1,
    point: str = "hand_A",
    y: float = 0.2,
    z: float | np.ndarray = 0.0,
) -> pd.DataFrame:
    """Frames of one point of block 1 of session S1 moving along x (a hand-written track)."""
    return pd.DataFrame(
        {
            "session_id": "S1",
            "block": 1,
            "trial": trial,
            "time": np.asarray(time, dtype=float),
            "point": point,
            "x": np.asarray(x, dtype=float),
            "y": y,
            "z": z,
        }
    )


@dataclass(frozen=True)
class Scenario:
    """What happens in one trial.

    kind: direct, pass, drop (release and re-grasp by the picker), contest (both reach,
    the other backs off), no_pickup (timeout, nobody moves), hold_timeout (picked up and
    never placed).
    """

    kind: str
    picker: str = "A"
    color: str = "G"
    disc_y: float = 0.445


class _Hand:
    def __init__(self, start: tuple[float, float]) -> None:
        self.start = np.array([start[0], start[1], TABLE_Z])
        self.pos = self.start.copy()
        self.t = 0.0
        self.moves: list[tuple[float, float, np.ndarray, np.ndarray]] = []

    def move(self, to: np.ndarray, duration: float, start: float | None = None) -> float:
        t0 = self.t if start is None else max(self.t, start)
        self.moves.append((t0, t0 + duration, self.pos.copy(), np.asarray(to, float).copy()))
        self.pos, self.t = np.asarray(to, float).copy(), t0 + duration
        return self.t

    def wait_until(self, t: float) -> None:
        self.t = max(self.t, t)

    def at(self, times: np.ndarray) -> np.ndarray:
        out = np.tile(self.start, (times.size, 1))
        for t0, t1, p0, p1 in self.moves:
            tau = np.clip((times - t0) / (t1 - t0), 0.0, 1.0)[:, None]
            s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
            later = times >= t0
            out[later] = (p0 + (p1 - p0) * s)[later]
        return out


def _xyz(xy: np.ndarray, z: float = TABLE_Z) -> np.ndarray:
    return np.array([xy[0], xy[1], z])


def _duration(a: np.ndarray, b: np.ndarray, rng: np.random.Generator) -> float:
    return 0.45 + 0.45 * float(np.hypot(*(b[:2] - a[:2]))) + rng.uniform(0, 0.1)


def _approach(hand: _Hand, disc_xy: np.ndarray, start: float, rng: np.random.Generator) -> None:
    """Move to the disc's edge and stop there (contact happens near the end of the move)."""
    u = disc_xy - hand.pos[:2]
    u = u / np.hypot(*u)
    stop = _xyz(disc_xy - APPROACH_GAP * u)
    hand.move(stop, _duration(hand.pos, stop, rng), start=start)


def _carry(hand: _Hand, disc_xy: np.ndarray, goal_xy: np.ndarray, rng: np.random.Generator):
    """Carry so that the disc (held at its contact offset) ends at ``goal_xy``."""
    offset = disc_xy - hand.pos[:2]
    stop = _xyz(goal_xy - offset)
    hand.move(stop, _duration(hand.pos, stop, rng))


def _lift_and_rest(hand: _Hand, rest: tuple[float, float], rng: np.random.Generator) -> float:
    up = hand.pos.copy()
    up[2] = LIFT_Z
    release = hand.move(up, 0.15 + rng.uniform(0, 0.05))
    hand.move(_xyz(np.array(rest), LIFT_Z), _duration(hand.pos, _xyz(np.array(rest)), rng))
    hand.move(_xyz(np.array(rest)), 0.15)
    return release


def synthetic_block(
    scenarios: list[Scenario],
    *,
    geometry: TaskGeometry | None = None,
    session: str = "S01",
    block: int = 1,
    seed: int = 0,
    jitter: float = 0.25,
    noise_m: float = 0.0005,
) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Frames and logged trials of one block; see the module docstring.

    Returns ``(frames, trials)`` in the schema's columns (frames with ``holder``).
    """
    g = geometry or TaskGeometry()
    rng = np.random.default_rng(seed)
    hands = {"A": _Hand(g.rest("A")), "B": _Hand(g.rest("B"))}
    frames, trials = [], []
    clock = 0.5
    for number, sc in enumerate(scenarios, start=1):
        appear = clock
        disc0 = np.array([rng.uniform(*g.appearance_x_m), sc.disc_y])
        target = np.array(g.target(sc.color))
        p, o = sc.picker, "B" if sc.picker == "A" else "A"
        end = _plan(sc, hands, p, o, disc0, target, appear, g, rng)
        times = _sample_times(appear, end, rng, jitter)
        pos = {s: h.at(times) + rng.normal(0, noise_m, (times.size, 3)) for s, h in hands.items()}
        disc, holder, events = _mechanics(times, pos, disc0, target, g)
        for point, xyz in (("hand_A", pos["A"]), ("hand_B", pos["B"]), ("disc", disc)):
            frames.append(
                pd.DataFrame(
                    {
                        "session_id": session,
                        "block": block,
                        "trial": number,
                        "time": times,
                        "point": point,
                        "x": xyz[:, 0],
                        "y": xyz[:, 1],
                        "z": xyz[:, 2],
                        "holder": holder,
                    }
                )
            )
        trials.append(
            {
                "session_id": session,
                "block": block,
                "trial": number,
                "color": sc.color,
                "appear_time": appear,
                "disc_x": disc0[0],
                "disc_y": disc0[1],
                **events,
            }
        )
        clock = end + 0.3
        for h in hands.values():
            h.wait_until(clock)
    trials_df = pd.DataFrame(trials)
    trials_df["passed"] = trials_df["passed"].astype("boolean")
    return pd.concat(frames, ignore_index=True), trials_df


def synthetic_dataset(
    n_trials: int, *, seed: int = 0, kinds: tuple[str, ...] | None = None, sessions: int = 1
) -> Dataset:
    """A valid dataset of ``sessions`` sessions x 2 blocks of ``n_trials`` mixed trials."""
    rng = np.random.default_rng(seed)
    kinds = kinds or ("direct", "direct", "pass", "pass", "contest", "drop")
    frames, trials, blocks = [], [], []
    colors = list(TaskGeometry().targets)
    for s in range(1, sessions + 1):
        session = f"S{s:02d}"
        for block in (1, 2):
            scenarios = [
                Scenario(
                    kind=str(rng.choice(kinds)),
                    picker=str(rng.choice(["A", "B"])),
                    color=str(rng.choice(colors)),
                    disc_y=float(rng.uniform(0.32, 0.57)),
                )
                for _ in range(n_trials)
            ]
            f, t = synthetic_block(
                scenarios, session=session, block=block, seed=int(rng.integers(2**31))
            )
            frames.append(f)
            trials.append(t)
            a, b = f"P{2 * s - 1:02d}", f"P{2 * s:02d}"
            blocks.append((session, block, "experimental", *((a, b) if block == 1 else (b, a))))
    ids = sorted({x for row in blocks for x in row[3:]})
    participants = pd.DataFrame(
        {
            "participant_id": ids,
            "kind": "human",
            "height_m": 1.7,
            "arm_length_m": 0.7,
        }
    )
    return Dataset(
        participants=participants,
        sessions=pd.DataFrame(
            {"session_id": [f"S{s:02d}" for s in range(1, sessions + 1)], "condition": "HHI"}
        ),
        blocks=pd.DataFrame(blocks, columns=["session_id", "block", "phase", "actor_A", "actor_B"]),
        trials=pd.concat(trials, ignore_index=True),
        frames=pd.concat(frames, ignore_index=True),
        meta=DatasetMeta(name="synthetic", nominal_rate_hz=RATE),
    )


def _sample_times(t0: float, t1: float, rng: np.random.Generator, jitter: float) -> np.ndarray:
    n = int((t1 - t0) * RATE * 1.5) + 2
    steps = (1 + rng.uniform(-jitter, jitter, n)) / RATE
    times = t0 + np.r_[0.0, np.cumsum(steps)]
    return times[times <= t1]


def _plan(sc, hands, p, o, disc0, target, appear, g, rng) -> float:
    """Plan both hands' moves for one trial; return the trial's end time."""
    hp, ho = hands[p], hands[o]
    react = appear + 0.2 + rng.uniform(0, 0.15)
    if sc.kind == "no_pickup":
        return appear + 2.0
    if sc.kind == "contest":
        u = disc0 - ho.pos[:2]
        u = u / np.hypot(*u)
        ho.move(_xyz(disc0 - 0.2 * u), 0.5, start=react + 0.05)
        ho.move(_xyz(np.array(g.rest(o))), 0.5)
    _approach(hp, disc0, react, rng)
    if sc.kind in ("direct", "contest"):
        _carry(hp, disc0, target, rng)
        hp.wait_until(hp.t + 0.2)
        return _lift_and_rest(hp, g.rest(p), rng) + 0.2
    if sc.kind == "hold_timeout":
        _carry(hp, disc0, (disc0 + target) / 2, rng)
        return hp.t + 1.0
    if sc.kind == "drop":
        middle = disc0 + 0.4 * (target - disc0)
        _carry(hp, disc0, middle, rng)
        hp.wait_until(hp.t + 0.1)
        down = hp.pos.copy()
        up = down.copy()
        up[2] = LIFT_Z
        hp.move(up, 0.15)
        hp.move(down, 0.2, start=hp.t + 0.2)
        _carry(hp, middle, target, rng)
        hp.wait_until(hp.t + 0.2)
        return _lift_and_rest(hp, g.rest(p), rng) + 0.2
    # pass: release near the receiver's rest, towards the table's middle
    rest_o = np.array(g.rest(o))
    toward = np.sign(g.table_width_m / 2 - rest_o[1])
    spot = rest_o + np.array([rng.uniform(-0.25, -0.1), toward * rng.uniform(0.08, 0.15)])
    _carry(hp, disc0, spot, rng)
    hp.wait_until(hp.t + 0.1 + rng.uniform(0, 0.1))
    release = _lift_and_rest(hp, g.rest(p), rng)
    ho.wait_until(release + 0.1 + rng.uniform(0, 0.1))
    _approach(ho, spot, ho.t, rng)
    _carry(ho, spot, target, rng)
    ho.wait_until(ho.t + 0.2)
    return _lift_and_rest(ho, g.rest(o), rng) + 0.2


def _mechanics(times, pos, disc0, target, g):
    """The logger's rules, sample by sample; returns disc xyz, holder and logged events."""
    contact, lift = g.contact_distance_m, g.lift_height_m
    n = times.size
    disc = np.zeros((n, 3))
    holder = np.full(n, None, dtype=object)
    here = disc0.astype(float).copy()
    held, offset, placed = None, None, False
    holds: list[tuple[str, float]] = []
    events = dict(
        outcome="timeout",
        pickup_side=None,
        pickup_time=np.nan,
        passed=False,
        release_time=np.nan,
        release_x=np.nan,
        release_y=np.nan,
        receive_side=None,
        receive_time=np.nan,
        place_side=None,
        place_time=np.nan,
    )
    for i in range(n):
        if not placed and held is None:
            dist = {s: float(np.hypot(*(pos[s][i, :2] - here))) for s in ("A", "B")}
            for s in sorted(dist, key=dist.get):
                if dist[s] <= contact and pos[s][i, 2] <= lift:
                    held, offset = s, here - pos[s][i, :2]
                    holds.append((s, times[i]))
                    break
        elif not placed:
            if pos[held][i, 2] > lift:
                if np.isnan(events["release_time"]):
                    events.update(release_time=times[i], release_x=here[0], release_y=here[1])
                held = None
            else:
                here = pos[held][i, :2] + offset
        holder[i] = held
        if held is not None and np.hypot(*(here - target)) <= PLACE_RADIUS:
            placed = True
            events.update(outcome="placed", place_side=held, place_time=times[i])
            held = None
        disc[i, :2] = here
    if holds:
        events.update(pickup_side=holds[0][0], pickup_time=holds[0][1])
    if len(holds) > 1:
        events.update(receive_side=holds[1][0], receive_time=holds[1][1])
        events["passed"] = holds[1][0] != holds[0][0]
    return disc, holder, events
