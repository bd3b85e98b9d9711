"""The predictive check: with the true actors the study lies inside its twins' intervals."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.calibrate import CHECK_COLUMNS, check_model, compare
from papa_analysis.errors import InputError
from papa_analysis.report.statistics import report_statistics
from tests.calibrate.conftest import TINY


@pytest.fixture(scope="module")
def checked(tiny_study, true_actors):
    return check_model(tiny_study, true_actors, replicates=4, random_state=2, config=TINY, jobs=1)


def test_true_twins_cover_the_observed_study(checked):
    table = checked.table
    assert list(table.columns) == list(CHECK_COLUMNS)
    sections = set(table["section"])
    assert {
        "division",
        "pass-percentages",
        "trees",
        "movement",
        "passes",
        "trajectories",
    } <= sections
    decided = table[table["verdict"] != "not computed"]
    assert len(decided) >= 15
    # the issue's done criterion: >= 90 % of the rows inside the twins' interval
    assert checked.share_inside >= 0.9, table[table["verdict"] == "outside"]
    assert (decided["n_replicates"] == 4).all()
    assert set(checked.replicates["replicate"]) == {0, 1, 2, 3}


def test_replicates_do_not_depend_on_their_number_nor_the_workers(tiny_study, true_actors, checked):
    # the study's statistics given, shifted: the check sets the replicates against them
    observed = report_statistics(tiny_study, random_state=0)
    shifted = observed.assign(value=observed["value"] + 1.0)
    two = check_model(
        tiny_study, true_actors, replicates=2, random_state=2, config=TINY, jobs=2,
        observed=shifted,
    )  # fmt: skip
    first = checked.replicates[checked.replicates["replicate"] < 2].reset_index(drop=True)
    pd.testing.assert_frame_equal(two.replicates, first)
    computed = checked.table["observed"].notna()
    np.testing.assert_allclose(
        two.table.loc[computed, "observed"], checked.table.loc[computed, "observed"] + 1.0
    )
    with pytest.raises(InputError, match="observed"):
        check_model(tiny_study, true_actors, replicates=2, observed=observed.drop(columns="unit"))


def test_each_twin_draws_its_own_analysis_seed(tiny_study, true_actors, monkeypatch):
    """The study's analyses use report_seed; every twin's use a seed of its own, so the
    twins' spread of a cross-validated accuracy holds the folds' share as the observed
    value's does (one seed for all: one design, so the same folds for every twin)."""
    import papa_analysis.calibrate.check as check

    seeds = []

    def recorded(dataset, *, random_state):
        seeds.append((dataset.meta.name, random_state))
        return report_statistics(dataset, random_state=random_state)

    monkeypatch.setattr(check, "report_statistics", recorded)
    check.check_model(
        tiny_study, true_actors, replicates=3, random_state=2, report_seed=7, config=TINY
    )
    twins = [seed for name, seed in seeds if "twins" in name]
    assert [seed for name, seed in seeds if "twins" not in name] == [7]
    assert len(twins) == 3 and len(set(twins)) == 3 and 7 not in twins


def _stats(values, group="g"):
    return pd.DataFrame(
        {"section": "s", "statistic": "x", "group": group, "value": values, "unit": "m", "note": ""}
    )


def test_compare_prediction_interval_and_verdicts():
    sims = pd.concat(
        [_stats([v]).assign(replicate=r) for r, v in enumerate([1.0, 2.0, 3.0])], ignore_index=True
    )
    row = compare(_stats([2.5]), sims).iloc[0]
    # mean 2, sd 1, t(0.975, 2) = 4.303 (R: qt(0.975, 2)), sqrt(1 + 1/3)
    half = 4.302653 * 1.0 * np.sqrt(4 / 3)
    assert row["interval_low"] == pytest.approx(2 - half, rel=1e-6)
    assert row["interval_high"] == pytest.approx(2 + half, rel=1e-6)
    assert row["verdict"] == "inside"
    assert compare(_stats([20.0]), sims).iloc[0]["verdict"] == "outside"
    missing = _stats([np.nan]).assign(note="no HHI trial has a pass")
    row = compare(missing, sims).iloc[0]
    assert row["verdict"] == "not computed"
    assert row["note"] == "not computed on the study: no HHI trial has a pass"
    one = compare(_stats([2.0]), sims[sims["replicate"] == 0]).iloc[0]
    assert one["verdict"] == "not computed" and "need 2" in one["note"]
    with pytest.raises(InputError, match="lacks the column"):
        compare(_stats([1.0]), _stats([1.0]))


def test_check_refuses_bad_arguments(tiny_study, true_actors):
    with pytest.raises(InputError, match="replicates"):
        check_model(tiny_study, true_actors, replicates=1)
    with pytest.raises(InputError, match="actors"):
        check_model(tiny_study, object())


def test_plot_check_puts_every_inside_row_within_the_band(checked):
    import matplotlib

    matplotlib.use("Agg")
    from papa_analysis.calibrate import plot_check

    drawn = plot_check(checked)
    decided = checked.table[checked.table["verdict"] != "not computed"]
    assert len(drawn.data) == len(decided)
    within = drawn.data["position"].abs() <= 1
    assert (within == (drawn.data["verdict"] == "inside")).all()
    assert drawn.ax.get_title().startswith(f"Predictive check: {int(within.sum())} of")
    with pytest.raises(InputError, match="ModelCheck"):
        plot_check(checked.table)
