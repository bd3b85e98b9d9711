"""Stratified k-fold cross-validation with Weka's fold assignment.

Weka's ``-x k -s seed`` shuffles the rows with ``java.util.Random(seed)``, groups them by
class, deals them out to the folds in turn, and tests on each contiguous block while
training on the rest (shuffled again by the same generator). This module replays that
sequence exactly, so with the same row order and the same classifier the folds, and hence
the pooled accuracy, are Weka's. Accuracy is pooled: correct predictions over all rows,
not the mean of the fold accuracies.
"""

from __future__ import annotations

import contextlib
from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
import pandas as pd
from sklearn.base import clone

from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, check_integer, check_random_state, is_integer
from papa_analysis.jit import njit_cached
from papa_analysis.parallel import parallel_map

_MULTIPLIER = np.uint64(0x5DEECE66D)
_ADDEND = np.uint64(0xB)
_MASK = np.uint64((1 << 48) - 1)


@njit_cached
def _next_int(state: np.uint64, bound: int) -> tuple[np.uint64, int]:
    """``Random.nextInt(bound)``: the new 48-bit state and the draw.

    The state update wraps modulo 2**64 in unsigned arithmetic; masking to 48 bits then
    gives Java's value, since 2**48 divides 2**64.
    """
    while True:
        state = (state * _MULTIPLIER + _ADDEND) & _MASK
        bits = np.int64(state >> np.uint64(17))  # Java's next(31)
        if bound & -bound == bound:
            return state, (bound * bits) >> 31
        value = bits % bound
        if bits - value + (bound - 1) < 2**31:  # Java's int-overflow rejection test
            return state, value


@njit_cached
def _shuffle(order: np.ndarray, state: np.uint64) -> np.uint64:
    """``Collections.shuffle``-style in-place shuffle (Weka's ``Instances.randomize``)."""
    for j in range(order.size - 1, 0, -1):
        state, k = _next_int(state, j + 1)
        order[j], order[k] = order[k], order[j]
    return state


@njit_cached
def _group_by_class(order: np.ndarray, y: np.ndarray) -> None:
    """Weka's in-place grouping of rows by class (a swap pass per class, not a stable sort)."""
    index = 1
    n = order.size
    while index < n:
        first = y[order[index - 1]]
        for j in range(index, n):
            if y[order[j]] == first:
                order[index], order[j] = order[j], order[index]
                index += 1
        index += 1


class JavaRandom:
    """The linear congruential generator of ``java.util.Random`` (as specified in its docs).

    Parameters
    ----------
    seed : int
        Java ``long`` seed.

    Examples
    --------
    >>> rng = JavaRandom(1)
    >>> [rng.next_int(10) for _ in range(4)]
    [5, 8, 7, 3]
    """

    def __init__(self, seed: int) -> None:
        self._state = np.uint64((seed ^ int(_MULTIPLIER)) & int(_MASK))

    def next_int(self, bound: int) -> int:
        """A uniform integer in ``[0, bound)``, as ``Random.nextInt(bound)``.

        Parameters
        ----------
        bound : int
            Exclusive upper bound, >= 1.

        Returns
        -------
        int
            The draw.
        """
        self._state, value = _next_int(self._state, bound)
        return int(value)

    def shuffle(self, order: np.ndarray) -> None:
        """Shuffle an integer array in place as Weka randomises instances.

        Parameters
        ----------
        order : numpy.ndarray of int64
            Shuffled in place.
        """
        self._state = _shuffle(order, self._state)


def weka_folds(
    y: np.ndarray, n_folds: int, random_state: RandomState = 1
) -> list[tuple[np.ndarray, np.ndarray]]:
    """Training and test rows of each fold of Weka's stratified cross-validation.

    Parameters
    ----------
    y : numpy.ndarray of shape (n_samples,)
        Class indices (or labels) in row order.
    n_folds : int
        Number of folds, 2 <= n_folds <= n_samples.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 1
        Weka's ``-s`` seed (an int); anything else draws one (:func:`weka_seed`).

    Returns
    -------
    list of (train_rows, test_rows)
        Row positions per fold; the training rows are in the order Weka trains on them.

    Examples
    --------
    >>> folds = weka_folds(np.array([0, 0, 0, 1, 1, 1]), 3, 1)
    >>> sorted(np.concatenate([test for _, test in folds]).tolist())
    [0, 1, 2, 3, 4, 5]
    """
    n = len(y)
    rng = JavaRandom(weka_seed(random_state))
    order = np.arange(n, dtype=np.int64)
    rng.shuffle(order)
    _group_by_class(order, pd.factorize(np.asarray(y))[0].astype(np.int64))
    order = np.concatenate([order[start::n_folds] for start in range(n_folds)])
    folds = []
    for fold in range(n_folds):
        size = n // n_folds + (1 if fold < n % n_folds else 0)
        first = fold * (n // n_folds) + min(fold, n % n_folds)
        train = np.concatenate([order[:first], order[first + size :]])
        rng.shuffle(train)
        folds.append((train.astype(np.intp), order[first : first + size].astype(np.intp)))
    return folds


@dataclass(frozen=True)
class CVResult:
    """Outcome of a cross-validation.

    Parameters
    ----------
    accuracy : float
        Correct predictions over all rows (pooled over folds).
    n_correct : int
        Number of rows predicted correctly.
    n_total : int
        Number of rows.
    folds : pandas.DataFrame
        One row per fold: ``fold`` (0-based), ``n_train``, ``n_test``, ``n_correct``,
        ``accuracy`` (``n_correct / n_test``).
    predictions : pandas.DataFrame
        One row per input row, in input order: ``row`` (position), ``fold``, ``y_true``,
        ``y_pred``, ``correct``.
    """

    accuracy: float
    n_correct: int
    n_total: int
    folds: pd.DataFrame
    predictions: pd.DataFrame


def _row_subset(data: Any, rows: np.ndarray) -> Any:
    return data.iloc[rows] if isinstance(data, pd.DataFrame | pd.Series) else data[rows]


def _header_like(X: Any, y: Any) -> tuple[Any, Any]:
    """Fix value lists on the whole data set, as an ARFF header does for every fold."""
    if isinstance(X, pd.DataFrame):
        X = X.copy()
        for column in X.columns:
            dtype = X[column].dtype
            if pd.api.types.is_bool_dtype(dtype):
                X[column] = pd.Categorical(X[column], categories=[False, True])
            elif pd.api.types.is_object_dtype(dtype) or pd.api.types.is_string_dtype(dtype):
                present = X[column].dropna()
                try:
                    categories = sorted(set(present))
                except TypeError:
                    continue  # mixed types: let the estimator report it
                X[column] = pd.Categorical(X[column], categories=categories)
    labels = pd.Series(np.asarray(y, dtype=object)) if not isinstance(y, pd.Series) else y
    if not isinstance(labels.dtype, pd.CategoricalDtype) and not labels.isna().any():
        with contextlib.suppress(TypeError):  # mixed label types: the estimator reports it
            labels = pd.Series(pd.Categorical(labels, categories=sorted(set(labels))))
    return X, labels.reset_index(drop=True)


@dataclass(frozen=True)
class WekaSplits:
    """Data with value lists fixed on all rows, and Weka's folds of it.

    Cross-validations of any subset of the columns share one of these (the folds depend
    only on the labels, their order and the seed), so their fold fits can run in one pool.

    Parameters
    ----------
    X : pandas.DataFrame or numpy.ndarray
        The features, nominal columns categorical with all their values.
    labels : pandas.Series
        The class labels, categorical when they can be ordered.
    folds : list of (train_rows, test_rows)
        As :func:`weka_folds`.
    """

    X: Any
    labels: pd.Series
    folds: list[tuple[np.ndarray, np.ndarray]]


def weka_splits(X: Any, y: Any, n_folds: int, random_state: RandomState) -> WekaSplits:
    """Check the inputs of a cross-validation, fix value lists and draw Weka's folds.

    Parameters
    ----------
    X, y, n_folds, random_state
        As :func:`cross_validate_weka`.

    Returns
    -------
    WekaSplits

    Raises
    ------
    InputError
        As :func:`cross_validate_weka`.
    """
    if not isinstance(X, pd.DataFrame | np.ndarray) or X.ndim != 2:
        got = f"shape {X.shape}" if isinstance(X, np.ndarray) else type(X).__name__
        raise InputError(f"X: expected a DataFrame or a 2-D numpy array of features, got {got}")
    n_rows = len(X)
    check_integer(n_folds, "n_folds")
    if not 2 <= n_folds <= n_rows:
        raise InputError(
            f"n_folds: must be between 2 and the number of rows ({n_rows}), got {n_folds}"
        )
    if y is not None and np.ndim(y) != 1:
        raise InputError(f"y: expected one label per row (1-D), got shape {np.shape(y)}")
    if y is None or len(y) != n_rows:
        got = "None" if y is None else f"{len(y)} labels"
        raise InputError(f"y: got {got} but X has {n_rows} rows; they must match")
    seed = weka_seed(random_state)
    X, labels = _header_like(X, y)
    if labels.isna().any():
        bad = np.flatnonzero(labels.isna().to_numpy())[:5].tolist()
        raise InputError(f"y: missing class label (NaN/None) at row(s) {bad}")
    codes = (
        labels.cat.codes.to_numpy()
        if isinstance(labels.dtype, pd.CategoricalDtype)
        else labels.to_numpy()
    )
    return WekaSplits(X, labels, weka_folds(codes, n_folds, seed))


def fit_fold(task: tuple[list[str] | None, int], estimator: Any, splits: WekaSplits) -> np.ndarray:
    """Fit a clone of ``estimator`` on one fold's training rows and predict its test rows.

    Parameters
    ----------
    task : (columns, fold)
        The columns of ``splits.X`` to use (None: all) and the fold's index.
    estimator : scikit-learn classifier
        Cloned, never fitted itself.
    splits : WekaSplits
        The data and folds.

    Returns
    -------
    numpy.ndarray of object
        Predicted labels of the fold's test rows.
    """
    columns, fold = task
    X = splits.X if columns is None else splits.X[columns]
    train, test = splits.folds[fold]
    model = clone(estimator).fit(_row_subset(X, train), splits.labels.iloc[train])
    return np.asarray(model.predict(_row_subset(X, test)), dtype=object)


def pooled_result(splits: WekaSplits, predicted: list[np.ndarray]) -> CVResult:
    """The cross-validation's outcome from each fold's predictions (in fold order).

    Parameters
    ----------
    splits : WekaSplits
        The data and folds predicted.
    predicted : list of numpy.ndarray
        :func:`fit_fold`'s output for every fold.

    Returns
    -------
    CVResult
    """
    labels, folds = splits.labels, splits.folds
    n_rows = len(labels)
    truth = labels.to_numpy(dtype=object)
    fold_of = np.empty(n_rows, dtype=np.intp)
    y_pred = np.empty(n_rows, dtype=object)
    fold_rows = []
    for fold, ((train, test), pred) in enumerate(zip(folds, predicted, strict=True)):
        fold_of[test] = fold
        y_pred[test] = pred
        n_correct = int((pred == truth[test]).sum())
        fold_rows.append((fold, len(train), len(test), n_correct, n_correct / len(test)))
    correct = y_pred == truth
    table = pd.DataFrame(fold_rows, columns=["fold", "n_train", "n_test", "n_correct", "accuracy"])
    predictions = pd.DataFrame(
        {
            "row": np.arange(n_rows),
            "fold": fold_of,
            "y_true": truth,
            "y_pred": y_pred,
            "correct": correct,
        }
    )
    n_correct = int(correct.sum())
    return CVResult(n_correct / n_rows, n_correct, n_rows, table, predictions)


def cross_validate_weka(
    estimator: Any,
    X: Any,
    y: Any,
    n_folds: int = 10,
    random_state: RandomState = 1,
    *,
    jobs: int | None = 1,
    executor: Any = None,
) -> CVResult:
    """Stratified k-fold cross-validation as Weka's ``-x n_folds -s random_state``.

    Parameters
    ----------
    estimator : scikit-learn classifier
        Cloned and fitted on each training fold (e.g. :class:`C45Classifier`).
    X : pandas.DataFrame or array-like of shape (n_samples, n_features)
        Features. Value lists of object/bool columns (and the classes) are fixed on all
        rows before splitting, as an ARFF header is, so that every fold sees every value.
    y : array-like of shape (n_samples,)
        Class labels.
    n_folds : int, default 10
        Number of folds (Weka ``-x``), between 2 and the number of rows.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 1
        Weka's ``-s`` seed (an int); anything else draws one (:func:`weka_seed`).
    jobs, executor : optional
        Where the folds run (:func:`papa_analysis.parallel.parallel_map`): default 1, in
        this process; None, all cores; or an executor such as a Dask client.

    Returns
    -------
    CVResult
        Pooled accuracy, per-fold table and per-row predictions.

    Raises
    ------
    InputError
        ``estimator`` lacks ``fit``/``predict``, ``X`` is not a table or 2-D array,
        ``n_folds`` out of range, lengths of ``X`` and ``y`` differ, missing labels, or
        whatever the estimator raises for its input.

    Notes
    -----
    The folds depend on the row order, as Weka's do: the same rows in the order of the
    ARFF file Weka read give Weka's folds and, with :class:`C45Classifier`, Weka's
    cross-validated accuracy. Another row order gives other folds, and the accuracy then
    agrees with Weka's only within sampling error (a few points on a few hundred rows).

    Examples
    --------
    >>> from papa_analysis.decisions import C45Classifier
    >>> X = np.arange(40.0).reshape(-1, 1)
    >>> y = np.where(X[:, 0] < 20, "low", "high")
    >>> result = cross_validate_weka(C45Classifier(), X, y, n_folds=5)
    >>> result.n_correct, result.n_total, result.folds["n_test"].tolist()
    (39, 40, [8, 8, 8, 8, 8])
    """
    if not all(callable(getattr(estimator, m, None)) for m in ("fit", "predict")):
        raise InputError(
            "estimator: expected a classifier with fit and predict (e.g. C45Classifier()), "
            f"got {type(estimator).__name__}"
        )
    splits = weka_splits(X, y, n_folds, random_state)
    predicted = parallel_map(
        partial(fit_fold, estimator=estimator, splits=splits),
        [(None, fold) for fold in range(len(splits.folds))],
        jobs=jobs,
        executor=executor,
    )
    return pooled_result(splits, predicted)


def weka_seed(random_state: RandomState) -> int:
    """The integer seed of Weka's fold shuffle (its ``-s``) a ``random_state`` stands for.

    An int is Weka's seed itself; a Generator, a SeedSequence or ``None`` (fresh entropy)
    draws one in ``[0, 2**31)`` (:func:`papa_analysis.inputs.check_random_state`).

    Examples
    --------
    >>> weka_seed(7)
    7
    >>> weka_seed(np.random.default_rng(0)) == weka_seed(np.random.default_rng(0))
    True
    >>> weka_seed(True)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: random_state: expected a non-negative int, ... got True
    """
    if is_integer(random_state):
        return int(random_state)
    return int(check_random_state(random_state).integers(2**31))
