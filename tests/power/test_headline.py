"""The headline tests on small simulated studies: each decides, and is reproducible."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.power import TESTS, plot_power_curve, study_power, study_replicate
from papa_analysis.power.headline import _emd_pairs, _pass_informed
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

SMALL = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=20))


@pytest.fixture(scope="module")
def study():
    return simulate_study(
        n_hhi=3, n_deception=3, n_informed=3, random_state=8, config=SMALL, jobs=1
    )


def test_the_study_tests_decide_as_the_report_does(study):
    emd = _emd_pairs(study)
    assert emd.note == "" and 0 <= emd.statistic <= 1
    passes = _pass_informed(study)
    assert passes.note == "" and 0 <= passes.statistic <= 1
    division = TESTS["division-equivalence"].analyse(study)
    assert division.statistic > 0
    assert division.reject == (division.statistic > 3)


def test_pickup_tree_runs_on_hhi_only():
    out = study_replicate(3, np.random.SeedSequence(2), test="pickup-tree", config=SMALL)
    assert isinstance(out.reject, bool) and 0 < out.statistic <= 1


def test_study_power_is_reproducible_and_worker_independent():
    one = study_power("pass-informed", [2, 3], 1, config=SMALL, random_state=4, jobs=1)
    two = study_power("pass-informed", [2, 3], 1, config=SMALL, random_state=4, jobs=2)
    pd.testing.assert_frame_equal(one.replicates, two.replicates)
    pd.testing.assert_frame_equal(one.summary, two.summary)
    assert one.summary["replicates"].tolist() == [1, 1]


def test_a_failed_analysis_is_a_non_rejection_with_its_reason():
    # one trial per block: hardly anyone passes, so the Tukey table often cannot form
    tiny = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=1))
    res = study_power("emd-pairs", [1], 1, config=tiny, random_state=1, jobs=1)
    row = res.replicates.iloc[0]
    assert not row["reject"] and row["note"] != ""
    assert res.summary["n_failed"].iloc[0] == 1


def test_unknown_test_is_named():
    with pytest.raises(InputError, match="unknown test 'emd'"):
        study_power("emd", [4], 1)


def test_power_curve_figure():
    summary = pd.DataFrame(
        {"n": [4, 10], "power": [0.2, 0.9], "mc_se": [0.09, 0.07], "replicates": [20, 20]}
    )
    ax = plot_power_curve(summary, title="t").ax
    assert ax.get_xlabel() == "pairs per condition"
    assert list(ax.get_xticks()) == [4, 10]
    # the bars are ±2 SE, cut at 1: 0.9 + 0.14 would pass it
    bars = ax.containers[0].lines[2][0].get_segments()
    ends = [float(v) for seg in bars for v in (seg[0][1], seg[1][1])]
    assert ends == pytest.approx([0.02, 0.38, 0.76, 1.0])
    with pytest.raises(InputError, match="lacks column"):
        plot_power_curve(summary.drop(columns="mc_se"))
