"""Simplifying a grown tree as C4.5 does: collapse, then pessimistic-error pruning (compiled).

The estimated errors of a leaf holding ``N`` (weighted) rows of which ``E`` are misclassified
are ``E + U_CF(E, N) - E``, where ``U_CF`` is the upper limit of the binomial confidence
interval at level ``CF`` (normal approximation with continuity correction; C4.5's
interpolations below one error and near ``E = N``). A subtree is replaced by a leaf, or by
its most populated branch ("subtree raising"), when that does not increase the estimate by
more than 0.1. The functions work on the flat tree of :mod:`papa_analysis.decisions._tree`
and walk it with explicit stacks (a chain-like tree can be thousands of levels deep).

References
----------
Quinlan, J. R. (1993). C4.5: Programs for Machine Learning, ch. 4. Morgan Kaufmann.
"""

from __future__ import annotations

import math

import numpy as np
from scipy.special import ndtri

from papa_analysis.decisions._route import route
from papa_analysis.decisions._scan import SMALL
from papa_analysis.decisions._split import class_weights, shares
from papa_analysis.decisions._sums import column_sums, pairwise_sum, row_sums
from papa_analysis.decisions._tree import node_distribution
from papa_analysis.jit import njit_cached


def normal_quantile(confidence: float) -> float:
    """The ``z`` of the confidence factor: Weka takes ``1 - CF`` in single precision.

    Examples
    --------
    >>> round(normal_quantile(0.25), 6)
    0.67449
    """
    return float(ndtri(float(np.float32(1.0) - np.float32(confidence))))


@njit_cached
def _added_errors_above_one(n: float, errors: float, z: float) -> float:
    if errors + 0.5 >= n:
        rest = n - errors
        return 0.0 if rest < 0.0 else rest
    f = (errors + 0.5) / n
    upper = (f + z * z / (2 * n) + z * math.sqrt(f / n - f * f / n + z * z / (4 * n * n))) / (
        1 + z * z / n
    )
    return upper * n - errors


@njit_cached
def added_errors(n: float, errors: float, confidence: float, z: float) -> float:
    """Extra errors C4.5 adds to a leaf: the pessimistic upper bound minus ``errors``.

    Parameters
    ----------
    n : float
        Weight at the leaf (> 0).
    errors : float
        Misclassified weight at the leaf.
    confidence : float
        Confidence factor CF in (0, 0.5], as Weka holds it (a 32-bit float).
    z : float
        ``normal_quantile(confidence)``.

    Returns
    -------
    float
        The number of errors to add.

    Examples
    --------
    >>> round(added_errors(6.0, 0.0, 0.25, normal_quantile(0.25)), 4)
    1.2378
    """
    if errors < 1:
        base = n * (1 - confidence ** (1 / n))
        if errors == 0:
            return base
        return base + errors * (_added_errors_above_one(n, 1.0, z) - base)
    return _added_errors_above_one(n, errors, z)


@njit_cached
def _estimated(weights: np.ndarray, confidence: float, z: float) -> float:
    total = pairwise_sum(weights)
    if abs(total) < SMALL:
        return 0.0
    errors = total - weights.max()
    return errors + added_errors(total, errors, confidence, z)


@njit_cached
def _subtree_estimate(tree: tuple, node: int, confidence: float, z: float) -> float:
    first, count, dist = tree[2], tree[3], tree[5]
    total = 0.0
    todo = [node]
    while len(todo):
        i = todo.pop()
        if count[i] == 0:
            total += _estimated(dist[i][0], confidence, z)
        for b in range(count[i] - 1, -1, -1):
            todo.append(first[i] + b)
    return total


@njit_cached
def _branch_estimate(
    tree: tuple, data: tuple, node: int, rows: np.ndarray, w: np.ndarray, cf: float, z: float
) -> float:
    """Estimated errors if these rows were classified by the subtree (fitted to them).

    A subtree's estimate is the sum, child by child, of its children's estimates; the
    explicit stack keeps that order of additions.
    """
    X, y = data[0], data[1]
    feature, threshold, first, count = tree[0], tree[1], tree[2], tree[3]
    n_classes = tree[5][0].shape[1]
    if count[node] == 0:
        return _estimated(class_weights(y, rows, w, n_classes), cf, z)
    refit = node_distribution(tree, data, node, rows, w)
    out_rows, out_w, bounds, _ = route(X, feature[node], threshold[node], rows, w, shares(refit))
    nodes, sums, nexts = [node], [0.0], [0]
    parts_rows, parts_w, parts_bounds = [out_rows], [out_w], [bounds]
    while True:
        top = len(nodes) - 1
        i, b = nodes[top], nexts[top]
        if b == count[i]:
            value = sums.pop()
            nodes.pop()
            nexts.pop()
            parts_rows.pop()
            parts_w.pop()
            parts_bounds.pop()
            if top == 0:
                return value
            sums[top - 1] += value
            continue
        nexts[top] = b + 1
        child = first[i] + b
        lo, hi = parts_bounds[top][b], parts_bounds[top][b + 1]
        r, pw = parts_rows[top][lo:hi], parts_w[top][lo:hi]
        if count[child] == 0:
            sums[top] += _estimated(class_weights(y, r, pw, n_classes), cf, z)
            continue
        refit = node_distribution(tree, data, child, r, pw)
        out_rows, out_w, bounds, _ = route(
            X, feature[child], threshold[child], r, pw, shares(refit)
        )
        nodes.append(child)
        sums.append(0.0)
        nexts.append(0)
        parts_rows.append(out_rows)
        parts_w.append(out_w)
        parts_bounds.append(bounds)


@njit_cached
def _refit(tree: tuple, data: tuple, node: int, rows: np.ndarray, w: np.ndarray) -> None:
    """Re-fit the distributions of a subtree to new rows (after raising it)."""
    X = data[0]
    feature, threshold, first, count, empty, dist, node_rows, node_w = tree
    nodes, todo_rows, todo_w = [node], [rows], [w]
    while len(nodes):
        i, r, pw = nodes.pop(), todo_rows.pop(), todo_w.pop()
        dist[i] = node_distribution(tree, data, i, r, pw)
        node_rows[i], node_w[i] = r, pw
        if count[i] == 0:
            if abs(pairwise_sum(pw)) >= SMALL:
                empty[i] = False
            continue
        out_rows, out_w, bounds, _ = route(X, feature[i], threshold[i], r, pw, shares(dist[i]))
        for b in range(count[i] - 1, -1, -1):
            nodes.append(first[i] + b)
            todo_rows.append(out_rows[bounds[b] : bounds[b + 1]])
            todo_w.append(out_w[bounds[b] : bounds[b + 1]])


@njit_cached
def _make_leaf(tree: tuple, node: int) -> None:
    feature, threshold, first, count, _, dist = tree[:6]
    totals = column_sums(dist[node])
    dist[node] = totals.reshape(1, totals.size)
    feature[node], threshold[node], first[node], count[node] = -1, np.nan, -1, 0


@njit_cached
def collapse(tree: tuple) -> None:
    """Turn subtrees that do not reduce the training error into leaves."""
    first, count, dist = tree[2], tree[3], tree[5]
    todo = [0]
    while len(todo):
        node = todo.pop()
        if count[node] == 0:
            continue
        subtree_errors = 0.0
        below = [node]
        while len(below):
            i = below.pop()
            if count[i] == 0:
                subtree_errors += pairwise_sum(dist[i][0]) - dist[i][0].max()
            for b in range(count[i] - 1, -1, -1):
                below.append(first[i] + b)
        totals = column_sums(dist[node])
        if subtree_errors >= pairwise_sum(totals) - totals.max() - 1e-3:
            _make_leaf(tree, node)
            continue
        for b in range(count[node] - 1, -1, -1):
            todo.append(first[node] + b)


@njit_cached
def _largest_branch(branch_weights: np.ndarray) -> int:
    """Weka's choice of the most populated branch: the last one within SMALL of the max."""
    best, index = 0.0, branch_weights.size - 1
    for i in range(branch_weights.size):
        if branch_weights[i] - best > -SMALL:
            best, index = branch_weights[i], i
    return index


@njit_cached
def prune(tree: tuple, data: tuple, confidence: float, z: float) -> None:
    """Pessimistic-error pruning with subtree raising, bottom-up (children first, in order).

    A node whose largest branch was raised into its place is pruned again.
    """
    feature, threshold, first, count, _, dist, node_rows, node_w = tree
    todo, visited = [0], [False]
    while len(todo):
        node = todo[-1]
        if count[node] == 0:
            todo.pop()
            visited.pop()
            continue
        if not visited[-1]:
            visited[-1] = True
            for b in range(count[node] - 1, -1, -1):
                todo.append(first[node] + b)
                visited.append(False)
            continue
        todo.pop()
        visited.pop()
        largest = first[node] + _largest_branch(row_sums(dist[node]))
        rows, w = node_rows[node], node_w[node]
        branch_errors = _branch_estimate(tree, data, largest, rows, w, confidence, z)
        leaf_errors = _estimated(column_sums(dist[node]), confidence, z)
        tree_errors = _subtree_estimate(tree, node, confidence, z)
        if (
            leaf_errors - (tree_errors + 0.1) < SMALL
            and leaf_errors - (branch_errors + 0.1) < SMALL
        ):
            _make_leaf(tree, node)
        elif branch_errors - (tree_errors + 0.1) < SMALL:
            feature[node], threshold[node] = feature[largest], threshold[largest]
            dist[node] = dist[largest]
            first[node], count[node] = first[largest], count[largest]
            _refit(tree, data, node, rows, w)
            todo.append(node)
            visited.append(False)
