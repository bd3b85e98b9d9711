"""Sums in NumPy's order, for compiled code that must reproduce NumPy-built trees exactly.

``ndarray.sum`` adds a contiguous run pairwise (eight running partial sums, runs over 128
split in halves); a compiled left-to-right loop rounds differently, and C4.5's comparisons
at a tolerance of 1e-6 can then flip. ``pairwise_sum`` is NumPy's algorithm; ``column_sums``
is ``dist.sum(axis=0)`` of a (branches x classes) table: rows added one after the other,
unless the table has one column (then NumPy sums that contiguous column pairwise).
"""

from __future__ import annotations

import numpy as np

from papa_analysis.jit import njit_cached

_BLOCK = 128


@njit_cached
def pairwise_sum(a: np.ndarray) -> float:
    """``a.sum()`` of a 1-D float array, rounded as NumPy rounds it."""
    n = a.size
    if n < 8:
        total = 0.0
        for i in range(n):
            total += a[i]
        return total
    if n <= _BLOCK:
        r0, r1, r2, r3 = a[0], a[1], a[2], a[3]
        r4, r5, r6, r7 = a[4], a[5], a[6], a[7]
        i = 8
        while i < n - n % 8:
            r0 += a[i]
            r1 += a[i + 1]
            r2 += a[i + 2]
            r3 += a[i + 3]
            r4 += a[i + 4]
            r5 += a[i + 5]
            r6 += a[i + 6]
            r7 += a[i + 7]
            i += 8
        total = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
        while i < n:
            total += a[i]
            i += 1
        return total
    half = n // 2
    half -= half % 8
    return pairwise_sum(a[:half]) + pairwise_sum(a[half:])


@njit_cached
def column_sums(dist: np.ndarray) -> np.ndarray:
    """``dist.sum(axis=0)`` of a 2-D float array, rounded as NumPy rounds it."""
    n_rows, n_cols = dist.shape
    out = np.zeros(n_cols)
    if n_cols == 1:
        out[0] = pairwise_sum(np.ascontiguousarray(dist[:, 0]))
        return out
    for i in range(n_rows):
        for c in range(n_cols):
            out[c] += dist[i, c]
    return out


@njit_cached
def row_sums(dist: np.ndarray) -> np.ndarray:
    """``dist.sum(axis=1)`` of a 2-D float array, rounded as NumPy rounds it."""
    out = np.empty(dist.shape[0])
    for i in range(dist.shape[0]):
        out[i] = pairwise_sum(dist[i])
    return out
