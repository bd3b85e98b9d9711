"""Weka-style cross-validation: Java's generator, Weka's folds, pooled accuracy."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from sklearn.tree import DecisionTreeClassifier

from papa_analysis.decisions import C45Classifier, CVResult, cross_validate_weka
from papa_analysis.decisions.crossval import JavaRandom, weka_folds
from papa_analysis.errors import InputError
from tests.decisions.goldens import DATA, cases, load, read_golden

# java.util.Random(seed).nextInt(bound), Java 17 (oracle/java_random.jsh)
DRAWS = pd.read_csv(DATA / "java_random.csv", dtype={"draws": str}).to_dict("records")


@pytest.mark.parametrize("row", DRAWS, ids=[f"{r['seed']}-{r['bound']}" for r in DRAWS])
def test_java_random_next_int_matches_java(row):
    rng = JavaRandom(int(row["seed"]))
    assert [rng.next_int(int(row["bound"])) for _ in range(8)] == [
        int(v) for v in row["draws"].split()
    ]


@pytest.mark.parametrize("name", ["iris__k10__s1", "diabetes__k5__s7", "credit-g__k3__s42"])
def test_folds_match_weka(name):
    # Weka 3.6.14 randomize(new Random(seed)), stratify(k), testCV, trainCV(k, i, random)
    # on the ARFF file's rows (oracle/weka_folds.jsh)
    dataset, k, seed = name.split("__")
    labels = pd.read_csv(DATA / f"{dataset}.csv").iloc[:, -1].to_numpy()
    folds = weka_folds(labels, int(k[1:]), int(seed[1:]))
    for line in (DATA / "folds" / f"{name}.csv").read_text().split():
        kind, fold, *rows = line.split(",")
        train, test = folds[int(fold)]
        assert (test if kind == "test" else train).tolist() == [int(r) for r in rows]


def _cheap(case: str) -> bool:
    """Time budget: skip 10 x fitting an -M < 25 tree on 1,000+ rows (their trees are tested
    in test_c45.py) and the ARFF-order twins of cases whose class order is the sorted one."""
    golden = read_golden(case)
    if golden.minobj < 25 and int(golden.values["n_rows"]) >= 1000:
        return False
    return golden.order == "sorted" or golden.dataset in ("weather.nominal", "breast-cancer")


@pytest.mark.parametrize("case", [c for c in cases() if _cheap(c)])
def test_cv_accuracy_identical_to_weka(case):
    # Weka 3.6.14 J48 -x 10 -s 1 "Correctly Classified Instances" (oracle/run_oracle.py);
    # identical because the rows are in the ARFF/CSV order Weka read.
    golden = read_golden(case)
    X, y = load(golden)
    result = cross_validate_weka(
        C45Classifier(confidence_factor=golden.conf, min_num_obj=golden.minobj), X, y
    )
    assert result.n_correct == int(golden.values["cv_correct"])
    assert result.accuracy == pytest.approx(float(golden.values["cv_accuracy"]), abs=5e-7)


def test_cv_on_shuffled_rows_agrees_with_weka_only_within_sampling_error():
    golden = read_golden("diabetes__M50__C0.25__sorted")
    X, y = load(golden)
    order = np.random.default_rng(3).permutation(len(X))
    result = cross_validate_weka(C45Classifier(min_num_obj=50), X.iloc[order], y.iloc[order])
    # Weka: 569 / 768 = 0.740885 on the file's order; other folds, other count
    assert abs(result.accuracy - float(golden.values["cv_accuracy"])) < 0.05


def test_result_tables():
    X, y = load(read_golden("iris__M2__C0.25__sorted"))
    result = cross_validate_weka(C45Classifier(), X, y, n_folds=7, random_state=3)
    assert isinstance(result, CVResult)
    assert list(result.folds.columns) == ["fold", "n_train", "n_test", "n_correct", "accuracy"]
    assert result.folds["n_test"].tolist() == [22, 22, 22, 21, 21, 21, 21]
    assert (result.folds["n_train"] + result.folds["n_test"] == 150).all()
    assert result.folds["n_correct"].sum() == result.n_correct
    assert result.n_total == 150 and result.accuracy == result.n_correct / 150
    np.testing.assert_allclose(
        result.folds["accuracy"], result.folds["n_correct"] / result.folds["n_test"]
    )
    preds = result.predictions
    assert list(preds.columns) == ["row", "fold", "y_true", "y_pred", "correct"]
    assert preds["row"].tolist() == list(range(150))
    assert (preds["y_true"] == y.to_numpy()).all()
    assert preds["correct"].sum() == result.n_correct
    assert preds.groupby("fold").size().tolist() == result.folds["n_test"].tolist()


def test_same_seed_same_result_and_generator_seed():
    X, y = load(read_golden("labor__M2__C0.25__sorted"))
    a = cross_validate_weka(C45Classifier(), X, y, random_state=5)
    b = cross_validate_weka(C45Classifier(), X, y, random_state=5)
    pd.testing.assert_frame_equal(a.predictions, b.predictions)
    g1 = cross_validate_weka(C45Classifier(), X, y, random_state=np.random.default_rng(9))
    g2 = cross_validate_weka(C45Classifier(), X, y, random_state=np.random.default_rng(9))
    assert g1.n_correct == g2.n_correct


def test_parallel_folds_equal_serial():
    X, y = load(read_golden("weather.numeric__M2__C0.25__sorted"))
    serial = cross_validate_weka(C45Classifier(), X, y, n_folds=3)
    parallel = cross_validate_weka(C45Classifier(), X, y, n_folds=3, jobs=2)
    pd.testing.assert_frame_equal(serial.predictions, parallel.predictions)


def test_any_sklearn_classifier_and_object_columns_fixed_on_all_rows():
    X, y = load(read_golden("iris__M2__C0.25__sorted"))
    result = cross_validate_weka(DecisionTreeClassifier(random_state=0), X.to_numpy(), y)
    assert 0.85 < result.accuracy <= 1
    # a value present in one row only still gets its (empty) branch in every fold
    frame = pd.DataFrame({"c": ["a", "b"] * 10 + ["rare"]})
    labels = ["p", "q"] * 10 + ["p"]
    assert cross_validate_weka(C45Classifier(), frame, labels, n_folds=3).n_correct == 21


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_folds": 1}, "n_folds: must be between 2 and the number of rows"),
        ({"n_folds": 11}, r"between 2 and the number of rows \(10\)"),
        ({"n_folds": 2.0}, "n_folds must be an integer"),
        ({"random_state": "seed"}, "random_state: expected a non-negative int, a numpy Generator"),
        ({"y": [0, 1] * 4}, "y: got 8 labels but X has 10 rows"),
        ({"y": None}, "y: got None"),
        ({"y": [0, 1] * 4 + [None, 1]}, r"missing class label .* row\(s\) \[8\]"),
    ],
)
def test_bad_inputs_raise_input_error(kwargs, match):
    args = {"estimator": C45Classifier(), "X": np.zeros((10, 1)), "y": [0, 1] * 5} | kwargs
    with pytest.raises(InputError, match=match):
        cross_validate_weka(**args)
