"""C45Classifier: Weka J48 goldens, scikit-learn conformance, degenerate and bad inputs."""

from __future__ import annotations

import pickle

import numpy as np
import pandas as pd
import pytest
from scipy import sparse
from sklearn.base import clone
from sklearn.model_selection import cross_val_score
from sklearn.utils.estimator_checks import parametrize_with_checks

from papa_analysis.decisions import C45Classifier
from papa_analysis.errors import InputError
from tests.decisions.goldens import cases, load, read_golden

# --- Weka 3.6.14 J48 goldens --------------------------------------------------------------
# Every case: /work/shared/oracles/j48 <data> --class <last column> --minobj M --conf CF
# (see tests/decisions/oracle/run_oracle.py; Weka's example ARFF files and gen_* datasets).


@pytest.mark.parametrize("case", cases())
def test_tree_identical_to_weka_j48(case):
    golden = read_golden(case)
    X, y = load(golden)
    tree = C45Classifier(confidence_factor=golden.conf, min_num_obj=golden.minobj).fit(X, y)
    assert tree.export_text() == golden.tree
    assert tree.n_leaves_ == int(golden.values["leaves"])
    assert tree.tree_size_ == int(golden.values["size"])
    n_correct = int((tree.predict(X) == y.to_numpy()).sum())
    assert n_correct == int(golden.values["train_correct"])


def test_iris_tree_and_used_features():
    # Weka 3.6.14: java weka.classifiers.trees.J48 -C 0.25 -M 2 -t iris.arff
    expected = """\
petalwidth <= 0.6: Iris-setosa (50.0)
petalwidth > 0.6
|   petalwidth <= 1.7
|   |   petallength <= 4.9: Iris-versicolor (48.0/1.0)
|   |   petallength > 4.9
|   |   |   petalwidth <= 1.5: Iris-virginica (3.0)
|   |   |   petalwidth > 1.5: Iris-versicolor (3.0/1.0)
|   petalwidth > 1.7: Iris-virginica (46.0/1.0)"""
    X, y = load(read_golden("iris__M2__C0.25__sorted"))
    tree = C45Classifier().fit(X, y)
    assert tree.export_text() == expected
    assert tree.used_features_.tolist() == ["petallength", "petalwidth"]
    assert tree.feature_names_in_.tolist() == list(X.columns)
    assert (tree.n_leaves_, tree.tree_size_, tree.n_features_in_) == (5, 9, 4)


def test_weka_min_split_can_cut_off_less_than_min_num_obj():
    # J48 -M 80 on 2,000 rows: minSplit = 0.1 * 2000 / 2 = 100 > 25 -> 25, so a leaf of 30.
    golden = read_golden("gen_small_leaf__M80__C0.25__sorted")
    X, y = load(golden)
    tree = C45Classifier(min_num_obj=80).fit(X, y)
    assert tree.export_text() == golden.tree == "x <= 1969: a (1970.0)\nx > 1969: b (30.0)"


# --- scikit-learn API --------------------------------------------------------------------


@parametrize_with_checks(
    [C45Classifier()],
    expected_failed_checks=lambda est: {
        "check_dtype_object": (
            "a non-numeric object array raises InputError (a ValueError, the project's "
            "input error), not the TypeError numpy raises"
        )
    },
)
def test_sklearn_estimator_checks(estimator, check):
    check(estimator)


def test_works_in_cross_val_score_and_clone():
    X, y = load(read_golden("iris__M2__C0.25__sorted"))
    scores = cross_val_score(C45Classifier(min_num_obj=5), X, y, cv=5)
    assert scores.shape == (5,) and scores.min() > 0.85
    est = clone(C45Classifier(confidence_factor=0.1, min_num_obj=7))
    assert est.get_params() == {"confidence_factor": 0.1, "min_num_obj": 7}
    assert est.set_params(min_num_obj=3).min_num_obj == 3


def test_pickle_round_trip_predicts_the_same():
    X, y = load(read_golden("credit-g__M50__C0.25__sorted"))
    tree = C45Classifier(min_num_obj=50).fit(X, y)
    again = pickle.loads(pickle.dumps(tree))
    assert again.export_text() == tree.export_text()
    np.testing.assert_array_equal(again.predict_proba(X), tree.predict_proba(X))


# --- missing values and categories at prediction -----------------------------------------


def _size_tree() -> tuple[C45Classifier, pd.DataFrame]:
    X = pd.DataFrame({"size": [1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0]})
    y = ["small"] * 9 + ["big"] * 3
    return C45Classifier().fit(X, y), X


def test_missing_value_at_prediction_mixes_branches_by_training_weight():
    tree, _ = _size_tree()
    assert tree.export_text() == "size <= 9: small (9.0)\nsize > 9: big (3.0)"
    proba = tree.predict_proba(pd.DataFrame({"size": [np.nan, 2.0]}))
    # classes_ = [big, small]; a missing size goes 9/12 left (all small), 3/12 right (all big)
    np.testing.assert_allclose(proba, [[0.25, 0.75], [0.0, 1.0]])
    assert tree.predict(pd.DataFrame({"size": [np.nan]})).tolist() == ["small"]


def test_unseen_category_counts_as_missing_and_empty_branch_uses_parent():
    X = pd.DataFrame(
        {"colour": pd.Categorical(["red"] * 6 + ["blue"] * 6, categories=["red", "blue", "green"])}
    )
    y = ["a"] * 5 + ["b"] + ["b"] * 6
    tree = C45Classifier().fit(X, y)
    assert tree.export_text() == (
        "colour = red: a (6.0/1.0)\ncolour = blue: b (6.0)\ncolour = green: b (0.0)"
    )
    proba = tree.predict_proba(pd.DataFrame({"colour": ["purple", "green"]}))
    # purple: unseen -> missing -> 6/12 of each branch; green: empty leaf -> the parent's
    # class proportions (5 a, 7 b), and its label is the parent's majority
    np.testing.assert_allclose(proba, [[5 / 12, 7 / 12], [5 / 12, 7 / 12]])


def test_bool_and_object_columns_are_nominal_with_sorted_values():
    X = pd.DataFrame({"flag": [True, False] * 10, "kind": ["z", "y"] * 10})
    tree = C45Classifier().fit(X, ["p", "q"] * 10)
    assert [a.values for a in tree.attributes_] == [(False, True), ("y", "z")]
    assert tree.export_text() == "flag = False: q (10.0)\nflag = True: p (10.0)"


def test_categorical_target_declares_class_order():
    y = pd.Series(pd.Categorical(["yes", "no", "yes", "no"], categories=["yes", "no", "maybe"]))
    tree = C45Classifier().fit(np.zeros((4, 1)), y)
    assert tree.classes_.tolist() == ["yes", "no", "maybe"]
    assert tree.export_text() == ": yes (4.0/2.0)"  # tie broken by declared order
    assert tree.predict_proba(np.zeros((1, 1))).tolist() == [[0.5, 0.5, 0.0]]


# --- degenerate inputs: a single leaf, never a crash --------------------------------------


@pytest.mark.parametrize(
    ("X", "y", "text"),
    [
        (np.arange(10.0).reshape(-1, 1), ["a"] * 10, ": a (10.0)"),  # one class
        (np.arange(3.0).reshape(-1, 1), ["a", "b", "b"], ": b (3.0/1.0)"),  # < 2 * M rows
        (np.ones((8, 2)), ["a", "b"] * 4, ": a (8.0/4.0)"),  # constant attributes
        (np.full((8, 1), np.nan), ["a", "b", "b", "b"] * 2, ": b (8.0/2.0)"),  # all missing
        (
            pd.DataFrame({"c": [None] * 6, "x": [np.nan] * 6}),
            ["a", "b", "b", "a", "b", "b"],
            ": b (6.0/2.0)",
        ),
    ],
    ids=["one-class", "few-rows", "constant", "all-nan", "all-missing-frame"],
)
def test_degenerate_inputs_give_a_single_leaf(X, y, text):
    tree = C45Classifier().fit(X, y)
    assert tree.export_text() == text
    assert (tree.n_leaves_, tree.tree_size_) == (1, 1)
    assert tree.used_features_.tolist() == []
    assert len(tree.predict(X)) == len(y)


def test_min_num_obj_above_rows_gives_leaf():
    X, y = load(read_golden("iris__M2__C0.25__sorted"))
    assert C45Classifier(min_num_obj=100).fit(X, y).n_leaves_ == 1


# --- bad inputs -----------------------------------------------------------------------------


@pytest.mark.parametrize(
    ("X", "y", "match"),
    [
        (np.zeros((3, 1)), None, "requires y to be passed"),
        (np.zeros((3, 1)), [1.0, np.nan, 2.0], r"y: missing class label .* row\(s\) 1"),
        (np.zeros((3, 1)), ["a", None, "b"], r"missing class label .* row\(s\) 1"),
        (np.zeros((3, 1)), ["a", "b"], "y: has 2 labels but X has 3 rows"),
        (np.zeros((0, 2)), [], "0 sample"),
        (np.zeros((3, 0)), ["a", "b", "c"], "0 feature"),
        (np.array([["a"], ["b"]]), ["a", "b"], "must be all numeric"),
        (np.zeros(3), ["a", "b", "c"], "expected a 2-D array"),
        (np.array([[1.0], [np.inf]]), ["a", "b"], "infinite value at row 1"),
        (sparse.csr_matrix(np.eye(2)), ["a", "b"], "sparse"),
        (np.array([[1j], [2j]]), ["a", "b"], "Complex data"),
        (np.zeros((3, 1)), [0.5, 1.5, 2.25], "Unknown label type: 'continuous'"),
        (np.zeros((2, 1)), [[1, 2], [3, 4]], "one label per row"),
        (
            pd.DataFrame({"t": pd.to_datetime(["2020-01-01", "2020-01-02"])}),
            ["a", "b"],
            "dtype datetime",
        ),
        (pd.DataFrame({"m": ["a", 1, "b"]}), ["a", "b", "c"], "column 'm' mixes value types"),
        (
            pd.DataFrame({"v": [1.0, -np.inf]}),
            ["a", "b"],
            r"column 'v' has infinite values at row\(s\) 1",
        ),
    ],
    ids=[
        "y-none",
        "y-nan",
        "y-none-label",
        "lengths",
        "no-rows",
        "no-columns",
        "strings",
        "1d",
        "inf",
        "sparse",
        "complex",
        "continuous-y",
        "2d-y",
        "datetime",
        "mixed",
        "inf-frame",
    ],
)
def test_bad_inputs_raise_input_error(X, y, match):
    with pytest.raises(InputError, match=match):
        C45Classifier().fit(X, y)


@pytest.mark.parametrize(
    ("params", "match"),
    [
        ({"min_num_obj": 0}, "min_num_obj: must be an integer >= 1"),
        ({"min_num_obj": 2.5}, "min_num_obj"),
        ({"min_num_obj": True}, "min_num_obj"),
        ({"confidence_factor": 0.0}, r"confidence_factor: must be a number in \(0, 0.5\]"),
        ({"confidence_factor": 0.6}, "confidence_factor"),
        ({"confidence_factor": "high"}, "confidence_factor"),
    ],
)
def test_bad_parameters_raise_input_error(params, match):
    with pytest.raises(InputError, match=match):
        C45Classifier(**params).fit(np.zeros((4, 1)), [0, 1, 0, 1])


@pytest.mark.filterwarnings("ignore:X does not have valid feature names")
def test_prediction_input_must_match_training_layout():
    tree, X = _size_tree()
    with pytest.raises(InputError, match="expecting 1 features"):
        tree.predict(np.zeros((2, 3)))
    with pytest.raises(InputError, match="feature names should match"):
        tree.predict(X.rename(columns={"size": "length"}))
    with pytest.raises(InputError, match="column 'size' was numeric in training"):
        tree.predict(pd.DataFrame({"size": ["big"]}))
    nominal = C45Classifier().fit(pd.DataFrame({"c": ["a", "b"] * 4}), ["x", "y"] * 4)
    with pytest.raises(InputError, match=r"categorical attributes \['c'\]; pass a DataFrame"):
        nominal.predict(np.zeros((1, 1)))


def test_values_closer_than_wekas_tolerance_do_not_recurse_forever():
    # 0.295 and 0.29500000000000004 are one value to J48 (1e-6 tolerance), but the cut,
    # moved to a training value of the whole set, then falls below this node's values;
    # the node must become a leaf instead of splitting into itself.
    x = np.r_[[0.295] * 200, [0.29500000000000004] * 200, [0.9] * 200]
    y = np.random.default_rng(0).choice(["a", "b"], x.size)
    tree = C45Classifier(min_num_obj=50).fit(pd.DataFrame({"d": x}), y)
    assert tree.tree_size_ >= 1
    assert tree.predict(pd.DataFrame({"d": [0.295, 0.9]})).shape == (2,)
