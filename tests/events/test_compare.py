"""Comparing derived with logged events (papa_analysis.events.compare)."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.events import compare_events

PERIOD = 1 / 70


def _trials() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "session_id": ["S1", "S1", "S1"],
            "block": [1, 1, 1],
            "trial": [1, 2, 3],
            "color": ["G", "M", "R"],
            "outcome": ["placed", "placed", "timeout"],
            "pickup_side": ["A", "B", None],
            "pickup_time": [1.0, 2.0, np.nan],
            "passed": pd.array([False, True, False], dtype="boolean"),
            "release_time": [np.nan, 2.5, np.nan],
            "release_x": [np.nan, 0.7, np.nan],
            "release_y": [np.nan, 0.6, np.nan],
            "place_time": [1.8, 3.1, np.nan],
        }
    )


def test_identical_tables_agree_everywhere():
    t = _trials()
    result = compare_events(t, t.copy(), PERIOD)
    assert result.agreement_rate == 1.0 and result.n_trials == 3
    assert set(result.by_field["field"]) == {
        "outcome",
        "pickup_side",
        "pickup_time",
        "passed",
        "release_time",
        "release_x",
        "release_y",
        "place_time",
    }
    assert (result.per_trial["disagreements"] == "").all()
    assert "3 of 3 trials (100.0 %" in result.summary()


def test_time_tolerance_is_in_frames():
    t = _trials()
    d = t.copy()
    d.loc[0, "pickup_time"] += 1.9 * PERIOD  # within 2 frames
    d.loc[1, "place_time"] += 3.0 * PERIOD  # outside
    result = compare_events(t, d, PERIOD)
    per = result.per_trial.set_index("trial")
    assert per.loc[1, "agree"] and not per.loc[2, "agree"]
    assert per.loc[2, "disagreements"] == "place_time: logged 3.1000, derived 3.1429 (3.0 frames)"
    assert per.loc[2, "max_time_error_frames"] == pytest.approx(3.0)
    assert result.agreement_rate == pytest.approx(2 / 3)
    loose = compare_events(t, d, PERIOD, tolerance_frames=3.5)
    assert loose.agreement_rate == 1.0


def test_categories_positions_and_missing_values():
    t = _trials()
    d = t.copy()
    d.loc[0, "pickup_side"] = "B"
    d.loc[1, "release_x"] += 0.05
    d.loc[2, "place_time"] = 5.0  # logged missing, derived present
    per = compare_events(t, d, PERIOD).per_trial.set_index("trial")
    assert per.loc[1, "disagreements"] == "pickup_side: logged 'A', derived 'B'"
    assert per.loc[2, "disagreements"].startswith("release_x: logged 0.7, derived 0.75")
    assert per.loc[3, "disagreements"] == "place_time: logged missing, derived 5.0"
    assert not per["pickup_side_agree"].loc[1] and per["pickup_side_agree"].loc[3]


def test_trials_missing_from_either_side_disagree():
    t = _trials()
    result = compare_events(t.iloc[1:], t.iloc[:2], PERIOD)
    per = result.per_trial.set_index("trial")
    assert per.loc[1, "disagreements"] == "trial missing from the logged table"
    assert per.loc[3, "disagreements"] == "trial missing from the derived table"
    assert per.loc[2, "agree"] and result.n_trials == 3


def test_only_logged_columns_with_values_are_compared():
    t = _trials()[["session_id", "block", "trial", "pickup_side", "pickup_time"]]
    t = t.assign(place_time=np.nan)
    result = compare_events(t, _trials(), PERIOD)
    assert result.by_field["field"].tolist() == ["pickup_side", "pickup_time"]


def test_errors():
    t = _trials()
    with pytest.raises(InputError, match="logged_trials has no event values to compare"):
        compare_events(t[["session_id", "block", "trial", "color"]], t, PERIOD)
    with pytest.raises(InputError, match=r"derived_trials lacks event column\(s\) \['passed'\]"):
        compare_events(t, t.drop(columns="passed"), PERIOD)
    with pytest.raises(InputError, match="tolerance_frames must be a non-negative number"):
        compare_events(t, t, PERIOD, tolerance_frames=-1)
    with pytest.raises(InputError, match="frame_period must be > 0"):
        compare_events(t, t, 0.0)
    with pytest.raises(InputError, match=r"logged_trials lacks column\(s\) \['trial'\]"):
        compare_events(t.drop(columns="trial"), t, PERIOD)
    with pytest.raises(InputError, match=r"derived trials table repeats the trial \['S1', 1, 1\]"):
        compare_events(t, pd.concat([t, t.iloc[[0]]]), PERIOD)
