"""The decision system integrated along sequences of trials, and the two decision kinds."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.model import hysteresis_sweep, integrate_decision
from papa_analysis.model.params import DecisionParams
from papa_analysis.model.sequences import (
    PASS,
    PICKUP,
    carried_states,
    decision_kind,
    integrate_sequences,
    sequence_order,
    sequence_starts,
)


def test_decision_kinds():
    assert decision_kind("pickup") is PICKUP and decision_kind(PASS) is PASS
    assert PICKUP.sequence == ("session_id", "block") and PASS.actor == "holder_id"
    with pytest.raises(InputError, match=r"^decision: expected 'pickup' or 'pass', got 'drop'$"):
        decision_kind("drop")


def test_one_trial_is_the_models_integration():
    # Reference: papa_analysis.model.integrate_decision (100 Euler steps of 0.01 from x0).
    alpha = np.array([-0.6, 0.1, 0.3, 1.2])
    x = integrate_sequences(alpha, np.ones(4, dtype=bool))
    assert x == pytest.approx(integrate_decision(np.zeros(4), alpha))


def test_state_is_carried_within_a_sequence():
    alpha = np.array([-1.0, 0.2, 0.2, 0.2, -0.3])
    start = np.array([True, False, False, True, False])
    x = integrate_sequences(alpha, start)
    expected = []
    state = 0.0
    for a, s in zip(alpha, start, strict=True):
        state = float(integrate_decision(0.0 if s else state, a))
        expected.append(state)
    assert x == pytest.approx(expected)
    assert x[1] > 0 and x[2] > 0  # a weak opposite drive does not flip it: hysteresis
    assert x[3] < 0  # a new sequence starts from 0


def test_matches_the_models_hysteresis_sweep():
    # Reference: papa_analysis.model.hysteresis_sweep, one update per drive value.
    up = np.linspace(-0.6, 0.6, 25)
    alphas = np.concatenate([up, up[::-1]])
    sweep = hysteresis_sweep(alphas, x0=0.0)
    start = np.zeros(alphas.size, dtype=bool)
    start[0] = True
    assert integrate_sequences(alphas, start) == pytest.approx(sweep["x"].to_numpy())


def test_unknown_drive_keeps_the_state():
    x = integrate_sequences(np.array([-1.0, np.nan, 0.0]), np.array([True, False, False]))
    assert x[1] == x[0]
    assert x[2] == pytest.approx(float(integrate_decision(x[0], 0.0)))


def test_candidates_and_derivatives():
    alpha = np.array([[-0.5, 0.2, 0.4], [0.3, -0.1, 0.0]])
    start = np.array([True, False, False])
    x, d_prev, d_alpha = integrate_sequences(alpha, start, gradient=True)
    for c in range(2):
        assert x[c] == pytest.approx(integrate_sequences(alpha[c], start))
    h = 1e-6
    for t in range(3):
        bumped = alpha[0].copy()
        bumped[t] += h
        fd = (integrate_sequences(bumped, start)[t] - x[0, t]) / h
        assert d_alpha[0, t] == pytest.approx(fd, rel=1e-4)
    # dx_t/dx_{t-1}: perturb the previous state through the first trial's drive.
    x0 = float(x[0, 0])
    fd_prev = (float(integrate_decision(x0 + h, 0.2)) - float(integrate_decision(x0, 0.2))) / h
    assert d_prev[0, 1] == pytest.approx(fd_prev, rel=1e-4)


def test_integration_options_are_checked():
    with pytest.raises(InputError, match="do not match"):
        integrate_sequences(np.zeros(3), np.zeros(2, dtype=bool))
    with pytest.raises(InputError, match="finite or NaN"):
        integrate_sequences(np.array([np.inf]), np.array([True]))
    with pytest.raises(InputError, match="n_steps"):
        integrate_sequences(np.zeros(1), np.array([True]), n_steps=0)
    with pytest.raises(InputError, match="step"):
        integrate_sequences(np.zeros(1), np.array([True]), step=-0.01)


def test_sequence_helpers():
    assert sequence_starts(pd.DataFrame({"s": ["a", "a", "b"], "b": [1, 2, 2]})).tolist() == [
        True,
        True,
        True,
    ]
    assert sequence_starts(pd.DataFrame({"s": []})).tolist() == []
    order, start = sequence_order(pd.DataFrame({"s": ["b", "a", "a"], "trial": [1, 2, 1]}), ["s"])
    assert order.tolist() == [2, 1, 0]
    assert start.tolist() == [True, False, True]


def test_carried_states_follows_keys():
    t = pd.DataFrame({"k": ["a", "b", "a"], "trial": [1, 1, 2]})
    x = carried_states(t, np.array([-1.0, 0.5, 0.2]), ["k"], DecisionParams())
    assert x[2] > 0  # continues sequence "a" from trial 1
    assert x[1] < 0
