"""The likelihood: designs, parameterisations, exact gradient, identifiability checks."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions.model_prediction import predict_passes, predict_pickups
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit.likelihood import (
    check_identifiable,
    log_likelihood,
    log_likelihood_and_gradient,
    parameterisation,
    pass_design,
    pickup_design,
)
from papa_analysis.fit.recovery import synthetic_decisions
from papa_analysis.model.params import DecisionParams

PICKUP = {"sigma": 2.8, "kappa": 8.0}
PASS = {"sigma_s": 1.45, "delta_s": 4.0, "kappa": 8.0}


def _theta(model, values):
    return np.array(
        [
            math.log(values[n]) if log else values[n]
            for n, log in zip(model.names, model.log_scale, strict=True)
        ]
    )


@pytest.mark.parametrize("delta", ["height", "exponent", "per-actor"])
def test_pickup_gradient_matches_finite_differences(delta):
    table = synthetic_decisions("pickup", PICKUP, n_sessions=2, n_trials=40)
    design = pickup_design(table)
    model = parameterisation(design, delta)
    rng = np.random.default_rng(1)
    theta = np.array(
        [rng.uniform(lo + 0.35 * (hi - lo), hi - 0.35 * (hi - lo)) for lo, hi in model.bounds]
    )
    ll, grad, _ = log_likelihood_and_gradient(theta, model, design)
    h = 1e-6
    numeric = [
        (log_likelihood(theta + e, model, design) - log_likelihood(theta - e, model, design))
        / (2 * h)
        for e in np.eye(theta.size) * h
    ]
    assert ll == pytest.approx(float(log_likelihood(theta, model, design)))
    assert grad == pytest.approx(numeric, rel=1e-5, abs=1e-6)


def test_pass_gradient_matches_finite_differences():
    design = pass_design(synthetic_decisions("pass", PASS, n_sessions=2, n_trials=40))
    model = parameterisation(design)
    theta = np.array([1.3, 0.5, 1.0])
    _, grad, _ = log_likelihood_and_gradient(theta, model, design)
    h = 1e-6
    numeric = [
        (log_likelihood(theta + e, model, design) - log_likelihood(theta - e, model, design))
        / (2 * h)
        for e in np.eye(3) * h
    ]
    assert grad == pytest.approx(numeric, rel=1e-5)


def test_states_are_the_predictions_states():
    # The fit's state at sigma = 2.8 is exactly model_prediction's (same carried integration).
    table = synthetic_decisions("pickup", PICKUP, n_sessions=2, n_trials=30)
    design = pickup_design(table)
    model = parameterisation(design, "height")
    _, _, x = log_likelihood_and_gradient(_theta(model, PICKUP), model, design)
    expected = predict_pickups(table, sigma=2.8)["x"].to_numpy()
    assert x == pytest.approx(expected)
    passes = synthetic_decisions("pass", PASS, n_sessions=2, n_trials=30)
    pd_ = pass_design(passes)
    _, _, xs = log_likelihood_and_gradient(
        _theta(parameterisation(pd_), PASS), parameterisation(pd_), pd_
    )
    pred = predict_passes(passes, sigma_s=1.45, delta_s=4.0)
    merged = pd_.keys.merge(
        pred.assign(session_id=pred["session_id"].astype(str)), on=["session_id", "block", "trial"]
    )
    assert xs == pytest.approx(merged["x"].to_numpy())


def test_log_likelihood_by_hand():
    # One trial, side A picks up: log P = log sigmoid(kappa x), x = 100 Euler steps from 0.
    table = pd.DataFrame(
        {
            "session_id": ["s"],
            "block": [1],
            "trial": [1],
            "pickup_side": ["A"],
            "actor_A": ["p"],
            "actor_B": ["q"],
            "hand_disc_distance_A": [0.3],
            "hand_disc_distance_B": [0.6],
            "arm_length_A": [0.6],
            "arm_length_B": [0.6],
            "height_A": [1.7],
            "height_B": [1.7],
        }
    )
    design = pickup_design(table)
    model = parameterisation(design, "height")
    x = 0.0
    alpha = 2.8 * (0.3 / 0.6 - 0.6 / 0.6)
    for _ in range(100):
        x += 0.01 * (-alpha + x - x**3)
    expected = -math.log1p(math.exp(-5.0 * x))
    theta = np.array([math.log(2.8), math.log(5.0)])
    assert float(log_likelihood(theta, model, design)) == pytest.approx(expected)
    many = log_likelihood(np.vstack([theta, theta + 0.1]), model, design)
    assert many.shape == (2,) and many[0] == pytest.approx(expected)


def test_unknown_hands_and_missing_pickups_are_not_scored():
    table = synthetic_decisions("pickup", PICKUP, n_sessions=1, n_trials=10)
    table.loc[2, "hand_disc_distance_A"] = np.nan
    table.loc[3, "pickup_side"] = None
    design = pickup_design(table)
    assert design.scored.sum() == 18  # 20 trials, one without a pick-up, one without a hand
    model = parameterisation(design, "height")
    ll, grad, _ = log_likelihood_and_gradient(_theta(model, PICKUP), model, design)
    assert np.isfinite(ll) and np.all(np.isfinite(grad))


def test_parameterisations():
    design = pickup_design(synthetic_decisions("pickup", PICKUP, n_sessions=2, n_trials=5))
    assert parameterisation(design, "height").names == ("sigma", "kappa")
    assert parameterisation(design, "exponent").names == ("sigma", "gamma", "kappa")
    per = parameterisation(design, "per-actor", reference_actor="s02-p1")
    assert per.names == ("sigma", "delta[s01-p1]", "delta[s01-p2]", "delta[s02-p2]", "kappa")
    assert per.reference_delta == pytest.approx(
        design.h_a[design.ia == design.actors.index("s02-p1")][0]
    )
    # gamma = 1 is the height scaling; equal deltas give the height drive.
    th_h = np.array([1.0, 2.0])
    th_e = np.array([1.0, 1.0, 2.0])
    assert parameterisation(design, "exponent").alpha(th_e, design) == pytest.approx(
        parameterisation(design, "height").alpha(th_h, design)
    )
    with pytest.raises(InputError, match="delta: expected one of"):
        parameterisation(design, "weight")
    with pytest.raises(InputError, match="reference_actor"):
        parameterisation(design, "per-actor", reference_actor="nobody")


def test_design_checks():
    table = synthetic_decisions("pickup", PICKUP, n_sessions=1, n_trials=5)
    with pytest.raises(InputError, match="lacks column"):
        pickup_design(table.drop(columns=["height_B"]))
    with pytest.raises(InputError, match="'arm_length_A' must be a positive number"):
        pickup_design(table.assign(arm_length_A=0.0))
    passes = synthetic_decisions("pass", PASS, n_sessions=1, n_trials=5)
    with pytest.raises(InputError, match="lacks column"):
        pass_design(passes.drop(columns=["holder_id"]))
    with pytest.raises(InputError, match="'arm_length_B' must be a positive number"):
        pass_design(passes.assign(arm_length_B=-1.0))
    ref = pickup_design(table, DecisionParams(height_ref_m=1.0))
    assert ref.h_a == pytest.approx(table["height_A"].to_numpy())


def test_fixed_height_exponent_of_the_height_mode():
    table = synthetic_decisions("pickup", PICKUP, n_sessions=1, n_trials=5)
    theta = np.array([math.log(2.0), 0.0])  # log sigma, log kappa
    literal = pickup_design(table)
    flat = pickup_design(table, DecisionParams(pickup_height_exponent=0))
    assert flat.height_exponent == 0
    alpha = parameterisation(flat, "height").alpha(theta, flat)
    assert alpha == pytest.approx(2.0 * (flat.u_a - flat.u_b))
    alpha = parameterisation(literal, "height").alpha(theta, literal)
    assert alpha == pytest.approx(2.0 * (literal.h_a * literal.u_a - literal.h_b * literal.u_b))
    # per-actor mode: the reference actor's delta follows the same fixed exponent
    assert parameterisation(flat, "per-actor").reference_delta == 1.0


def test_not_identifiable():
    passes = synthetic_decisions("pass", PASS, n_sessions=1, n_trials=20)
    with pytest.raises(NotIdentifiableError, match="none of its 40 picked-up discs was passed"):
        check_identifiable(pass_design(passes.assign(passed=False)), "g")
    with pytest.raises(NotIdentifiableError, match="all of its 40 picked-up discs were passed"):
        check_identifiable(pass_design(passes.assign(passed=True)), "g")
    table = synthetic_decisions("pickup", PICKUP, n_sessions=2, n_trials=20)
    # s01-p1 stands on A in block 1 and on B in block 2: it picks up every disc.
    table["pickup_side"] = np.where(table["block"] == 1, "A", "B")
    with pytest.raises(NotIdentifiableError, match="s01-p1 picked up all 40 discs"):
        check_identifiable(pickup_design(table), "g")
    mixed = table.copy()
    mixed.loc[mixed["session_id"] == "s02", "pickup_side"] = "A"
    assert check_identifiable(pickup_design(mixed), "g") == ["s01"]
    unknown = table.assign(hand_disc_distance_A=np.nan)
    with pytest.raises(NotIdentifiableError, match="both hands' positions"):
        check_identifiable(pickup_design(unknown), "g")
