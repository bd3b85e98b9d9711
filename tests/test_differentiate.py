"""Shared differentiation: segmented central differences and moving averages."""

from __future__ import annotations

import numpy as np
import pandas as pd

from papa_analysis.differentiate import central_difference, segment_moving_average
from papa_analysis.events import planar_speed


def test_moving_average_matches_pandas_rolling_per_segment():
    rng = np.random.default_rng(3)
    v = rng.normal(size=(40, 2))
    v[[4, 17], 0] = np.nan
    starts, lengths = np.array([0, 11, 25]), np.array([11, 14, 15])
    ours = segment_moving_average(v, starts, lengths, 5)
    for s, n in zip(starts, lengths, strict=True):
        # pandas' rolling mean is the reference semantics (min_periods=1, centred)
        ref = pd.DataFrame(v[s : s + n]).rolling(5, center=True, min_periods=1).mean().to_numpy()
        np.testing.assert_allclose(ours[s : s + n], ref, rtol=1e-12)


def test_planar_speed_never_differences_across_segments():
    t = np.r_[np.arange(10) / 70, 5 + np.arange(10) / 70]
    x = np.r_[0.5 * t[:10], 3.0 + 0.2 * (t[10:] - 5)]
    speed = planar_speed(t, x, np.zeros_like(x), smooth_s=0.05, starts=np.array([0, 10]))
    np.testing.assert_allclose(speed[:10], 0.5, rtol=1e-9)
    np.testing.assert_allclose(speed[10:], 0.2, rtol=1e-9)


def test_planar_speed_short_segment_is_nan():
    t = np.array([0.0, 0.1, 1.0, 1.1, 1.2])
    speed = planar_speed(t, t, t, smooth_s=0, starts=np.array([0, 2]))
    assert np.isnan(speed[:2]).all() and np.isfinite(speed[2:]).all()


def test_central_difference_equals_numpy_gradient_edge_order_2():
    t = np.cumsum(np.random.default_rng(1).uniform(0.01, 0.02, 30))
    f = np.sin(t)[:, None]
    ours = central_difference(t, f, np.array([0]), np.array([30]))[:, 0]
    np.testing.assert_allclose(ours, np.gradient(f[:, 0], t, edge_order=2), rtol=1e-10)
