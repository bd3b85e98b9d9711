"""Deriving trial events from frames (papa_analysis.events.pickups)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.events import (
    EventThresholds,
    compare_events,
    derive_events,
    derive_trial_events,
    with_derived_events,
)
from papa_analysis.events.pickups import event_columns
from papa_analysis.geometry import TaskGeometry
from papa_analysis.io import load_dataset
from papa_analysis.simulate import simulate_study
from papa_analysis.simulate.protocol import Protocol
from papa_analysis.simulate.study import StudyConfig
from tests.conftest import EXAMPLE
from tests.events.synthetic import RATE, Scenario, synthetic_block, synthetic_dataset

G = TaskGeometry()
ALL_KINDS = [
    Scenario("direct", "A", "M", 0.40),
    Scenario("pass", "A", "R", 0.45),
    Scenario("pass", "B", "M", 0.50),
    Scenario("drop", "B", "G", 0.35),
    Scenario("contest", "A", "Y", 0.44),
    Scenario("no_pickup", "A", "B", 0.50),
    Scenario("hold_timeout", "B", "R", 0.40),
    Scenario("direct", "B", "B", 0.56),
]


@pytest.fixture(scope="module")
def block():
    return synthetic_block(ALL_KINDS, seed=7)


def _events(frames, trials, **kw):
    return derive_trial_events(frames, trials, G, **kw)


@pytest.mark.parametrize("holder", ["logged", "derived"])
def test_every_scenario_matches_the_loggers_events(block, holder):
    # reference: the synthetic logger's own event record (tests/events/synthetic.py)
    frames, trials = block
    result = compare_events(trials, _events(frames, trials, holder=holder), 1 / RATE)
    assert result.agreement_rate == 1.0, result.per_trial["disagreements"].tolist()
    assert result.per_trial["max_time_error_frames"].max() == 0.0


def test_outcomes_passes_and_drops(block):
    frames, trials = block
    ev = _events(frames, trials, holder="derived").set_index("trial")
    assert ev.loc[1, ["outcome", "pickup_side", "passed", "place_side"]].tolist() == [
        "placed",
        "A",
        False,
        "A",
    ]
    assert ev.loc[2, "passed"] and ev.loc[2, "receive_side"] == "B"
    assert ev.loc[2, "place_side"] == "B" and not ev.loc[2, "dropped"]
    # drop: released and re-grasped by the same actor
    assert ev.loc[4, ["passed", "dropped", "receive_side", "n_pickups", "n_releases"]].tolist() == [
        False,
        True,
        "B",
        2,
        1,
    ]
    assert ev.loc[5, "pickup_side"] == "A"  # contest: B backed off
    assert ev.loc[6, "outcome"] == "timeout" and pd.isna(ev.loc[6, "pickup_time"])
    assert bool(ev.loc[6, "passed"]) is False
    hold = ev.loc[7]
    assert hold["outcome"] == "timeout" and hold["pickup_side"] == "B"
    assert pd.isna(hold["release_time"]) and pd.isna(hold["place_time"])
    assert (ev["holder_source"] == "derived").all() and (ev["note"] == "").all()


def test_agreement_on_a_mixed_synthetic_dataset_is_at_least_99_percent():
    # the acceptance criterion, on trials whose logged events are known exactly
    ds = synthetic_dataset(40, seed=11, kinds=("direct", "pass", "contest", "drop"))
    for holder in ("auto", "derived"):
        result = compare_events(ds.trials, derive_events(ds, holder=holder), 1 / RATE)
        assert result.agreement_rate >= 0.99, result.summary()
        assert (result.per_trial["max_time_error_frames"].fillna(0) <= 2).mean() >= 0.99


def test_simulated_study_agreement():
    # the acceptance check on the project's simulator (frames carry its holder)
    ds = simulate_study(
        n_hhi=1,
        n_deception=1,
        n_informed=0,
        random_state=3,
        config=StudyConfig(protocol=Protocol(n_blocks=2, n_trials=60)),
        jobs=1,
    )
    result = compare_events(ds.trials, derive_events(ds), 1 / ds.meta.nominal_rate_hz)
    assert result.agreement_rate >= 0.99, result.summary()


def test_drop_outs_neither_start_nor_end_a_hold(block):
    frames, trials = block
    holey = frames.copy()
    # 6 samples of the carrying hand lost in the middle of trial 1's carry
    t = trials.set_index("trial")
    mid = (t.loc[1, "pickup_time"] + t.loc[1, "place_time"]) / 2
    rows = holey.index[(holey["trial"] == 1) & (holey["point"] == "hand_A")]
    times = holey.loc[rows, "time"]
    lost = rows[np.argsort(np.abs(times.to_numpy() - mid))[:6]]
    holey.loc[lost, ["x", "y", "z"]] = np.nan
    ev = _events(holey, trials, holder="derived")
    assert compare_events(trials, ev, 1 / RATE).agreement_rate == 1.0


def _carry_trial(z: bool) -> tuple[pd.DataFrame, pd.DataFrame]:
    """Hand A reaches the disc, carries it 0.4 m, stops; then moves away (no lift)."""
    t = np.arange(0, 3, 1 / RATE)
    start, disc0, stop = np.array([0.6, 0.3]), np.array([0.3, 0.45]), np.array([0.7, 0.45])
    reach = np.clip((t - 0.2) / 0.5, 0, 1)[:, None]
    carry = np.clip((t - 0.8) / 0.6, 0, 1)[:, None]
    away = np.clip((t - 1.8) / 0.5, 0, 1)[:, None]
    hand = start + (disc0 - start) * reach
    hand = np.where(t[:, None] >= 0.8, disc0 + (stop - disc0) * carry, hand)
    hand = np.where(t[:, None] >= 1.8, stop + np.array([0.0, -0.3]) * away, hand)
    disc = np.where(t[:, None] < 0.8, disc0, hand)
    disc = np.where(t[:, None] >= 1.8, stop, disc)
    height = np.zeros(t.size) if z else np.full(t.size, np.nan)
    rows = []
    for point, xy in (("hand_A", hand), ("disc", disc)):
        rows.append(
            pd.DataFrame(
                {
                    "session_id": "S1",
                    "block": 1,
                    "trial": 1,
                    "time": t,
                    "point": point,
                    "x": xy[:, 0],
                    "y": xy[:, 1],
                    "z": height,
                }
            )
        )
    trials = pd.DataFrame(
        {"session_id": ["S1"], "block": [1], "trial": [1], "color": ["G"], "appear_time": [0.0]}
    )
    return pd.concat(rows, ignore_index=True), trials


@pytest.mark.parametrize("z", [True, False])
def test_release_without_a_lift_is_where_the_disc_came_to_rest(z):
    frames, trials = _carry_trial(z)
    ev = _events(frames, trials).iloc[0]
    # hand-built: the disc stops with the hand at t = 1.4 s (first sample at or after it)
    first_still = np.arange(0, 3, 1 / RATE)[np.arange(0, 3, 1 / RATE) >= 1.4 - 1e-9][0]
    assert ev["release_time"] == pytest.approx(first_still, abs=1.01 / RATE)
    assert (ev["release_x"], ev["release_y"]) == pytest.approx((0.7, 0.45), abs=1e-3)
    assert ev["outcome"] == "timeout" and ev["dropped"]


def test_pickup_rules_on_the_example_dataset():
    # tests/data/example-dataset attaches the disc when the hand reaches its centre
    ds = load_dataset(EXAMPLE)
    contact = derive_events(ds, holder="derived", pickup_rule="contact")
    motion = derive_events(ds, holder="derived", pickup_rule="motion")
    np.testing.assert_allclose(motion["pickup_time"], ds.trials["pickup_time"], atol=1e-9)
    # first touch comes 4-5 frames earlier: the hand is within contact distance before
    early = (ds.trials["pickup_time"] - contact["pickup_time"]) * RATE
    assert early.between(3.5, 5.5).all()


def test_with_derived_events_fills_only_empty_columns():
    ds = synthetic_dataset(3, seed=1)
    bare = ds.trials.copy()
    bare["release_time"] = np.nan
    out = with_derived_events(ds.with_tables(trials=bare)).trials
    assert out["release_time"].notna().sum() == ds.trials["release_time"].notna().sum()
    logged = ds.trials.copy()
    logged["pickup_time"] = 99.0
    kept = with_derived_events(ds.with_tables(trials=logged)).trials
    assert (kept["pickup_time"] == 99.0).all()
    replaced = with_derived_events(ds.with_tables(trials=logged), replace=True).trials
    np.testing.assert_allclose(replaced["pickup_time"], ds.trials["pickup_time"])


def test_trials_without_frames_or_with_unknown_colour_get_a_note(block):
    frames, trials = block
    extra = pd.concat(
        [trials, trials.iloc[[0]].assign(trial=99), trials.iloc[[1]].assign(trial=2, color="Q")]
    ).drop_duplicates(["trial", "color"])
    ev = _events(frames, extra.reset_index(drop=True))
    notes = dict(zip(zip(ev["trial"], extra["color"], strict=True), ev["note"], strict=True))
    assert notes[(99, extra.iloc[-2]["color"])] == "no frames for this trial"
    assert notes[(2, "Q")] == "unknown target colour 'Q'"


def test_no_disc_is_not_identifiable(block):
    frames, trials = block
    with pytest.raises(NotIdentifiableError, match=r"no 'disc' point.*movement_segments"):
        _events(frames[frames["point"] != "disc"], trials)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"holder": "maybe"}, "holder must be 'auto', 'logged' or 'derived'"),
        ({"pickup_rule": "touch"}, "pickup_rule must be 'contact' or 'motion'"),
        ({"nominal_rate_hz": 0.0}, "nominal_rate_hz must be a positive number"),
    ],
)
def test_bad_options(block, kwargs, match):
    frames, trials = block
    with pytest.raises(InputError, match=match):
        _events(frames, trials, **kwargs)


def test_bad_tables(block):
    frames, trials = block
    with pytest.raises(InputError, match=r"trials lacks column\(s\) \['color'\]"):
        _events(frames, trials.drop(columns="color"))
    with pytest.raises(InputError, match=r"frames lacks column\(s\) \['x'\]"):
        _events(frames.drop(columns="x"), trials)
    with pytest.raises(InputError, match=r"holder='logged' but frames\.holder is empty"):
        _events(frames.drop(columns="holder"), trials, holder="logged")
    with pytest.raises(InputError, match=r"column 'holder' must be 'A', 'B' or missing.*'C'"):
        _events(frames.assign(holder="C"), trials)
    with pytest.raises(InputError, match=r"column 'time' is missing in row\(s\) \[1\]"):
        _events(frames.assign(time=np.r_[np.nan, frames["time"].to_numpy()[1:]]), trials)
    with pytest.raises(InputError, match="trials: expected a pandas DataFrame"):
        _events(frames, trials.to_dict())


def test_thresholds_come_from_the_geometry():
    g = TaskGeometry(disc_radius_m=0.05, hand_radius_m=0.02, contact_tolerance_m=0.01)
    th = EventThresholds.from_geometry(g)
    # reference: the documented derivations in docs/events.md
    assert th.contact_distance_m == pytest.approx(0.08)
    assert th.lift_height_m == g.lift_height_m
    assert th.move_threshold_m == pytest.approx(0.01)
    assert th.still_tolerance_m == pytest.approx(0.002)
    assert th.place_radius_m == pytest.approx(0.025)
    assert th.rest_radius_m == pytest.approx(0.08)
    assert EventThresholds.from_geometry(g, rest_radius_m=0.1).rest_radius_m == 0.1
    with pytest.raises(InputError, match=r"unknown threshold\(s\) \['radius'\]"):
        EventThresholds.from_geometry(g, radius=0.1)
    with pytest.raises(InputError, match="place_radius_m must be a positive number"):
        EventThresholds.from_geometry(g, place_radius_m=-1.0)
    with pytest.raises(InputError, match="geometry must be a TaskGeometry"):
        EventThresholds.from_geometry({"disc_radius_m": 0.04})


def test_hands_sampled_at_other_times_than_the_disc(block):
    frames, trials = block
    shifted = frames.copy()
    hands = shifted["point"] != "disc"
    # a second clock: hand samples stamped 2 ms after the disc's; hand positions are then
    # interpolated to the disc's times. (A disc parented right at the contact distance
    # tolerates little more: 5 ms at 1.5 m/s moves it past the hold's 5 mm hysteresis.)
    for shift in (0.002, -0.002):
        moved = shifted.copy()
        moved.loc[hands, "time"] += shift
        result = compare_events(trials, _events(moved, trials, holder="derived"), 1 / RATE)
        assert result.agreement_rate == 1.0, result.per_trial["disagreements"].tolist()


def test_without_a_logged_colour_the_disc_is_placed_where_it_ends(block):
    frames, trials = block
    known = _events(frames, trials, holder="derived")
    blank = _events(frames, trials.assign(color=None), holder="derived")
    events = [c for c in event_columns() if c != "note"]
    pd.testing.assert_frame_equal(blank[events], known[events])
    placed = known["outcome"] == "placed"
    assert placed.sum() >= 5 and (~placed).sum() >= 2  # both kinds are covered
    for note, color in zip(blank.loc[placed, "note"], trials.loc[placed, "color"], strict=True):
        assert note == (
            "target colour not logged (trials.color is empty): the disc ends on the "
            f"{color} target; the placement is there"
        )
    assert set(blank.loc[~placed, "note"]) == {
        "target colour not logged (trials.color is empty): the disc ends on no target"
    }


def test_without_a_logged_colour_a_disc_still_carried_is_not_placed(block):
    frames, trials = block
    first = trials.iloc[[0]]
    ev = _events(frames, first, holder="derived")
    assert ev["outcome"].tolist() == ["placed"]
    # the trial's frames cut while the disc is carried: it has not reached any target
    cut = (ev["pickup_time"].iloc[0] + ev["place_time"].iloc[0]) / 2
    part = frames[(frames["trial"] == first["trial"].iloc[0]) & (frames["time"] <= cut)]
    blank = _events(part, first.assign(color=None), holder="derived")
    assert blank["outcome"].tolist() == ["timeout"]
    assert blank["pickup_side"].tolist() == ev["pickup_side"].tolist()
    assert blank["pickup_time"].tolist() == ev["pickup_time"].tolist()
    assert blank["place_time"].isna().all()
