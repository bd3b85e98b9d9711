"""Choosing the test at a node as C4.5 release 8 (Weka's J48) does.

Weights are instance counts that may be fractional (an instance with a missing value goes
down every branch with a share of its weight). Entropies are kept unnormalised, in bits
times weight, as C4.5 does; comparisons use Weka's tolerance of 1e-6 (``SMALL``) so that
results do not hinge on rounding.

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

from dataclasses import dataclass

import numpy as np

from papa_analysis.decisions._scan import SMALL, numeric_cuts

_LN2 = float(np.log(2.0))


@dataclass(frozen=True)
class SplitContext:
    """What the split search needs from the whole training set.

    Parameters
    ----------
    X : numpy.ndarray of shape (n_samples, n_features)
        Encoded features (nominal as value indices, NaN missing).
    y : numpy.ndarray of int of shape (n_samples,)
        Class indices.
    n_classes : int
        Number of declared classes.
    n_values : tuple of int
        Number of values of each nominal attribute, 0 for a numeric one.
    min_num_obj : int
        J48's ``-M``.
    training_values : tuple of (numpy.ndarray or None)
        Known values of each numeric attribute over all training rows, sorted (stably),
        where cuts are moved to; ``None`` for nominal attributes.
    training_rows : tuple of (numpy.ndarray or None)
        The row of each entry of ``training_values``.
    many_valued_only : bool
        True when every attribute is nominal with at least 0.3 * n_samples values; only
        then do such attributes count towards the average gain.
    """

    X: np.ndarray
    y: np.ndarray
    n_classes: int
    n_values: tuple[int, ...]
    min_num_obj: int
    training_values: tuple[np.ndarray | None, ...]
    training_rows: tuple[np.ndarray | None, ...]
    many_valued_only: bool

    @classmethod
    def from_training(
        cls, X: np.ndarray, y: np.ndarray, n_classes: int, n_values: tuple[int, ...], m: int
    ) -> SplitContext:
        """Derive the context from the encoded training set (see the class docstring)."""
        n_rows = X.shape[0]
        values: list[np.ndarray | None] = []
        rows: list[np.ndarray | None] = []
        for j, v in enumerate(n_values):
            if v:
                values.append(None)
                rows.append(None)
                continue
            known = np.flatnonzero(~np.isnan(X[:, j]))
            order = known[np.argsort(X[known, j], kind="stable")]
            values.append(X[order, j])
            rows.append(order)
        many_valued_only = all(v > 0 and v >= 0.3 * n_rows - SMALL for v in n_values)
        return cls(X, y, n_classes, n_values, m, tuple(values), tuple(rows), many_valued_only)

    def training_cut(self, feature: int, cut: float) -> float:
        """Move a cut to the largest training value not above it, as Weka does.

        Weka scans the training rows in order and keeps a value when it is at most
        ``cut + SMALL`` and beats the one kept so far by more than ``SMALL``; the result can
        therefore sit up to ``SMALL`` below the largest such value. Only values within
        ``2 * SMALL`` of that largest one can decide the scan, so only those are replayed.
        """
        values, rows = self.training_values[feature], self.training_rows[feature]
        end = int(np.searchsorted(values, cut + SMALL, side="left"))
        largest = values[end - 1]
        start = int(np.searchsorted(values, largest - 2 * SMALL, side="left"))
        in_row_order = values[start:end][np.argsort(rows[start:end])]
        kept = -np.inf
        for value in _running_records(in_row_order):
            if value - kept > SMALL:
                kept = value
        return float(kept)

    def counts_towards_average(self, feature: int) -> bool:
        """Whether an attribute's gain enters the average-gain filter."""
        v = self.n_values[feature]
        return v == 0 or self.many_valued_only or v < 0.3 * self.X.shape[0] - SMALL


@dataclass(frozen=True)
class Split:
    """A candidate test on one attribute.

    Parameters
    ----------
    feature : int
        Attribute index.
    info_gain : float
        Information gain (MDL-corrected for numeric attributes).
    gain_ratio : float
        Gain ratio.
    threshold : float
        Cut of a numeric attribute (``x <= threshold`` goes to branch 0); NaN if nominal.
    dist : numpy.ndarray of shape (n_branches, n_classes)
        Class weights per branch of the rows with a known value.
    """

    feature: int
    info_gain: float
    gain_ratio: float
    threshold: float
    dist: np.ndarray


def xlog2x(a: np.ndarray | float) -> np.ndarray:
    """``a * log2(a)``, taken as 0 below ``SMALL`` (C4.5's convention for empty bags).

    Parameters
    ----------
    a : array-like
        Non-negative weights.

    Returns
    -------
    numpy.ndarray
        Elementwise ``a * log2(a)``.

    Examples
    --------
    >>> float(xlog2x(4.0)), float(xlog2x(0.0))
    (8.0, 0.0)
    """
    a = np.asarray(a, dtype=float)
    return np.where(a >= SMALL, a * np.log(np.maximum(a, SMALL)) / _LN2, 0.0)


def _entropy_before(class_weights: np.ndarray) -> float:
    return float(xlog2x(class_weights.sum()) - xlog2x(class_weights).sum())


def _info_gain(
    entropy_before: float, entropy_after: np.ndarray, known: float, total: float
) -> np.ndarray:
    gain = (1.0 - (total - known) / total) * (entropy_before - entropy_after)
    return np.where(np.abs(gain) < SMALL, 0.0, gain / known)


def _gain_ratio(gain: float, branch_weights: np.ndarray, known: float, total: float) -> float:
    if known <= SMALL:
        return 0.0
    split_info = float(xlog2x(total) - xlog2x(branch_weights).sum() - xlog2x(total - known))
    if abs(split_info) < SMALL:
        return 0.0
    return gain / (split_info / total)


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


def _running_records(values: np.ndarray) -> np.ndarray:
    """The values that exceed every value before them (the only ones a tolerant scan keeps)."""
    if values.size == 0:
        return values
    previous = np.maximum.accumulate(np.concatenate(([-np.inf], values[:-1])))
    return values[values > previous]


def numeric_splits(
    ctx: SplitContext, features: list[int], rows: np.ndarray, w: np.ndarray, total: float
) -> list[Split | None]:
    """The best binary cut of each numeric attribute at a node (None where none is
    admissible), searched by the compiled scan of :mod:`papa_analysis.decisions._scan`.

    Parameters
    ----------
    ctx : SplitContext
        The training set.
    features : list of int
        Numeric attribute indices.
    rows, w : numpy.ndarray
        The node's row indices and their weights.
    total : float
        The node's total weight.

    Returns
    -------
    list of (Split or None)
        Per attribute, the cut (not yet moved to a training value) with its gain and gain
        ratio.
    """
    if not features:
        return []
    found, gains, ratios, thresholds, dists = numeric_cuts(
        ctx.X,
        ctx.y,
        rows,
        w,
        np.asarray(features, dtype=np.intp),
        ctx.n_classes,
        ctx.min_num_obj,
        total,
    )
    return [
        Split(feature, float(gains[j]), float(ratios[j]), float(thresholds[j]), dists[j])
        if found[j]
        else None
        for j, feature in enumerate(features)
    ]


def nominal_split(
    ctx: SplitContext, feature: int, rows: np.ndarray, w: np.ndarray, total: float
) -> Split | None:
    """The multiway split on a nominal attribute, or None if fewer than two branches hold
    ``min_num_obj`` weight.

    Parameters
    ----------
    ctx : SplitContext
        The training set.
    feature : int
        Attribute index.
    rows, w : numpy.ndarray
        The node's row indices and their weights.
    total : float
        The node's total weight.

    Returns
    -------
    Split or None
        One branch per value, with its gain and gain ratio.
    """
    n_values, n_classes = ctx.n_values[feature], ctx.n_classes
    x = ctx.X[rows, feature]
    known = ~np.isnan(x)
    cells = x[known].astype(np.intp) * n_classes + ctx.y[rows][known]
    dist = np.bincount(cells, weights=w[known], minlength=n_values * n_classes).reshape(
        n_values, n_classes
    )
    branch_weights = dist.sum(axis=1)
    if int((branch_weights - ctx.min_num_obj > -SMALL).sum()) < 2:
        return None
    known_weight = float(branch_weights.sum())
    entropy_after = float(xlog2x(branch_weights).sum() - xlog2x(dist).sum())
    gain = float(
        _info_gain(_entropy_before(dist.sum(axis=0)), np.array(entropy_after), known_weight, total)
    )
    ratio = _gain_ratio(gain, branch_weights, known_weight, total)
    return Split(feature, gain, ratio, float("nan"), dist)


def add_unknowns(dist: np.ndarray, y_missing: np.ndarray, w_missing: np.ndarray) -> np.ndarray:
    """Spread rows with a missing value over the branches in proportion to branch weight.

    Parameters
    ----------
    dist : numpy.ndarray of shape (n_branches, n_classes)
        Class weights per branch of the rows with a known value.
    y_missing, w_missing : numpy.ndarray
        Classes and weights of the rows with a missing value.

    Returns
    -------
    numpy.ndarray
        The distribution including the missing rows (uniform shares if ``dist`` is empty).
    """
    if y_missing.size == 0:  # the common case: adding zero shares changes nothing
        return dist.copy()
    known = dist.sum()
    shares = dist.sum(axis=1) / known if abs(known) >= SMALL else np.full(len(dist), 1 / len(dist))
    missing = np.bincount(y_missing, weights=w_missing, minlength=dist.shape[1])
    return dist + np.outer(shares, missing)


def select_split(
    ctx: SplitContext, rows: np.ndarray, w: np.ndarray, class_weights: np.ndarray
) -> Split | None:
    """The test C4.5 puts at a node, or None if the node becomes a leaf.

    Parameters
    ----------
    ctx : SplitContext
        The training set.
    rows, w : numpy.ndarray
        The node's row indices and their weights.
    class_weights : numpy.ndarray of shape (n_classes,)
        The node's class weights.

    Returns
    -------
    Split or None
        The chosen test with its distribution including rows with a missing value and,
        for a numeric attribute, the cut moved to the largest training value not above it.
    """
    total = float(class_weights.sum())
    if total - 2 * ctx.min_num_obj < -SMALL or abs(total - class_weights.max()) < SMALL:
        return None
    numeric = [f for f, v in enumerate(ctx.n_values) if v == 0]
    found = dict(zip(numeric, numeric_splits(ctx, numeric, rows, w, total), strict=True))
    candidates: list[Split] = []
    gain_sum, n_counted = 0.0, 0
    for feature, n_values in enumerate(ctx.n_values):
        split = nominal_split(ctx, feature, rows, w, total) if n_values else found[feature]
        if split is None:
            continue
        candidates.append(split)
        if ctx.counts_towards_average(feature):
            gain_sum += split.info_gain
            n_counted += 1
    if n_counted == 0:
        return None
    average_gain = gain_sum / n_counted
    best: Split | None = None
    best_ratio = 0.0
    for split in candidates:
        if split.info_gain >= average_gain - 1e-3 and split.gain_ratio - best_ratio > SMALL:
            best, best_ratio = split, split.gain_ratio
    if best is None:
        return None
    x = ctx.X[rows, best.feature]
    missing = np.isnan(x)
    dist = add_unknowns(best.dist, ctx.y[rows][missing], w[missing])
    threshold = best.threshold
    if ctx.training_values[best.feature] is not None:
        threshold = ctx.training_cut(best.feature, threshold)
    return Split(best.feature, best.info_gain, best.gain_ratio, threshold, dist)
