"""Exact ranges of the sums of squares over rounding boxes, against random search."""

from __future__ import annotations

import numpy as np
import pytest
from scipy import optimize

from papa_analysis.errors import InputError
from papa_analysis.stats.intervals import ss_between_range, ss_within_range


def _ssb(n, m):
    return np.sum(n * (m - np.sum(n * m, axis=-1, keepdims=True) / n.sum()) ** 2, axis=-1)


@pytest.mark.parametrize("seed", range(5))
def test_ss_between_range_bounds_every_point_and_is_attained(seed):
    rng = np.random.default_rng(seed)
    k = int(rng.integers(2, 6))
    n = rng.integers(1, 20, k).astype(float)
    centre = rng.normal(0, 1, k)
    half = rng.uniform(0, 0.6, k)
    lo, hi = ss_between_range(n, centre - half, centre + half)
    samples = rng.uniform(centre - half, centre + half, size=(20_000, k))
    values = _ssb(n, samples)
    assert values.min() >= lo - 1e-12 and values.max() <= hi + 1e-12
    # attained: the maximum at a vertex (2000 random vertices cover all 2^k), the minimum
    # where a generic bounded optimiser finds it (the function is convex)
    vertices = np.where(rng.random((2000, k)) < 0.5, centre - half, centre + half)
    assert _ssb(n, vertices).max() == pytest.approx(hi, rel=1e-12)
    best = optimize.minimize(
        lambda m: _ssb(n, m),
        centre,
        bounds=list(zip(centre - half, centre + half, strict=True)),
        method="L-BFGS-B",
        options={"ftol": 1e-15, "gtol": 1e-12},
    )
    assert best.fun == pytest.approx(lo, abs=1e-7)


def test_overlapping_means_can_have_no_spread():
    assert ss_between_range(np.array([3, 4]), np.array([0.0, 0.5]), np.array([1.0, 2.0]))[0] == 0


def test_ss_within_range():
    lo, hi = ss_within_range(np.array([10, 10]), np.array([1.0, 2.0]), np.array([1.5, 2.5]))
    assert (lo, hi) == pytest.approx((9 * 1 + 9 * 4, 9 * 2.25 + 9 * 6.25))


def test_bad_ranges():
    with pytest.raises(InputError, match="lower bound exceeds"):
        ss_between_range(np.array([1, 1]), np.array([1.0, 0.0]), np.array([0.0, 1.0]))
    with pytest.raises(InputError, match="at most 12 groups"):
        ss_between_range(np.ones(13), np.zeros(13), np.ones(13))
