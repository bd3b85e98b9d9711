"""C4.5 decision trees as Weka's J48 builds them, as a scikit-learn classifier.

The tree is grown with gain ratio among attributes of at least average gain, binary cuts on
numeric attributes (chosen by MDL-corrected gain and moved to a training value), one branch
per value of a nominal attribute, and fractional instances for missing values; it is then
collapsed and pruned by pessimistic error with subtree raising. The defaults are J48's
(``-C 0.25 -M 2``) and the result, printed by :meth:`C45Classifier.export_text`, is the
tree Weka 3.6 prints for the same data.
"""

from __future__ import annotations

import sys
from collections.abc import Iterator
from contextlib import contextmanager
from typing import Any

import numpy as np
import pandas as pd
from scipy import sparse
from sklearn.base import BaseEstimator, ClassifierMixin
from sklearn.utils import Tags
from sklearn.utils.validation import check_is_fitted, validate_data

from papa_analysis.decisions._build import fit_tree
from papa_analysis.decisions._data import (
    encode_features,
    encode_features_fit,
    encode_target,
)
from papa_analysis.decisions._format import tree_text
from papa_analysis.decisions._tree import accumulate_probabilities
from papa_analysis.errors import InputError
from papa_analysis.inputs import is_finite_number, is_integer

# Tree walks recurse once per level; a chain-like tree on many rows can be deep.
_RECURSION_LIMIT = 20_000


@contextmanager
def _deep_recursion() -> Iterator[None]:
    old = sys.getrecursionlimit()
    sys.setrecursionlimit(max(old, _RECURSION_LIMIT))
    try:
        yield
    finally:
        sys.setrecursionlimit(old)


def _ndim(X: Any) -> int | None:
    """Dimensions of an array-like, None for tables, sparse input or unreadable input."""
    if isinstance(X, pd.DataFrame) or sparse.issparse(X):
        return None
    try:
        return np.asarray(X).ndim
    except (TypeError, ValueError):
        return None


class C45Classifier(ClassifierMixin, BaseEstimator):
    """C4.5 release 8 decision tree, reproducing Weka's J48 (``-C cf -M m``).

    Parameters
    ----------
    confidence_factor : float, default 0.25
        Confidence level of the pessimistic error estimate used in pruning (J48 ``-C``),
        in (0, 0.5]; smaller prunes more. Held in single precision, as Weka does.
    min_num_obj : int, default 2
        J48 ``-M``. A node with less than ``2 * min_num_obj`` weight is a leaf; a nominal
        split needs two branches with at least ``min_num_obj``; a numeric cut needs
        ``clamp(0.1 * known weight / n_classes, min_num_obj, 25)`` on both sides (so for
        ``min_num_obj > 25`` a large node can cut off fewer than ``min_num_obj`` rows).

    Attributes
    ----------
    classes_ : numpy.ndarray
        Class labels: the sorted distinct labels of ``y``, or all categories of a
        categorical ``y`` in their order (like an ARFF header).
    n_features_in_ : int
        Number of features seen in ``fit``.
    feature_names_in_ : numpy.ndarray of str
        Column names, when ``X`` was a DataFrame with string column names.
    attributes_ : list of Feature
        Each attribute's name (``x0``, ``x1``, ... for arrays) and, if nominal, its values
        in branch order (categories of a categorical column, else sorted distinct values).
    tree_ : Node
        Root of the pruned tree.
    n_leaves_ : int
        Number of leaves (Weka's "Number of Leaves").
    tree_size_ : int
        Number of nodes, leaves included (Weka's "Size of the tree").
    used_features_ : numpy.ndarray of str
        Names of the attributes tested somewhere in the tree, in column order.

    Notes
    -----
    Missing values (``NaN``/``None``) are allowed in ``X`` in ``fit`` and ``predict``; at a
    test they send the row down every branch with a share of its weight. A nominal value
    not seen in ``fit`` counts as missing. Ties are broken by value and class order, as in
    Weka, so give categorical dtypes to reproduce a Weka run whose ARFF header lists values
    in another order. ``predict_proba`` rows are normalised to sum to 1 (J48's can sum to
    less when a missing value meets an empty branch); ``predict`` takes the first most
    probable class, as Weka's evaluation does.

    References
    ----------
    Quinlan, J. R. (1993). C4.5: Programs for Machine Learning. Morgan Kaufmann.
    Witten, I. H., Frank, E., & Hall, M. A. (2011). Data Mining: Practical Machine Learning
    Tools and Techniques (3rd ed.), section 6.1. Morgan Kaufmann (Weka's J48).

    Examples
    --------
    >>> import pandas as pd
    >>> X = pd.DataFrame({"size": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]})
    >>> y = ["small"] * 4 + ["big"] * 4
    >>> tree = C45Classifier().fit(X, y)
    >>> print(tree.export_text())
    size <= 4: small (4.0)
    size > 4: big (4.0)
    >>> tree.predict(pd.DataFrame({"size": [2.5, 7.5]})).tolist()
    ['small', 'big']
    """

    def __init__(self, confidence_factor: float = 0.25, min_num_obj: int = 2) -> None:
        self.confidence_factor = confidence_factor
        self.min_num_obj = min_num_obj

    def __sklearn_tags__(self) -> Tags:
        """Declare that missing values and categorical columns are supported."""
        tags = super().__sklearn_tags__()
        tags.input_tags.allow_nan = True
        tags.input_tags.categorical = True
        return tags

    def _check_params(self) -> tuple[float, int]:
        cf, m = self.confidence_factor, self.min_num_obj
        if not (is_integer(m) and m >= 1):
            raise InputError(f"min_num_obj: must be an integer >= 1, got {m!r}")
        if not (is_finite_number(cf) and 0 < cf <= 0.5):
            raise InputError(f"confidence_factor: must be a number in (0, 0.5], got {cf!r}")
        return float(np.float32(cf)), int(m)

    def _validate(self, X: Any, *, reset: bool) -> None:
        ndim = _ndim(X)
        if ndim is not None and ndim != 2:
            raise InputError(
                f"X: expected a 2-D array (rows x features), got {ndim}-D. Reshape your "
                "data with X.reshape(-1, 1) for a single feature or X.reshape(1, -1) for a "
                "single row"
            )
        try:
            validate_data(self, X, reset=reset, skip_check_array=True)
        except ValueError as exc:
            raise InputError(f"X: {exc}") from None

    def fit(self, X: Any, y: Any) -> C45Classifier:
        """Grow and prune the tree on training data.

        Parameters
        ----------
        X : pandas.DataFrame or array-like of shape (n_samples, n_features)
            Numeric columns and, in a DataFrame, nominal columns (object, string, category
            or bool dtype). ``NaN``/``None`` are missing values.
        y : array-like of shape (n_samples,)
            Class labels, none missing.

        Returns
        -------
        C45Classifier
            The fitted estimator.

        Raises
        ------
        InputError
            Invalid parameters; empty, sparse, complex, non-numeric (array) or infinite
            ``X``; missing or continuous ``y``; ``X`` and ``y`` of different lengths.
        """
        confidence, min_num_obj = self._check_params()
        self._validate(X, reset=True)
        matrix, attributes = encode_features_fit(X)
        codes, classes = encode_target(y, matrix.shape[0])
        # A nominal column with no value at all (all missing) gets 0 like a numeric one:
        # either way it can never split.
        n_values = tuple(len(a.values) if a.values is not None else 0 for a in attributes)
        root = fit_tree(matrix, codes, len(classes), n_values, min_num_obj, confidence)
        nodes = root.iter_nodes()
        used = {node.feature for node in nodes if not node.is_leaf}
        self.classes_ = classes
        self.attributes_ = attributes
        self.tree_ = root
        self.n_leaves_ = sum(node.is_leaf for node in nodes)
        self.tree_size_ = len(nodes)
        self.used_features_ = np.array(
            [a.name for j, a in enumerate(attributes) if j in used], dtype=object
        )
        return self

    def _class_weights(self, X: Any) -> np.ndarray:
        check_is_fitted(self)
        self._validate(X, reset=False)
        matrix = encode_features(X, self.attributes_)
        out = np.zeros((matrix.shape[0], len(self.classes_)))
        rows = np.arange(matrix.shape[0])
        with _deep_recursion():
            accumulate_probabilities(self.tree_, matrix, rows, np.ones(len(rows)), out)
        return out

    def predict_proba(self, X: Any) -> np.ndarray:
        """Class probabilities of each row.

        Parameters
        ----------
        X : pandas.DataFrame or array-like of shape (n_samples, n_features)
            Features laid out as in ``fit``.

        Returns
        -------
        numpy.ndarray of shape (n_samples, n_classes)
            Class proportions at the leaf reached (weighted over leaves for missing
            values), columns in the order of ``classes_``, rows summing to 1.

        Raises
        ------
        InputError
            ``X`` does not match the training layout or is invalid as in ``fit``.
        """
        weights = self._class_weights(X)
        totals = weights.sum(axis=1, keepdims=True)
        uniform = np.full_like(weights, 1.0 / weights.shape[1])
        return np.divide(weights, totals, out=uniform, where=totals > 0)

    def predict(self, X: Any) -> np.ndarray:
        """Predicted class of each row.

        Parameters
        ----------
        X : pandas.DataFrame or array-like of shape (n_samples, n_features)
            Features laid out as in ``fit``.

        Returns
        -------
        numpy.ndarray of shape (n_samples,)
            Labels from ``classes_``: the first most probable class.

        Raises
        ------
        InputError
            ``X`` does not match the training layout or is invalid as in ``fit``.
        """
        weights = self._class_weights(X)
        return self.classes_[np.argmax(weights, axis=1)]

    def export_text(self) -> str:
        """The tree in Weka's J48 layout.

        Returns
        -------
        str
            Lines such as ``petalwidth <= 0.6: Iris-setosa (50.0)`` and
            ``|   petalwidth > 1.7: Iris-virginica (46.0/1.0)``: the test, ``|   `` per
            level, and at a leaf its class with the training weight reaching it and, when
            above zero, the misclassified weight. Cuts print with up to 6 decimals.

        Examples
        --------
        >>> tree = C45Classifier(min_num_obj=1).fit([[0.0], [1.0]], ["a", "b"])
        >>> print(tree.export_text())
        x0 <= 0: a (1.0)
        x0 > 0: b (1.0)
        """
        check_is_fitted(self)
        return tree_text(self.tree_, self.attributes_, [str(c) for c in self.classes_])


__all__ = ["C45Classifier"]
