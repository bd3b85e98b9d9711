"""Parameter recovery: small simulation study, choice simulation, plot."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions.model_prediction import predict_pickups
from papa_analysis.errors import InputError
from papa_analysis.fit.likelihood import parameterisation, pickup_design
from papa_analysis.fit.recovery import (
    ModelSimulator,
    RecoveryResult,
    parameter_recovery,
    plot_recovery,
    recovery_summary,
    simulate_choices,
    synthetic_decisions,
    theta_from,
)

# Expected diagnostics of weakly determined fits; tests that need them use pytest.warns.
pytestmark = pytest.mark.filterwarnings("ignore::papa_analysis.fit.fit.FitWarning")


def test_small_recovery_of_sigma():
    # Two values of sigma, 6 replicates each, 4 synthetic pairs per replicate.
    sim = ModelSimulator("pickup", size={"n_sessions": 4, "n_trials": 100})
    truths = pd.DataFrame({"sigma": [1.5, 4.0], "kappa": [6.0, 6.0]})
    fast = {"cv_folds": 0, "n_starts": 3}
    result = parameter_recovery(sim, truths, n_replicates=6, fit_options=fast, random_state=3)
    sigma = result.summary[result.summary["parameter"] == "sigma"].set_index("true")
    assert (sigma["relative_bias"].abs() < 0.10).all()
    assert (sigma["coverage"] >= 4 / 6).all()
    assert (sigma["n"] == 6).all() and (sigma["n_failed"] == 0).all()
    assert list(result.truths.columns) == ["truth_id", "sigma", "kappa"]
    assert len(result.replicates) == 2 * 6 * 2
    again = parameter_recovery(
        sim, truths.iloc[:1], n_replicates=2, fit_options=fast, random_state=3
    )
    pd.testing.assert_frame_equal(
        again.replicates,
        result.replicates[result.replicates["truth_id"] == 0].head(4).reset_index(drop=True),
    )


def test_recovery_counts_unfittable_replicates():
    def no_passes(truth, seed):
        table = synthetic_decisions("pass", truth, n_sessions=1, n_trials=20, random_state=seed)
        return table.assign(passed=False)

    result = parameter_recovery(
        no_passes,
        [{"sigma_s": 1.35, "delta_s": 4.0, "kappa": 6.0}],
        decision="pass",
        n_replicates=2,
        fit_options={"cv_folds": 0},
    )
    assert (result.summary["n_failed"] == 2).all()
    assert result.replicates["error"].str.contains("none of its").all()


def test_simulate_choices_keeps_the_covariates():
    truth = {"sigma": 2.8, "kappa": 6.0}
    table = synthetic_decisions("pickup", truth, n_sessions=2, n_trials=30, random_state=1)
    table.loc[5, "pickup_side"] = None
    drawn = simulate_choices(table, "pickup", {"sigma": 2.0, "kappa": 3.0}, random_state=4)
    key = ["session_id", "block", "trial"]
    merged = table.merge(drawn, on=key, suffixes=("", "_new"))
    assert (merged["hand_disc_distance_A"] == merged["hand_disc_distance_A_new"]).all()
    assert merged.loc[merged["pickup_side"].isna(), "pickup_side_new"].isna().all()
    assert set(drawn["pickup_side"].dropna()) == {"A", "B"}
    same = simulate_choices(table, "pickup", {"sigma": 2.0, "kappa": 3.0}, random_state=4)
    pd.testing.assert_frame_equal(drawn, same)
    # Choices follow the model: with a steep slope almost every choice has the state's sign.
    steep = simulate_choices(table, "pickup", {"sigma": 2.8, "kappa": 200.0}, random_state=0)
    design = pickup_design(steep)
    model = parameterisation(design, "height")
    agree = (predict_pickups(steep)["predicted"] == steep["pickup_side"]).mean()
    assert agree > 0.98
    on_table = ModelSimulator("pickup", table=table)({"sigma": 2.0, "kappa": 3.0}, 4)
    pd.testing.assert_frame_equal(on_table, drawn)
    assert model.n_params == 2


def test_truth_checks():
    design = pickup_design(
        synthetic_decisions("pickup", {"sigma": 2.8, "kappa": 6.0}, n_sessions=1, n_trials=5)
    )
    model = parameterisation(design, "height")
    assert theta_from({"sigma": np.e, "kappa": 1.0}, model) == pytest.approx([1.0, 0.0])
    with pytest.raises(InputError, match=r"missing value\(s\) for \['kappa'\]"):
        theta_from({"sigma": 2.8}, model)
    with pytest.raises(InputError, match="must be finite and > 0"):
        theta_from({"sigma": -1.0, "kappa": 1.0}, model)
    with pytest.raises(InputError, match="decision"):
        synthetic_decisions("drop", {"sigma": 2.8, "kappa": 1.0})
    with pytest.raises(InputError, match="n_sessions"):
        synthetic_decisions("pickup", {"sigma": 2.8, "kappa": 1.0}, n_sessions=0)
    with pytest.raises(InputError, match="decision"):
        simulate_choices(pd.DataFrame(), "drop", {})


def test_recovery_options_are_checked():
    sim = ModelSimulator("pickup", size={"n_sessions": 1, "n_trials": 20})
    with pytest.raises(InputError, match="at least one"):
        parameter_recovery(sim, [])
    with pytest.raises(InputError, match="n_replicates"):
        parameter_recovery(sim, [{"sigma": 2.8, "kappa": 6.0}], n_replicates=0)
    with pytest.raises(InputError, match="pooled"):
        parameter_recovery(sim, [{"sigma": 2.8, "kappa": 6.0}], fit_options={"by": "pair"})
    with pytest.raises(InputError, match="decision"):
        parameter_recovery(sim, [{"sigma": 2.8, "kappa": 6.0}], decision="drop")
    with pytest.raises(InputError, match=r"\['jobs'\] are set by parameter_recovery"):
        parameter_recovery(sim, [{"sigma": 2.8, "kappa": 6.0}], fit_options={"jobs": 2})
    with pytest.raises(InputError, match="'gamma' is not a parameter"):
        parameter_recovery(
            sim,
            [{"sigma": 2.8, "kappa": 6.0, "gamma": 1.0}],
            n_replicates=1,
            fit_options={"cv_folds": 0},
        )


def test_summary_by_hand():
    reps = pd.DataFrame(
        {
            "truth_id": [0, 0, 0],
            "parameter": ["s"] * 3,
            "true": [2.0] * 3,
            "estimate": [1.8, 2.4, np.nan],
            "ci_low": [1.5, 2.1, np.nan],
            "ci_high": [2.1, 2.7, np.nan],
            "covered": [True, False, False],
            "at_bound": [False, True, False],
        }
    )
    row = recovery_summary(reps).iloc[0]
    assert row["median"] == pytest.approx(2.1) and row["bias"] == pytest.approx(0.1)
    assert row["relative_bias"] == pytest.approx(0.05)
    assert row["rmse"] == pytest.approx(np.sqrt((0.2**2 + 0.4**2) / 2))
    assert row["coverage"] == 0.5 and row["n"] == 2 and row["n_failed"] == 1
    assert row["n_at_bound"] == 1 and row["median_ci_width"] == pytest.approx(0.6)


def test_plot_recovery_returns_its_data():
    reps = pd.DataFrame(
        {
            "parameter": ["s"] * 4,
            "true": [1.0, 1.0, 2.0, 2.0],
            "estimate": [1.1, 0.9, 2.2, 1.7],
            "ci_low": [0.9, 0.8, 2.0, 1.5],
            "ci_high": [1.3, 1.2, 2.4, 1.9],
            "covered": [True, True, True, False],
        }
    )
    result = RecoveryResult(reps, pd.DataFrame(), pd.DataFrame())
    fig, ax = plt.subplots()
    drawn = plot_recovery(result, "s", ax=ax)
    assert drawn.ax is ax
    data = drawn.data
    assert data["estimate"].tolist() == [1.1, 0.9, 2.2, 1.7]
    assert data["jitter"].tolist() == pytest.approx([-0.075, 0.075, -0.075, 0.075])
    assert len(ax.lines) >= 1 and ax.get_xlabel() == "true s"
    plt.close(fig)
    with pytest.raises(InputError, match="no replicate"):
        plot_recovery(result, "sigma")
