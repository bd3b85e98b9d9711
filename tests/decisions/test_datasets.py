"""Decision tables: one row per pick-up / pass decision with every candidate attribute."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions.datasets import (
    KEY_COLUMNS,
    PASS_ATTRIBUTES,
    PASS_LABELS,
    PICKUP_ATTRIBUTES,
    PICKUP_LABELS,
    candidate_attributes,
    decision_table,
    decision_tables,
    pass_decisions,
    pickup_decisions,
)
from papa_analysis.errors import InputError
from papa_analysis.events import event_columns
from papa_analysis.io import load_dataset
from tests.conftest import EXAMPLE


@pytest.fixture(scope="module")
def example():
    return load_dataset(EXAMPLE)


def test_pickup_table_has_every_column_in_order(example):
    table = pickup_decisions(example)
    assert list(table.columns) == [*KEY_COLUMNS, *PICKUP_LABELS, *PICKUP_ATTRIBUTES]
    assert len(table) == 12  # every trial of the example's experimental blocks
    assert table[["session_id", "block", "trial"]].values.tolist()[:3] == [
        ["S01", 1, 1],
        ["S01", 1, 2],
        ["S01", 1, 3],
    ]


def test_pickup_attributes_by_hand(example):
    # The example's hands rest at the geometry's rest positions, A (0.825, 0.15) and
    # B (0.825, 0.74), when each disc appears; trial S01/1/1: disc (0.12, 0.45), target M
    # (1.50, 0.745).
    row = pickup_decisions(example).iloc[0]
    assert row["hand_disc_distance_A"] == pytest.approx(math.hypot(0.825 - 0.12, 0.15 - 0.45))
    assert row["hand_disc_distance_B"] == pytest.approx(math.hypot(0.825 - 0.12, 0.74 - 0.45))
    assert row["hand_target_distance_A"] == pytest.approx(math.hypot(1.5 - 0.825, 0.745 - 0.15))
    assert row["rest_target_distance_B"] == pytest.approx(math.hypot(1.5 - 0.825, 0.745 - 0.74))
    assert (row["target_x"], row["target_y"]) == (1.5, 0.745)
    # participants.csv: P01 1.62 m, arm 0.66 m, waist 0.98 m on side A; P02 on side B.
    assert (row["height_A"], row["arm_length_A"], row["waist_height_A"]) == (1.62, 0.66, 0.98)
    assert (row["height_B"], row["arm_length_B"], row["waist_height_B"]) == (1.80, 0.74, 1.08)
    assert (row["actor_A"], row["actor_B"], row["pickup_side"], row["picker_id"]) == (
        "P01",
        "P02",
        "A",
        "P01",
    )
    assert bool(row["hands_known"])


def test_sides_follow_the_blocks(example):
    table = pickup_decisions(example)
    block2 = table[(table["session_id"] == "S01") & (table["block"] == 2)].iloc[0]
    assert (block2["actor_A"], block2["height_A"]) == ("P02", 1.80)
    papa = table[(table["session_id"] == "S02") & (table["block"] == 2)].iloc[0]
    assert (papa["actor_A"], papa["kind_A"]) == ("PAPA03", "agent")
    assert math.isnan(papa["waist_height_A"])  # PAPA03 has no waist height in the example


def test_mirror_image_distances_are_equal(example):
    # G is the middle target: both rests are 0.295 m from it across the table, so the
    # distances must be equal exactly (a cut between them would be a floating-point cut).
    table = pickup_decisions(example)
    green = table[table["color"] == "G"].iloc[0]
    assert green["rest_target_distance_A"] == green["rest_target_distance_B"]


def test_pass_table(example):
    table = pass_decisions(example)
    assert list(table.columns) == [*KEY_COLUMNS, *PASS_LABELS, *PASS_ATTRIBUTES]
    assert len(table) == 12
    assert table["holder_side"].tolist()[:3] == ["A", "B", "A"]
    assert table["holder_id"].tolist()[:3] == ["P01", "P02", "P01"]
    first = table.iloc[0]
    assert first["holder_rest_target_distance"] == first["rest_target_distance_A"]
    second = table.iloc[1]
    assert second["holder_rest_target_distance"] == second["rest_target_distance_B"]
    assert table["passed"].dtype == bool


def test_previous_pass_decisions():
    # Hand-made pass sequence within one block: passes on trials 2 and 3.
    table = _with_passes([False, True, True, False], ["A", "B", "A", "A"])
    assert table["previous_pass"].astype(object).tolist()[1:] == ["no", "yes", "yes"]
    assert pd.isna(table["previous_pass"].iloc[0])
    # Holder's own: A on trials 1, 3, 4 -> NaN, "no", "yes"; B on trial 2 -> NaN.
    own = table["holder_previous_pass"].astype(object).tolist()
    assert pd.isna(own[0]) and pd.isna(own[1])
    assert own[2:] == ["no", "yes"]
    assert list(table["previous_pass"].cat.categories) == ["no", "yes"]


def _with_passes(passed: list[bool], sides: list[str]):
    ds = load_dataset(EXAMPLE)
    trials = ds.trials[(ds.trials["session_id"] == "S01") & (ds.trials["block"] == 1)].copy()
    extra = trials.iloc[[0]].assign(trial=4, appear_time=7.7)
    trials = pd.concat([trials, extra], ignore_index=True)
    trials["passed"] = pd.array(passed, dtype="boolean")
    trials["pickup_side"] = sides
    frames = ds.frames[(ds.frames["session_id"] == "S01") & (ds.frames["block"] == 1)]
    blocks = ds.blocks[(ds.blocks["session_id"] == "S01") & (ds.blocks["block"] == 1)]
    sessions = ds.sessions[ds.sessions["session_id"] == "S01"]
    return pass_decisions(
        ds.with_tables(trials=trials, frames=frames, blocks=blocks, sessions=sessions)
    )


def test_hand_far_from_appearance_is_missing(example):
    frames = example.frames.copy()
    # Drop side A's samples of S01 block 1 trial 1 within 0.3 s of the appearance (0.5 s).
    late = (
        (frames["session_id"] == "S01")
        & (frames["block"] == 1)
        & (frames["point"] == "hand_A")
        & (frames["time"] < 0.8)
    )
    table = pickup_decisions(example.with_tables(frames=frames[~late]), max_lag_s=0.1)
    row = table.iloc[0]
    assert math.isnan(row["hand_disc_distance_A"]) and not row["hands_known"]
    assert not math.isnan(row["hand_disc_distance_B"])
    wide = pickup_decisions(example.with_tables(frames=frames[~late]), max_lag_s=0.5)
    assert bool(wide.iloc[0]["hands_known"])


def test_tracking_dropout_uses_nearest_valid_sample(example):
    frames = example.frames.copy()
    first = (frames["session_id"] == "S01") & (frames["block"] == 1) & (frames["point"] == "hand_B")
    first &= frames["time"] == frames.loc[first, "time"].min()
    frames.loc[first, ["x", "y"]] = np.nan
    row = pickup_decisions(example.with_tables(frames=frames)).iloc[0]
    assert bool(row["hands_known"])


def test_events_are_derived_when_not_logged(example):
    logged = pickup_decisions(example)["pickup_side"].tolist()
    bare = example.trials.drop(columns=[c for c in event_columns() if c in example.trials.columns])
    derived = pickup_decisions(example.with_tables(trials=bare))
    assert derived["pickup_side"].tolist() == logged


def test_filters(example):
    hhi = pickup_decisions(example, conditions=["HHI"])
    assert set(hhi["session_id"]) == {"S01"}
    with pytest.raises(InputError, match="no trial left"):
        pickup_decisions(example, conditions=["HAI-deception"])
    with pytest.raises(InputError, match="no trial left"):
        pickup_decisions(example, phases=["practice"])
    with pytest.raises(InputError, match="single string"):
        pickup_decisions(example, conditions="HHI")


def test_decision_table_and_candidates(example):
    assert len(decision_table(example, "pass")) == 12
    assert candidate_attributes("pass")[-4:] == [
        "holder_side",
        "holder_rest_target_distance",
        "previous_pass",
        "holder_previous_pass",
    ]
    with pytest.raises(InputError, match="expected 'pickup' or 'pass'"):
        candidate_attributes("drop")
    with pytest.raises(InputError, match="expected 'pickup' or 'pass'"):
        decision_table(example, "drop")


def test_decision_tables_are_the_tables_one_by_one():
    from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

    config = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=15))
    study = simulate_study(n_hhi=2, n_deception=1, n_informed=0, random_state=4, config=config)
    options = {"conditions": ["HHI", "HAI-deception"], "phases": None, "max_lag_s": 0.05}
    both = decision_tables(study, ["pass", "pickup"], **options)
    assert list(both) == ["pass", "pickup"]
    for name, table in both.items():
        pd.testing.assert_frame_equal(
            table, decision_table(study, name, **options), check_exact=True
        )
    assert list(decision_tables(study, ["pickup"])) == ["pickup"]
    with pytest.raises(InputError, match="expected 'pickup' or 'pass'"):
        decision_tables(study, ["pickup", "drop"])
    for bad in ("pickup", [], None):
        with pytest.raises(InputError, match="expected a non-empty sequence of 'pickup'/'pass'"):
            decision_tables(study, bad)


def test_bad_inputs(example):
    with pytest.raises(InputError, match="max_lag_s"):
        pickup_decisions(example, max_lag_s=0)
    with pytest.raises(InputError, match=r"frames lacks column\(s\) \['x'\]"):
        pickup_decisions(example.with_tables(frames=example.frames.drop(columns=["x"])))
    with pytest.raises(InputError, match=r"trials lacks column\(s\) \['appear_time'\]"):
        pickup_decisions(example.with_tables(trials=example.trials.drop(columns=["appear_time"])))
    bad = example.trials.assign(color="X")
    with pytest.raises(
        InputError, match=r"names target\(s\) \['X'\] the dataset's geometry does not"
    ):
        pickup_decisions(example.with_tables(trials=bad))
    with pytest.raises(InputError, match="no trial was picked up"):
        pass_decisions(_nobody_picks_up(example))
    no_passed = example.trials.copy()
    no_passed["passed"] = pd.array([pd.NA] * 12, dtype="boolean")
    with pytest.raises(InputError, match="'passed' is missing"):
        pass_decisions(example.with_tables(trials=no_passed))


def _nobody_picks_up(ds):
    """No logged events; the hands stay at x = 0.825 and the discs never move."""
    frames = ds.frames.copy()
    hand = frames["point"].astype(str).str.startswith("hand")
    frames.loc[hand, "x"] = 0.825
    disc = frames["point"].astype(str) == "disc"
    where = frames[disc].merge(ds.trials, on=["session_id", "block", "trial"], how="left")
    frames.loc[disc, "x"] = where["disc_x"].to_numpy()
    frames.loc[disc, "y"] = where["disc_y"].to_numpy()
    frames.loc[disc, "z"] = 0.0
    frames["holder"] = pd.Series(pd.NA, index=frames.index, dtype=frames["holder"].dtype)
    trials = ds.trials[["session_id", "block", "trial", "color", "appear_time", "disc_x", "disc_y"]]
    return ds.with_tables(trials=trials, frames=frames)


def test_participant_problems(example):
    unmeasured = example.participants.drop(columns=["arm_length_m"])
    table = pickup_decisions(example.with_tables(participants=unmeasured))
    assert table[["arm_length_A", "arm_length_B"]].isna().all().all()  # kept, as unmeasured
    stranger = example.blocks.copy()
    stranger.loc[0, "actor_A"] = "P99"
    with pytest.raises(InputError, match=r"actor\(s\) \['P99'\] are not in the participants"):
        pickup_decisions(example.with_tables(blocks=stranger))
    no_waist = example.participants.drop(columns=["waist_height_m"])
    assert (
        pickup_decisions(example.with_tables(participants=no_waist))["waist_height_A"].isna().all()
    )
    assert len(pickup_decisions(example, phases=None)) == 12
