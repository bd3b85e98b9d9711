"""Speed-based movement segmentation (papa_analysis.events.movements)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.events import movement_segments, planar_speed, track_speed
from tests.events.synthetic import point_track

RATE = 70.0
# minimum-jerk reach: speed = D/T * 30 tau^2 (1 - tau)^2, peak 1.875 D/T at tau = 0.5;
# 5 % of peak at tau (1 - tau) = sqrt(0.05 * 1.875 / 30), i.e. tau = 0.059434 and 0.940566
TAU_ON, TAU_OFF = 0.059434, 0.940566


def _reach(t, start, duration, distance):
    tau = np.clip((t - start) / duration, 0, 1)
    return distance * (10 * tau**3 - 15 * tau**4 + 6 * tau**5)


def _frames(x, t, point="hand_A", trial=1):
    return point_track(0.2 + np.asarray(x), t, point=point, trial=trial, y=0.3)


def test_one_minimum_jerk_reach():
    t = np.arange(0, 2, 1 / RATE)
    m = movement_segments(_frames(_reach(t, 0.5, 0.8, 0.6), t), smooth_s=0)
    assert len(m) == 1
    row = m.iloc[0]
    # analytic minimum-jerk values (see TAU_ON); a sample is at most one period off
    assert row["t_start"] == pytest.approx(0.5 + 0.8 * TAU_ON, abs=1 / RATE)
    assert row["t_end"] == pytest.approx(0.5 + 0.8 * TAU_OFF, abs=1 / RATE)
    assert row["peak_speed_m_s"] == pytest.approx(1.875 * 0.6 / 0.8, rel=0.01)
    assert row["t_peak"] == pytest.approx(0.9, abs=1 / RATE)
    assert row["peak_fraction"] == pytest.approx(0.5, abs=0.03)
    # position at TAU_ON: 10 tau^3 - 15 tau^4 + 6 tau^5 = 0.0019167 of the distance
    assert row["distance_m"] == pytest.approx(0.6 * (1 - 2 * 0.0019167), abs=0.005)
    assert row["threshold_m_s"] == pytest.approx(0.05 * row["peak_speed_m_s"])
    assert row["truncated"] == "" and row["side"] == "A" and row["movement"] == 1


def test_uneven_sampling_uses_the_recorded_times():
    rng = np.random.default_rng(0)
    t = np.cumsum(rng.uniform(0.5, 1.5, 200)) / RATE
    speed = planar_speed(t, 0.3 * t, 0.4 * t, smooth_s=0)
    np.testing.assert_allclose(speed, 0.5)  # a straight line at 0.5 m/s, exactly


def test_two_reaches_jitter_and_fixed_threshold():
    t = np.arange(0, 3, 1 / RATE)
    x = _reach(t, 0.3, 0.6, 0.4) + _reach(t, 1.6, 0.8, -0.5)
    x = x + np.random.default_rng(1).normal(0, 0.0005, t.size)
    m = movement_segments(_frames(x, t))
    assert m["movement"].tolist() == [1, 2]
    assert m["t_start"].tolist() == pytest.approx(
        [0.3 + 0.6 * TAU_ON, 1.6 + 0.8 * TAU_ON], abs=0.05
    )
    still = movement_segments(_frames(np.random.default_rng(2).normal(0, 0.0005, t.size), t))
    assert still.empty  # tracker jitter never reaches 0.2 m/s
    fixed = movement_segments(_frames(x, t), threshold_m_s=0.5)
    assert (fixed["threshold_m_s"] == 0.5).all()
    assert (fixed["duration_s"] < m["duration_s"]).all()


def test_truncated_movements_and_participants():
    t = np.arange(0, 1.5, 1 / RATE)
    x = _reach(t, -0.2, 0.8, 0.6)  # already moving at the first sample
    frames = pd.concat([_frames(x, t), _frames(_reach(t, 0.3, 0.8, 0.6), t, point="hand_B")])
    holey = frames.copy()
    holey.loc[(holey["point"] == "hand_B") & (holey["time"].between(0.6, 0.7)), "x"] = np.nan
    blocks = pd.DataFrame(
        {"session_id": ["S1"], "block": [1], "actor_A": ["P1"], "actor_B": ["P2"]}
    )
    m = movement_segments(holey, blocks=blocks)
    # hand_A moves at the first sample; hand_B's reach is cut by the drop-out at 0.6-0.7 s
    cut = m.groupby("point")["truncated"].agg(list).to_dict()
    assert cut["hand_A"][0] == "start" and "end" in cut["hand_B"] and "" not in cut["hand_B"]
    assert dict(zip(m["point"], m["participant_id"], strict=False)) == {
        "hand_A": "P1",
        "hand_B": "P2",
    }
    whole = movement_segments(frames[frames["point"] == "hand_B"])
    assert (whole["truncated"] == "").all()


def test_points_and_bad_inputs():
    t = np.arange(0, 1, 1 / RATE)
    f = _frames(_reach(t, 0.1, 0.6, 0.5), t, point="extra_stylus")
    with pytest.raises(InputError, match=r"no hand_\* point.*\['extra_stylus'\]"):
        movement_segments(f)
    assert len(movement_segments(f, points=["extra_stylus"])) == 1
    assert movement_segments(f, points=["extra_stylus"])["side"].isna().all()
    with pytest.raises(InputError, match=r"point\(s\) \['hand_A'\] not in frames"):
        movement_segments(f, points=["hand_A"])
    with pytest.raises(InputError, match="onset_fraction must be a finite number > 0"):
        movement_segments(f, points=["extra_stylus"], onset_fraction=0)
    with pytest.raises(InputError, match="threshold_m_s must be a finite number > 0"):
        movement_segments(f, points=["extra_stylus"], threshold_m_s=-1.0)
    with pytest.raises(InputError, match="smooth_s must be a finite number >= 0"):
        movement_segments(f, points=["extra_stylus"], smooth_s=np.nan)
    with pytest.raises(InputError, match=r"frames lacks column\(s\) \['y'\]"):
        movement_segments(f.drop(columns="y"))


def test_speed_over_chosen_dimensions_for_vertical_reaches():
    t = np.arange(0, 1.5, 1 / RATE)
    lift = _frames(np.full(t.size, 0.4), t).assign(z=_reach(t, 0.3, 0.6, 0.5))
    assert movement_segments(lift).empty  # no movement in the table plane
    up = movement_segments(lift, dims=("x", "y", "z"))
    assert len(up) == 1 and up["dims"].iloc[0] == "x+y+z" and up["truncated"].iloc[0] == ""
    assert up["distance_m"].iloc[0] == pytest.approx(0.5, abs=0.01)
    speed = track_speed(t, lift[["x", "y", "z"]].to_numpy(), smooth_s=0)
    assert np.nanmax(speed) == pytest.approx(up["peak_speed_m_s"].iloc[0], rel=0.05)
    with pytest.raises(InputError, match="dims: expected distinct names"):
        movement_segments(lift, dims=("x", "w"))
