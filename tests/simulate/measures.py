"""Calibration measures computed directly on simulated tables (used by the tests and by
``python -m tests.simulate.measures`` to print the figures of docs/simulation.md).

These are deliberately simple, self-contained measurements — not the project's analyses —
so the simulator is calibrated independently of the analysis code it is used to test.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

#: A hand is moving while its speed exceeds this (m/s).
ONSET_SPEED = 0.05
#: Movements shorter than this path length (m) or duration (s) are ignored.
MIN_PATH_M = 0.05
MIN_DURATION_S = 0.15


def pickup_roles(ds) -> pd.DataFrame:
    """Trials with the participant who first picked the disc up and whether they passed."""
    t = ds.trials.dropna(subset=["pickup_side"])
    blocks = ds.blocks[ds.blocks["phase"] == "experimental"]
    t = t.merge(blocks, on=["session_id", "block"])
    picker = np.where(t["pickup_side"] == "A", t["actor_A"], t["actor_B"])
    return pd.DataFrame(
        {
            "session_id": t["session_id"].to_numpy(),
            "participant_id": picker,
            "passed": t["passed"].to_numpy(dtype=bool),
        }
    )


def pass_rates(ds) -> pd.DataFrame:
    """Per participant: pick-ups, passes, pass rate (passes / pick-ups), condition and kind."""
    roles = pickup_roles(ds)
    out = roles.groupby("participant_id").agg(
        session_id=("session_id", "first"), pickups=("passed", "size"), passes=("passed", "sum")
    )
    out["pass_rate"] = out["passes"] / out["pickups"]
    out = out.reset_index().merge(ds.sessions, on="session_id")
    return out.merge(ds.participants[["participant_id", "kind"]], on="participant_id")


def pickup_share_difference(ds) -> pd.DataFrame:
    """Per session: |share of pick-ups of one actor - share of the other| (0..1)."""
    roles = pickup_roles(ds)
    rows = []
    for sid, g in roles.groupby("session_id"):
        blocks = ds.blocks[ds.blocks["session_id"] == sid]
        ids = sorted(set(blocks["actor_A"]) | set(blocks["actor_B"]))
        counts = g["participant_id"].value_counts()
        shares = [counts.get(p, 0) / len(g) for p in ids]
        rows.append((sid, abs(shares[0] - shares[1])))
    out = pd.DataFrame(rows, columns=["session_id", "share_difference"])
    return out.merge(ds.sessions, on="session_id")


def block_durations(ds) -> pd.DataFrame:
    """Per session and block: duration of the logged block (s)."""
    f = ds.frames
    g = f.groupby(["session_id", "block"], observed=True)["time"]
    return (g.max() - g.min()).rename("duration_s").reset_index()


def movements(ds, points=("hand_A", "hand_B")) -> pd.DataFrame:
    """Hand movements found by a speed threshold, with peak speed and relative peak time.

    Speed is the central difference of the logged positions over the logged times.
    """
    rows = []
    f = ds.frames[ds.frames["point"].isin(points)]
    for (sid, block, point), g in f.groupby(["session_id", "block", "point"], observed=True):
        g = g.sort_values("time")
        t = g["time"].to_numpy()
        xy = g[["x", "y"]].to_numpy()
        if t.size < 5:
            continue
        v = np.zeros(t.size)
        d = np.hypot(*(xy[2:] - xy[:-2]).T)
        v[1:-1] = d / (t[2:] - t[:-2])
        moving = v > ONSET_SPEED
        edges = np.flatnonzero(np.diff(moving.astype(np.int8)))
        starts = edges[~moving[edges]] + 1 if edges.size else np.array([], dtype=int)
        for s in starts:
            e = s
            while e < t.size and moving[e]:
                e += 1
            seg = slice(s - 1, min(e + 1, t.size))
            ts, vs = t[seg], v[seg]
            path = np.hypot(*np.diff(xy[seg], axis=0).T).sum()
            dur = ts[-1] - ts[0]
            if path < MIN_PATH_M or dur < MIN_DURATION_S:
                continue
            k = int(np.argmax(vs))
            rows.append((sid, block, point, ts[0], dur, path, vs[k], (ts[k] - ts[0]) / dur))
    return pd.DataFrame(
        rows,
        columns=[
            "session_id",
            "block",
            "point",
            "t_start",
            "duration",
            "path",
            "peak_speed",
            "peak_at",
        ],
    )


def summary(ds) -> dict[str, float]:
    """The calibration figures of the issue, measured on ``ds``."""
    rates = pass_rates(ds)
    humans = rates[rates["kind"] == "human"]
    mv = movements(ds)
    shares = pickup_share_difference(ds)
    out = {
        "peak_speed_mean": mv["peak_speed"].mean(),
        "peak_speed_median": mv["peak_speed"].median(),
        "peak_at_mean": mv["peak_at"].mean(),
        "peak_at_sd": mv["peak_at"].std(),
        "block_minutes_mean": block_durations(ds)["duration_s"].mean() / 60,
        "share_difference_mean": shares["share_difference"].mean(),
        "timeouts": float((ds.trials["outcome"] == "timeout").mean()),
    }
    for cond in ("HHI", "HAI-deception", "HAI-informed"):
        r = humans[humans["condition"] == cond]["pass_rate"]
        out[f"pass_rate_{cond}"] = r.mean()
        out[f"pass_rate_sd_{cond}"] = r.std()
        a = rates[(rates["kind"] == "agent") & (rates["condition"] == cond)]["pass_rate"]
        if len(a):
            out[f"papa_pass_rate_{cond}"] = a.mean()
    return out


if __name__ == "__main__":
    import sys
    import time

    from papa_analysis.simulate import simulate_study

    t0 = time.perf_counter()
    ds = simulate_study(random_state=int(sys.argv[1]) if len(sys.argv) > 1 else 2019)
    print(f"simulated in {time.perf_counter() - t0:.1f} s")
    for k, v in summary(ds).items():
        print(f"{k:28s} {v:8.3f}")
