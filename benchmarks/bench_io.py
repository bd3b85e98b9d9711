"""Load + validate speed of a Parquet dataset, in frame rows per second (target >= 1e6/s).

Baseline, measured in the same run: reading the same Parquet files with pandas alone (no
validation). Run: ``.venv/bin/python benchmarks/bench_io.py [--sessions 20]``.
"""

from __future__ import annotations

import argparse
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.io import Dataset, DatasetMeta, load_dataset, save_dataset


def synthetic_dataset(n_sessions: int, trials: int = 150, samples: int = 280) -> Dataset:
    """A schema-valid dataset of the default study's shape with random-walk positions."""
    rng = np.random.default_rng(0)
    ids = [f"S{i:03d}" for i in range(n_sessions)]
    people = [f"P{i:03d}" for i in range(2 * n_sessions)]
    participants = pd.DataFrame(
        {
            "participant_id": people,
            "kind": "human",
            "height_m": rng.uniform(1.5, 1.9, len(people)),
            "arm_length_m": rng.uniform(0.6, 0.8, len(people)),
        }
    )
    sessions = pd.DataFrame({"session_id": ids, "condition": "HHI"})
    blocks = pd.DataFrame(
        [
            {
                "session_id": s,
                "block": b,
                "phase": "experimental",
                "actor_A": people[2 * i + b - 1],
                "actor_B": people[2 * i + 2 - b],
            }
            for i, s in enumerate(ids)
            for b in (1, 2)
        ]
    )
    key = pd.MultiIndex.from_product(
        [ids, [1, 2], range(1, trials + 1)], names=["session_id", "block", "trial"]
    ).to_frame(index=False)
    trials_df = key.assign(
        color=rng.choice(list("MYGBR"), len(key)),
        appear_time=(key["trial"] - 1) * 4.0 + 0.5,
        disc_x=0.1,
        disc_y=rng.uniform(0.3, 0.59, len(key)),
    )
    points = ["hand_A", "hand_B", "disc"]
    n = len(key) * len(points) * samples
    rep = np.repeat(np.arange(len(key)), len(points) * samples)
    t0 = trials_df["appear_time"].to_numpy()[rep]
    frames = pd.DataFrame(
        {
            "session_id": pd.Categorical(key["session_id"].to_numpy()[rep]),
            "block": key["block"].to_numpy()[rep],
            "trial": key["trial"].to_numpy()[rep],
            "time": t0 + np.tile(np.arange(samples) / 70.0, len(key) * len(points)),
            "point": pd.Categorical(np.tile(np.repeat(points, samples), len(key))),
            "x": rng.uniform(0, 1.65, n),
            "y": rng.uniform(0, 0.89, n),
            "z": 0.0,
            "holder": pd.Categorical([None] * n, categories=["A", "B"]),
        }
    )
    return Dataset(
        participants, sessions, blocks, trials_df, frames, meta=DatasetMeta(name="bench")
    )


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sessions", type=int, default=20)
    args = parser.parse_args()
    ds = synthetic_dataset(args.sessions)
    with tempfile.TemporaryDirectory() as tmp:
        path = save_dataset(ds, Path(tmp) / "bench")
        rows = len(ds.frames)
        files = sorted((path / "frames").glob("*.parquet"))
        start = time.perf_counter()
        baseline = sum(len(pd.read_parquet(f)) for f in files)
        t_base = time.perf_counter() - start
        start = time.perf_counter()
        loaded = load_dataset(path)
        t_ours = time.perf_counter() - start
    assert len(loaded.frames) == rows == baseline
    print(f"frame rows: {rows:,}")
    print(f"papa load_dataset (read + validate): {rows / t_ours:>14,.0f} rows/s  ({t_ours:.2f} s)")
    print(f"baseline pandas.read_parquet only:   {rows / t_base:>14,.0f} rows/s  ({t_base:.2f} s)")
    print(f"validation overhead: x{t_ours / t_base:.2f} of a bare read; target >= 1,000,000 rows/s")


if __name__ == "__main__":
    main()
