"""The bistable decision system: fixed points, bistability range, Euler update, hysteresis."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.model.decision import (
    CRITICAL_ALPHA,
    critical_alpha,
    fixed_points,
    hysteresis_sweep,
    integrate_decision,
    potential,
    switch_points,
)
from papa_analysis.model.equations import decision_rate


def test_critical_alpha_is_the_saddle_node():
    # 2 / (3 sqrt 3) = 0.38490017945975052 (closed form of the saddle-node of x^3 - x + alpha)
    assert critical_alpha() == pytest.approx(0.38490017945975052, abs=1e-15)
    assert critical_alpha() == CRITICAL_ALPHA


def test_fixed_points_at_zero_drive():
    fp = fixed_points(0.0)
    np.testing.assert_allclose(fp["x"], [-1.0, 0.0, 1.0], atol=1e-12)
    assert fp["stable"].tolist() == [True, False, True]
    np.testing.assert_allclose(fp["slope"], [-2.0, 1.0, -2.0], atol=1e-12)


@pytest.mark.parametrize("alpha", [-0.6, -0.38, -0.2, 0.1, 0.3, 0.38, 0.5, 2.0])
def test_fixed_points_are_roots(alpha):
    fp = fixed_points(alpha)
    x = fp["x"].to_numpy()
    np.testing.assert_allclose(x**3 - x + alpha, 0.0, atol=1e-10)


def test_bistability_range():
    alphas = np.linspace(-0.8, 0.8, 321)
    fp = fixed_points(alphas)
    n_stable = fp[fp["stable"]].groupby("alpha").size().reindex(alphas, fill_value=0)
    inside = np.abs(alphas) < CRITICAL_ALPHA - 1e-9
    assert (n_stable[inside] == 2).all()
    assert (n_stable[~inside] == 1).all()
    # outside the range the single stable state has the sign of -alpha
    single = fp[fp["stable"] & (fp["alpha"].abs() > CRITICAL_ALPHA)]
    assert (np.sign(single["x"]) == -np.sign(single["alpha"])).all()


def test_fixed_point_at_the_critical_drive_is_a_double_root():
    fp = fixed_points(CRITICAL_ALPHA)
    # x^3 - x + 2/(3 sqrt 3) = (x - 1/sqrt 3)^2 (x + 2/sqrt 3)
    np.testing.assert_allclose(fp["x"], [-2 / math.sqrt(3), 1 / math.sqrt(3)], atol=1e-9)
    assert fp["stable"].tolist() == [True, False]


def test_potential_is_the_negative_integral_of_the_rate():
    x = np.linspace(-1.5, 1.5, 31)
    h = 1e-6
    for alpha in (-0.3, 0.0, 0.2):
        slope = (potential(x + h, alpha) - potential(x - h, alpha)) / (2 * h)
        np.testing.assert_allclose(-slope, decision_rate(x, alpha), atol=1e-6)
    assert potential(1.0, 0.0) == -0.25  # 0 - 1/2 + 1/4


def test_integrate_decision_is_the_euler_update():
    x, alpha = 0.3, 0.1
    for _ in range(100):  # the plain Euler recursion of equation (3), step 0.01
        x = x + 0.01 * decision_rate(x, alpha)
    assert float(integrate_decision(0.3, 0.1)) == pytest.approx(x, abs=1e-13)


def test_integrate_decision_settles_on_the_stable_state_with_the_sign_of_minus_alpha():
    out = integrate_decision(np.zeros(4), np.array([-0.8, -0.5, 0.5, 0.8]), n_steps=2000)
    assert (out[:2] > 0).all() and (out[2:] < 0).all()
    expected = [fixed_points(a).query("stable")["x"].iloc[0] for a in (-0.8, -0.5, 0.5, 0.8)]
    np.testing.assert_allclose(out, expected, atol=1e-6)


def test_integration_from_the_current_state_keeps_a_decision_inside_the_range():
    # alpha = 0.2 favours x < 0 but is inside the bistable range: a prior "act" persists
    assert float(integrate_decision(1.0, 0.2, n_steps=5000)) > 0
    assert float(integrate_decision(-1.0, 0.2, n_steps=5000)) < 0


def test_hysteresis_sweep_switches_at_different_alphas_up_and_down():
    up = np.linspace(-0.7, 0.7, 57)
    sweep = hysteresis_sweep(np.concatenate([up, up[::-1]]), x0=1.0, updates_per_alpha=20)
    switches = switch_points(sweep)
    assert switches["act"].tolist() == [False, True]
    going_up, going_down = switches["alpha"]
    # going up the "act" state survives until alpha passes +alpha_c; going down the
    # "do not" state survives until alpha passes -alpha_c
    assert CRITICAL_ALPHA <= going_up < CRITICAL_ALPHA + 0.05
    assert -CRITICAL_ALPHA - 0.05 < going_down <= -CRITICAL_ALPHA
    # within the bistable range the decision depends on the history
    mid = sweep[np.isclose(sweep["alpha"], 0.0)]
    assert mid["act"].tolist() == [True, False]


def test_switch_points_of_a_table():
    s = pd.DataFrame({"index": [0, 1, 2, 3], "alpha": [0, 1, 2, 3], "act": [1, 1, 0, 1]})
    assert switch_points(s)["index"].tolist() == [2, 3]


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_steps": -1}, "n_steps must be an integer >= 0"),
        ({"n_steps": 2.5}, "n_steps must be an integer >= 0"),
        ({"step": 0.0}, "step must be > 0"),
    ],
)
def test_integrate_decision_bad_arguments(kwargs, match):
    with pytest.raises(InputError, match=match):
        integrate_decision(0.0, 0.1, **kwargs)


def test_integrate_decision_rejects_non_finite_input():
    with pytest.raises(InputError, match="alpha must be finite"):
        integrate_decision(0.0, np.nan)
    with pytest.raises(InputError, match="x0 must be finite"):
        integrate_decision(np.inf, 0.0)


def test_bad_sweeps_and_tables():
    with pytest.raises(InputError, match="alphas: expected a real number or a non-empty array"):
        hysteresis_sweep([])
    with pytest.raises(InputError, match="alphas must be finite"):
        hysteresis_sweep([0.1, np.nan])
    with pytest.raises(InputError, match="updates_per_alpha must be an integer >= 1"):
        hysteresis_sweep([0.1], updates_per_alpha=0)
    with pytest.raises(InputError, match="x0 must be finite"):
        hysteresis_sweep([0.1], x0=float("nan"))
    with pytest.raises(InputError, match="lacks column"):
        switch_points(pd.DataFrame({"alpha": [0.1]}))
    with pytest.raises(InputError, match="alpha must be finite"):
        fixed_points([0.0, np.inf])
