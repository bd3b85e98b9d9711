"""Derivatives of sampled signals on their real, unevenly spaced time stamps.

Shared by :mod:`papa_analysis.events` (movement onsets) and :mod:`papa_analysis.kinematics`
(velocity profiles), so both differentiate the same way: the second-order finite difference
for uneven spacing (exact for quadratic motion; equal to
``numpy.gradient(f, t, edge_order=2)``), computed for many concatenated segments at once.
"""

from __future__ import annotations

import numpy as np


def central_difference(
    t: np.ndarray, f: np.ndarray, starts: np.ndarray, lengths: np.ndarray
) -> np.ndarray:
    """Derivative of several concatenated segments at once (formula in the module notes).

    Parameters
    ----------
    t : numpy.ndarray, shape (N,)
        Times of all segments, back to back; strictly increasing within each segment.
    f : numpy.ndarray, shape (N, d)
        Values at those times.
    starts, lengths : numpy.ndarray of int
        First index and number of samples (>= 3) of each segment; together they tile
        ``0 .. N-1``.

    Returns
    -------
    numpy.ndarray, shape (N, d)
        ``df/dt`` at every sample, never mixing samples of different segments.

    Examples
    --------
    >>> t = np.array([0.0, 1.0, 3.0, 0.0, 0.5, 1.0])
    >>> central_difference(t, t[:, None] ** 2, np.array([0, 3]), np.array([3, 3]))[:, 0]
    array([0., 2., 6., 0., 1., 2.])
    """
    first = starts
    last = starts + lengths - 1
    out = np.empty_like(f)
    # the central formula on the whole array; at segment ends it straddles two segments (even
    # a zero step where segments share a sample), and those rows are overwritten below
    with np.errstate(divide="ignore", invalid="ignore"):
        h1 = (t[1:-1] - t[:-2])[:, None]
        h2 = (t[2:] - t[1:-1])[:, None]
        out[1:-1] = (
            -h2 / (h1 * (h1 + h2)) * f[:-2]
            + (h2 - h1) / (h1 * h2) * f[1:-1]
            + h1 / (h2 * (h1 + h2)) * f[2:]
        )
    h1 = (t[first + 1] - t[first])[:, None]
    h2 = (t[first + 2] - t[first + 1])[:, None]
    out[first] = (
        -(2 * h1 + h2) / (h1 * (h1 + h2)) * f[first]
        + (h1 + h2) / (h1 * h2) * f[first + 1]
        - h1 / (h2 * (h1 + h2)) * f[first + 2]
    )
    h1 = (t[last - 1] - t[last - 2])[:, None]
    h2 = (t[last] - t[last - 1])[:, None]
    out[last] = (
        h2 / (h1 * (h1 + h2)) * f[last - 2]
        - (h1 + h2) / (h1 * h2) * f[last - 1]
        + (2 * h2 + h1) / (h2 * (h1 + h2)) * f[last]
    )
    return out


def segment_moving_average(
    values: np.ndarray, starts: np.ndarray, lengths: np.ndarray, width: int
) -> np.ndarray:
    """Centred moving average of ``width`` samples within each segment, ignoring NaN.

    Near a segment's ends the window is cut at the segment's boundary; NaN values are left
    out of each mean (a window with no finite value gives NaN), like pandas'
    ``rolling(width, center=True, min_periods=1).mean()`` applied per segment.

    Parameters
    ----------
    values : numpy.ndarray, shape (N,) or (N, d)
        Concatenated segments.
    starts, lengths : numpy.ndarray of int
        First index and number of samples of each segment; together they tile ``0 .. N-1``.
    width : int
        Window length in samples (odd).

    Returns
    -------
    numpy.ndarray
        The averages, shaped like ``values``.

    Examples
    --------
    >>> v = np.array([1.0, 2.0, 3.0, 10.0, 20.0])
    >>> segment_moving_average(v, np.array([0, 3]), np.array([3, 2]), 3).tolist()
    [1.5, 2.0, 2.5, 15.0, 15.0]
    """
    flat = values.ndim == 1
    v = values[:, None] if flat else values
    n = v.shape[0]
    finite = np.isfinite(v)
    csum = np.vstack([np.zeros((1, v.shape[1])), np.cumsum(np.where(finite, v, 0.0), axis=0)])
    ccount = np.vstack([np.zeros((1, v.shape[1])), np.cumsum(finite, axis=0)])
    seg = np.repeat(np.arange(starts.size), lengths)
    idx = np.arange(n)
    half = width // 2
    lo = np.maximum(idx - half, starts[seg])
    hi = np.minimum(idx + half + 1, starts[seg] + lengths[seg])
    total = csum[hi] - csum[lo]
    count = ccount[hi] - ccount[lo]
    with np.errstate(invalid="ignore", divide="ignore"):
        out = np.where(count > 0, total / count, np.nan)
    return out[:, 0] if flat else out
