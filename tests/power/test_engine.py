"""The power engine: seeding, summaries, and agreement with the analytic noncentral-F power."""

from __future__ import annotations

from functools import partial

import numpy as np
import pandas as pd
import pytest
from statsmodels.stats.power import FTestAnovaPower

from papa_analysis.errors import InputError
from papa_analysis.power import normal_anova_replicate, simulated_power, summarise

MEANS = (0.0, 0.0, 0.5)


def _cohen_f(means, sd=1.0):
    """Cohen's f: SD of the group means (1/k denominator) over the common SD."""
    return float(np.std(means) / sd)


def test_simulated_anova_power_matches_the_noncentral_f():
    sizes, reps = [10, 20, 40], 300
    result = simulated_power(
        partial(normal_anova_replicate, means=MEANS), sizes, reps, random_state=5, jobs=1
    )
    summary = result.summary.set_index("n")
    for n in sizes:
        # G*Power's "ANOVA: fixed effects, omnibus, one-way" = statsmodels FTestAnovaPower
        exact = FTestAnovaPower().power(
            effect_size=_cohen_f(MEANS), nobs=n * len(MEANS), alpha=0.05, k_groups=len(MEANS)
        )
        se = np.sqrt(exact * (1 - exact) / reps)
        assert abs(summary.loc[n, "power"] - exact) < 3 * se, (n, summary.loc[n, "power"], exact)
        assert summary.loc[n, "mc_se"] == pytest.approx(
            np.sqrt(summary.loc[n, "power"] * (1 - summary.loc[n, "power"]) / reps)
        )
    # under the null the rejection rate is the level
    null = simulated_power(
        partial(normal_anova_replicate, means=(0, 0, 0)), [15], 400, random_state=2, jobs=1
    )
    assert abs(null.summary["power"].iloc[0] - 0.05) < 3 * np.sqrt(0.05 * 0.95 / 400)


def test_replicates_depend_only_on_seed_size_and_index():
    one = partial(normal_anova_replicate, means=MEANS)
    a = simulated_power(one, [6, 12], 10, random_state=3, jobs=1)
    b = simulated_power(one, [12], 15, random_state=3, jobs=2)
    rows_a = a.replicates[a.replicates["n"] == 12].reset_index(drop=True)
    rows_b = b.replicates.iloc[:10].reset_index(drop=True)
    pd.testing.assert_frame_equal(rows_a, rows_b)
    c = simulated_power(one, [12], 10, random_state=4, jobs=1)
    assert not np.allclose(c.replicates["statistic"], rows_a["statistic"])


def test_summary_counts_failures_as_non_rejections():
    rows = pd.DataFrame(
        {
            "n": [4, 4, 4, 8, 8],
            "reject": [True, False, False, True, True],
            "note": ["", "no passes", "", "", ""],
        }
    )
    out = summarise(rows)
    assert out["n"].tolist() == [4, 8]
    assert out["rejections"].tolist() == [1, 2]
    assert out["n_failed"].tolist() == [1, 0]
    assert out["power"].tolist() == pytest.approx([1 / 3, 1.0])
    assert out["mc_se"].tolist() == pytest.approx([np.sqrt(2 / 27), 0.0])


@pytest.mark.parametrize(
    ("sizes", "reps", "seed", "message"),
    [
        ([], 5, 1, "sizes must be integers >= 1"),
        ([4, 0], 5, 1, "sizes must be integers >= 1"),
        ([4, 4], 5, 1, "sizes repeat"),
        ([4], 0, 1, "replicates must be an integer >= 1"),
        ([4], 5, -1, "random_state: expected a non-negative int"),
    ],
)
def test_bad_arguments_are_named(sizes, reps, seed, message):
    with pytest.raises(InputError, match=message):
        simulated_power(normal_anova_replicate, sizes, reps, random_state=seed, jobs=1)
