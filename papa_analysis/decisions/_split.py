"""Choosing the test at a node as C4.5 release 8 (Weka's J48) does.

Weights are instance counts that may be fractional (an instance with a missing value goes
down every branch with a share of its weight). Entropies are kept unnormalised, in bits
times weight, as C4.5 does; comparisons use Weka's tolerance of 1e-6 (``SMALL``) so that
results do not hinge on rounding. Everything here is compiled and sums in NumPy's order
(:mod:`papa_analysis.decisions._sums`), so trees are those of the NumPy formulation.

Criteria, with ``W`` the node weight, ``K`` the weight with a known value of the attribute
and ``n_ij`` the weight of class ``j`` in branch ``i``:

* info gain = (K / W) * (H(classes) - sum_i H(classes | branch i)) / K;
* split info = H(branch sizes plus one bag of the unknowns), divided by ``W``;
* numeric attributes: the best cut by info gain, then gain -= log2(#admissible cuts) / W
  (Quinlan's MDL correction), each side needing at least
  ``minSplit = clamp(0.1 * K / n_classes, min_num_obj, 25)``;
* nominal attributes: one branch per value, at least two branches with ``min_num_obj``;
* among the attributes whose gain is at least the average gain (minus 1e-3), the best gain
  ratio wins; a numeric cut moves to the largest training value not above it.

References
----------
Quinlan, J. R. (1993). C4.5: Programs for Machine Learning. Morgan Kaufmann.
Quinlan, J. R. (1996). Improved use of continuous attributes in C4.5. Journal of Artificial
Intelligence Research, 4, 77-90.
"""

from __future__ import annotations

import numpy as np

from papa_analysis.decisions._scan import SMALL, numeric_cuts, xlog2x_scalar
from papa_analysis.decisions._sums import column_sums, pairwise_sum, row_sums
from papa_analysis.jit import njit_cached


def max_index(weights: np.ndarray) -> int:
    """Index of the largest weight as Weka picks it: the first one beating 0 by ``SMALL``.

    Parameters
    ----------
    weights : numpy.ndarray of shape (n,)
        Class weights.

    Returns
    -------
    int
        The index (0 when every weight is ~0).

    Examples
    --------
    >>> max_index(np.array([2.0, 5.0, 5.0000001]))
    1
    """
    best, index = 0.0, 0
    for i, value in enumerate(weights):
        if value - best > SMALL:
            best, index = value, i
    return index


@njit_cached
def _xlog2x_sum(a: np.ndarray) -> float:
    """Sum of ``a * log2(a)`` over a 1-D array, in NumPy's order."""
    terms = np.empty(a.size)
    for i in range(a.size):
        terms[i] = xlog2x_scalar(a[i])
    return pairwise_sum(terms)


@njit_cached
def class_weights(y: np.ndarray, rows: np.ndarray, w: np.ndarray, n_classes: int) -> np.ndarray:
    """Total weight of each class among ``rows`` (added in row order, as ``np.bincount``)."""
    out = np.zeros(n_classes)
    for i in range(rows.size):
        out[y[rows[i]]] += w[i]
    return out


@njit_cached
def shares(dist: np.ndarray) -> np.ndarray:
    """Each branch's share of a distribution's weight (zeros for an empty one)."""
    total = pairwise_sum(dist.ravel())
    if total > 0:
        return row_sums(dist) / total
    return np.zeros(dist.shape[0])


@njit_cached
def add_unknowns(
    dist: np.ndarray, y: np.ndarray, rows: np.ndarray, w: np.ndarray, missing: np.ndarray
) -> np.ndarray:
    """Spread the rows with a missing value over the branches in proportion to branch weight.

    ``dist`` holds the class weights per branch of the rows with a known value; ``missing``
    flags, per entry of ``rows``, a missing value. Uniform shares when ``dist`` is empty.
    """
    out = dist.copy()
    if not missing.any():
        return out
    n_branches, n_classes = dist.shape
    known = pairwise_sum(dist.ravel())
    uniform = abs(known) < SMALL
    share = np.full(n_branches, 1 / n_branches) if uniform else row_sums(dist) / known
    lost = np.zeros(n_classes)
    for i in range(rows.size):
        if missing[i]:
            lost[y[rows[i]]] += w[i]
    for b in range(n_branches):
        for c in range(n_classes):
            out[b, c] += share[b] * lost[c]
    return out


@njit_cached
def nominal_cut(
    X: np.ndarray,
    y: np.ndarray,
    rows: np.ndarray,
    w: np.ndarray,
    feature: int,
    n_values: int,
    n_classes: int,
    min_num_obj: int,
    total: float,
) -> tuple[bool, float, float, np.ndarray]:
    """The multiway split on a nominal attribute.

    Returns
    -------
    found : bool
        False when fewer than two branches hold ``min_num_obj`` weight.
    gain, ratio : float
        Info gain and gain ratio.
    dist : numpy.ndarray of shape (n_values, n_classes)
        Class weights per branch of the rows with a known value.
    """
    dist = np.zeros((n_values, n_classes))
    for i in range(rows.size):
        value = X[rows[i], feature]
        if not np.isnan(value):
            dist[int(value), y[rows[i]]] += w[i]
    branch_weights = row_sums(dist)
    n_large = 0
    for b in range(n_values):
        if branch_weights[b] - min_num_obj > -SMALL:
            n_large += 1
    if n_large < 2:
        return False, 0.0, 0.0, dist
    known = pairwise_sum(branch_weights)
    entropy_after = _xlog2x_sum(branch_weights) - _xlog2x_sum(dist.ravel())
    before = column_sums(dist)
    entropy_before = xlog2x_scalar(pairwise_sum(before)) - _xlog2x_sum(before)
    gain = (1.0 - (total - known) / total) * (entropy_before - entropy_after)
    gain = 0.0 if abs(gain) < SMALL else gain / known
    ratio = 0.0
    if known > SMALL:
        split_info = (
            xlog2x_scalar(total) - _xlog2x_sum(branch_weights) - xlog2x_scalar(total - known)
        )
        if abs(split_info) >= SMALL:
            ratio = gain / (split_info / total)
    return True, gain, ratio, dist


@njit_cached
def training_cut(values: np.ndarray, rows: np.ndarray, cut: float) -> float:
    """Move a numeric cut to a training value as J48 does.

    ``values`` are the attribute's known values over all training rows, sorted stably, and
    ``rows`` their rows. Weka scans the training rows in order and keeps a value when it is
    at most ``cut + SMALL`` and beats the one kept so far by more than ``SMALL``; the result
    can therefore sit up to ``SMALL`` below the largest such value. Only values within
    ``2 * SMALL`` of that largest one can decide the scan (and of those only the ones above
    every earlier one in row order), so only those are replayed.
    """
    end = np.searchsorted(values, cut + SMALL, side="left")
    largest = values[end - 1]
    start = np.searchsorted(values, largest - 2 * SMALL, side="left")
    near = values[start:end][np.argsort(rows[start:end])]
    kept, record = -np.inf, -np.inf
    for value in near:
        if value > record:
            record = value
            if value - kept > SMALL:
                kept = value
    return kept


@njit_cached
def select_split(
    data: tuple, rows: np.ndarray, w: np.ndarray, weights: np.ndarray
) -> tuple[bool, int, float, np.ndarray]:
    """The test C4.5 puts at a node.

    Parameters
    ----------
    data : tuple
        The training set as :func:`papa_analysis.decisions._tree.training_data` packs it.
    rows, w : numpy.ndarray
        The node's row indices and their weights.
    weights : numpy.ndarray of shape (n_classes,)
        The node's class weights.

    Returns
    -------
    found : bool
        False when the node becomes a leaf.
    feature : int
        The attribute tested.
    threshold : float
        For a numeric attribute the cut moved to the largest training value not above it;
        NaN for a nominal one.
    dist : numpy.ndarray of shape (n_branches, n_classes)
        Class weights per branch, rows with a missing value included.
    """
    X, y, n_values, numeric, values, value_rows, starts, min_num_obj, many_valued_only = data
    n_classes = weights.size
    total = pairwise_sum(weights)
    none = np.zeros((0, n_classes))
    if total - 2 * min_num_obj < -SMALL or abs(total - weights.max()) < SMALL:
        return False, -1, np.nan, none
    found, gains, ratios, thresholds, dists = numeric_cuts(
        X, y, rows, w, numeric, n_classes, min_num_obj, total
    )
    n_features = n_values.size
    ok = np.zeros(n_features, np.bool_)
    gain = np.zeros(n_features)
    ratio = np.zeros(n_features)
    gain_sum, n_counted, j = 0.0, 0, 0
    for feature in range(n_features):
        if n_values[feature]:
            ok[feature], gain[feature], ratio[feature], _ = nominal_cut(
                X, y, rows, w, feature, n_values[feature], n_classes, min_num_obj, total
            )
        else:
            ok[feature], gain[feature], ratio[feature] = found[j], gains[j], ratios[j]
            j += 1
        if not ok[feature]:
            continue
        v = n_values[feature]
        if v == 0 or many_valued_only or v < 0.3 * X.shape[0] - SMALL:
            gain_sum += gain[feature]
            n_counted += 1
    if n_counted == 0:
        return False, -1, np.nan, none
    average_gain = gain_sum / n_counted
    best, best_ratio = -1, 0.0
    for feature in range(n_features):
        eligible = ok[feature] and gain[feature] >= average_gain - 1e-3
        if eligible and ratio[feature] - best_ratio > SMALL:
            best, best_ratio = feature, ratio[feature]
    if best < 0:
        return False, -1, np.nan, none
    missing = np.isnan(X[rows, best])
    if n_values[best]:
        known = nominal_cut(X, y, rows, w, best, n_values[best], n_classes, min_num_obj, total)[3]
        return True, best, np.nan, add_unknowns(known, y, rows, w, missing)
    at = np.searchsorted(numeric, best)
    lo, hi = starts[best], starts[best + 1]
    threshold = training_cut(values[lo:hi], value_rows[lo:hi], thresholds[at])
    return True, best, threshold, add_unknowns(dists[at], y, rows, w, missing)
