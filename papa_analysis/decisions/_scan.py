"""The compiled per-node search of numeric cuts (the hot loop of growing a tree).

For each numeric attribute the node's rows are sorted by value (stably, missing values
left out) and one pass over the sorted rows accumulates the class weights left of each
position, from which every admissible cut's MDL-corrected gain follows. The arithmetic is
done in the same order as C4.5's formulas in :mod:`papa_analysis.decisions._split` (sums
over classes left to right, entropies in bits times weight), so a tree does not depend on
whether this kernel or a plain NumPy evaluation ran. Compiled by numba with ``cache=True``:
the first process compiles (about a second), later ones load the machine code.
"""

from __future__ import annotations

import math

import numpy as np

from papa_analysis.jit import njit_cached

SMALL = 1e-6
_LN2 = math.log(2.0)


@njit_cached(inline="always")
def xlog2x_scalar(a: float) -> float:
    """``a * log2(a)``, 0 below ``SMALL`` (C4.5's convention for empty bags)."""
    if a >= SMALL:
        return a * math.log(a) / _LN2
    return 0.0


@njit_cached
def _gain_ratio(gain: float, left: float, right: float, known: float, total: float) -> float:
    if known <= SMALL:
        return 0.0
    split_info = (
        xlog2x_scalar(total)
        - (xlog2x_scalar(left) + xlog2x_scalar(right))
        - xlog2x_scalar(total - known)
    )
    if abs(split_info) < SMALL:
        return 0.0
    return gain / (split_info / total)


@njit_cached
def numeric_cuts(
    X: np.ndarray,
    y: np.ndarray,
    rows: np.ndarray,
    w: np.ndarray,
    features: np.ndarray,
    n_classes: int,
    min_num_obj: int,
    total: float,
) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """The best binary cut of each numeric attribute at a node.

    Parameters
    ----------
    X : numpy.ndarray of shape (n_samples, n_features)
        Encoded features, NaN missing.
    y : numpy.ndarray of int
        Class index of every training row.
    rows, w : numpy.ndarray
        The node's row indices and their weights.
    features : numpy.ndarray of int
        The numeric attributes to search.
    n_classes, min_num_obj : int
        Number of classes and J48's ``-M``.
    total : float
        The node's total weight.

    Returns
    -------
    found : numpy.ndarray of bool
        Whether the attribute has an admissible cut with positive corrected gain.
    gain, ratio, threshold : numpy.ndarray of float
        Its MDL-corrected info gain, gain ratio and cut (before moving it to a training
        value).
    dist : numpy.ndarray of shape (n_attributes, 2, n_classes)
        Class weights left and right of the cut, over rows with a known value.
    """
    k = n_classes
    n_features = features.size
    found = np.zeros(n_features, np.bool_)
    gains = np.zeros(n_features)
    ratios = np.zeros(n_features)
    thresholds = np.full(n_features, np.nan)
    dists = np.zeros((n_features, 2, k))
    n = rows.size
    values = np.empty(n)
    known_rows = np.empty(n, np.int64)
    left = np.zeros(k)
    class_known = np.zeros(k)
    best_left = np.zeros(k)
    for j in range(n_features):
        feature = features[j]
        n_known = 0
        for i in range(n):
            value = X[rows[i], feature]
            if not math.isnan(value):
                values[n_known] = value
                known_rows[n_known] = i
                n_known += 1
        if n_known == 0:
            continue
        order = np.argsort(values[:n_known], kind="mergesort")
        class_known[:] = 0.0
        for i in range(n_known):
            position = known_rows[order[i]]
            class_known[y[rows[position]]] += w[position]
        known_weight = 0.0
        for c in range(k):
            known_weight += class_known[c]
        min_split = 0.1 * known_weight / k
        if min_split - min_num_obj < SMALL:
            min_split = float(min_num_obj)
        elif min_split - 25 > SMALL:
            min_split = 25.0
        if n_known - 2 * min_split < -SMALL:
            continue
        entropy_before = xlog2x_scalar(known_weight)
        other = 0.0
        for c in range(k):
            other += xlog2x_scalar(class_known[c])
        entropy_before -= other
        left[:] = 0.0
        n_cuts = 0
        best_gain, best_at = 0.0, -1
        for i in range(n_known - 1):
            position = known_rows[order[i]]
            left[y[rows[position]]] += w[position]
            below = values[order[i]]
            if not below + 1e-5 < values[order[i + 1]]:
                continue
            left_weight = 0.0
            for c in range(k):
                left_weight += left[c]
            if not (
                left_weight - min_split > -SMALL and known_weight - left_weight - min_split > -SMALL
            ):
                continue
            n_cuts += 1
            sum_left, sum_right = 0.0, 0.0
            for c in range(k):
                sum_left += xlog2x_scalar(left[c])
            for c in range(k):
                sum_right += xlog2x_scalar(class_known[c] - left[c])
            entropy_after = (
                xlog2x_scalar(left_weight)
                - sum_left
                + xlog2x_scalar(known_weight - left_weight)
                - sum_right
            )
            gain = (1.0 - (total - known_weight) / total) * (entropy_before - entropy_after)
            gain = 0.0 if abs(gain) < SMALL else gain / known_weight
            # Weka keeps a cut only when it beats the kept one by more than SMALL.
            if gain - best_gain > SMALL:
                best_gain, best_at = gain, i
                best_left[:] = left
        if n_cuts == 0:
            continue
        gain = best_gain - math.log2(n_cuts) / total
        if gain < SMALL:
            continue
        below, above = values[order[best_at]], values[order[best_at + 1]]
        threshold = (below + above) / 2
        if threshold == above:  # the midpoint of two adjacent doubles rounds up
            threshold = below
        left_sum, right_sum = 0.0, 0.0
        for c in range(k):
            dists[j, 0, c] = best_left[c]
            dists[j, 1, c] = class_known[c] - best_left[c]
            left_sum += dists[j, 0, c]
            right_sum += dists[j, 1, c]
        found[j] = True
        gains[j] = gain
        ratios[j] = _gain_ratio(gain, left_sum, right_sum, known_weight, total)
        thresholds[j] = threshold
    return found, gains, ratios, thresholds, dists
