"""The study's decision-tree procedure on decision tables."""

from __future__ import annotations

import math
from functools import cache

import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions.analysis import (
    decision_tree_analysis,
    format_analysis,
    paper_tree,
)
from papa_analysis.decisions.datasets import candidate_attributes, pass_decisions, pickup_decisions
from papa_analysis.errors import InputError, LeftOutWarning
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

_BODY = {"height_A", "height_B", "arm_length_A", "arm_length_B", "waist_height_A", "waist_height_B"}


@cache
def _study():
    # Six simulated HHI pairs, two blocks of 100 trials (about 1 s to simulate).
    config = StudyConfig(protocol=Protocol(n_trials=100))
    return simulate_study(
        n_hhi=6, n_deception=0, n_informed=0, random_state=3, config=config, jobs=1
    )


def test_pickup_tree_uses_hand_distances():
    result = decision_tree_analysis(_study(), "pickup")
    kept = set(result.attributes["attribute"])
    # The paper's pattern: the hands' distances to the disc decide; what else survives is
    # where the hands and the disc are, or body size -- never the target or rest locations.
    assert result.tree_text.startswith("hand_disc_distance_")
    where = {
        a for a in kept if a.startswith(("hand_disc_distance_", "hand_target_distance_", "disc_"))
    }
    assert kept <= where | _BODY
    assert result.n == 1200
    assert 0.75 < result.accuracy <= 1.0
    assert "hand_disc_distance" in result.tree_text
    assert result.attributes["used_by_tree"].all()
    summary = result.summary.set_index("quantity")
    assert summary.loc["accuracy", "paper"] == 0.86  # paper, section 2.2.1
    assert summary.loc["n", "paper"] == 2998
    assert result.folds["n_test"].sum() == 1200
    assert list(result.steps.columns) == [
        "step",
        "attribute",
        "reason",
        "accuracy_with",
        "accuracy_without",
        "change",
    ]
    # Every candidate is either kept or dropped at exactly one step.
    assert len(result.steps) + len(kept) == len(candidate_attributes("pickup"))


def test_default_study_pickup_tree_keeps_body_size():
    # Issue 5's acceptance: on the default simulated study (the HHI pairs of seed 2019, as
    # `make report` simulates them) the pick-up tree keeps the hand distances and body size,
    # as the paper's does (section 2.2.1). With the model's delta proportional to height for
    # the humans too, body size cancels from equation (6) and this failed.
    study = simulate_study(n_hhi=10, n_deception=0, n_informed=0, random_state=2019, jobs=1)
    result = decision_tree_analysis(study, "pickup", random_state=2019)
    kept = set(result.attributes["attribute"])
    assert {"hand_disc_distance_A", "hand_disc_distance_B"} <= kept
    assert kept & _BODY
    assert result.n == 3000
    assert 0.78 < result.accuracy < 0.90  # paper 86 %


def test_pass_tree_uses_the_rest_to_target_distance():
    result = decision_tree_analysis(_study(), "pass")
    assert "holder_rest_target_distance" in set(result.attributes["attribute"])
    assert result.summary.set_index("quantity").loc["accuracy", "paper"] == 0.79
    assert 0.7 < result.accuracy <= 1.0
    text = format_analysis(result)
    assert text.splitlines()[1].endswith("(paper 79 %)")


def test_decision_table_input_and_attribute_subset():
    table = pickup_decisions(_study())
    result = decision_tree_analysis(table, attributes=["hand_disc_distance_A", "disc_y"], n_folds=5)
    assert set(result.attributes["attribute"]) <= {"hand_disc_distance_A", "disc_y"}


def _table(n: int, seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    table = pass_decisions(_study()).head(n).copy()
    table["passed"] = rng.random(n) < 0.3
    return table


def test_one_class_only_gives_a_single_leaf():
    table = _table(300).assign(passed=False)
    result = decision_tree_analysis(table, "pass")
    assert result.tree is None and result.tree_text == ""
    assert result.attributes.empty
    assert result.accuracy == 1.0
    assert format_analysis(result).splitlines()[2] == "attributes: (none)"


def test_fewer_rows_than_twice_the_node_size():
    result = decision_tree_analysis(_table(90), "pass", min_num_obj=50)
    assert result.attributes.empty  # a single leaf uses no attribute
    assert math.isfinite(result.accuracy)


def test_constant_and_missing_attributes():
    table = _table(400)
    table["hand_disc_distance_A"] = np.nan
    result = decision_tree_analysis(table, "pass")
    assert "hand_disc_distance_A" not in set(result.attributes["attribute"])
    assert "rest_x_A" not in set(result.attributes["attribute"])  # constant: never used


def test_bad_inputs():
    table = pickup_decisions(_study())
    with pytest.raises(InputError, match="expected 'pickup' or 'pass'"):
        decision_tree_analysis(table, "drop")
    with pytest.raises(InputError, match="not candidate attributes"):
        decision_tree_analysis(table, attributes=["shoe_size"])
    with pytest.raises(InputError, match="lacks column"):
        decision_tree_analysis(table.drop(columns=["disc_x"]))
    with pytest.raises(InputError, match="label column 'pickup_side'"):
        decision_tree_analysis(table.drop(columns=["pickup_side"]))
    with pytest.raises(InputError, match="lacks column"):
        decision_tree_analysis(table, "pass")
    passes = pass_decisions(_study())
    with pytest.raises(InputError, match="label column 'passed'"):
        decision_tree_analysis(passes.drop(columns=["passed"]), "pass")
    with pytest.raises(InputError, match="no pickup decision has a label"):
        decision_tree_analysis(table.assign(pickup_side=None))
    # paper, section 2.2.1: N = 2998 decisions each; 86 % (pick-up) and 79 % (pass) in CV
    assert [paper_tree(d)["accuracy"] for d in ("pickup", "pass")] == [0.86, 0.79]
    assert {paper_tree(d)["n"] for d in ("pickup", "pass")} == {2998}


def test_a_session_without_any_decision_is_named_as_left_out():
    table = pickup_decisions(_study())
    first = table["session_id"] == table["session_id"].iloc[0]
    table.loc[first, "pickup_side"] = pd.NA
    with pytest.warns(LeftOutWarning, match=r"pickup tree: 1 session\(s\) left out .*no pickup"):
        result = decision_tree_analysis(table, "pickup")
    assert result.n == int((~first).sum())
