"""Import and event-derivation speed, in frames per second.

Data: a simulated study (``papa_analysis.simulate``), written as Unity-style wide CSV logs
for ``examples/mappings/unity.toml``. Figures:

- import: ``import_wide`` on those logs, in logged frames (CSV rows) per second; baseline, in
  the same run: a per-row Python loop (``csv`` module, float parsing, the axis transform,
  one dict per sample and point) over the first log;
- events: ``derive_events`` in frame rows per second, from the logged holder and from
  co-movement alone; baseline: a per-sample Python state machine (contact, lift,
  placement) over the first 200 trials.

Run: ``.venv/bin/python benchmarks/bench_events.py [--sessions 2]``.
"""

from __future__ import annotations

import argparse
import csv
import math
import tempfile
import time
from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.events import derive_events
from papa_analysis.importers import import_wide, read_mapping
from papa_analysis.simulate import simulate_study

MAPPING = Path(__file__).resolve().parent.parent / "examples" / "mappings" / "unity.toml"
NAMES = {"hand_A": "HandA", "hand_B": "HandB", "disc": "Disc"}
COLORS = {"M": "Magenta", "Y": "Yellow", "G": "Green", "B": "Blue", "R": "Red"}


def write_logs(ds, folder: Path) -> list[Path]:
    """One Unity-style CSV per session, plus the participants file the mapping expects."""
    transform = read_mapping(MAPPING).transform
    f = ds.frames.astype({"session_id": str, "point": str})
    wide = f.pivot_table(
        index=["session_id", "block", "trial", "time"],
        columns="point",
        values=["x", "y", "z"],
        aggfunc="first",
    )
    holder = f[f["point"] == "disc"].set_index(["session_id", "block", "trial", "time"])["holder"]
    out = pd.DataFrame(index=wide.index)
    blocks = ds.blocks.astype({"session_id": str}).set_index(["session_id", "block"])
    keys = out.index.to_frame(index=False)
    actors = blocks.loc[list(zip(keys["session_id"], keys["block"], strict=True))]
    out["Time"] = keys["time"].to_numpy()
    out["Block"] = keys["block"].to_numpy()
    out["Trial"] = keys["trial"].to_numpy() - 1
    out["PlayerA"] = actors["actor_A"].to_numpy()
    out["PlayerB"] = actors["actor_B"].to_numpy()
    colors = ds.trials.astype({"session_id": str}).set_index(["session_id", "block", "trial"])
    out["DiscColor"] = colors["color"].reindex(out.index.droplevel("time")).map(COLORS).to_numpy()
    out["Event"] = ""
    out["Holder"] = (
        holder.reindex(out.index)
        .astype(object)
        .map({"A": "PlayerA", "B": "PlayerB"})
        .fillna("None")
    )
    for point, name in NAMES.items():
        world = transform.invert(np.column_stack([wide[(c, point)].to_numpy() for c in "xyz"]))
        for k, axis in enumerate("xyz"):
            out[f"{name}_{axis}"] = world[:, k]
    first = out.groupby(level=["session_id", "block", "trial"]).head(1).index
    out.loc[first, "Event"] = "Appear"
    paths = []
    for session, part in out.groupby(level="session_id"):
        path = folder / f"pickplace_{session}_bench.csv"
        part.to_csv(path, index=False)
        paths.append(path)
    people = ds.participants
    pd.DataFrame(
        {
            "ID": people["participant_id"],
            "Height (cm)": people["height_m"] * 100,
            "Arm (cm)": people["arm_length_m"] * 100,
            "Sex": "F",
            "Age": 20,
        }
    ).to_csv(folder / "participants.csv", index=False)
    text = MAPPING.read_text()
    text = text.replace("../../tests/importers/data/unity/participants.csv", "participants.csv")
    (folder / "map.toml").write_text(text)
    return paths


def naive_import(path: Path) -> int:
    """The baseline: parse and transform one log row by row in Python."""
    m = read_mapping(MAPPING)
    rows = []
    with path.open(newline="") as fh:
        reader = csv.DictReader(fh)
        for row in reader:
            t = float(row["Time"])
            for point in m.points:
                logged = [float(row[point.x]), float(row[point.y]), float(row[point.z])]
                xyz = [0.0, 0.0, 0.0]
                for k, (axis, sign) in enumerate(m.transform.axes):
                    xyz[k] = sign * m.transform.factor * (logged[axis] - m.transform.origin[axis])
                rows.append(
                    {
                        "session_id": path.name.split("_")[1],
                        "block": int(row["Block"]),
                        "trial": int(row["Trial"]) + 1,
                        "time": t,
                        "point": point.name,
                        "x": xyz[0],
                        "y": xyz[1],
                        "z": xyz[2],
                    }
                )
    return len(rows) // len(m.points)


def naive_events(ds, n_trials: int) -> tuple[int, float]:
    """The baseline: a per-sample Python state machine over the first ``n_trials`` trials."""
    g = ds.geometry
    f = ds.frames.astype({"session_id": str, "point": str})
    trials = ds.trials.astype({"session_id": str}).head(n_trials)
    wanted = set(zip(trials["session_id"], trials["block"], trials["trial"], strict=True))
    sub = f[[k in wanted for k in zip(f["session_id"], f["block"], f["trial"], strict=True)]]
    start = time.perf_counter()
    by_key: dict = {}
    for row in sub.itertuples(index=False):
        by_key.setdefault((row.session_id, row.block, row.trial), {}).setdefault(
            row.point, []
        ).append((row.time, row.x, row.y, row.z))
    for trial in trials.itertuples(index=False):
        points = by_key[(trial.session_id, trial.block, trial.trial)]
        tx, ty = g.target(trial.color)
        held, pickup, place = None, None, None
        for i, (t, dx, dy, _) in enumerate(points["disc"]):
            for side in ("A", "B"):
                _, hx, hy, hz = points[f"hand_{side}"][i]
                close = math.hypot(hx - dx, hy - dy) <= g.contact_distance_m
                if held is None and close and hz <= g.lift_height_m:
                    held, pickup = side, pickup if pickup is not None else t
                elif held == side and (hz > g.lift_height_m or not close):
                    held = None
            if held is not None and math.hypot(dx - tx, dy - ty) <= 0.02:
                place = t
                break
        assert place is None or place >= pickup
    return len(sub), time.perf_counter() - start


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sessions", type=int, default=2, help="sessions per condition")
    args = parser.parse_args()
    n = args.sessions
    ds = simulate_study(n_hhi=n, n_deception=n, n_informed=n, random_state=1, jobs=1)
    print(f"simulated {len(ds.trials)} trials, {len(ds.frames):,} frame rows")
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        logs = write_logs(ds, folder)
        n_rows = sum(sum(1 for _ in p.open()) - 1 for p in logs)
        start = time.perf_counter()
        imported = import_wide(logs, folder / "map.toml")
        ours = n_rows / (time.perf_counter() - start)
        start = time.perf_counter()
        base_rows = naive_import(logs[0])
        base = base_rows / (time.perf_counter() - start)
    print(
        f"import: import_wide {ours:,.0f} frames/s ({n_rows:,} logged frames, "
        f"{len(imported.frames):,} frame rows); per-row Python loop {base:,.0f} frames/s "
        f"({base_rows:,} frames) -> {ours / base:.1f}x"
    )
    for holder in ("logged", "derived"):
        start = time.perf_counter()
        derive_events(ds, holder=holder)
        rate = len(ds.frames) / (time.perf_counter() - start)
        print(f"events: derive_events(holder={holder!r}) {rate:,.0f} frame rows/s")
    rows, seconds = naive_events(ds, 200)
    print(f"events: per-sample Python state machine {rows / seconds:,.0f} frame rows/s ({rows:,})")


if __name__ == "__main__":
    main()
