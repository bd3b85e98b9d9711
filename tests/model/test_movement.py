"""A single reach: a bell-shaped speed profile, as the paper reports for human movements."""

from __future__ import annotations

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.model.movement import simulate_reach
from papa_analysis.model.params import MovementParams

REST_A = (0.825, 0.15)
DISC = (0.125, 0.445)  # the middle of the appearance box: a 0.76 m reach


def test_single_reach_is_bell_shaped():
    reach = simulate_reach(REST_A, DISC)
    v = reach["speed"].to_numpy()
    k = int(np.argmax(v))
    # one peak: speed rises (non-decreasing) to it and falls (non-increasing) after it
    assert (np.diff(v[: k + 1]) >= -1e-12).all()
    assert (np.diff(v[k:]) <= 1e-12).all()
    # the paper (section 2.2.2): mean peak 1.23 m/s at 57 % of the movement; the calibration
    # bands of the issue are 1.0-1.45 m/s and 45-65 %
    assert 1.0 <= v[k] <= 1.45
    assert 0.45 <= reach["time"].iloc[k] / reach["time"].iloc[-1] <= 0.65
    assert reach["distance"].iloc[-1] < MovementParams().arrival_tolerance_m


def test_reach_aimed_at_the_goal_is_straight():
    reach = simulate_reach((0.0, 0.0), (0.8, 0.0))
    assert reach["y"].abs().max() < 1e-12


def test_peak_speed_grows_with_distance():
    peaks = [simulate_reach((0.0, 0.0), (d, 0.0))["speed"].max() for d in (0.2, 0.5, 0.8, 1.4)]
    assert np.all(np.diff(peaks) > 0)


def test_reach_bad_arguments():
    with pytest.raises(InputError, match="rate_hz must be a finite number > 0"):
        simulate_reach(REST_A, DISC, rate_hz=0)
    with pytest.raises(InputError, match="max_time_s must be a finite number > 0"):
        simulate_reach(REST_A, DISC, max_time_s=-1)
    with pytest.raises(InputError, match=r"start must be a pair \(x, y\)"):
        simulate_reach((0.1, 0.2, 0.3), DISC)
    with pytest.raises(InputError, match="goal y must be a finite number"):
        simulate_reach(REST_A, (0.1, None))
    with pytest.raises(InputError, match="was not reached"):
        simulate_reach(REST_A, DISC, max_time_s=0.2)
