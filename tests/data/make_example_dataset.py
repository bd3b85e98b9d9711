"""Write tests/data/example-dataset: a tiny, hand-built, valid dataset (CSV, diffable).

Two sessions (HHI and HAI-informed), two experimental blocks of three trials, sides switched
between blocks; each trial is one straight reach-and-carry sampled at 70 Hz. Run with
``.venv/bin/python tests/data/make_example_dataset.py`` after changing the schema.
"""

from pathlib import Path

import numpy as np
import pandas as pd

from papa_analysis.geometry import TaskGeometry
from papa_analysis.io import Dataset, DatasetMeta, save_dataset

OUT = Path(__file__).parent / "example-dataset"
RATE = 70.0


def main() -> None:
    g = TaskGeometry()
    participants = pd.DataFrame(
        {
            "participant_id": ["P01", "P02", "P03", "PAPA03"],
            "kind": ["human", "human", "human", "agent"],
            "height_m": [1.62, 1.80, 1.71, 1.75],
            "arm_length_m": [0.66, 0.74, 0.70, 0.72],
            "waist_height_m": [0.98, 1.08, 1.02, np.nan],
            "sex": ["F", "M", "F", pd.NA],
            "age": pd.array([21, 24, 19, pd.NA], dtype="Int64"),
        }
    )
    sessions = pd.DataFrame({"session_id": ["S01", "S02"], "condition": ["HHI", "HAI-informed"]})
    blocks = pd.DataFrame(
        {
            "session_id": ["S01", "S01", "S02", "S02"],
            "block": [1, 2, 1, 2],
            "phase": ["experimental"] * 4,
            "actor_A": ["P01", "P02", "P03", "PAPA03"],
            "actor_B": ["P02", "P01", "PAPA03", "P03"],
        }
    )
    trial_rows, frame_rows = [], []
    colors = ["M", "G", "R"]
    for (session, block), _ in blocks.groupby(["session_id", "block"]):
        clock = 0.0
        for trial, color in enumerate(colors, start=1):
            side = "A" if trial != 2 else "B"
            disc = (0.12, 0.35 + 0.1 * trial)
            start = g.rest(side)
            target = g.target(color)
            appear = clock + 0.5
            t_pick = appear + 0.7
            t_place = t_pick + 0.9
            times = np.arange(appear, t_place + 0.3, 1 / RATE)
            hand = _path(times, [(appear, start), (t_pick, disc), (t_place, target)])
            other = np.tile(g.rest("B" if side == "A" else "A"), (times.size, 1))
            disc_xy = np.where((times < t_pick)[:, None], disc, hand)
            disc_xy = np.where((times > t_place)[:, None], target, disc_xy)
            holder = np.where((times >= t_pick) & (times <= t_place), side, None)
            for point, xy in (
                (f"hand_{side}", hand),
                ("hand_B" if side == "A" else "hand_A", other),
                ("disc", disc_xy),
            ):
                frame_rows.append(
                    pd.DataFrame(
                        {
                            "session_id": session,
                            "block": block,
                            "trial": trial,
                            "time": np.round(times, 6),
                            "point": point,
                            "x": np.round(xy[:, 0], 6),
                            "y": np.round(xy[:, 1], 6),
                            "z": 0.0,
                            "holder": holder,
                        }
                    )
                )
            trial_rows.append(
                {
                    "session_id": session,
                    "block": block,
                    "trial": trial,
                    "color": color,
                    "appear_time": round(appear, 6),
                    "disc_x": disc[0],
                    "disc_y": disc[1],
                    "outcome": "placed",
                    "pickup_side": side,
                    "pickup_time": round(t_pick, 6),
                    "passed": False,
                    "place_side": side,
                    "place_time": round(t_place, 6),
                }
            )
            clock = t_place + 0.3
    questionnaire = pd.DataFrame(
        {
            "session_id": ["S02"],
            "participant_id": ["P03"],
            "question": ["Was your partner in control of their avatar the entire time?"],
            "answer": ["Yes"],
        }
    )
    ds = Dataset(
        participants=participants,
        sessions=sessions,
        blocks=blocks,
        trials=pd.DataFrame(trial_rows),
        frames=pd.concat(frame_rows, ignore_index=True),
        questionnaire=questionnaire,
        meta=DatasetMeta(
            name="example-dataset",
            geometry=g,
            nominal_rate_hz=RATE,
            provenance={"made_by": "tests/data/make_example_dataset.py"},
        ),
    )
    save_dataset(ds, OUT, format="csv", overwrite=True)


def _path(times: np.ndarray, knots: list[tuple[float, tuple[float, float]]]) -> np.ndarray:
    """Piecewise straight movement through the knots, holding still after the last."""
    ts = [k[0] for k in knots]
    xs = np.interp(times, ts, [k[1][0] for k in knots])
    ys = np.interp(times, ts, [k[1][1] for k in knots])
    return np.column_stack([xs, ys])


if __name__ == "__main__":
    main()
