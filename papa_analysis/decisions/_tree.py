"""The tree: nodes, growing, sending weighted rows down a test, and class probabilities.

A node holds the class-weight distribution of its test (one row per branch; a leaf has one
row). Rows with a missing value at a test go down every branch with a share of their
weight equal to the branch's share of the node's distribution.
"""

from __future__ import annotations

import numpy as np

from papa_analysis.decisions._route import branches, route
from papa_analysis.decisions._split import SMALL, SplitContext, add_unknowns, select_split


class Node:
    """One node of a C4.5 tree.

    Parameters
    ----------
    dist : numpy.ndarray of shape (n_branches, n_classes)
        Class weights per branch of the node's test (one row for a leaf).
    rows, weights : numpy.ndarray or None
        The training rows that reached the node and their weights (kept while pruning).
    feature : int, default -1
        Attribute tested, -1 for a leaf.
    threshold : float, default NaN
        Cut of a numeric test (``x <= threshold`` is branch 0).
    children : list of Node or None
        Subtrees, one per branch; None for a leaf.
    empty : bool, default False
        A leaf grown from no training weight: prediction then uses the parent's branch.
    """

    __slots__ = ("children", "dist", "empty", "feature", "rows", "threshold", "weights")

    def __init__(
        self,
        dist: np.ndarray,
        rows: np.ndarray | None,
        weights: np.ndarray | None,
        feature: int = -1,
        threshold: float = float("nan"),
        children: list[Node] | None = None,
        empty: bool = False,
    ) -> None:
        self.dist = dist
        self.rows = rows
        self.weights = weights
        self.feature = feature
        self.threshold = threshold
        self.children = children
        self.empty = empty

    @property
    def is_leaf(self) -> bool:
        """Whether the node is a leaf."""
        return self.children is None

    def make_leaf(self) -> None:
        """Replace the subtree by a leaf holding the node's class weights."""
        self.dist = self.dist.sum(axis=0, keepdims=True)
        self.children = None
        self.feature = -1
        self.threshold = float("nan")

    def iter_nodes(self) -> list[Node]:
        """All nodes of the subtree, parents before children."""
        out, stack = [], [self]
        while stack:
            node = stack.pop()
            out.append(node)
            if node.children is not None:
                stack.extend(reversed(node.children))
        return out


def class_weights(y: np.ndarray, w: np.ndarray, n_classes: int) -> np.ndarray:
    """Total weight of each class."""
    return np.bincount(y, weights=w, minlength=n_classes)


def branch_of(node: Node, X: np.ndarray, rows: np.ndarray) -> np.ndarray:
    """Branch index of each row under the node's test, -1 where the value is missing."""
    return branches(X, node.feature, node.threshold, rows)


def _shares(dist: np.ndarray) -> np.ndarray:
    total = dist.sum()
    return dist.sum(axis=1) / total if total > 0 else np.zeros(len(dist))


def split_rows(
    node: Node, dist: np.ndarray, X: np.ndarray, rows: np.ndarray, w: np.ndarray
) -> tuple[list[tuple[np.ndarray, np.ndarray]], bool]:
    """Send weighted rows down the node's test; missing values split by ``dist``'s shares.

    Parameters
    ----------
    node : Node
        An internal node.
    dist : numpy.ndarray
        The distribution whose branch shares weight the rows with a missing value.
    X : numpy.ndarray
        Encoded features.
    rows, w : numpy.ndarray
        Row indices and weights.

    Returns
    -------
    parts : list of (rows, weights)
        One pair per branch: its rows with a known value, then (if its share exceeds
        ``SMALL``) the rows with a missing value, weighted by the share.
    one_branch : bool
        Whether every known value went down the same branch.
    """
    out_rows, out_w, bounds, known = route(X, node.feature, node.threshold, rows, w, _shares(dist))
    parts = [
        (out_rows[bounds[i] : bounds[i + 1]], out_w[bounds[i] : bounds[i + 1]])
        for i in range(len(bounds) - 1)
    ]
    return parts, int(np.count_nonzero(known)) == 1


def node_distribution(
    node: Node, X: np.ndarray, y: np.ndarray, rows: np.ndarray, w: np.ndarray, n_classes: int
) -> np.ndarray:
    """The distribution of rows under the node's test, for re-fitting it to other rows.

    Rows with a missing value are shared out in proportion to the new known weights, as
    when the test was chosen.

    Parameters
    ----------
    node : Node
        Any node (a leaf puts everything in its single branch).
    X, y : numpy.ndarray
        Encoded features and class indices.
    rows, w : numpy.ndarray
        Row indices and weights.
    n_classes : int
        Number of classes.

    Returns
    -------
    numpy.ndarray of shape (n_branches, n_classes)
    """
    if node.is_leaf:
        return class_weights(y[rows], w, n_classes)[None, :]
    branch = branch_of(node, X, rows)
    known = branch >= 0
    n_branches = len(node.dist)
    cells = branch[known] * n_classes + y[rows][known]
    dist = np.bincount(cells, weights=w[known], minlength=n_branches * n_classes)
    return add_unknowns(dist.reshape(n_branches, n_classes), y[rows][~known], w[~known])


def grow(ctx: SplitContext, rows: np.ndarray, w: np.ndarray) -> Node:
    """Grow the unpruned tree on weighted rows.

    Parameters
    ----------
    ctx : SplitContext
        The training set.
    rows, w : numpy.ndarray
        Row indices and weights.

    Returns
    -------
    Node
        The root; every node keeps its rows and weights.
    """
    weights = class_weights(ctx.y[rows], w, ctx.n_classes)
    split = select_split(ctx, rows, w, weights)
    if split is None:
        return Node(weights[None, :], rows, w, empty=abs(w.sum()) < SMALL)
    node = Node(split.dist, rows, w, split.feature, split.threshold)
    parts, one_branch = split_rows(node, node.dist, ctx.X, rows, w)
    if one_branch:
        # The cut, moved to a training value of the whole set (as J48 moves it), can fall
        # below every value at this node when values closer than J48's 1e-6 tolerance
        # differ (e.g. 0.295 and 0.29500000000000004): every row then goes one way and J48
        # itself would recurse without end. Such a node is a leaf.
        return Node(weights[None, :], rows, w, empty=abs(w.sum()) < SMALL)
    node.children = [grow(ctx, r, pw) for r, pw in parts]
    return node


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
    branch = branch_of(node, X, rows)
    missing = branch < 0
    shares = _shares(node.dist)
    for i, child in enumerate(node.children):
        here = branch == i
        if child.empty:
            out[rows[here]] += w[here, None] * _class_probability(node.dist, i)[None, :]
            continue
        part_rows = np.concatenate([rows[here], rows[missing]])
        part_w = np.concatenate([w[here], w[missing] * shares[i]])
        if part_rows.size:
            accumulate_probabilities(child, X, part_rows, part_w, out)
