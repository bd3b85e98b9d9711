"""Model-based prediction of pick-ups (equations 5-6) and passes (3-4), state carried."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions.model_prediction import (
    accuracy_summary,
    model_prediction,
    pair_accuracy,
    paper_pickup_accuracy,
    pickup_drives,
    predict_passes,
    predict_pickups,
)
from papa_analysis.errors import InputError
from papa_analysis.io import load_dataset
from papa_analysis.model import integrate_decision
from papa_analysis.model.params import DecisionParams
from tests.conftest import EXAMPLE


def _pickup_table() -> pd.DataFrame:
    return pd.DataFrame(
        {
            "session_id": ["s"] * 4,
            "block": [1, 1, 1, 2],
            "trial": [1, 2, 3, 1],
            "pickup_side": ["A", "A", None, "B"],
            "hand_disc_distance_A": [0.4, 0.7, 0.7, 0.9],
            "hand_disc_distance_B": [0.9, 0.65, 0.7, 0.4],
            "arm_length_A": [0.60] * 4,
            "arm_length_B": [0.55] * 4,
            "height_A": [1.80] * 4,
            "height_B": [1.60] * 4,
        }
    )


def test_pickup_drive_is_equation_6():
    t = _pickup_table()
    expected = 2.8 * (0.4 / 0.60 * (1.80 / 1.70) - 0.9 / 0.55 * (1.60 / 1.70))
    assert pickup_drives(t)[0] == pytest.approx(expected)
    assert pickup_drives(t, sigma=1.0, height_ref_m=1.0)[0] == pytest.approx(
        0.4 / 0.60 * 1.80 - 0.9 / 0.55 * 1.60
    )
    with pytest.raises(InputError, match="sigma"):
        pickup_drives(t, sigma=-1)
    # gamma = 0: distances in arm lengths only, no height scaling
    assert pickup_drives(t, height_exponent=0)[0] == pytest.approx(2.8 * (0.4 / 0.60 - 0.9 / 0.55))
    with pytest.raises(InputError, match="height_exponent must be a finite number, got nan"):
        pickup_drives(t, height_exponent=float("nan"))


def test_predict_pickups_reads_the_height_exponent():
    t = _pickup_table()
    flat = predict_pickups(t, params=DecisionParams(pickup_height_exponent=0))
    assert flat["alpha"].to_numpy() == pytest.approx(pickup_drives(t, height_exponent=0))


def test_predict_pickups_carries_the_state_per_block():
    t = _pickup_table()
    out = predict_pickups(t)
    alpha = pickup_drives(t)
    x1 = float(integrate_decision(0.0, alpha[0]))
    x2 = float(integrate_decision(x1, alpha[1]))
    assert out["x"].tolist()[:2] == pytest.approx([x1, x2])
    assert out["x"].iloc[3] == pytest.approx(float(integrate_decision(0.0, alpha[3])))
    assert out["predicted"].tolist() == ["A", "A", "A", "B"]
    assert out["correct"].tolist()[:2] == [True, True]
    assert pd.isna(out["correct"].iloc[2])  # nobody picked up: not scored
    # Shuffled rows give the same per-trial result.
    shuffled = predict_pickups(t.iloc[[3, 1, 0, 2]])
    assert shuffled.set_index(["block", "trial"])["x"].sort_index().tolist() == pytest.approx(
        out.set_index(["block", "trial"])["x"].sort_index().tolist()
    )


def test_predict_passes_per_holder():
    t = pd.DataFrame(
        {
            "session_id": ["s"] * 4,
            "block": [1] * 4,
            "trial": [1, 2, 3, 4],
            "holder_id": ["p", "q", "p", "q"],
            "holder_side": ["A", "B", "A", "B"],
            "holder_rest_target_distance": [0.9, 0.68, 0.80, 0.9],
            "arm_length_A": [0.56] * 4,
            "arm_length_B": [0.60] * 4,
            "passed": [True, False, True, True],
        }
    )
    params = DecisionParams()
    out = predict_passes(t, params=params)
    alpha = (
        params.sigma_s - np.array([0.9 / 0.56, 0.68 / 0.60, 0.80 / 0.56, 0.9 / 0.60])
    ) * params.delta_s
    assert out["alpha"].to_numpy() == pytest.approx(alpha)
    xp1 = float(integrate_decision(0.0, alpha[0]))
    assert out["x"].iloc[2] == pytest.approx(float(integrate_decision(xp1, alpha[2])))
    xq1 = float(integrate_decision(0.0, alpha[1]))
    assert out["x"].iloc[3] == pytest.approx(float(integrate_decision(xq1, alpha[3])))
    assert out["predicted"].tolist() == list(out["x"] > 0)
    custom = predict_passes(t, sigma_s=2.0, delta_s=1.0)
    assert custom["alpha"].iloc[0] == pytest.approx(2.0 - 0.9 / 0.56)
    with pytest.raises(InputError, match="delta_s"):
        predict_passes(t, delta_s=0)
    with pytest.raises(InputError, match="lacks column"):
        predict_passes(t.drop(columns=["holder_id"]))


def test_pair_accuracy_and_summary():
    predictions = pd.DataFrame(
        {
            "session_id": ["s1"] * 4 + ["s2"] * 3 + ["s3"] * 2,
            "correct": pd.array(
                [True, True, False, pd.NA, True, True, True, False, False], dtype="boolean"
            ),
        }
    )
    pairs = pair_accuracy(predictions)
    assert pairs["n"].tolist() == [3, 3, 2]
    assert pairs["accuracy"].tolist() == pytest.approx([2 / 3, 1.0, 0.0])
    summary = accuracy_summary(pairs).set_index("statistic")
    acc = np.array([2 / 3, 1.0, 0.0])
    assert summary.loc["mean", "ours"] == pytest.approx(acc.mean())
    assert summary.loc["sd", "ours"] == pytest.approx(acc.std(ddof=1))
    assert summary.loc["min", "ours"] == 0.0 and summary.loc["max", "ours"] == 1.0
    # Paper, section 3.1: 78 % (SD 12.2 %, min 59 %, max 96.7 %) over the 10 HHI pairs.
    assert summary["paper"].tolist() == [0.78, 0.122, 0.59, 0.967, 10.0]
    assert paper_pickup_accuracy() == {
        "mean": 0.78,
        "sd": 0.122,
        "min": 0.59,
        "max": 0.967,
        "n_pairs": 10.0,
    }
    empty = accuracy_summary(pairs, paper={})
    assert empty["paper"].isna().all()
    with pytest.raises(InputError, match="accuracy"):
        accuracy_summary(pd.DataFrame({"x": [1]}))
    with pytest.raises(InputError, match="correct"):
        pair_accuracy(pd.DataFrame({"session_id": ["s"]}))


def test_model_prediction_on_a_dataset():
    ds = load_dataset(EXAMPLE)
    result = model_prediction(ds, conditions=None)
    assert result.pairs["n"].tolist() == [6, 6]
    assert set(result.summary["statistic"]) == {"mean", "sd", "min", "max", "n_pairs"}
    passes = model_prediction(ds, "pass", conditions=None)
    assert len(passes.predictions) == 12
    hhi = model_prediction(ds)  # default: HHI pairs only, as the paper
    assert hhi.pairs["session_id"].tolist() == ["S01"]
    table = result.predictions
    with pytest.raises(InputError, match="decision"):
        model_prediction(ds, "drop")
    with pytest.raises(InputError, match="lacks column"):
        model_prediction(pd.DataFrame({"session_id": ["s"]}))
    with pytest.raises(InputError, match="expected a pandas DataFrame"):
        predict_pickups([1, 2, 3])
    assert math.isfinite(table["alpha"].iloc[0])
