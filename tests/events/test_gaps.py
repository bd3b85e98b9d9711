"""Tracking gaps: detection, opt-in interpolation, flags and exclusion counts."""

from __future__ import annotations

import logging

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.events import (
    exclude_gap_trials,
    find_gaps,
    flag_gap_trials,
    interpolate_gaps,
)
from tests.events.synthetic import point_track

RATE = 10.0  # 0.1 s steps keep the hand-computed expectations readable


def _track(x, *, trial=1, point="hand_A", time=None, z=0.0) -> pd.DataFrame:
    t = np.arange(len(x)) / RATE if time is None else time
    return point_track(x, t, trial=trial, point=point, z=z)


def test_interior_edge_and_whole_track_gaps():
    nan = np.nan
    frames = pd.concat(
        [
            _track([nan, 1, 2, nan, nan, 5, 6, nan]),
            _track([nan, nan], trial=2),
        ],
        ignore_index=True,
    )
    gaps = find_gaps(frames, RATE)
    # hand-computed from the tracks above
    assert gaps[["trial", "t_start", "t_end", "n_missing", "kind", "edge"]].values.tolist() == [
        [1, 0.0, 0.1, 1, "missing", "start"],
        [1, 0.2, 0.5, 2, "missing", ""],
        [1, 0.6, 0.7, 1, "missing", "end"],
        [2, 0.0, 0.1, 2, "missing", "all"],
    ]
    assert gaps["duration_s"].tolist() == pytest.approx([0.1, 0.3, 0.1, 0.1])
    assert (gaps["point"] == "hand_A").all() and (gaps["session_id"] == "S1").all()


def test_long_time_steps_are_gaps_too():
    frames = _track([0, 1, 2, 3], time=[0.0, 0.1, 0.35, 0.45])
    gaps = find_gaps(frames, RATE)  # 0.25 s > 1.5 x 0.1 s
    assert gaps[["t_start", "t_end", "n_missing", "kind"]].values.tolist() == [
        [0.1, 0.35, 0, "time_step"]
    ]
    assert find_gaps(frames, RATE, k=3.0).empty


def test_missing_height_counts_only_where_heights_are_logged():
    with_z = _track([0, 1, 2], z=[0.0, np.nan, 0.0])
    without_z = _track([0, 1, 2], z=np.nan, point="hand_B")
    gaps = find_gaps(pd.concat([with_z, without_z]), RATE)
    assert gaps[["point", "n_missing"]].values.tolist() == [["hand_A", 1]]


def test_interpolation_fills_short_interior_gaps_only(caplog):
    nan = np.nan
    frames = pd.concat(
        [
            _track([nan, 1, nan, 3, nan, nan, nan, nan, 8], z=[0, 0, nan, 0, 0, 0, 0, 0, 0]),
            _track([0, nan, 2], point="disc", z=nan),
        ],
        ignore_index=True,
    )
    with caplog.at_level(logging.INFO, logger="papa_analysis.events.gaps"):
        repair = interpolate_gaps(frames, max_gap_s=0.25)
    hand = repair.frames[repair.frames["point"] == "hand_A"]
    np.testing.assert_allclose(hand["x"].to_numpy()[1:4], [1.0, 2.0, 3.0])
    assert np.isnan(hand["x"].iloc[0])  # edge gap: never extrapolated
    assert hand["x"].iloc[4:8].isna().all()  # 0.5 s > max_gap_s: left
    assert hand["z"].iloc[2] == 0.0  # both neighbours have z
    disc = repair.frames[repair.frames["point"] == "disc"]
    assert disc["x"].iloc[1] == pytest.approx(1.0) and np.isnan(disc["z"].iloc[1])
    assert repair.n_samples == 2 and len(repair.filled) == 2
    assert "filled 2 sample(s) in 2 gap(s)" in caplog.text
    assert "2 longer or edge gap(s) left" in caplog.text
    assert frames["x"].isna().sum() == 7  # the input is not modified


def test_interpolation_keeps_valid_values_and_row_order():
    frames = _track([0.0, 1.0, 5.0, 3.0], z=[0.0, np.nan, 0.0, 0.0]).iloc[::-1]
    repair = interpolate_gaps(frames, 1.0)
    assert repair.frames.index.tolist() == frames.index.tolist()
    assert repair.frames["x"].tolist() == [3.0, 5.0, 1.0, 0.0]  # x was valid: untouched
    assert repair.frames["z"].tolist() == pytest.approx([0.0, 0.0, 0.0, 0.0])


def test_flags_and_exclusion_counts():
    nan = np.nan
    frames = pd.concat(
        [
            _track([0, nan, 2, 3], trial=1),
            _track([0, nan, nan, nan, nan, 5], trial=2),
            _track([0, 1, 2], trial=3),
            _track([0, nan, nan, nan, nan, 5], trial=3, point="disc"),
        ],
        ignore_index=True,
    )
    trials = pd.DataFrame({"session_id": "S1", "block": 1, "trial": [1, 2, 3, 4]})
    gaps = find_gaps(frames, RATE)
    flags = flag_gap_trials(gaps, 0.3, trials=trials)
    assert flags[["trial", "n_gaps", "n_missing", "excluded"]].values.tolist() == [
        [1, 1, 1, False],
        [2, 1, 4, True],
        [3, 1, 4, True],
        [4, 0, 0, False],
    ]
    assert flags["longest_gap_s"].tolist() == pytest.approx([0.2, 0.5, 0.5, 0.0])
    hands_only = flag_gap_trials(gaps, 0.3, trials=trials, points=["hand_A"])
    assert hands_only["excluded"].tolist() == [False, True, False, False]
    ex = exclude_gap_trials(trials, flags)
    assert ex.kept["trial"].tolist() == [1, 4]
    assert (ex.n_trials, ex.n_excluded, ex.n_kept) == (4, 2, 2)
    assert ex.excluded["trial"].tolist() == [2, 3]
    assert ex.summary() == ("excluded 2 of 4 trials with a tracking gap longer than 0.3 s (2 kept)")
    assert ex.counts() == {"n_trials": 4, "n_excluded_gaps": 2, "n_kept": 2, "max_gap_s": 0.3}
    on_frames = exclude_gap_trials(frames, flags)
    assert set(on_frames.kept["trial"]) == {1} and on_frames.n_trials == 3


def test_gap_input_errors():
    frames = _track([0, 1])
    with pytest.raises(InputError, match="nominal_rate_hz must be a positive number"):
        find_gaps(frames, 0)
    with pytest.raises(InputError, match="k must be a positive number"):
        find_gaps(frames, RATE, k=-1)
    with pytest.raises(InputError, match="max_gap_s must be a positive number"):
        interpolate_gaps(frames, 0)
    with pytest.raises(InputError, match="max_gap_s must be a positive number"):
        flag_gap_trials(find_gaps(frames, RATE), float("nan"))
    with pytest.raises(InputError, match=r"frames lacks column\(s\) \['point'\]"):
        find_gaps(frames.drop(columns="point"), RATE)
    with pytest.raises(InputError, match=r"column 'time' is missing in row\(s\) \[2\]"):
        find_gaps(frames.assign(time=[0.0, np.nan]), RATE)
    with pytest.raises(InputError, match=r"gaps lacks column\(s\) \['duration_s'\]"):
        flag_gap_trials(find_gaps(frames, RATE).drop(columns="duration_s"), 0.1)
    with pytest.raises(InputError, match=r"flags lacks column\(s\) \['excluded'"):
        exclude_gap_trials(frames, pd.DataFrame({"session_id": [], "block": [], "trial": []}))
