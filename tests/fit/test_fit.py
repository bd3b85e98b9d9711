"""fit_pickup / fit_pass: estimates, intervals, groups, diagnostics, errors."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit import FitWarning, fit_pass, fit_pickup, synthetic_decisions
from papa_analysis.fit.fit import ESTIMATE_COLUMNS, SUMMARY_COLUMNS
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

# Expected diagnostics of weakly determined fits; tests that need them use pytest.warns.
pytestmark = pytest.mark.filterwarnings("ignore::papa_analysis.fit.fit.FitWarning")

PICKUP = {"sigma": 2.8, "kappa": 6.0}
PASS = {"sigma_s": 1.35, "delta_s": 4.0, "kappa": 6.0}
FAST = {"cv_folds": 0}


def _est(result, name):
    return result.estimates.set_index("parameter").loc[name]


def test_pickup_pooled_recovers_sigma():
    # Choices drawn from the model with sigma 2.8 on 3 synthetic pairs (900 trials).
    table = synthetic_decisions("pickup", PICKUP, n_sessions=3, random_state=11)
    result = fit_pickup(table, cv_folds=3)
    sigma = _est(result, "sigma")
    assert sigma["estimate"] == pytest.approx(2.8, rel=0.1)
    assert sigma["ci_low"] < 2.8 < sigma["ci_high"]
    assert sigma["ci_method"] == "wald" and sigma["identifiable"] and not sigma["at_bound"]
    assert list(result.estimates.columns) == list(ESTIMATE_COLUMNS)
    assert list(result.summary.columns) == list(SUMMARY_COLUMNS)
    row = result.summary.iloc[0]
    assert row["n_decisions"] == 900 and row["n_blocks"] == 6 and row["n_sessions"] == 3
    assert 0.8 < row["accuracy"] <= 1 and 0.8 < row["cv_accuracy"] <= 1
    assert row["aic"] == pytest.approx(2 * 2 - 2 * row["log_likelihood"])
    # Accuracy is the share of trials whose sign prediction matches.
    pred = result.predictions
    assert row["accuracy"] == pytest.approx((pred["observed"] == pred["predicted"]).mean())
    assert ((pred["x"] > 0) == (pred["predicted"] == "A")).all()
    assert ((pred["p_act"] > 0.5) == (pred["x"] > 0)).all()
    assert len(result.cv) == 3 and result.cv["n_test"].sum() == 900
    assert result.bootstrap.empty and result.warnings == ()


def test_height_exponent_and_per_actor_deltas():
    truth = {"sigma": 2.8, "gamma": 3.0, "kappa": 6.0}
    table = synthetic_decisions("pickup", truth, delta="exponent", n_sessions=3, random_state=2)
    result = fit_pickup(table, delta="exponent", **FAST)
    assert _est(result, "gamma")["estimate"] == pytest.approx(3.0, abs=0.5)
    truth = {"sigma": 2.8, "delta[s01-p2]": 1.3, "kappa": 8.0}
    table = synthetic_decisions(
        "pickup", truth, delta="per-actor", n_sessions=1, n_blocks=4, random_state=4
    )
    result = fit_pickup(table, delta="per-actor", **FAST)
    assert _est(result, "delta[s01-p2]")["estimate"] == pytest.approx(1.3, rel=0.05)
    reference = _est(result, "delta[s01-p1]")
    assert reference["fixed"] and reference["ci_method"] == "fixed"
    assert reference["estimate"] == pytest.approx(table["height_A"].iloc[0] / 1.70)


def test_pass_pooled_recovers_sigma_s():
    table = synthetic_decisions("pass", PASS, n_sessions=3, random_state=5)
    result = fit_pass(table, **FAST)
    assert _est(result, "sigma_s")["estimate"] == pytest.approx(1.35, rel=0.02)
    assert _est(result, "delta_s")["estimate"] == pytest.approx(4.0, rel=0.3)
    assert result.delta is None
    assert result.predictions["observed"].dtype == "boolean"


def test_groups():
    table = synthetic_decisions("pickup", PICKUP, n_sessions=2, n_trials=60, random_state=1)
    few = {"cv_folds": 0, "n_starts": 2}
    pairs = fit_pickup(table, by="pair", **few)
    assert pairs.summary["group"].tolist() == ["s01", "s02"]
    people = fit_pickup(table, by="participant", **few)
    assert people.summary["group"].tolist() == ["s01-p1", "s01-p2", "s02-p1", "s02-p2"]
    # A participant's trials are its pair's, so both members of a pair get the pair's fit.
    s01 = _est(pairs, "sigma").loc[lambda d: d["group"] == "s01", "estimate"].item()
    both = people.estimates.query("parameter == 'sigma' and group.str.startswith('s01')")
    assert both["estimate"].to_numpy() == pytest.approx([s01, s01], rel=1e-4)
    passes = synthetic_decisions("pass", PASS, n_sessions=2, n_trials=60, random_state=1)
    holders = fit_pass(passes, by="participant", **few)
    assert holders.summary["n_decisions"].sum() == 240
    table_out = holders.table()
    assert list(table_out.columns[:5]) == ["group", "decision", "by", "delta", "scale"]


def test_degenerate_data_raise_a_clear_error():
    passes = synthetic_decisions("pass", PASS, n_sessions=2, n_trials=30)
    with pytest.raises(NotIdentifiableError, match="none of its 120 picked-up discs was passed"):
        fit_pass(passes.assign(passed=False), **FAST)
    table = synthetic_decisions("pickup", PICKUP, n_sessions=1, n_trials=30)
    table["pickup_side"] = np.where(table["block"] == 1, "A", "B")  # s01-p1 always picks up
    with pytest.raises(NotIdentifiableError, match="s01-p1 picked up all 60 discs"):
        fit_pickup(table, **FAST)
    with pytest.raises(NotIdentifiableError, match="no group of the participant pass fit"):
        fit_pass(passes.assign(passed=False), by="participant", **FAST)


def test_degenerate_groups_are_skipped_with_a_warning():
    passes = synthetic_decisions("pass", PASS, n_sessions=2, n_trials=60, random_state=3)
    passes.loc[passes["holder_id"] == "s01-p1", "passed"] = False
    with pytest.warns(FitWarning, match="group 's01-p1' skipped: .*none of its"):
        result = fit_pass(passes, by="participant", **FAST)
    skipped = result.summary.set_index("group").loc["s01-p1"]
    assert "none of its" in skipped["note"] and skipped["n_decisions"] == 0
    assert "s01-p1" not in set(result.estimates["group"])
    assert any("skipped" in w for w in result.warnings)


def _fit_warnings(fit, table):
    with warnings.catch_warnings(record=True) as caught:
        warnings.simplefilter("always", FitWarning)
        result = fit(table, **FAST)
    return result, [str(w.message) for w in caught if issubclass(w.category, FitWarning)]


def test_bound_and_identifiability_warnings():
    # Passes exactly at v = d/R > 1.35: perfect separation drives the gain to its bound.
    table = synthetic_decisions("pass", PASS, n_sessions=2, random_state=0)
    arm = table["arm_length_A"].where(table["holder_side"].eq("A"), table["arm_length_B"])
    table["passed"] = table["holder_rest_target_distance"] / arm > 1.35
    result, texts = _fit_warnings(fit_pass, table)
    assert any("delta_s = 100 sits on a bound" in t for t in texts)
    flagged = result.estimates[result.estimates["at_bound"]]
    assert flagged["parameter"].tolist() == ["delta_s"] and flagged["ci_low"].isna().all()
    assert result.warnings == tuple(texts)
    # Nearly deterministic choices from a steep model: nothing pins the scale down.
    steep = synthetic_decisions(
        "pass", {"sigma_s": 1.45, "delta_s": 60.0, "kappa": 150.0}, n_sessions=2
    )
    result, texts = _fit_warnings(fit_pass, steep)
    assert any("kappa is not identifiable" in t for t in texts)
    assert not result.estimates.set_index("parameter").loc["kappa", "identifiable"]


def test_same_seed_same_result():
    table = synthetic_decisions("pickup", PICKUP, n_sessions=2, n_trials=60, random_state=8)
    a = fit_pickup(table, random_state=5, cv_folds=2)
    b = fit_pickup(table, random_state=5, cv_folds=2)
    pd.testing.assert_frame_equal(a.estimates, b.estimates)
    pd.testing.assert_frame_equal(a.cv, b.cv)
    c = fit_pickup(table, random_state=np.random.default_rng(1), cv_folds=0)
    assert _est(c, "sigma")["estimate"] == pytest.approx(_est(a, "sigma")["estimate"], rel=1e-3)


def test_bootstrap_intervals():
    table = synthetic_decisions("pass", PASS, n_sessions=2, n_trials=80, random_state=9)
    result = fit_pass(table, bootstrap=8, cv_folds=0, n_starts=1)
    est = result.estimates
    assert (est["ci_method"] == "bootstrap-block").all()
    assert (est["ci_low"] <= est["estimate"]).all() and (est["estimate"] <= est["ci_high"]).all()
    assert result.bootstrap["replicate"].nunique() == 8
    assert set(result.bootstrap["group"]) == {"all"}
    session = fit_pass(table, bootstrap=4, resample="session", cv_folds=0, n_starts=1)
    assert (session.estimates["ci_method"] == "bootstrap-session").all()


def test_dataset_input():
    config = StudyConfig(protocol=Protocol(n_trials=40))
    ds = simulate_study(n_hhi=2, n_deception=0, n_informed=0, random_state=4, config=config, jobs=1)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        result = fit_pickup(ds, **FAST)
        passes = fit_pass(ds, conditions=["HHI"], **FAST)
    assert result.summary["n_decisions"].iloc[0] > 100
    assert passes.summary["n_sessions"].iloc[0] == 2


def test_bad_options():
    table = synthetic_decisions("pickup", PICKUP, n_sessions=1, n_trials=20)
    with pytest.raises(InputError, match="by: expected one of"):
        fit_pickup(table, by="team")
    with pytest.raises(InputError, match="delta: expected one of"):
        fit_pickup(table, delta="weight")
    with pytest.raises(InputError, match="resample: expected one of"):
        fit_pickup(table, resample="trial")
    with pytest.raises(InputError, match="ci_level"):
        fit_pickup(table, ci_level=1.5)
    with pytest.raises(InputError, match="bootstrap must be an integer >= 0"):
        fit_pickup(table, bootstrap=-1)
    with pytest.raises(InputError, match="cv_folds"):
        fit_pickup(table, cv_folds=1.5)
    with pytest.raises(InputError, match="n_starts"):
        fit_pickup(table, n_starts=0)
    with pytest.raises(InputError, match="random_state"):
        fit_pickup(table, random_state="seed")
    with pytest.raises(InputError, match="non-empty"):
        fit_pickup(table.iloc[:0])
    with pytest.raises(InputError, match="single session"):
        fit_pickup(table, bootstrap=2, resample="session", cv_folds=0)


def test_per_actor_deltas_by_participant_fix_the_participant():
    truth = {"sigma": 2.8, "kappa": 6.0}
    table = synthetic_decisions("pickup", truth, n_sessions=1, n_trials=80, random_state=6)
    result = fit_pickup(table, by="participant", delta="per-actor", cv_folds=0, n_starts=2)
    fixed = result.estimates[result.estimates["fixed"]]
    assert fixed["group"].tolist() == ["s01-p1", "s01-p2"]
    assert fixed["parameter"].tolist() == ["delta[s01-p1]", "delta[s01-p2]"]


def test_table_keeps_skipped_groups():
    passes = synthetic_decisions("pass", PASS, n_sessions=1, n_trials=60, random_state=3)
    passes.loc[passes["holder_id"] == "s01-p1", "passed"] = False
    result = fit_pass(passes, by="participant", **FAST)
    table = result.table()
    skipped = table[table["group"] == "s01-p1"]
    assert len(skipped) == 1 and skipped["parameter"].isna().all()
    assert "none of its" in skipped["note"].iloc[0]
    assert (table.loc[table["group"] == "s01-p2", "parameter"]).tolist() == [
        "sigma_s",
        "delta_s",
        "kappa",
    ]
