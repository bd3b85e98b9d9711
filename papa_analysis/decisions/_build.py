"""One C4.5 fit in compiled code: grow, collapse, prune, then hand the tree to Python."""

from __future__ import annotations

import numpy as np

from papa_analysis.decisions._prune import collapse, normal_quantile, prune
from papa_analysis.decisions._tree import Node, flatten, grow, nodes_from_preorder, training_data
from papa_analysis.jit import njit_cached


@njit_cached
def _fit(data: tuple, n_classes: int, confidence: float, z: float) -> tuple:
    tree = grow(data, n_classes)
    collapse(tree)
    prune(tree, data, confidence, z)
    return flatten(tree)


def fit_tree(
    X: np.ndarray,
    y: np.ndarray,
    n_classes: int,
    n_values: tuple[int, ...],
    min_num_obj: int,
    confidence: float,
) -> Node:
    """The pruned C4.5 tree of an encoded training set.

    Parameters
    ----------
    X : numpy.ndarray of shape (n_samples, n_features)
        Encoded features (nominal as value indices, NaN missing).
    y : numpy.ndarray of int
        Class indices.
    n_classes : int
        Number of declared classes.
    n_values : tuple of int
        Number of values of each nominal attribute, 0 for a numeric one.
    min_num_obj : int
        J48's ``-M``.
    confidence : float
        Confidence factor (already rounded to single precision).

    Returns
    -------
    Node
        The root of the pruned tree.
    """
    data = training_data(X, y, n_values, min_num_obj)
    flat = _fit(data, n_classes, confidence, normal_quantile(confidence))
    return nodes_from_preorder(flat)
