"""The shared input checks: scalars (booleans are never numbers), tables and random state."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.inputs import (
    check_integer,
    check_numbers,
    check_random_state,
    is_finite_number,
    is_integer,
    require_columns,
    require_dataset,
    require_instance,
    seed_sequence,
)
from papa_analysis.parallel import spawn_seeds


@pytest.mark.parametrize(
    ("value", "integer", "number"),
    [
        (3, True, True),
        (np.int64(3), True, True),
        (3.0, False, True),
        (np.float32(0.5), False, True),
        (True, False, False),
        (np.bool_(True), False, False),
        (float("nan"), False, False),
        (float("-inf"), False, False),
        ("2", False, False),
        (None, False, False),
        (1 + 0j, False, False),
    ],
)
def test_predicates(value, integer, number):
    assert is_integer(value) is integer
    assert is_finite_number(value) is number


def test_check_integer_refuses_booleans_and_values_below_the_minimum():
    assert check_integer(np.int16(2), "n", minimum=1) == 2
    with pytest.raises(InputError, match="n must be an integer >= 1, got True"):
        check_integer(True, "n", minimum=1)
    with pytest.raises(InputError, match="n must be an integer >= 1, got 0"):
        check_integer(0, "n", minimum=1)


@pytest.mark.parametrize(
    ("call", "kwargs"),
    [
        # the checks that used to accept True as an integer
        ("papa_analysis.clustering.kmeans:kmeans", {"points": [[0, 0], [1, 1]], "k": True}),
        (
            "papa_analysis.clustering.gap:gap_statistic",
            {"X": [[0, 0], [1, 1], [2, 0]], "k_max": True},
        ),
        (
            "papa_analysis.model.decision:integrate_decision",
            {"x0": 0.0, "alpha": 0.1, "n_steps": True},
        ),
    ],
)
def test_public_functions_refuse_true_as_a_count(call, kwargs):
    import importlib

    module, name = call.split(":")
    func = getattr(importlib.import_module(module), name)
    with pytest.raises(InputError, match="True"):
        func(**kwargs)


def test_check_random_state_accepts_int_generator_seedsequence_and_none():
    assert check_random_state(5).random() == np.random.default_rng(5).random()
    g = np.random.default_rng(1)
    assert check_random_state(g) is g
    s = np.random.SeedSequence(9)
    assert check_random_state(s).random() == np.random.default_rng(s).random()
    a, b = check_random_state(None), check_random_state(None)
    assert isinstance(a, np.random.Generator) and a.random() != b.random()


@pytest.mark.parametrize("bad", [True, -1, 1.5, "7", np.random.RandomState(0), [1]])
def test_check_random_state_refuses_everything_else(bad):
    with pytest.raises(InputError, match="random_state: expected a non-negative int"):
        check_random_state(bad)
    with pytest.raises(InputError, match="random_state"):
        spawn_seeds(bad, 2)


def test_a_generator_seeds_children_reproducibly_and_advances():
    first = seed_sequence(np.random.default_rng(3)).entropy
    assert first == seed_sequence(np.random.default_rng(3)).entropy
    g = np.random.default_rng(3)
    assert seed_sequence(g).entropy == first
    assert seed_sequence(g).entropy != first  # the stream moved on
    kids = [np.random.default_rng(c).random() for c in spawn_seeds(4, 3)]
    assert kids == [np.random.default_rng(c).random() for c in spawn_seeds(4, 3)]
    assert len(set(kids)) == 3


def test_require_columns_names_table_missing_and_present_columns():
    table = pd.DataFrame({"x": [1.0]})
    assert require_columns(table, "frames", ["x"]) is table
    with pytest.raises(InputError, match=r"^frames lacks column\(s\) \['y'\]; it has \['x'\]$"):
        require_columns(table, "frames", ["x", "y"])
    with pytest.raises(InputError, match="frames: expected a pandas DataFrame, got dict"):
        require_columns({"x": [1]}, "frames", ["x"])
    with pytest.raises(
        InputError, match=r"frames: column names must be strings, got \['DataFrame'\]"
    ):
        require_columns(table, "frames", [pd.DataFrame()])


def test_check_numbers_keeps_scalars_scalar_and_refuses_non_numbers():
    assert check_numbers(np.int64(2), "x") == 2.0 and isinstance(check_numbers(2, "x"), float)
    assert check_numbers(pd.DataFrame({"a": [1, 2]}), "xyz").tolist() == [[1.0], [2.0]]
    np.testing.assert_array_equal(check_numbers([1, np.nan], "x"), [1.0, np.nan])
    for bad in (None, True, "1", [], pd.DataFrame(), object(), [1, [2, 3]], ["a"], [True]):
        with pytest.raises(InputError, match=r"^f: x: expected a real number or a non-empty"):
            check_numbers(bad, "f: x")
    with pytest.raises(InputError, match=r"^f: x must be finite, got \[1.0, nan\]$"):
        check_numbers([1, np.nan], "f: x", finite=True)


def test_require_instance_and_require_dataset_name_argument_and_expectation():
    assert require_instance(3, "n", int, "an int") == 3
    with pytest.raises(InputError, match=r"^f: result: expected a Thing, got None$"):
        require_instance(None, "f: result", int, "a Thing")
    with pytest.raises(InputError, match=r"^f: dataset: expected a papa_analysis.io.Dataset"):
        require_dataset(pd.DataFrame(), "f: dataset")
