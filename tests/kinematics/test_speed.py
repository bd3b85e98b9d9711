"""speed(): the non-uniform central difference, smoothing, NaN handling, refusals."""

from __future__ import annotations

import numpy as np
import pytest

from papa_analysis.differentiate import central_difference
from papa_analysis.errors import InputError
from papa_analysis.kinematics import speed

from .synthetic import PEAK_FACTOR, min_jerk_position, min_jerk_speed, uneven_times


def test_equals_numpy_gradient_edge_order_2_on_uneven_times():
    rng = np.random.default_rng(0)
    t = uneven_times(0.0, 1.0, 70, rng)
    xyz = rng.normal(size=(len(t), 3)).cumsum(axis=0)
    expected = np.linalg.norm(np.gradient(xyz, t, axis=0, edge_order=2), axis=1)
    assert np.allclose(speed(t, xyz), expected, rtol=1e-12, atol=1e-12)


def test_exact_for_quadratic_motion_including_the_ends():
    t = np.array([0.0, 0.013, 0.031, 0.04, 0.071, 0.08])
    x = 3.0 * t**2 - 2.0 * t + 0.1  # velocity 6 t - 2, exact for a 3-point stencil
    assert np.allclose(speed(t, x), np.abs(6 * t - 2), atol=1e-12)


def test_constant_velocity_in_3d():
    t = np.sort(np.random.default_rng(1).uniform(0, 2, 30))
    v = np.array([0.3, -0.4, 1.2])
    assert np.allclose(speed(t, t[:, None] * v), np.linalg.norm(v), rtol=1e-12)


def test_minimum_jerk_peak_is_1_875_l_over_t_at_half_time():
    length, duration = 0.8, 0.65
    t = uneven_times(2.0, duration, 500, np.random.default_rng(2))
    s = speed(t, length * min_jerk_position((t - 2.0) / duration))
    i = int(np.argmax(s))
    assert s[i] == pytest.approx(PEAK_FACTOR * length / duration, rel=1e-4)
    assert (t[i] - 2.0) / duration == pytest.approx(0.5, abs=0.005)
    truth = min_jerk_speed((t - 2.0) / duration, length, duration)
    assert np.abs(s - truth).max() < 1e-3 * s.max()


def test_nan_spreads_to_the_stencil_only():
    t = np.linspace(0, 1, 8)
    x = t.copy()
    x[3] = np.nan
    s = speed(t, x)
    assert np.isnan(s).tolist() == [False, False, True, True, True, False, False, False]
    x = t.copy()
    x[0] = np.nan
    assert np.isnan(speed(t, x)).tolist() == [True, True] + [False] * 6


def test_segments_never_mix_in_the_batched_form():
    t = np.array([0.0, 0.1, 0.3, 5.0, 5.2, 5.3, 5.5])
    f = np.concatenate([t[:3] * 2, 100 - t[3:]])[:, None]
    d = central_difference(t, f, np.array([0, 3]), np.array([3, 4]))[:, 0]
    assert np.allclose(d, [2, 2, 2, -1, -1, -1, -1])


def test_savgol_smoothing_reduces_noise():
    rng = np.random.default_rng(3)
    length, duration = 0.7, 0.8
    t = uneven_times(0.0, duration, 70, rng)
    x = length * min_jerk_position(t / duration) + rng.normal(0, 0.002, len(t))
    truth = min_jerk_speed(t / duration, length, duration)
    raw = np.abs(speed(t, x) - truth)[3:-3].mean()
    smooth = np.abs(speed(t, x, smooth=("savgol", 0.1, 2)) - truth)[3:-3].mean()
    assert smooth < 0.6 * raw


def test_savgol_keeps_linear_motion_exact_on_uneven_times():
    t = uneven_times(0.0, 1.0, 60, np.random.default_rng(4))
    xyz = np.column_stack([0.5 * t, -0.2 * t, 0.1 + 0 * t])
    s = speed(t, xyz, smooth=("savgol", 0.2, 3))
    assert np.allclose(s, np.hypot(0.5, 0.2), rtol=1e-9)


@pytest.mark.parametrize(
    ("t", "x", "kwargs", "match"),
    [
        ([0.0, 0.1], [0.0, 1.0], {}, "at least 3 samples to differentiate, got 2"),
        ([0.0, 0.1, 0.1, 0.2], [0, 1, 2, 3], {}, r"strictly increasing; t\[1\] = 0.1"),
        ([0.0, 0.2, 0.1], [0, 1, 2], {}, "strictly increasing"),
        ([0.0, np.nan, 0.2], [0, 1, 2], {}, "non-finite"),
        ([0.0, 0.1, 0.2], [[0, 1]] * 2, {}, "same n"),
        ([0.0, 0.1, 0.2], [0, 1, 2], {"smooth": ("lowess", 0.1, 2)}, "smooth must be None"),
        ([0.0, 0.1, 0.2], [0, 1, 2], {"smooth": ("savgol", -1, 2)}, "smooth must be None"),
        ([0.0, 0.1, 0.2], [0, 1, 2], {"smooth": ("savgol", 0.1, 2.5)}, "smooth must be None"),
        (
            [0.0, 0.1, 0.2, 0.3],
            [0, np.nan, 2, 3],
            {"smooth": ("savgol", 0.3, 2)},
            "missing \\(NaN\\) samples",
        ),
        (
            np.linspace(0, 0.2, 5),
            np.arange(5.0),
            {"smooth": ("savgol", 1.0, 2)},
            "shorter than the smoothing window",
        ),
        (
            np.linspace(0, 1, 11),
            np.arange(11.0),
            {"smooth": ("savgol", 0.1, 3)},
            "must span more than polyorder = 3",
        ),
    ],
)
def test_refusals(t, x, kwargs, match):
    with pytest.raises(InputError, match=match):
        speed(t, x, **kwargs)


def test_segments_sharing_a_boundary_sample():
    # back-to-back movements share the sample at which one ends and the next starts
    t = np.array([0.0, 0.1, 0.2, 0.2, 0.3, 0.45])
    f = np.array([0.0, 0.1, 0.2, 0.2, 0.4, 0.7])[:, None]
    d = central_difference(t, f, np.array([0, 3]), np.array([3, 3]))[:, 0]
    assert np.allclose(d, [1, 1, 1, 2, 2, 2])
