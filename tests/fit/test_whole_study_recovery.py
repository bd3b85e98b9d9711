"""Recovery on whole simulated studies: the simulator's per-trial decision mode is the
likelihood's own generative model, so fitting its output must return the sigma it used."""

from __future__ import annotations

import pytest

from papa_analysis.errors import InputError
from papa_analysis.fit import fit_pickup
from papa_analysis.model import DecisionParams
from papa_analysis.simulate import (
    HumanPopulation,
    Protocol,
    StudyConfig,
    papa_actor,
    simulate_study,
)

#: the simulated humans' height exponent of delta_p, the likelihood's fixed gamma here
HUMAN_GAMMA = HumanPopulation().pickup_height_exponent


@pytest.mark.parametrize("sigma", [2.0, 4.0])
def test_pickup_sigma_recovered_from_a_simulated_study(sigma):
    decision = DecisionParams(sigma_pickup=sigma)  # humans inherit PAPA's decision parameters
    config = StudyConfig(
        protocol=Protocol(n_blocks=2, n_trials=150, decision_mode="per-trial"),
        papa=papa_actor(decision=decision),
    )
    study = simulate_study(
        n_hhi=4, n_deception=0, n_informed=0, random_state=3, config=config, jobs=1
    )
    fit = fit_pickup(study, cv_folds=0, params=DecisionParams(pickup_height_exponent=HUMAN_GAMMA))
    est = fit.estimates.set_index("parameter").loc["sigma"]
    assert est["estimate"] == pytest.approx(sigma, rel=0.10)  # issue 6: within 10 %
    # coverage is a frequency over replicates (benchmarks/bench_fit.py --whole-study); one
    # study can only show the interval is informative and near the truth
    assert est["ci_high"] - est["ci_low"] < 0.1 * sigma
    assert est["ci_low"] - 0.05 * sigma <= sigma <= est["ci_high"] + 0.05 * sigma
    kappa = fit.estimates.set_index("parameter").loc["kappa", "estimate"]
    assert kappa == pytest.approx(decision.choice_slope, rel=0.25)
    # with gamma free the fit finds the humans' own exponent, and the same sigma
    free = fit_pickup(study, cv_folds=0, delta="exponent").estimates.set_index("parameter")
    assert free.loc["gamma", "estimate"] == pytest.approx(HUMAN_GAMMA, abs=0.2)
    assert free.loc["sigma", "estimate"] == pytest.approx(sigma, rel=0.10)


def test_decision_mode_is_checked():
    with pytest.raises(InputError, match="decision_mode must be one of"):
        Protocol(decision_mode="sometimes")
