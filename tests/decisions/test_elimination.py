"""Attribute elimination: the two exclusion rules, their order, and the tables."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions import C45Classifier, cross_validate_weka, eliminate_attributes
from papa_analysis.errors import InputError


def _data(seed: int = 0, n: int = 800) -> tuple[pd.DataFrame, np.ndarray]:
    """signal decides most; weak matters a little (for signal <= 0.5); noise not at all."""
    rng = np.random.default_rng(seed)
    X = pd.DataFrame(
        {
            "noise": rng.normal(size=n).round(2),
            "signal": rng.uniform(size=n).round(3),
            "weak": rng.uniform(size=n).round(3),
            "second": rng.uniform(size=n).round(3),
        }
    )
    high = X["signal"] > 0.5
    p = np.where(
        high, np.where(X["second"] > 0.5, 0.95, 0.6), np.where(X["weak"] > 0.85, 0.6, 0.05)
    )
    return X, np.where(rng.uniform(size=n) < p, "yes", "no")


def _cv(X: pd.DataFrame, y: np.ndarray, columns: list[str]) -> float:
    return cross_validate_weka(C45Classifier(min_num_obj=30), X[columns], y).accuracy


def test_unused_then_small_change_attributes_are_dropped():
    X, y = _data()
    result = eliminate_attributes(X, y, min_num_obj=30)
    assert result.features == ["signal"]
    steps = result.steps
    assert steps[["step", "attribute"]].values.tolist() == [
        [1, "noise"],
        [1, "second"],
        [2, "weak"],
    ]
    assert steps["reason"].tolist() == ["not used by the tree"] * 2 + [
        "removal changes CV accuracy by less than the threshold"
    ]
    # every accuracy is the Weka-fold CV of the attribute set at that point
    everything, two, one = (
        _cv(X, y, list(X.columns)),
        _cv(X, y, ["signal", "weak"]),
        _cv(X, y, ["signal"]),
    )
    np.testing.assert_allclose(steps["accuracy_with"], [everything, everything, two])
    np.testing.assert_allclose(steps["accuracy_without"], [two, two, one])
    np.testing.assert_allclose(steps["change"], steps["accuracy_without"] - steps["accuracy_with"])
    assert abs(steps["change"].iloc[2]) < 0.03
    assert result.accuracy == pytest.approx(one)
    assert result.cv.accuracy == result.accuracy
    assert result.tree.used_features_.tolist() == ["signal"]
    trials = result.trials
    assert trials[["attribute", "dropped"]].values.tolist() == [["signal", False], ["weak", True]]
    assert trials["change"].iloc[0] < -0.1  # signal matters far beyond the threshold


def test_final_round_is_recorded_when_nothing_more_goes():
    X, y = _data()
    result = eliminate_attributes(X, y, min_num_obj=30, min_features=0)
    assert result.features == ["signal"]
    last = result.trials[result.trials["step"] == result.trials["step"].max()]
    assert last[["attribute", "dropped"]].values.tolist() == [["signal", False]]
    assert result.steps["step"].max() == last["step"].iloc[0] - 1


def test_zero_threshold_keeps_every_used_attribute():
    X, y = _data()
    result = eliminate_attributes(X, y, min_num_obj=30, threshold=0.0)
    assert result.features == ["signal", "weak"]
    assert set(result.steps["reason"]) == {"not used by the tree"}


def test_tree_without_tests_keeps_no_attribute():
    rng = np.random.default_rng(1)
    X = pd.DataFrame({"a": rng.normal(size=200), "b": rng.normal(size=200)})
    y = np.where(rng.uniform(size=200) < 0.7, "common", "rare")
    result = eliminate_attributes(X, y, min_num_obj=50)
    assert result.features == [] and result.tree is None and result.cv is None
    assert result.steps["attribute"].tolist() == ["a", "b"]
    # a leaf's CV accuracy equals C4.5's on an attribute that cannot split
    leaf = cross_validate_weka(C45Classifier(min_num_obj=50), np.zeros((200, 1)), y).accuracy
    assert result.accuracy == pytest.approx(leaf)
    assert result.steps["accuracy_without"].tolist() == [leaf, leaf]


def test_array_input_gets_x_names_and_is_deterministic():
    X, y = _data(seed=2, n=400)
    a = eliminate_attributes(X.to_numpy(), y, min_num_obj=30, random_state=4)
    b = eliminate_attributes(X.to_numpy(), y, min_num_obj=30, random_state=4)
    assert a.features == b.features and "x1" in a.features
    pd.testing.assert_frame_equal(a.steps, b.steps)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"threshold": 1.5}, r"threshold: must be a proportion in \[0, 1\]"),
        ({"min_features": -1}, "min_features must be an integer >= 0"),
        ({"random_state": 1.5}, "random_state: expected a non-negative int, a numpy Generator"),
        ({"min_num_obj": 0}, "min_num_obj: must be an integer >= 1"),
        ({"X": pd.DataFrame([[1, 2]] * 4, columns=["a", "a"])}, r"repeated: \['a'\]"),
        ({"X": np.zeros(4)}, "X: expected a 2-D table"),
        ({"y": ["p", None, "q", "q"]}, "missing class label"),
    ],
)
def test_bad_inputs_raise_input_error(kwargs, match):
    args = {"X": pd.DataFrame({"a": [1.0, 2.0, 3.0, 4.0]}), "y": ["p", "q"] * 2} | kwargs
    X, y = args.pop("X"), args.pop("y")
    with pytest.raises(InputError, match=match):
        eliminate_attributes(X, y, n_folds=2, **args)
