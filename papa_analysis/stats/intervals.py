"""Exact ranges of one-way test statistics when the group summaries are rounded numbers.

A printed mean or SD stands for an interval (see :mod:`papa_analysis.stats.rounding`), so a
statistic recomputed from printed summaries is only known to lie in a range. The between-
and within-group sums of squares depend on disjoint inputs (means vs SDs), and F, the Tukey
q and (for equal group sizes) the Bayes factor are monotone in them, so their exact ranges
follow from the ranges of the two sums of squares computed here.
"""

from __future__ import annotations

import itertools

import numpy as np
from scipy import optimize

from papa_analysis.errors import InputError

#: Most groups for which the vertices of the box of means are enumerated.
MAX_GROUPS = 12


def ss_between_range(n: np.ndarray, low: np.ndarray, high: np.ndarray) -> tuple[float, float]:
    """Smallest and largest between-group sum of squares over a box of group means.

    Parameters
    ----------
    n : numpy.ndarray
        Group sizes.
    low, high : numpy.ndarray
        Bounds of each group mean.

    Returns
    -------
    tuple of float
        ``(min, max)`` of sum n_i (m_i - m)^2 with m the size-weighted mean of the m_i,
        over every m_i in [low_i, high_i]. The function is convex, so the maximum is at a
        vertex of the box; the minimum equals min over c of sum n_i dist(c, [low_i,
        high_i])^2, a one-dimensional convex problem solved exactly by its root.

    Raises
    ------
    InputError
        If there are more than :data:`MAX_GROUPS` groups or a bound is reversed.

    Examples
    --------
    >>> lo, hi = ss_between_range(np.array([10, 10]), np.array([0.95, 1.95]),
    ...                           np.array([1.05, 2.05]))
    >>> round(lo, 6), round(hi, 6)
    (4.05, 6.05)
    """
    n, low, high = (np.asarray(x, dtype=float) for x in (n, low, high))
    if len(n) > MAX_GROUPS:
        raise InputError(f"ss_between_range: at most {MAX_GROUPS} groups, got {len(n)}")
    if np.any(low > high):
        raise InputError("ss_between_range: a lower bound exceeds its upper bound")

    def ssb(m: np.ndarray) -> float:
        return float(np.sum(n * (m - np.sum(n * m) / np.sum(n)) ** 2))

    hi = max(ssb(np.where(v, high, low)) for v in itertools.product([False, True], repeat=len(n)))
    if low.max() <= high.min():
        return 0.0, hi

    def slope(c: float) -> float:
        return float(np.sum(n * (c - np.clip(c, low, high))))

    c = optimize.brentq(slope, high.min(), low.max(), xtol=1e-14, rtol=4 * np.finfo(float).eps)
    return float(np.sum(n * (c - np.clip(c, low, high)) ** 2)), hi


def ss_within_range(n: np.ndarray, sd_low: np.ndarray, sd_high: np.ndarray) -> tuple[float, float]:
    """Smallest and largest within-group sum of squares, sum (n_i - 1) sd_i^2, over SD bounds.

    Parameters
    ----------
    n : numpy.ndarray
        Group sizes.
    sd_low, sd_high : numpy.ndarray
        Bounds of each group SD (a group of one contributes nothing; its bounds may be NaN).

    Returns
    -------
    tuple of float
        ``(min, max)``; negative lower SD bounds are clipped to 0.

    Examples
    --------
    >>> ss_within_range(np.array([3, 1]), np.array([0.95, np.nan]), np.array([1.05, np.nan]))
    (1.805, 2.205)
    """
    n = np.asarray(n, dtype=float)
    w = np.where(n > 1, n - 1, 0.0)
    lo = np.where(n > 1, np.clip(np.asarray(sd_low, dtype=float), 0.0, None), 0.0)
    hi = np.where(n > 1, np.asarray(sd_high, dtype=float), 0.0)
    return float(np.sum(w * lo**2)), float(np.sum(w * hi**2))
