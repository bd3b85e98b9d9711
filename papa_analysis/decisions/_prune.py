"""Simplifying a grown tree as C4.5 does: collapse, then pessimistic-error pruning.

The estimated errors of a leaf holding ``N`` (weighted) rows of which ``E`` are misclassified
are ``E + U_CF(E, N) - E``, where ``U_CF`` is the upper limit of the binomial confidence
interval at level ``CF`` (normal approximation with continuity correction; C4.5's
interpolations below one error and near ``E = N``). A subtree is replaced by a leaf, or by
its most populated branch ("subtree raising"), when that does not increase the estimate by
more than 0.1.

References
----------
Quinlan, J. R. (1993). C4.5: Programs for Machine Learning, ch. 4. Morgan Kaufmann.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import ndtri

from papa_analysis.decisions._split import SMALL
from papa_analysis.decisions._tree import Node, class_weights, node_distribution, split_rows


def added_errors(n: float, errors: float, confidence: float) -> float:
    """Extra errors C4.5 adds to a leaf: the pessimistic upper bound minus ``errors``.

    Parameters
    ----------
    n : float
        Weight at the leaf (> 0).
    errors : float
        Misclassified weight at the leaf.
    confidence : float
        Confidence factor CF in (0, 0.5], as Weka holds it (a 32-bit float).

    Returns
    -------
    float
        The number of errors to add.

    Examples
    --------
    >>> round(added_errors(6.0, 0.0, 0.25), 4)
    1.2378
    """
    if errors < 1:
        base = n * (1 - confidence ** (1 / n))
        if errors == 0:
            return base
        return base + errors * (added_errors(n, 1.0, confidence) - base)
    if errors + 0.5 >= n:
        return max(n - errors, 0.0)
    # Weka takes 1 - CF in single precision before the inverse normal.
    z = float(ndtri(float(np.float32(1.0) - np.float32(confidence))))
    f = (errors + 0.5) / n
    upper = (f + z * z / (2 * n) + z * math.sqrt(f / n - f * f / n + z * z / (4 * n * n))) / (
        1 + z * z / n
    )
    return upper * n - errors


class Pruner:
    """Collapse and prune one grown tree in place.

    Parameters
    ----------
    X, y : numpy.ndarray
        Encoded training features and class indices.
    n_classes : int
        Number of classes.
    confidence : float
        Confidence factor (already rounded to single precision).
    """

    def __init__(self, X: np.ndarray, y: np.ndarray, n_classes: int, confidence: float) -> None:
        self.X, self.y, self.n_classes, self.confidence = X, y, n_classes, confidence

    def _estimated(self, weights: np.ndarray) -> float:
        total = float(weights.sum())
        if abs(total) < SMALL:
            return 0.0
        errors = total - float(weights.max())
        return errors + added_errors(total, errors, self.confidence)

    def _subtree_estimate(self, node: Node) -> float:
        return sum(self._estimated(n.dist[0]) for n in node.iter_nodes() if n.is_leaf)

    def _branch_estimate(self, node: Node, rows: np.ndarray, w: np.ndarray) -> float:
        """Estimated errors if these rows were classified by the subtree (fitted to them)."""
        if node.is_leaf:
            return self._estimated(class_weights(self.y[rows], w, self.n_classes))
        refit = node_distribution(node, self.X, self.y, rows, w, self.n_classes)
        parts, _ = split_rows(node, refit, self.X, rows, w)
        total = 0.0
        for child, (r, pw) in zip(
            node.children, parts, strict=True
        ):  # a loop, not a generator: deep trees
            total += self._branch_estimate(child, r, pw)
        return total

    def refit(self, node: Node, rows: np.ndarray, w: np.ndarray) -> None:
        """Re-fit the distributions of a subtree to new rows (after raising it)."""
        node.dist = node_distribution(node, self.X, self.y, rows, w, self.n_classes)
        node.rows, node.weights = rows, w
        if node.is_leaf:
            if abs(w.sum()) >= SMALL:
                node.empty = False
            return
        parts, _ = split_rows(node, node.dist, self.X, rows, w)
        for child, (r, pw) in zip(node.children, parts, strict=True):
            self.refit(child, r, pw)

    def collapse(self, node: Node) -> None:
        """Turn subtrees that do not reduce the training error into leaves."""
        if node.is_leaf:
            return
        leaves = [n for n in node.iter_nodes() if n.is_leaf]
        subtree_errors = sum(float(n.dist[0].sum() - n.dist[0].max()) for n in leaves)
        totals = node.dist.sum(axis=0)
        if subtree_errors >= float(totals.sum() - totals.max()) - 1e-3:
            node.make_leaf()
            return
        for child in node.children:
            self.collapse(child)

    def prune(self, node: Node) -> None:
        """Pessimistic-error pruning with subtree raising, bottom-up."""
        if node.is_leaf:
            return
        for child in node.children:
            self.prune(child)
        largest = _largest_branch(node.dist.sum(axis=1))
        branch_errors = self._branch_estimate(node.children[largest], node.rows, node.weights)
        leaf_errors = self._estimated(node.dist.sum(axis=0))
        tree_errors = self._subtree_estimate(node)
        if (
            leaf_errors - (tree_errors + 0.1) < SMALL
            and leaf_errors - (branch_errors + 0.1) < SMALL
        ):
            node.make_leaf()
            return
        if branch_errors - (tree_errors + 0.1) < SMALL:
            raised = node.children[largest]
            node.feature, node.threshold = raised.feature, raised.threshold
            node.dist, node.children = raised.dist, raised.children
            self.refit(node, node.rows, node.weights)
            self.prune(node)


def _largest_branch(branch_weights: np.ndarray) -> int:
    """Weka's choice of the most populated branch: the last one within SMALL of the max."""
    best, index = 0.0, -1
    for i, value in enumerate(branch_weights):
        if value - best > -SMALL:
            best, index = float(value), i
    return index
