"""The tree: growing it (compiled), its nodes, and class probabilities from it.

A grown tree is held flat while it is pruned: per node its test (``feature``, ``threshold``),
its children (``count`` consecutive node ids from ``first``), its class-weight distribution
(one row per branch; a leaf has one row), an ``empty`` flag and the training rows and weights
that reached it. Rows with a missing value at a test go down every branch with a share of
their weight equal to the branch's share of the node's distribution. The pruned tree is then
handed to Python as :class:`Node` objects.
"""

from __future__ import annotations

import numpy as np

from papa_analysis.decisions._route import branches, route
from papa_analysis.decisions._scan import SMALL
from papa_analysis.decisions._split import add_unknowns, class_weights, select_split, shares
from papa_analysis.decisions._sums import pairwise_sum
from papa_analysis.jit import njit_cached


class Node:
    """One node of a fitted C4.5 tree.

    Parameters
    ----------
    dist : numpy.ndarray of shape (n_branches, n_classes)
        Class weights per branch of the node's test (one row for a leaf).
    feature : int, default -1
        Attribute tested, -1 for a leaf.
    threshold : float, default NaN
        Cut of a numeric test (``x <= threshold`` is branch 0).
    children : list of Node or None
        Subtrees, one per branch; None for a leaf.
    empty : bool, default False
        A leaf grown from no training weight: prediction then uses the parent's branch.
    """

    __slots__ = ("children", "dist", "empty", "feature", "threshold")

    def __init__(
        self,
        dist: np.ndarray,
        feature: int = -1,
        threshold: float = float("nan"),
        children: list[Node] | None = None,
        empty: bool = False,
    ) -> None:
        self.dist = dist
        self.feature = feature
        self.threshold = threshold
        self.children = children
        self.empty = empty

    @property
    def is_leaf(self) -> bool:
        """Whether the node is a leaf."""
        return self.children is None

    def iter_nodes(self) -> list[Node]:
        """All nodes of the subtree, parents before children."""
        out, stack = [], [self]
        while stack:
            node = stack.pop()
            out.append(node)
            if node.children is not None:
                stack.extend(reversed(node.children))
        return out


def training_data(X: np.ndarray, y: np.ndarray, n_values: tuple[int, ...], m: int) -> tuple:
    """Pack the encoded training set for the compiled growth.

    Parameters
    ----------
    X : numpy.ndarray of shape (n_samples, n_features)
        Encoded features (nominal as value indices, NaN missing).
    y : numpy.ndarray of int
        Class indices.
    n_values : tuple of int
        Number of values of each nominal attribute, 0 for a numeric one.
    m : int
        J48's ``-M``.

    Returns
    -------
    tuple
        ``(X, y, n_values, numeric, values, value_rows, starts, m, many_valued_only)``:
        ``numeric`` lists the numeric attributes; ``values[starts[j]:starts[j + 1]]`` are
        the known values of attribute ``j`` over all rows, sorted stably (where cuts are
        moved to), and ``value_rows`` their rows; ``many_valued_only`` is True when every
        attribute is nominal with at least 0.3 * n_samples values (only then do such
        attributes count towards the average gain).
    """
    X = np.ascontiguousarray(X, dtype=np.float64)
    n_rows = X.shape[0]
    values, rows, starts = [np.empty(0)], [np.empty(0, np.intp)], [0]
    for j, v in enumerate(n_values):
        if not v:
            known = np.flatnonzero(~np.isnan(X[:, j]))
            order = known[np.argsort(X[known, j], kind="stable")]
            values.append(X[order, j])
            rows.append(order)
        starts.append(starts[-1] + (0 if v else order.size))
    many_valued_only = all(v > 0 and v >= 0.3 * n_rows - SMALL for v in n_values)
    return (
        X,
        np.ascontiguousarray(y, dtype=np.intp),
        np.asarray(n_values, dtype=np.int64),
        np.array([j for j, v in enumerate(n_values) if not v], dtype=np.intp),
        np.concatenate(values),
        np.concatenate(rows).astype(np.intp),
        np.asarray(starts, dtype=np.intp),
        int(m),
        bool(many_valued_only),
    )


@njit_cached
def grow(data: tuple, n_classes: int) -> tuple:
    """Grow the unpruned tree on every training row (weight 1).

    Returns
    -------
    tuple
        The flat tree ``(feature, threshold, first, count, empty, dist, rows, weights)``,
        one list entry per node (see the module docstring); node 0 is the root.
    """
    X, y = data[0], data[1]
    n_rows = X.shape[0]
    feature, threshold, first, count, empty = [-1], [np.nan], [-1], [0], [False]
    dist = [np.zeros((1, n_classes))]
    node_rows, node_w = [np.arange(n_rows)], [np.ones(n_rows)]
    todo = [0]
    while len(todo):
        i = todo.pop()
        rows, w = node_rows[i], node_w[i]
        weights = class_weights(y, rows, w, n_classes)
        found, test, cut, split = select_split(data, rows, w, weights)
        if found:
            out_rows, out_w, bounds, known = route(X, test, cut, rows, w, shares(split))
            # The cut, moved to a training value of the whole set (as J48 moves it), can
            # fall below every value at this node when values closer than J48's 1e-6
            # tolerance differ (e.g. 0.295 and 0.29500000000000004): every row then goes
            # one way and J48 itself would recurse without end. Such a node is a leaf.
            if np.count_nonzero(known) != 1:
                feature[i], threshold[i], dist[i] = test, cut, split
                first[i], count[i] = len(feature), bounds.size - 1
                for b in range(bounds.size - 1):
                    feature.append(-1)
                    threshold.append(np.nan)
                    first.append(-1)
                    count.append(0)
                    empty.append(False)
                    dist.append(np.zeros((1, n_classes)))
                    node_rows.append(out_rows[bounds[b] : bounds[b + 1]])
                    node_w.append(out_w[bounds[b] : bounds[b + 1]])
                for b in range(count[i] - 1, -1, -1):
                    todo.append(first[i] + b)
                continue
        dist[i] = weights.reshape(1, n_classes)
        empty[i] = abs(pairwise_sum(w)) < SMALL
    return feature, threshold, first, count, empty, dist, node_rows, node_w


@njit_cached
def node_distribution(
    tree: tuple, data: tuple, node: int, rows: np.ndarray, w: np.ndarray
) -> np.ndarray:
    """The distribution of other rows under a node's test (for re-fitting it to them).

    Rows with a missing value are shared out in proportion to the new known weights, as
    when the test was chosen; a leaf puts everything in its single branch.
    """
    X, y = data[0], data[1]
    feature, threshold, count, dist = tree[0], tree[1], tree[3], tree[5]
    n_branches, n_classes = dist[node].shape
    if count[node] == 0:
        return class_weights(y, rows, w, n_classes).reshape(1, n_classes)
    branch = branches(X, feature[node], threshold[node], rows)
    out = np.zeros((n_branches, n_classes))
    for i in range(rows.size):
        if branch[i] >= 0:
            out[branch[i], y[rows[i]]] += w[i]
    return add_unknowns(out, y, rows, w, branch < 0)


@njit_cached
def flatten(tree: tuple) -> tuple:
    """The nodes reachable from the root, in preorder, as arrays.

    Returns
    -------
    tuple
        ``(feature, threshold, n_children, empty, n_branches, dist)``, ``dist`` holding every
        node's distribution one after the other.
    """
    feature, threshold, first, count, empty, dist = tree[:6]
    order = []
    todo = [0]
    while len(todo):
        i = todo.pop()
        order.append(i)
        for b in range(count[i] - 1, -1, -1):
            todo.append(first[i] + b)
    n = len(order)
    n_classes = dist[0].shape[1]
    out_feature = np.empty(n, np.intp)
    out_threshold = np.empty(n)
    out_count = np.empty(n, np.intp)
    out_empty = np.empty(n, np.bool_)
    out_branches = np.empty(n, np.intp)
    size = 0
    for i in order:
        size += dist[i].shape[0]
    out_dist = np.empty((size, n_classes))
    at = 0
    for k in range(n):
        i = order[k]
        out_feature[k], out_threshold[k], out_count[k] = feature[i], threshold[i], count[i]
        out_empty[k], out_branches[k] = empty[i], dist[i].shape[0]
        out_dist[at : at + dist[i].shape[0]] = dist[i]
        at += dist[i].shape[0]
    return out_feature, out_threshold, out_count, out_empty, out_branches, out_dist


def nodes_from_preorder(flat: tuple) -> Node:
    """Build :class:`Node` objects from :func:`flatten`'s arrays; returns the root."""
    feature, threshold, count, empty, n_branches, dist = flat
    bounds = np.concatenate(([0], np.cumsum(n_branches)))
    root: Node | None = None
    parents: list[tuple[Node, int]] = []
    for k in range(feature.size):
        n = int(count[k])
        node = Node(
            dist[bounds[k] : bounds[k + 1]],
            int(feature[k]),
            float(threshold[k]),
            [] if n else None,
            bool(empty[k]),
        )
        if parents:
            parent, expected = parents[-1]
            parent.children.append(node)
            if len(parent.children) == expected:
                parents.pop()
        else:
            root = node
        if n:
            parents.append((node, n))
    return root


def _class_probability(dist: np.ndarray, branch: int) -> np.ndarray:
    weights = dist[branch]
    if weights.sum() > SMALL:
        return weights / weights.sum()
    overall = dist.sum(axis=0)
    return overall / overall.sum() if abs(overall.sum()) >= SMALL else np.zeros_like(overall)


def accumulate_probabilities(
    node: Node, X: np.ndarray, rows: np.ndarray, w: np.ndarray, out: np.ndarray
) -> None:
    """Add each row's weighted class probabilities from the subtree to ``out``.

    Parameters
    ----------
    node : Node
        Root of the subtree.
    X : numpy.ndarray
        Encoded features.
    rows, w : numpy.ndarray
        Rows (unique) reaching the node and their weights.
    out : numpy.ndarray of shape (n_samples, n_classes)
        Accumulator, updated in place. A row with a missing value tested visits every
        non-empty branch with the branch's share of its weight; a known value leading to
        an empty leaf takes the parent's class proportions for that branch.
    """
    if node.is_leaf:
        out[rows] += w[:, None] * _class_probability(node.dist, 0)[None, :]
        return
    branch = branches(X, node.feature, node.threshold, rows)
    missing = branch < 0
    share = shares(node.dist)
    for i, child in enumerate(node.children):
        here = branch == i
        if child.empty:
            out[rows[here]] += w[here, None] * _class_probability(node.dist, i)[None, :]
            continue
        part_rows = np.concatenate([rows[here], rows[missing]])
        part_w = np.concatenate([w[here], w[missing] * share[i]])
        if part_rows.size:
            accumulate_probabilities(child, X, part_rows, part_w, out)
