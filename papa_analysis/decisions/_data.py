"""Turn the tables and arrays a user passes into the numeric matrix the tree works on.

Every feature becomes one float column: a numeric feature keeps its values, a nominal
(categorical) one holds the index of its value in the feature's value list; ``NaN`` marks a
missing value in both. The value list plays the part of an ARFF header: its order is the
order of the branches of a multiway split and decides ties.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy import sparse
from sklearn.utils.multiclass import type_of_target
from sklearn.utils.validation import column_or_1d

from papa_analysis.errors import InputError


@dataclass(frozen=True)
class Feature:
    """One attribute: its display name and, for a nominal one, its values in branch order.

    Parameters
    ----------
    name : str
        The name printed in the tree.
    values : tuple or None
        Values of a nominal attribute in branch order; ``None`` for a numeric attribute.
    """

    name: str
    values: tuple[Any, ...] | None = None

    @property
    def nominal(self) -> bool:
        """Whether the attribute is nominal."""
        return self.values is not None


def _rows(mask: np.ndarray) -> str:
    bad = np.flatnonzero(mask)
    shown = ", ".join(str(i) for i in bad[:5])
    return f"row(s) {shown}" + (f" and {bad.size - 5} more" if bad.size > 5 else "")


def _sorted_values(values: list[Any], column: str) -> tuple[Any, ...]:
    try:
        return tuple(sorted(set(values)))
    except TypeError:
        kinds = sorted({type(v).__name__ for v in values})
        raise InputError(
            f"X: column {column!r} mixes value types {kinds}; a categorical column needs "
            "values of one type"
        ) from None


def _nominal_column(series: pd.Series, column: str) -> tuple[np.ndarray, tuple[Any, ...]]:
    if isinstance(series.dtype, pd.CategoricalDtype):
        codes = series.cat.codes.to_numpy().astype(float)
        codes[codes < 0] = np.nan
        return codes, tuple(series.cat.categories)
    present = series[~series.isna()]
    if pd.api.types.is_bool_dtype(series.dtype):
        values: tuple[Any, ...] = (False, True)
    else:
        values = _sorted_values(present.tolist(), column)
    return _map_codes(series, values), values


def _map_codes(series: pd.Series, values: tuple[Any, ...]) -> np.ndarray:
    lookup = {v: float(i) for i, v in enumerate(values)}
    objects = series.astype(object)
    missing = objects.isna().to_numpy()
    codes = np.array([lookup.get(v, np.nan) for v in objects.to_numpy()], dtype=float)
    codes[missing] = np.nan
    return codes


def _numeric_column(series: pd.Series, column: str) -> np.ndarray:
    if pd.api.types.is_complex_dtype(series.dtype):
        raise InputError(f"X: column {column!r}: Complex data not supported")
    values = series.to_numpy(dtype=float, na_value=np.nan)
    infinite = np.isinf(values)
    if infinite.any():
        raise InputError(
            f"X: column {column!r} has infinite values at {_rows(infinite)}; expected finite "
            "numbers or NaN for missing"
        )
    return values


def _is_nominal_dtype(dtype: Any) -> bool:
    return (
        isinstance(dtype, pd.CategoricalDtype)
        or pd.api.types.is_bool_dtype(dtype)
        or pd.api.types.is_object_dtype(dtype)
        or pd.api.types.is_string_dtype(dtype)
    )


def _check_shape(n_rows: int, n_cols: int) -> None:
    if n_rows == 0:
        raise InputError(
            f"X: Found array with 0 sample(s) (shape=({n_rows}, {n_cols})) while a minimum of "
            "1 is required."
        )
    if n_cols == 0:
        raise InputError(
            f"X: Found array with 0 feature(s) (shape=({n_rows}, {n_cols})) while a minimum "
            "of 1 is required."
        )


def _frame_features(frame: pd.DataFrame) -> tuple[np.ndarray, list[Feature]]:
    _check_shape(*frame.shape)
    columns, features = [], []
    for name in frame.columns:
        series = frame[name]
        label = str(name)
        if _is_nominal_dtype(series.dtype):
            codes, values = _nominal_column(series, label)
            columns.append(codes)
            features.append(Feature(label, values))
        elif pd.api.types.is_numeric_dtype(series.dtype):
            columns.append(_numeric_column(series, label))
            features.append(Feature(label))
        else:
            raise InputError(
                f"X: column {label!r} has dtype {series.dtype}; expected a numeric, boolean, "
                "object or categorical column"
            )
    return np.column_stack(columns), features


def _array_matrix(X: Any) -> np.ndarray:
    if sparse.issparse(X):
        raise InputError("X: sparse matrices are not supported; pass a dense array")
    try:
        array = np.asarray(X)
    except (TypeError, ValueError) as exc:
        raise InputError(f"X: cannot be read as an array ({exc})") from None
    if array.ndim != 2:
        raise InputError(
            f"X: expected a 2-D array (rows x features), got {array.ndim}-D with shape "
            f"{array.shape}; reshape a single feature with X.reshape(-1, 1)"
        )
    _check_shape(*array.shape)
    if array.dtype.kind == "c":
        raise InputError("X: Complex data not supported")
    if array.dtype.kind not in "biuf":
        try:
            array = array.astype(float)
        except (TypeError, ValueError) as exc:
            raise InputError(
                f"X: an array must be all numeric (pass a DataFrame for categorical columns); "
                f"got dtype {array.dtype} with a non-numeric value ({exc})"
            ) from None
    matrix = np.array(array, dtype=float)
    infinite = np.isinf(matrix)
    if infinite.any():
        bad_rows, bad_cols = np.nonzero(infinite)
        raise InputError(
            f"X: infinite value at row {bad_rows[0]}, column {bad_cols[0]} "
            f"({infinite.sum()} in all); expected finite numbers or NaN for missing"
        )
    return matrix


def encode_features_fit(X: Any) -> tuple[np.ndarray, list[Feature]]:
    """Encode training features and derive each attribute's kind and value list.

    Parameters
    ----------
    X : pandas.DataFrame or array-like of shape (n_samples, n_features)
        A DataFrame may mix numeric columns with nominal ones (object, string, category or
        bool dtype); anything else must be all numeric. ``NaN``/``None`` are missing values.

    Returns
    -------
    matrix : numpy.ndarray of shape (n_samples, n_features)
        Float values, nominal columns as value indices, ``NaN`` where missing.
    features : list of Feature
        Names (``x0``, ``x1``, ... for arrays) and nominal value lists: a categorical
        column keeps its categories in their order, other nominal columns their distinct
        values sorted.

    Raises
    ------
    InputError
        Empty input, a sparse, complex, non-numeric or non-2-D array, infinite values, a
        column of another dtype, or a nominal column mixing value types.
    """
    if isinstance(X, pd.DataFrame):
        return _frame_features(X)
    matrix = _array_matrix(X)
    return matrix, [Feature(f"x{j}") for j in range(matrix.shape[1])]


def encode_features(X: Any, features: list[Feature]) -> np.ndarray:
    """Encode features for prediction with the value lists learned in ``fit``.

    Parameters
    ----------
    X : pandas.DataFrame or array-like of shape (n_samples, n_features)
        Columns in the order of training. Must be a DataFrame when any attribute is
        nominal. A nominal value not seen in training counts as missing.
    features : list of Feature
        As returned by :func:`encode_features_fit`.

    Returns
    -------
    numpy.ndarray of shape (n_samples, n_features)
        Float values as in :func:`encode_features_fit`.

    Raises
    ------
    InputError
        As in :func:`encode_features_fit`, or an array where a DataFrame is needed, or a
        numeric attribute given as a non-numeric column.
    """
    if not isinstance(X, pd.DataFrame):
        nominal = [f.name for f in features if f.nominal]
        if nominal:
            raise InputError(f"X: the model has categorical attributes {nominal}; pass a DataFrame")
        return _array_matrix(X)
    _check_shape(*X.shape)
    columns = []
    for feature, name in zip(features, X.columns, strict=True):
        series = X[name]
        if feature.values is not None:
            columns.append(_map_codes(series, feature.values))
        elif pd.api.types.is_numeric_dtype(series.dtype) and not _is_nominal_dtype(series.dtype):
            columns.append(_numeric_column(series, feature.name))
        else:
            raise InputError(
                f"X: column {feature.name!r} was numeric in training but has dtype "
                f"{series.dtype} now"
            )
    return np.column_stack(columns)


def encode_target(y: Any, n_rows: int) -> tuple[np.ndarray, np.ndarray]:
    """Encode class labels as indices into the list of classes.

    Parameters
    ----------
    y : array-like of shape (n_samples,)
        Class labels. A pandas categorical declares the classes (all its categories, in
        order, like an ARFF header); otherwise the classes are the sorted distinct labels.
    n_rows : int
        Number of rows of ``X``, which ``y`` must match.

    Returns
    -------
    codes : numpy.ndarray of int of shape (n_samples,)
        Index of each row's class in ``classes``.
    classes : numpy.ndarray
        The class labels.

    Raises
    ------
    InputError
        ``y`` is None, not one-dimensional, of another length, has missing labels, or is
        not a set of class labels (e.g. continuous values).
    """
    if y is None:
        raise InputError("y: C45Classifier requires y to be passed, but the target y is None")
    if isinstance(y, pd.Series | pd.Categorical) and isinstance(y.dtype, pd.CategoricalDtype):
        categorical = pd.Series(y)
        _check_target_length(len(categorical), n_rows)
        codes = categorical.cat.codes.to_numpy()
        if (codes < 0).any():
            raise InputError(f"y: missing class label at {_rows(codes < 0)}")
        return codes.astype(np.intp), np.asarray(categorical.cat.categories, dtype=object)
    array = np.asarray(y)
    if array.ndim == 2 and array.shape[1] == 1:
        array = column_or_1d(array, warn=True)
    if array.ndim != 1:
        raise InputError(f"y: expected one label per row (1-D), got shape {array.shape}")
    _check_target_length(array.shape[0], n_rows)
    missing = np.asarray(pd.isna(array), dtype=bool)
    if missing.any():
        raise InputError(f"y: missing class label (NaN/None) at {_rows(missing)}")
    try:
        kind = type_of_target(array)
        classes, codes = np.unique(array, return_inverse=True)
    except (TypeError, ValueError) as exc:
        raise InputError(f"y: Unknown label type: cannot read class labels ({exc})") from None
    if kind not in ("binary", "multiclass"):
        raise InputError(
            f"y: Unknown label type: {kind!r}; C4.5 needs class labels (strings, integers "
            "or booleans), not continuous values"
        )
    return codes.astype(np.intp), classes


def _check_target_length(n_labels: int, n_rows: int) -> None:
    if n_labels != n_rows:
        raise InputError(f"y: has {n_labels} labels but X has {n_rows} rows; they must match")
