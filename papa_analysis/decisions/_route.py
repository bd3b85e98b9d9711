"""Sending a node's weighted rows down its test, compiled (called at every node while a tree
is grown, pruned and applied)."""

from __future__ import annotations

import math

import numpy as np

from papa_analysis.decisions._scan import SMALL
from papa_analysis.jit import njit_cached


@njit_cached
def branches(X: np.ndarray, feature: int, threshold: float, rows: np.ndarray) -> np.ndarray:
    """Branch of each row under a test, -1 where the value is missing.

    A NaN ``threshold`` marks a nominal test (the branch is the value's index); otherwise
    ``x <= threshold`` is branch 0 and ``x > threshold`` branch 1.
    """
    out = np.empty(rows.size, np.intp)
    nominal = math.isnan(threshold)
    for i in range(rows.size):
        value = X[rows[i], feature]
        if math.isnan(value):
            out[i] = -1
        elif nominal:
            out[i] = int(value)
        else:
            out[i] = 1 if value > threshold else 0
    return out


@njit_cached
def route(
    X: np.ndarray,
    feature: int,
    threshold: float,
    rows: np.ndarray,
    w: np.ndarray,
    shares: np.ndarray,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Rows and weights of every branch, one after the other.

    Branch ``i`` gets its rows with a known value in their order, then (when its share
    exceeds ``SMALL``) every row with a missing value, its weight times ``shares[i]``.

    Returns
    -------
    rows, weights : numpy.ndarray
        All branches' rows and weights, concatenated.
    bounds : numpy.ndarray of shape (n_branches + 1,)
        Branch ``i`` is ``rows[bounds[i]:bounds[i + 1]]``.
    known : numpy.ndarray of shape (n_branches,)
        Number of rows with a known value in each branch.
    """
    n_branches = shares.size
    branch = branches(X, feature, threshold, rows)
    known = np.zeros(n_branches, np.intp)
    n_missing = 0
    for b in branch:
        if b < 0:
            n_missing += 1
        else:
            known[b] += 1
    bounds = np.zeros(n_branches + 1, np.intp)
    for i in range(n_branches):
        size = known[i] + (n_missing if n_missing and shares[i] > SMALL else 0)
        bounds[i + 1] = bounds[i] + size
    out_rows = np.empty(bounds[-1], np.intp)
    out_w = np.empty(bounds[-1])
    fill = bounds[:-1].copy()
    for j in range(rows.size):
        b = branch[j]
        if b >= 0:
            out_rows[fill[b]] = rows[j]
            out_w[fill[b]] = w[j]
            fill[b] += 1
    if n_missing:
        for i in range(n_branches):
            if shares[i] <= SMALL:
                continue
            for j in range(rows.size):
                if branch[j] < 0:
                    out_rows[fill[i]] = rows[j]
                    out_w[fill[i]] = w[j] * shares[i]
                    fill[i] += 1
    return out_rows, out_w, bounds, known
