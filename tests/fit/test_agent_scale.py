"""The agent-scale fit recovers the decision parameters of continuously deciding actors.

The studies here are small (3 HHI pairs, 2 blocks of 100 trials) so the test runs in
seconds; ``benchmarks/bench_fit_agent.py`` measures bias and coverage on the paper's design.
"""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit import (
    AgentCalibration,
    FitWarning,
    auxiliary_statistics,
    calibrate_agent_scale,
    fit_agent_scale,
    fit_pickup,
)
from papa_analysis.model import DecisionParams
from papa_analysis.simulate import Protocol, StudyConfig
from papa_analysis.simulate.decision_studies import DecisionStudy

HUMANS = DecisionParams(pickup_height_exponent=0)  # the simulated humans' own gamma
STUDY = DecisionStudy(n_hhi=3, config=StudyConfig(protocol=Protocol(n_blocks=2, n_trials=100)))
TRUE_SIGMA = 2.8


@pytest.fixture(scope="module")
def calibration() -> AgentCalibration:
    return calibrate_agent_scale(
        STUDY,
        [{"sigma": s} for s in (1.8, 2.8, 4.4)],
        n_replicates=3,
        params=HUMANS,
        random_state=5,
        jobs=1,
    )


@pytest.fixture(scope="module")
def observed():
    return STUDY({"sigma": TRUE_SIGMA}, 12345)


def test_agent_scale_recovers_the_continuous_sigma(calibration, observed):
    fit = fit_agent_scale(observed, calibration)
    est = fit.estimates.set_index("parameter").loc["sigma"]
    assert fit.scale == "agent" and est["ci_method"] == "indirect-inference"
    assert est["estimate"] == pytest.approx(TRUE_SIGMA, rel=0.15)
    assert est["ci_low"] <= TRUE_SIGMA <= est["ci_high"]
    # informative, not vacuous: 9 calibration studies leave 6 degrees of freedom (t = 2.45)
    assert est["ci_high"] / est["ci_low"] < 2.5
    assert fit.table()["scale"].eq("agent").all()


def test_the_trial_level_scale_would_fail(calibration, observed):
    """The trial-level sigma of the same study is far from the agent's: a fit that returned
    it (the wrong scale) would lie outside the agent-scale interval."""
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        trial = fit_pickup(observed, cv_folds=0, n_starts=3, params=HUMANS)
    sigma_trial = trial.estimates.set_index("parameter").loc["sigma", "estimate"]
    agent = fit_agent_scale(observed, calibration).estimates.set_index("parameter").loc["sigma"]
    assert trial.scale == "trial"
    assert sigma_trial > 1.5 * TRUE_SIGMA
    assert not agent["ci_low"] <= sigma_trial <= agent["ci_high"]


def test_statistics_follow_the_parameters(calibration):
    # choices follow the hands more steeply with a larger sigma (the 500 ms statistic; the
    # 350 ms one is flatter and noisy in studies this small)
    runs = calibration.runs.groupby("sigma")["log_distance_slope_500ms"].mean()
    assert (np.diff(runs.to_numpy()) > 0).all()


def test_pass_statistics_read_the_threshold():
    data = DecisionStudy(n_hhi=2, config=StudyConfig(protocol=Protocol(n_blocks=2, n_trials=60)))
    stats = auxiliary_statistics(data({"sigma_s": 1.5, "delta_s": 4.0}, 3), "pass")
    assert stats["threshold"] == pytest.approx(1.5, abs=0.05)
    assert stats["hysteresis_width"] > 0


def test_inputs_are_checked(calibration, observed):
    with pytest.raises(InputError, match="needs at least 3"):
        calibrate_agent_scale(STUDY, [{"sigma": 2.0}, {"sigma": 3.0}])
    with pytest.raises(InputError, match="lacks"):
        calibrate_agent_scale(STUDY, [{"sigma_s": 1.4}] * 6, decision="pass")
    with pytest.raises(InputError, match="simulate"):
        calibrate_agent_scale("not a simulator")
    with pytest.raises(InputError, match="AgentCalibration"):
        fit_agent_scale(observed, pd.DataFrame())
    too_few = AgentCalibration("pickup", calibration.runs.iloc[:4], HUMANS)
    with pytest.raises(NotIdentifiableError, match="usable simulated studies"):
        fit_agent_scale(observed, too_few)
