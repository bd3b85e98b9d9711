"""Subtask segmentation (papa_analysis.events.segments)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.events import SUBTASKS, derive_events, subtask_segments
from papa_analysis.geometry import TaskGeometry
from papa_analysis.io import Dataset, DatasetMeta, load_dataset
from tests.conftest import EXAMPLE
from tests.events.synthetic import synthetic_dataset

RATE = 70.0
G = TaskGeometry()


def test_example_dataset_segments_match_its_generator():
    # tests/data/make_example_dataset.py: the hand leaves rest at appear_time, reaches the
    # disc at pickup_time and the target at place_time, moving at constant speed
    ds = load_dataset(EXAMPLE)
    res = subtask_segments(ds)
    assert res.events_source == "logged" and res.skipped.empty
    seg = res.segments
    approach = seg[seg["subtask"] == "rest-to-pickup"].reset_index(drop=True)
    np.testing.assert_allclose(approach["t_start"], ds.trials["appear_time"], atol=1.01 / RATE)
    np.testing.assert_allclose(approach["t_end"], ds.trials["pickup_time"])
    carry = seg[seg["subtask"] == "pickup-to-target"].reset_index(drop=True)
    np.testing.assert_allclose(carry["t_end"], ds.trials["place_time"])
    assert approach["participant_id"].tolist()[:3] == ["P01", "P02", "P01"]
    first = carry.iloc[0]
    assert (first["x_end"], first["y_end"]) == pytest.approx(G.target("M"))
    assert first["distance_m"] == pytest.approx(np.hypot(1.5 - 0.12, 0.745 - 0.45))


def test_counts_follow_the_scenarios():
    ds = synthetic_dataset(12, seed=5, kinds=("direct", "pass", "drop"))
    res = subtask_segments(ds)
    kinds = ds.trials.assign(
        kind=np.where(
            ds.trials["passed"],
            "pass",
            np.where(ds.trials["release_time"].notna(), "drop", "direct"),
        )
    )["kind"].value_counts()
    counts = res.counts().set_index("subtask")
    n_pass, n_drop, n_direct = kinds.get("pass", 0), kinds.get("drop", 0), kinds.get("direct", 0)
    assert counts.loc["rest-to-pickup", "n_segments"] == len(ds.trials)
    assert counts.loc["pickup-to-target", "n_segments"] == n_direct
    assert counts.loc["pickup-to-target", "n_skipped"] == n_drop
    for name in ("pickup-to-pass", "pass-to-rest", "rest-to-receive", "receive-to-target"):
        assert counts.loc[name, "n_segments"] == n_pass, name
    assert counts.index.tolist() == list(SUBTASKS)
    assert set(res.skipped["reason"]) <= {"trial has a drop (a release not passed on)"}
    seg = res.segments
    assert (seg["t_end"] > seg["t_start"]).all()
    # each segment ends where its event says: pass segments at the release and the receive
    merged = seg.merge(ds.trials, on=["session_id", "block", "trial"])
    pas = merged[merged["subtask"] == "pickup-to-pass"]
    np.testing.assert_allclose(pas["t_end"], pas["release_time"])
    rec = merged[merged["subtask"] == "rest-to-receive"]
    np.testing.assert_allclose(rec["t_end"], rec["receive_time"])
    back = merged[merged["subtask"] == "pass-to-rest"]
    assert (np.hypot(back["x_end"] - 0.825, np.abs(back["y_end"] - 0.445) - 0.295) < 0.08).all()
    derived = subtask_segments(ds, events=derive_events(ds))
    assert derived.events_source == "given"
    pd.testing.assert_frame_equal(derived.segments, res.segments)


def _hand_built(per_trial_clock: bool = False) -> Dataset:
    """Side A places trial 1's disc, then goes straight from the target to trial 2's disc."""
    target, rest_a, rest_b = np.array(G.target("G")), np.array(G.rest("A")), G.rest("B")
    disc1, disc2 = np.array([0.12, 0.40]), np.array([0.15, 0.50])
    legs = {
        1: [(0.5, rest_a), (1.2, disc1), (2.1, target), (2.4, target)],
        2: [(2.4, target), (3.2, disc2), (4.0, target), (4.3, target)],
    }
    frames, trials = [], []
    for trial, (disc, path) in enumerate(zip((disc1, disc2), legs.values(), strict=True), 1):
        t = np.arange(path[0][0], path[-1][0] + 1e-9, 1 / RATE)
        hand = np.column_stack(
            [np.interp(t, [p[0] for p in path], [p[1][k] for p in path]) for k in range(2)]
        )
        disc_xy = np.where((t < path[1][0])[:, None], disc, hand)
        shift = -path[0][0] + 0.5 if per_trial_clock else 0.0
        for point, xy in (
            ("hand_A", hand),
            ("hand_B", np.tile(rest_b, (t.size, 1))),
            ("disc", disc_xy),
        ):
            frames.append(
                pd.DataFrame(
                    {
                        "session_id": "S1",
                        "block": 1,
                        "trial": trial,
                        "time": t + shift,
                        "point": point,
                        "x": xy[:, 0],
                        "y": xy[:, 1],
                        "z": 0.0,
                    }
                )
            )
        trials.append(
            {
                "session_id": "S1",
                "block": 1,
                "trial": trial,
                "color": "G",
                "appear_time": path[0][0] + shift,
                "disc_x": disc[0],
                "disc_y": disc[1],
                "outcome": "placed",
                "pickup_side": "A",
                "pickup_time": path[1][0] + shift,
                "passed": False,
                "place_side": "A",
                "place_time": path[2][0] + shift,
            }
        )
    return Dataset(
        participants=pd.DataFrame(
            {"participant_id": ["P1", "P2"], "kind": "human", "height_m": 1.7, "arm_length_m": 0.7}
        ),
        sessions=pd.DataFrame({"session_id": ["S1"], "condition": ["HHI"]}),
        blocks=pd.DataFrame(
            {
                "session_id": ["S1"],
                "block": [1],
                "phase": ["experimental"],
                "actor_A": ["P1"],
                "actor_B": ["P2"],
            }
        ),
        trials=pd.DataFrame(trials),
        frames=pd.concat(frames, ignore_index=True),
        meta=DatasetMeta(name="hand-built", nominal_rate_hz=RATE),
    )


def test_target_to_pickup_when_the_hand_skips_rest():
    seg = subtask_segments(_hand_built()).segments
    assert seg["subtask"].tolist() == [
        "rest-to-pickup",
        "pickup-to-target",
        "target-to-pickup",
        "pickup-to-target",
    ]
    third = seg.iloc[2]
    assert (third["t_start"], third["t_end"]) == pytest.approx((2.1, 3.2))
    assert (third["x_start"], third["y_start"]) == pytest.approx(G.target("G"))


def test_per_trial_clocks_never_span_trials():
    res = subtask_segments(_hand_built(per_trial_clock=True))
    assert "target-to-pickup" not in set(res.segments["subtask"])
    assert res.skipped[["trial", "subtask", "reason"]].values.tolist() == [
        [2, "rest-to-pickup", "hand not at rest before the pick-up"]
    ]


def test_segment_input_errors():
    ds = _hand_built()
    with pytest.raises(InputError, match=r"onset_fraction must be in \(0, 1\)"):
        subtask_segments(ds, onset_fraction=1.5)
    with pytest.raises(InputError, match=r"events lacks column\(s\) \['pickup_time'\]"):
        subtask_segments(ds, events=ds.trials.drop(columns="pickup_time"))
    with pytest.raises(InputError, match=r"blocks lacks column\(s\) \['actor_B'\]"):
        subtask_segments(ds.with_tables(blocks=ds.blocks.drop(columns="actor_B")))
