"""Backward elimination of attributes around a C4.5 tree and its cross-validated accuracy.

An attribute is irrelevant when the tree grown on all rows does not test it, or when
leaving it out changes the cross-validated accuracy by less than a threshold (3 points in
the study). The procedure, made deterministic:

1. Grow the tree on the current attributes. If it leaves some unused, drop them all (one
   step) and start again.
2. Otherwise cross-validate once without each attribute in turn. Take the attribute whose
   removal changes the accuracy least in absolute value (the first in column order on a
   tie); if that change is below the threshold, drop it and go to 1, else stop.

Step 2 stops when ``min_features`` attributes remain; step 1 may go below (a tree that is
a single leaf uses no attribute, and then none is relevant). Every cross-validation uses
the same folds (Weka's, from ``random_state``), so accuracies are comparable.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import partial
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.decisions._split import max_index
from papa_analysis.decisions.c45 import C45Classifier
from papa_analysis.decisions.crossval import (
    CVResult,
    WekaSplits,
    fit_fold,
    pooled_result,
    weka_seed,
    weka_splits,
)
from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, check_integer, is_finite_number
from papa_analysis.parallel import parallel_map

_UNUSED = "not used by the tree"
_SMALL_CHANGE = "removal changes CV accuracy by less than the threshold"


@dataclass(frozen=True)
class EliminationResult:
    """Outcome of :func:`eliminate_attributes`.

    Parameters
    ----------
    features : list of str
        The attributes kept, in column order.
    tree : C45Classifier or None
        The tree grown on all rows with ``features``; None if no attribute is kept.
    accuracy : float
        Cross-validated accuracy with ``features`` (of a single leaf if none is kept).
    cv : CVResult or None
        The cross-validation with ``features``; None if no attribute is kept.
    steps : pandas.DataFrame
        One row per dropped attribute: ``step`` (1-based; attributes dropped together
        share it), ``attribute``, ``reason`` (``"not used by the tree"`` or ``"removal
        changes CV accuracy by less than the threshold"``), ``accuracy_with`` and
        ``accuracy_without`` (CV accuracy before and after the step), ``change``
        (without - with).
    trials : pandas.DataFrame
        Every removal tried in step 2: ``step`` (the step it decided, or the last step + 1
        for the final, failed round), ``attribute``, ``accuracy_with``,
        ``accuracy_without``, ``change`` and ``dropped`` (bool).
    """

    features: list[str]
    tree: C45Classifier | None
    accuracy: float
    cv: CVResult | None
    steps: pd.DataFrame
    trials: pd.DataFrame


def _leaf_accuracy(splits: WekaSplits) -> float:
    """CV accuracy of a tree without attributes: each fold predicts its majority class."""
    codes, classes = _target_codes(splits.labels)
    correct = 0
    for train, test in splits.folds:
        majority = max_index(np.bincount(codes[train], minlength=len(classes)).astype(float))
        correct += int((codes[test] == majority).sum())
    return correct / len(codes)


@dataclass(frozen=True)
class _Evaluator:
    """Cross-validations of column subsets on shared folds, their fold fits in one pool."""

    splits: WekaSplits
    estimator: C45Classifier
    jobs: int | None
    executor: Any
    progress: str | None

    def cv_many(self, subsets: list[list[str]]) -> list[tuple[float, CVResult | None]]:
        n_folds = len(self.splits.folds)
        tasks = [(subset, fold) for subset in subsets if subset for fold in range(n_folds)]
        predicted = parallel_map(
            partial(fit_fold, estimator=self.estimator, splits=self.splits),
            tasks,
            jobs=self.jobs,
            executor=self.executor,
            progress=self.progress,
        )
        out: list[tuple[float, CVResult | None]] = []
        for subset in subsets:
            if not subset:
                out.append((_leaf_accuracy(self.splits), None))
                continue
            result = pooled_result(self.splits, predicted[:n_folds])
            predicted = predicted[n_folds:]
            out.append((result.accuracy, result))
        return out

    def cv(self, features: list[str]) -> tuple[float, CVResult | None]:
        return self.cv_many([features])[0]


def _target_codes(y: Any) -> tuple[np.ndarray, np.ndarray]:
    labels = pd.Series(y).reset_index(drop=True)
    if isinstance(labels.dtype, pd.CategoricalDtype):
        return labels.cat.codes.to_numpy(), np.asarray(labels.cat.categories)
    classes, codes = np.unique(labels.to_numpy(dtype=object), return_inverse=True)
    return codes, classes


def _check(
    X: Any, threshold: float, min_features: int, random_state: Any
) -> tuple[pd.DataFrame, int]:
    if not isinstance(X, pd.DataFrame):
        array = np.asarray(X)
        if array.ndim != 2:
            raise InputError(
                f"X: expected a 2-D table (rows x attributes), got shape {array.shape}"
            )
        X = pd.DataFrame(array, columns=[f"x{j}" for j in range(array.shape[1])])
    names = [str(c) for c in X.columns]
    duplicated = sorted({n for n in names if names.count(n) > 1})
    if duplicated:
        raise InputError(f"X: column names must be unique, repeated: {duplicated}")
    if not is_finite_number(threshold) or not 0 <= threshold <= 1:
        raise InputError(f"threshold: must be a proportion in [0, 1], got {threshold!r}")
    check_integer(min_features, "min_features", minimum=0)
    seed = weka_seed(random_state)
    return X.set_axis(names, axis=1), seed


def eliminate_attributes(
    X: Any,
    y: Any,
    *,
    min_num_obj: int = 50,
    confidence_factor: float = 0.25,
    threshold: float = 0.03,
    n_folds: int = 10,
    random_state: RandomState = 1,
    min_features: int = 1,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> EliminationResult:
    """Drop attributes a C4.5 tree does not use or whose removal barely changes accuracy.

    Parameters
    ----------
    X : pandas.DataFrame or array-like of shape (n_samples, n_features)
        Candidate attributes (numeric or categorical columns, see :class:`C45Classifier`).
    y : array-like of shape (n_samples,)
        Class labels.
    min_num_obj : int, default 50
        J48 ``-M`` (the study's minimum node size).
    confidence_factor : float, default 0.25
        J48 ``-C``.
    threshold : float, default 0.03
        An attribute whose removal changes the CV accuracy by less than this (absolute
        difference of proportions; 0.03 = 3 percentage points) is dropped.
    n_folds : int, default 10
        Folds of the cross-validation.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 1
        Seed of the (Weka) fold assignment, shared by every cross-validation
        (:func:`~papa_analysis.decisions.crossval.weka_seed`).
    min_features : int, default 1
        The accuracy rule stops when this many attributes remain.
    jobs, executor : optional
        Where the fold fits run (:func:`papa_analysis.parallel.parallel_map`); the folds of
        every removal tried in a round go to one pool (default 1: in this process).
    progress : bool, default False
        Show a progress bar over the fold fits of each round.

    Returns
    -------
    EliminationResult
        Kept attributes, their tree and CV accuracy, the steps and every removal tried.

    Raises
    ------
    InputError
        Bad options, repeated column names, or invalid ``X``/``y`` (see
        :class:`C45Classifier` and :func:`cross_validate_weka`).

    References
    ----------
    Quinlan, J. R. (1993). C4.5: Programs for Machine Learning. Morgan Kaufmann.

    Examples
    --------
    >>> rng = np.random.default_rng(0)
    >>> X = pd.DataFrame({"signal": rng.uniform(size=300), "noise": rng.uniform(size=300)})
    >>> y = np.where(X["signal"] > 0.5, "yes", "no")
    >>> result = eliminate_attributes(X, y, min_num_obj=10)
    >>> result.features, round(result.accuracy, 2)
    (['signal'], 1.0)
    """
    X, seed = _check(X, threshold, min_features, random_state)
    estimator = C45Classifier(confidence_factor=confidence_factor, min_num_obj=min_num_obj)
    evaluator = _Evaluator(
        weka_splits(X, y, n_folds, seed),
        estimator,
        jobs,
        executor,
        "fold fits" if progress else None,
    )
    current = list(X.columns)
    accuracy, cv = evaluator.cv(current)
    steps: list[tuple[int, str, str, float, float, float]] = []
    trials: list[tuple[int, str, float, float, float, bool]] = []
    step = 0
    while current:
        tree = C45Classifier(confidence_factor=confidence_factor, min_num_obj=min_num_obj)
        tree.fit(X[current], y)
        used = set(tree.used_features_)
        unused = [f for f in current if f not in used]
        if unused:
            step += 1
            current = [f for f in current if f in used]
            new_accuracy, cv = evaluator.cv(current)
            steps += [
                (step, f, _UNUSED, accuracy, new_accuracy, new_accuracy - accuracy) for f in unused
            ]
            accuracy = new_accuracy
            continue
        if len(current) <= min_features:
            break
        # every removal's folds in one pool, so no core idles while a round ends
        results = evaluator.cv_many([[g for g in current if g != f] for f in current])
        without = [a for a, _ in results]
        changes = [a - accuracy for a in without]
        pick = int(np.argmin(np.abs(changes)))
        drop = abs(changes[pick]) < threshold
        step += 1
        trials += [
            (step, f, accuracy, a, c, drop and i == pick)
            for i, (f, a, c) in enumerate(zip(current, without, changes, strict=True))
        ]
        if not drop:
            break
        steps.append((step, current[pick], _SMALL_CHANGE, accuracy, without[pick], changes[pick]))
        current = current[:pick] + current[pick + 1 :]
        accuracy, cv = results[pick]
    return EliminationResult(
        features=current,
        tree=tree if current else None,
        accuracy=accuracy,
        cv=cv,
        steps=pd.DataFrame(
            steps,
            columns=["step", "attribute", "reason", "accuracy_with", "accuracy_without", "change"],
        ),
        trials=pd.DataFrame(
            trials,
            columns=["step", "attribute", "accuracy_with", "accuracy_without", "change", "dropped"],
        ),
    )
