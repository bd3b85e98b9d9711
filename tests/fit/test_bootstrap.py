"""Block / session bootstrap: whole units resampled, seeded, independent of workers."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.fit.bootstrap import bootstrap_estimates, percentile_intervals, resample_units
from papa_analysis.fit.likelihood import parameterisation, pass_design, pickup_design
from papa_analysis.fit.recovery import synthetic_decisions, theta_from

# Expected diagnostics of weakly determined fits; tests that need them use pytest.warns.
pytestmark = pytest.mark.filterwarnings("ignore::papa_analysis.fit.fit.FitWarning")

PASS = {"sigma_s": 1.35, "delta_s": 4.0, "kappa": 6.0}


def _design():
    return pickup_design(
        synthetic_decisions("pickup", {"sigma": 2.8, "kappa": 6.0}, n_sessions=3, n_trials=5)
    )


def _segments(sample):
    """The runs of rows between state-sequence starts."""
    starts = np.flatnonzero(sample.start)
    return [sample.keys.iloc[i:j] for i, j in zip(starts, [*starts[1:], sample.n], strict=True)]


def test_blocks_are_drawn_whole_and_in_order():
    design = _design()
    sample = resample_units(design, "block", np.random.default_rng(0))
    assert sample.n == design.n  # equal-sized blocks
    segments = _segments(sample)
    assert len(segments) == 6  # every drawn block starts a new state sequence
    for seg in segments:
        assert seg["trial"].tolist() == [1, 2, 3, 4, 5]
        assert seg[["session_id", "block"]].drop_duplicates().shape[0] == 1
    again = resample_units(design, "block", np.random.default_rng(0))
    pd.testing.assert_frame_equal(sample.keys, again.keys)


def test_sessions_keep_their_blocks_together():
    design = _design()
    sample = resample_units(design, "session", np.random.default_rng(3))
    blocks = [int(seg["block"].iloc[0]) for seg in _segments(sample)]
    assert blocks == [1, 2, 1, 2, 1, 2]  # each drawn session brings both its blocks
    with pytest.raises(InputError, match="resample"):
        resample_units(design, "trial", np.random.default_rng(0))


def test_replicates_are_seeded_and_do_not_depend_on_jobs():
    design = pass_design(
        synthetic_decisions("pass", PASS, n_sessions=2, n_trials=40, random_state=2)
    )
    model = parameterisation(design)
    theta = theta_from(PASS, model)
    one = bootstrap_estimates(design, model, theta, n_boot=4, random_state=7, jobs=1)
    two = bootstrap_estimates(design, model, theta, n_boot=4, random_state=7, jobs=2)
    pd.testing.assert_frame_equal(one, two)
    assert one["replicate"].tolist() == [0, 0, 0, 1, 1, 1, 2, 2, 2, 3, 3, 3]
    assert one["parameter"].tolist()[:3] == ["sigma_s", "delta_s", "kappa"]
    other = bootstrap_estimates(design, model, theta, n_boot=4, random_state=8, jobs=1)
    assert not np.allclose(one["estimate"], other["estimate"])
    assert np.isfinite(one["estimate"]).all()


def test_degenerate_replicates_are_counted_as_failed():
    table = synthetic_decisions("pass", PASS, n_sessions=2, n_trials=40, random_state=2)
    # Passes only in one of the four blocks: many replicates draw no pass at all.
    table["passed"] = table["passed"] & (table["session_id"] == "s01") & (table["block"] == 1)
    design = pass_design(table)
    model = parameterisation(design)
    reps = bootstrap_estimates(design, model, theta_from(PASS, model), n_boot=12, random_state=0)
    intervals = percentile_intervals(reps)
    assert (intervals["n_failed"] > 0).all()
    assert (intervals["n_ok"] + intervals["n_failed"] == 12).all()


def test_percentile_intervals():
    values = np.arange(1.0, 101.0)
    reps = pd.DataFrame({"parameter": "a", "estimate": values})
    row = percentile_intervals(reps).iloc[0]
    assert (row["ci_low"], row["ci_high"]) == pytest.approx(
        tuple(np.quantile(values, [0.025, 0.975]))
    )
    assert row["se"] == pytest.approx(values.std(ddof=1))
    empty = percentile_intervals(pd.DataFrame({"parameter": ["a"], "estimate": [np.nan]})).iloc[0]
    assert math.isnan(empty["ci_low"]) and empty["n_failed"] == 1
    with pytest.raises(InputError, match="ci_level"):
        percentile_intervals(reps, 1.0)


def test_bad_options():
    design = _design()
    model = parameterisation(design, "height")
    theta = theta_from({"sigma": 2.8, "kappa": 6.0}, model)
    with pytest.raises(InputError, match="integer >= 1"):
        bootstrap_estimates(design, model, theta, n_boot=0)
    one_block = design.take(np.flatnonzero(design.unit_block == 0))
    with pytest.raises(InputError, match="single block"):
        bootstrap_estimates(one_block, model, theta, n_boot=2)
