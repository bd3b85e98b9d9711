"""One block through the compiled kernel: decisions, task mechanics and the logger."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pandas as pd
import pytest

from papa_analysis.geometry import TaskGeometry
from papa_analysis.simulate import (
    ActorParams,
    HumanPopulation,
    Protocol,
    StudyConfig,
    papa_actor,
    pass_points,
    simulate_block,
)
from papa_analysis.simulate.tables import POINTS, frames_table, trials_table

GEOMETRY = TaskGeometry()
CONFIG = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=10, log_jitter=0.0))
FRAME_DT = 1 / 70


def run(actor_a, actor_b, schedule, config=CONFIG, seed=0):
    rec, arrays = simulate_block(actor_a, actor_b, schedule, config, np.random.default_rng(seed))
    trials = trials_table("s", 1, schedule, rec)
    frames = frames_table("s", [(1, arrays)])
    return trials, frames


def schedule(colors, discs, iti=0.8):
    discs = np.asarray(discs, dtype=float)
    return pd.DataFrame(
        {
            "trial": np.arange(1, len(colors) + 1),
            "color": list(colors),
            "disc_x": discs[:, 0],
            "disc_y": discs[:, 1],
            "iti_s": np.full(len(colors), iti),
        }
    )


def test_pickup_goes_to_the_nearer_actor():
    papa = papa_actor()
    near_a, near_b = (0.10, 0.30), (0.10, 0.59)  # appearance-box corners on A's and B's side
    trials, _ = run(papa, papa, schedule("GGGG", [near_a, near_b, near_a, near_b]))
    assert trials["pickup_side"].tolist() == ["A", "B", "A", "B"]


def test_pickup_goes_to_the_actor_nearer_in_reach_normalised_distance():
    # equal metres from both rest positions; A's reach is 1.5 x B's: |alpha| = 2.8 * 0.76 *
    # (1/0.5 - 1/0.75) = 1.4 > alpha_c, so A must pick up every time, from rest
    papa = papa_actor()
    long_arm = replace(papa, arm_length_m=0.75)
    short_arm = replace(papa, arm_length_m=0.50)
    centre = (0.125, 0.445)
    cfg = replace(CONFIG, protocol=replace(CONFIG.protocol, iti_s=(3.0, 3.0)))
    trials, _ = run(long_arm, short_arm, schedule("GGG", [centre] * 3, iti=3.0), config=cfg)
    assert trials["pickup_side"].tolist() == ["A", "A", "A"]
    trials, _ = run(short_arm, long_arm, schedule("GGG", [centre] * 3, iti=3.0), config=cfg)
    assert trials["pickup_side"].tolist() == ["B", "B", "B"]


def test_a_far_target_is_passed_and_placed_by_the_receiver():
    papa = papa_actor()
    # M is 0.90 m from A's rest: 0.90 / 0.5644 = 1.595 > sigma_s = 1.42 -> alpha_s < -alpha_c
    trials, frames = run(papa, papa, schedule("M", [(0.10, 0.30)]))
    t = trials.iloc[0]
    assert (t["pickup_side"], bool(t["passed"]), t["receive_side"], t["place_side"]) == (
        "A",
        True,
        "B",
        "B",
    )
    assert t["appear_time"] < t["pickup_time"] < t["release_time"] < t["receive_time"]
    assert t["receive_time"] < t["place_time"] and t["outcome"] == "placed"
    # released within the arrival tolerance of one of the pass points near B's rest hand
    pts = pass_points(GEOMETRY, "B", CONFIG.protocol)
    gap = np.hypot(pts[:, 0] - t["release_x"], pts[:, 1] - t["release_y"]).min()
    assert gap <= papa.movement.arrival_tolerance_m + 1e-9
    # the release lifted A's hand above the release height
    lift = frames[
        (frames["point"] == "hand_A")
        & (frames["time"].between(*t[["pickup_time", "receive_time"]]))
    ]
    assert lift["z"].max() >= GEOMETRY.lift_height_m


def test_near_targets_are_not_passed():
    papa = papa_actor()
    # from A's rest R is 0.675 m: alpha_s = (1.42 - 0.675 / 0.5644) * 4 = 0.90; G is 0.735 m
    # from either rest: alpha_s = 0.47; both beyond +alpha_c -> carry it
    trials, _ = run(papa, papa, schedule("RGG", [(0.10, 0.30)] * 3))
    assert trials["passed"].tolist() == [False] * 3
    assert (trials["pickup_side"] == trials["place_side"]).all()


def test_receiver_does_not_pass_back():
    # B would pass everything it picked up (sigma_s tiny), but it only receives here
    papa = papa_actor()
    greedy = replace(papa, decision=replace(papa.decision, sigma_s=0.1))
    trials, _ = run(papa, greedy, schedule("M", [(0.10, 0.30)]))
    assert trials["receive_side"].tolist() == ["B"] and trials["place_side"].tolist() == ["B"]


def test_frames_holder_agrees_with_logged_events_within_two_frames():
    people = HumanPopulation()
    rng = np.random.default_rng(3)
    a, b = people.draw(rng, papa_actor()), people.draw(rng, papa_actor())
    sched = schedule("MYGBRMYGBR", [(0.05 + 0.015 * k, 0.30 + 0.029 * k) for k in range(10)])
    trials, frames = run(a, b, sched, seed=4)
    disc = frames[frames["point"] == "disc"]
    assert (trials["outcome"] == "placed").all()
    for _, t in trials.iterrows():
        d = disc[disc["trial"] == t["trial"]]
        held = d[d["holder"] == t["pickup_side"]]
        assert 0 <= held["time"].iloc[0] - t["pickup_time"] <= 2 * FRAME_DT
        last = d[d["holder"].notna()]["time"].iloc[-1]
        assert 0 <= t["place_time"] - last <= 2 * FRAME_DT
        if t["passed"]:
            recv = d[(d["holder"] == t["receive_side"]) & (d["time"] > t["release_time"])]
            assert 0 <= recv["time"].iloc[0] - t["receive_time"] <= 2 * FRAME_DT


def test_disc_moves_with_its_holder_at_a_fixed_offset():
    papa = papa_actor()
    _, frames = run(papa, papa, schedule("G", [(0.12, 0.40)]))
    wide = frames.pivot_table(index="time", columns="point", values=["x", "y"], observed=True)
    held = frames[(frames["point"] == "disc") & (frames["holder"] == "A")]["time"]
    offset = (wide["x"]["disc"] - wide["x"]["hand_A"]).loc[held]
    assert offset.std() < 1e-9 and len(held) > 20
    # the offset is the touch: about the contact distance
    dist = np.hypot(offset, (wide["y"]["disc"] - wide["y"]["hand_A"]).loc[held])
    assert dist.iloc[0] == pytest.approx(GEOMETRY.contact_distance_m, abs=0.02)


def test_logger_times_are_70_hz_and_points_complete():
    papa = papa_actor()
    _, frames = run(papa, papa, schedule("GB", [(0.12, 0.40), (0.15, 0.50)]))
    for _, g in frames.groupby(["trial", "point"], observed=True):
        dt = np.diff(g["time"].to_numpy())
        np.testing.assert_allclose(dt, FRAME_DT, atol=1e-9)
    counts = frames.groupby("point", observed=True).size()
    assert set(counts.index) == set(POINTS) and counts.nunique() == 1
    hands = frames[frames["point"] != "disc"]
    assert hands["z"].min() == 0.0 and (frames[frames["point"] == "disc"]["z"] == 0).all()


def test_log_jitter_makes_uneven_but_increasing_times():
    papa = papa_actor()
    cfg = replace(CONFIG, protocol=replace(CONFIG.protocol, log_jitter=0.3))
    _, frames = run(papa, papa, schedule("G", [(0.12, 0.40)]), config=cfg)
    dt = np.diff(frames[frames["point"] == "disc"]["time"].to_numpy())
    assert (dt > 0).all() and dt.min() < 0.8 * FRAME_DT and dt.max() > 1.2 * FRAME_DT
    assert np.median(dt) == pytest.approx(FRAME_DT, rel=0.05)


def test_time_limit_gives_a_timeout():
    # two identical noiseless actors at rest and a disc exactly between them: alpha = 0 and
    # both decisions start at the unstable fixed point x = 0, so nobody ever acts
    papa = papa_actor()
    cfg = replace(CONFIG, protocol=replace(CONFIG.protocol, time_limit_s=3.0))
    middle = (0.05, 0.445)
    trials, frames = run(papa, papa, schedule("GG", [middle, middle]), config=cfg)
    assert trials["outcome"].tolist() == ["timeout", "timeout"]
    assert trials["pickup_side"].isna().all()
    assert frames.groupby("trial")["time"].agg(lambda s: s.max() - s.min()).min() >= 3.0


def test_agents_and_humans_differ_in_noise():
    papa = papa_actor()
    human = HumanPopulation().draw(np.random.default_rng(1), papa)
    assert papa.noise.drive_noise_sd == 0 and human.noise.drive_noise_sd > 0
    assert isinstance(human, ActorParams) and human.kind == "human"
