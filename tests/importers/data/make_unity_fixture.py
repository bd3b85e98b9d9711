"""Write tests/importers/data/unity/: a small Unity-style log for examples/mappings/unity.toml.

The trials come from tests/events/synthetic.py (a pass and a direct carry per block),
written the way a typical Unity logger would: world coordinates in metres, y up, the table
centred on the world origin with its top at y = 0.995 m, one row per frame, trials counted
from 0, event flags and the disc's holder as text. Run from the repository root with
``PYTHONPATH=. .venv/bin/python tests/importers/data/make_unity_fixture.py`` after changing the
generator; the mapping's transform must invert the one used here.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.importers.mapping import read_mapping
from tests.events.synthetic import Scenario, synthetic_block

HERE = Path(__file__).parent
MAPPING = HERE.parents[2] / "examples" / "mappings" / "unity.toml"
COLORS = {"M": "Magenta", "Y": "Yellow", "G": "Green", "B": "Blue", "R": "Red"}
HOLDERS = {"A": "PlayerA", "B": "PlayerB", None: "None"}
SESSIONS = {
    "S01": [
        ("P01", "P02", [Scenario("pass", "A", "M", 0.40), Scenario("direct", "B", "R", 0.50)]),
        ("P02", "P01", [Scenario("direct", "A", "G", 0.45), Scenario("pass", "B", "B", 0.35)]),
    ],
    "S02": [
        ("P03", "P04", [Scenario("direct", "A", "Y", 0.42), Scenario("no_pickup", "A", "G", 0.44)])
    ],
}


def main() -> None:
    transform = read_mapping(MAPPING).transform
    for session, blocks in SESSIONS.items():
        parts = []
        for block, (actor_a, actor_b, scenarios) in enumerate(blocks, start=1):
            frames, trials = synthetic_block(scenarios, session=session, block=block, seed=block)
            wide = frames.pivot(index=["trial", "time"], columns="point", values=["x", "y", "z"])
            holder = frames[frames["point"] == "disc"].set_index(["trial", "time"])["holder"]
            out = pd.DataFrame(index=wide.index)
            out["Block"] = block
            out["Trial"] = wide.index.get_level_values("trial") - 1
            out["PlayerA"], out["PlayerB"] = actor_a, actor_b
            color = trials.set_index("trial")["color"].map(COLORS)
            out["DiscColor"] = color.reindex(out.index.get_level_values("trial")).to_numpy()
            out["Holder"] = [
                HOLDERS[h if isinstance(h, str) else None] for h in holder.reindex(out.index)
            ]
            out["Event"] = ""
            for point, name in (("hand_A", "HandA"), ("hand_B", "HandB"), ("disc", "Disc")):
                table = np.column_stack([wide[(c, point)].to_numpy() for c in "xyz"])
                world = transform.invert(table)
                for k, axis in enumerate("xyz"):
                    out[f"{name}_{axis}"] = np.round(world[:, k], 5)
            times = out.index.get_level_values("time").to_numpy()
            trial_of = out.index.get_level_values("trial").to_numpy()
            for row in trials.itertuples():
                rows = np.flatnonzero(trial_of == row.trial)
                out.iloc[rows[0], out.columns.get_loc("Event")] = "Appear"
                for column, flag in (
                    ("pickup_time", "PickUp"),
                    ("release_time", "Release"),
                    ("receive_time", "Receive"),
                    ("place_time", "Place"),
                ):
                    t = getattr(row, column)
                    if np.isfinite(t):
                        at = rows[np.flatnonzero(times[rows] == t)[0]]
                        out.iloc[at, out.columns.get_loc("Event")] = flag
                if row.outcome == "timeout":
                    out.iloc[rows[-1], out.columns.get_loc("Event")] = "Timeout"
            out = out.reset_index()
            out["Time"] = out["time"].round(5)
            parts.append(out.drop(columns=["trial", "time"]))
        log = pd.concat(parts, ignore_index=True)
        first = ["Time", "Block", "Trial", "PlayerA", "PlayerB", "DiscColor", "Event", "Holder"]
        log = log[first + [c for c in log.columns if c not in first]]
        log.to_csv(HERE / "unity" / f"pickplace_{session}_2019-03-14.csv", index=False)
    pd.DataFrame(
        {
            "ID": ["P01", "P02", "P03", "P04"],
            "Height (cm)": [162, 180, 171, 175],
            "Arm (cm)": [66, 74, 70, 72],
            "Sex": ["F", "M", "F", "M"],
            "Age": [21, 24, 19, 22],
        }
    ).to_csv(HERE / "unity" / "participants.csv", index=False)


if __name__ == "__main__":
    main()
