"""Benchmark: speed profiles of ~20,000 subtask segments from a study-sized frames table.

30 sessions x 2 blocks x 2 hands, 170 movements per hand and block (0.4-1.2 s each, 70 Hz with
jittered intervals): ~20,400 segments, ~1.1 million hand frames. Ours: ``segment_profiles``
(every segment at once: one sort, one searchsorted per hand and block, one vectorised
difference and interpolation). Baseline, measured in the same run: a loop over segments doing
``np.gradient(edge_order=2)`` + ``np.interp`` to 512 samples on frames already split into
sorted per-hand arrays (the grouping is not timed, which favours the baseline).

    .venv/bin/python benchmarks/bench_kinematics.py
"""

from __future__ import annotations

import time

import numpy as np
import pandas as pd

from papa_analysis.kinematics import group_profiles, peak_summary, segment_profiles

N_SESSIONS, MOVES, RATE_HZ, N_SAMPLES = 30, 170, 70.0, 512


def make_study(seed: int = 0) -> tuple[pd.DataFrame, pd.DataFrame]:
    rng = np.random.default_rng(seed)
    streams = [(s, b, side) for s in range(N_SESSIONS) for b in (1, 2) for side in "AB"]
    n_seg = len(streams) * MOVES
    duration = rng.uniform(0.4, 1.2, n_seg)
    pause = rng.uniform(0.05, 0.5, n_seg)
    length = 0.1 + 0.6 * duration + rng.normal(0, 0.03, n_seg)  # peaks near 1.2 m/s
    # movements of a stream follow each other on the block clock
    ends = np.cumsum((duration + pause).reshape(len(streams), MOVES), axis=1).ravel()
    t_start = ends - duration
    n_frames = np.round(duration * RATE_HZ).astype(int) + 1
    seg = np.repeat(np.arange(n_seg), n_frames)
    first = np.cumsum(n_frames) - n_frames
    step = rng.uniform(0.6, 1.4, n_frames.sum())
    step[first] = 0.0
    cum = np.cumsum(step)
    cum -= np.repeat(cum[first], n_frames)
    tau = cum / np.repeat(cum[first + n_frames - 1], n_frames)
    s = 10 * tau**3 - 15 * tau**4 + 6 * tau**5
    angle = np.repeat(rng.uniform(0, 2 * np.pi, n_seg), n_frames)
    reach = np.repeat(length, n_frames) * s
    stream = seg // MOVES
    sid = np.array([f"S{s:02d}" for s, _, _ in streams])
    block = np.array([b for _, b, _ in streams])
    point = np.array([f"hand_{side}" for _, _, side in streams])
    frames = pd.DataFrame(
        {
            "session_id": sid[stream],
            "block": block[stream],
            "trial": 1 + (seg % MOVES) // 2,
            "time": np.repeat(t_start, n_frames) + tau * np.repeat(duration, n_frames),
            "point": point[stream],
            "x": 0.2 + reach * np.cos(angle),
            "y": 0.4 + reach * np.sin(angle),
            "z": 0.02 * np.sin(np.pi * tau),
        }
    )
    seg_stream = np.arange(n_seg) // MOVES
    segments = pd.DataFrame(
        {
            "session_id": sid[seg_stream],
            "block": block[seg_stream],
            "trial": 1 + (np.arange(n_seg) % MOVES) // 2,
            "side": np.array([side for _, _, side in streams])[seg_stream],
            "participant_id": [
                f"P{s:02d}{side}" for s, _, side in np.array(streams, dtype=object)[seg_stream]
            ],
            "subtask": "pickup-to-target",
            "t_start": t_start,
            "t_end": t_start + duration,
        }
    )
    return frames, segments


def baseline(frames: pd.DataFrame, segments: pd.DataFrame) -> tuple[np.ndarray, float]:
    grouped = {
        key: (g["time"].to_numpy(), g[["x", "y", "z"]].to_numpy())
        for key, g in frames.sort_values("time").groupby(["session_id", "block", "point"])
    }
    grid = np.linspace(0, 1, N_SAMPLES)
    out = np.empty((len(segments), N_SAMPLES))
    t0 = time.perf_counter()
    for i, seg in enumerate(segments.itertuples(index=False)):
        t, xyz = grouped[(seg.session_id, seg.block, f"hand_{seg.side}")]
        lo = np.searchsorted(t, seg.t_start - 1e-9)
        hi = np.searchsorted(t, seg.t_end + 1e-9, side="right")
        ts = t[lo:hi]
        v = np.linalg.norm(np.gradient(xyz[lo:hi], ts, axis=0, edge_order=2), axis=1)
        out[i] = np.interp(grid, (ts - ts[0]) / (ts[-1] - ts[0]), v)
    return out, time.perf_counter() - t0


def main() -> None:
    frames, segments = make_study()
    hands = frames["point"].str.startswith("hand_").sum()
    print(f"{len(segments)} segments, {hands} hand frames, profiles of {N_SAMPLES} samples")

    t0 = time.perf_counter()
    res = segment_profiles(frames, segments, n_samples=N_SAMPLES)
    ours = time.perf_counter() - t0
    t0 = time.perf_counter()
    group = group_profiles(res, by=("subtask", "side"))
    grouping = time.perf_counter() - t0
    loop, loop_time = baseline(frames, segments)

    print(f"  ours, segment_profiles (all steps)                 {ours:6.2f} s  (target < 10 s)")
    print(f"  ours, group_profiles (per participant, t band)     {grouping:6.2f} s")
    label = "baseline: per-segment np.gradient + np.interp loop"
    print(f"  {label} {loop_time:6.2f} s  (untimed grouping)")
    diff = np.abs(res.profiles - loop).max()
    print(f"  speed-up x{loop_time / ours:.1f}; max |ours - baseline| = {diff:.2e} m/s")
    summary = peak_summary(res).set_index("statistic")
    print(
        f"  peak speed mean {summary.loc['peak_speed_mean', 'value']:.3f} m/s, peak at "
        f"{100 * summary.loc['peak_time_mean', 'value']:.1f} % (minimum-jerk: 50 %); "
        f"{len(group)} group-profile rows"
    )


if __name__ == "__main__":
    main()
