"""Model-based prediction of the study's decisions from equations (3)-(6).

Pick-up (paper, section 3.1): at each trial the drive of the actor on side A is equation (6),
``alpha = sigma ((d_A / R_A) delta_A - (d_B / R_B) delta_B)``, from the hands' distances to
the disc when it appeared, the arm lengths ``R`` and the height scalings
``delta = (height / height_ref) ** gamma`` (:class:`papa_analysis.model.params.DecisionParams`;
gamma = 1, delta proportional to height, by default). The
decision state is integrated by equation (5) for 100 Euler steps of 0.01 *from the state the
previous trial left* (reset to 0 at the start of a block), as the agent does, and side A is
predicted to pick up when the state ends positive. Side B's drive is the negative of A's, so
its state is the negative of A's and one state describes the pair.

Pass: the holder's drive is equation (4), ``alpha_s = (sigma_s - d_gs / R_s) delta_s``, with
``d_gs`` the distance from the holder's resting-hand location to the target; each actor
carries its own pass state from one of its pick-ups to the next within a block, and a
positive state predicts a pass.

The sequential integration (:func:`papa_analysis.model.sequences.integrate_sequences`) is one
numba-compiled loop shared with :mod:`papa_analysis.fit`, which also needs the derivatives
of each state.

References
----------
Lamb, M., et al. (2017). To pass or not to pass: Modeling the movement and affordance
dynamics of a pick and place task. Frontiers in Psychology 8, 1061.
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass
from typing import Any, Literal

import numpy as np
import pandas as pd

from papa_analysis.decisions.datasets import decision_table, require_measured
from papa_analysis.inputs import check_number, check_positive, require_columns
from papa_analysis.model.equations import pass_drive, pickup_drive
from papa_analysis.model.params import DecisionParams
from papa_analysis.model.sequences import (
    PASS,
    PICKUP,
    DecisionKind,
    carried_states,
    decision_kind,
)
from papa_analysis.paper_results import finding, proportion


def paper_pickup_accuracy() -> dict[str, float]:
    """The paper's per-pair accuracy of equation (6) (section 3.1), as proportions, and the
    number of pairs, from :mod:`papa_analysis.paper_results`.

    Examples
    --------
    >>> paper_pickup_accuracy()["max"]
    0.967
    """
    found = finding("model_pickup_accuracy")
    shares = {k: proportion(found[f"{k}_pct"]) for k in ("mean", "sd", "min", "max")}
    return {**shares, "n_pairs": float(found["n_pairs"])}


_PICKUP_NEEDS = (
    "session_id",
    "block",
    "trial",
    "pickup_side",
    "hand_disc_distance_A",
    "hand_disc_distance_B",
    "arm_length_A",
    "arm_length_B",
    "height_A",
    "height_B",
)
_PASS_NEEDS = (
    "session_id",
    "block",
    "trial",
    "holder_id",
    "holder_side",
    "holder_rest_target_distance",
    "arm_length_A",
    "arm_length_B",
    "passed",
)


def pickup_drives(
    table: pd.DataFrame,
    *,
    sigma: float = 2.8,
    delta_a: Any = None,
    delta_b: Any = None,
    height_ref_m: float = 1.70,
    height_exponent: float = 1.0,
) -> np.ndarray:
    """Equation (6) for the actor on side A, one value per row of a pick-up table.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`papa_analysis.decisions.datasets.pickup_decisions`.
    sigma : float
        ``sigma`` of equation (6).
    delta_a, delta_b : array-like, optional
        Height scalings of the two sides; default
        ``(height / height_ref_m) ** height_exponent``.
    height_ref_m : float
        Reference height of the default scaling (m).
    height_exponent : float
        ``gamma`` of the default scaling (1: proportional to height; 0: no scaling).

    Returns
    -------
    numpy.ndarray
        ``alpha_p,A``; NaN where a hand position is unknown.

    Raises
    ------
    InputError
        If a column is missing or an option is not a positive number.

    Examples
    --------
    >>> t = pd.DataFrame({"hand_disc_distance_A": [0.3], "hand_disc_distance_B": [0.6],
    ...                   "arm_length_A": [0.6], "arm_length_B": [0.6],
    ...                   "height_A": [1.7], "height_B": [1.7]})
    >>> pickup_drives(t).round(3).tolist()
    [-1.4]
    """
    require_columns(table, "table", _PICKUP_NEEDS[4:])
    require_measured(table, ["arm_length", "height"], "the pick-up drive (equation 6)")
    sigma = check_positive(sigma, "sigma")
    scaling = DecisionParams(
        height_ref_m=check_positive(height_ref_m, "height_ref_m"),
        pickup_height_exponent=check_number(height_exponent, "height_exponent"),
    )
    col = {c: table[c].to_numpy(dtype=float) for c in _PICKUP_NEEDS[4:]}
    da = scaling.pickup_delta(col["height_A"]) if delta_a is None else np.asarray(delta_a, float)
    db = scaling.pickup_delta(col["height_B"]) if delta_b is None else np.asarray(delta_b, float)
    return pickup_drive(
        col["hand_disc_distance_A"],
        col["arm_length_A"],
        da,
        col["hand_disc_distance_B"],
        col["arm_length_B"],
        db,
        sigma,
    )


def holder_reach(table: pd.DataFrame) -> np.ndarray:
    """The holder's arm length (reach ``R_s``) on each row of a pass table.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`papa_analysis.decisions.datasets.pass_decisions`.

    Returns
    -------
    numpy.ndarray
        ``arm_length_A`` where side A holds, else ``arm_length_B`` (m).

    Examples
    --------
    >>> t = pd.DataFrame({"holder_side": ["A", "B"], "arm_length_A": [0.5, 0.5],
    ...                   "arm_length_B": [0.6, 0.6]})
    >>> holder_reach(t).tolist()
    [0.5, 0.6]
    """
    require_measured(table, ["arm_length"], "the pass drive (equation 4)")
    a = table["holder_side"].astype(object).eq("A").to_numpy()
    return np.where(a, table["arm_length_A"].to_numpy(float), table["arm_length_B"].to_numpy(float))


def predict_pickups(
    table: pd.DataFrame,
    *,
    sigma: float = 2.8,
    params: DecisionParams | None = None,
) -> pd.DataFrame:
    """Predict who picks up each disc from equations (5)-(6), carrying the state.

    Parameters
    ----------
    table : pandas.DataFrame
        A pick-up table (:func:`~papa_analysis.decisions.datasets.pickup_decisions`); the
        state is carried in trial order within each block, whatever the row order.
    sigma : float
        ``sigma`` of equation (6) (the paper: 2.8).
    params : DecisionParams, optional
        Euler steps, step size and the height scaling
        ``delta = (height / height_ref) ** gamma`` (``height_ref_m``,
        ``pickup_height_exponent``).

    Returns
    -------
    pandas.DataFrame
        One row per trial: ``session_id, block, trial``, ``observed`` (pickup_side, missing
        if nobody picked up), ``alpha`` (equation 6 for side A; NaN if a hand is unknown),
        ``x`` (side A's state after the trial's integration), ``predicted`` (A if ``x > 0``
        else B; missing when the drive is unknown), ``correct`` (boolean, missing when
        either side is missing).

    Raises
    ------
    InputError
        If a column is missing or an option is invalid.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s", "s"], "block": [1, 1], "trial": [1, 2],
    ...     "pickup_side": ["A", "B"], "hand_disc_distance_A": [0.3, 0.9],
    ...     "hand_disc_distance_B": [0.9, 0.3], "arm_length_A": [0.6, 0.6],
    ...     "arm_length_B": [0.6, 0.6], "height_A": [1.7, 1.7], "height_B": [1.7, 1.7]})
    >>> predict_pickups(t)["predicted"].tolist()
    ['A', 'B']
    """
    require_columns(table, "table", _PICKUP_NEEDS)
    params = DecisionParams() if params is None else params
    alpha = pickup_drives(
        table,
        sigma=sigma,
        height_ref_m=params.height_ref_m,
        height_exponent=params.pickup_height_exponent,
    )
    return _prediction_frame(table, PICKUP, alpha, params)


def predict_passes(
    table: pd.DataFrame,
    *,
    sigma_s: float | None = None,
    delta_s: float | None = None,
    params: DecisionParams | None = None,
) -> pd.DataFrame:
    """Predict each pass decision from equations (3)-(4), carrying each actor's state.

    Parameters
    ----------
    table : pandas.DataFrame
        A pass table (:func:`~papa_analysis.decisions.datasets.pass_decisions`).
    sigma_s, delta_s : float, optional
        Parameters of equation (4); default ``params.sigma_s`` and ``params.delta_s`` (the
        paper gives no values: these are the package's documented assumptions).
    params : DecisionParams, optional
        Defaults for the above and the Euler steps.

    Returns
    -------
    pandas.DataFrame
        One row per pass decision, in the table's order: ``session_id, block, trial``,
        ``observed`` (bool passed), ``alpha`` (equation 4), ``x`` (the holder's pass state
        after the trial), ``predicted`` (``x > 0``), ``correct``.

    Raises
    ------
    InputError
        If a column is missing or an option is invalid.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"] * 2, "block": [1, 1], "trial": [1, 2],
    ...     "holder_id": ["p", "p"], "holder_side": ["A", "A"],
    ...     "holder_rest_target_distance": [0.9, 0.5], "arm_length_A": [0.56, 0.56],
    ...     "arm_length_B": [0.56, 0.56], "passed": [True, False]})
    >>> predict_passes(t)["predicted"].tolist()
    [True, False]
    """
    require_columns(table, "table", _PASS_NEEDS)
    params = DecisionParams() if params is None else params
    sigma_s = params.sigma_s if sigma_s is None else check_positive(sigma_s, "sigma_s")
    delta_s = params.delta_s if delta_s is None else check_positive(delta_s, "delta_s")
    alpha = pass_drive(
        table["holder_rest_target_distance"].to_numpy(dtype=float),
        holder_reach(table),
        sigma_s,
        delta_s,
    )
    return _prediction_frame(table, PASS, alpha, params)


def _prediction_frame(
    table: pd.DataFrame, kind: DecisionKind, alpha: np.ndarray, params: DecisionParams
) -> pd.DataFrame:
    x = carried_states(table, alpha, kind.sequence, params)
    predicted = kind.labels(x > 0, np.isfinite(alpha))
    observed = table[kind.label].astype(kind.choice_dtype).reset_index(drop=True)
    both = observed.notna() & predicted.notna()
    correct = pd.Series(pd.NA, index=observed.index, dtype="boolean")
    correct[both] = (observed[both].astype(object) == predicted[both].astype(object)).to_numpy()
    out = table[["session_id", "block", "trial"]].reset_index(drop=True).copy()
    out["observed"] = observed
    out["alpha"] = alpha
    out["x"] = x
    out["predicted"] = predicted
    out["correct"] = correct
    return out


def pair_accuracy(predictions: pd.DataFrame) -> pd.DataFrame:
    """Proportion of decisions predicted correctly in each session (pair).

    Parameters
    ----------
    predictions : pandas.DataFrame
        From :func:`predict_pickups` or :func:`predict_passes`.

    Returns
    -------
    pandas.DataFrame
        One row per session: ``session_id``, ``n`` (decisions with both an observation and
        a prediction), ``n_correct``, ``accuracy`` (NaN when ``n`` is 0).

    Raises
    ------
    InputError
        If a column is missing.

    Examples
    --------
    >>> p = pd.DataFrame({"session_id": ["s", "s"], "correct": [True, False]})
    >>> pair_accuracy(p)["accuracy"].tolist()
    [0.5]
    """
    require_columns(predictions, "predictions", ("session_id", "correct"))
    scored = predictions.assign(
        _n=predictions["correct"].notna().astype(int),
        _k=predictions["correct"].fillna(False).astype(bool).astype(int),
    )
    out = scored.groupby("session_id", sort=True, observed=True)[["_n", "_k"]].sum().reset_index()
    out = out.rename(columns={"_n": "n", "_k": "n_correct"})
    out["accuracy"] = out["n_correct"] / out["n"].where(out["n"] > 0)
    return out


def accuracy_summary(pairs: pd.DataFrame, *, paper: dict[str, float] | None = None) -> pd.DataFrame:
    """Mean, SD, min and max of the per-pair accuracies, beside the paper's figures.

    Parameters
    ----------
    pairs : pandas.DataFrame
        From :func:`pair_accuracy`.
    paper : dict, optional
        The paper's figures by statistic (default :func:`paper_pickup_accuracy`); pass an
        empty dict when there is none (the pass decision).

    Returns
    -------
    pandas.DataFrame
        One row per statistic (``mean``, ``sd`` — sample SD over pairs —, ``min``, ``max``,
        ``n_pairs``): ``statistic``, ``ours``, ``paper`` (NaN where the paper gives none).

    Raises
    ------
    InputError
        If ``pairs`` lacks an ``accuracy`` column.

    Examples
    --------
    >>> s = accuracy_summary(pd.DataFrame({"accuracy": [0.7, 0.9]}))
    >>> s.set_index("statistic").loc["mean"].round(2).tolist()
    [0.8, 0.78]
    """
    require_columns(pairs, "pairs", ("accuracy",))
    paper = paper_pickup_accuracy() if paper is None else paper
    acc = pairs["accuracy"].dropna().to_numpy(dtype=float)
    ours = {
        "mean": float(acc.mean()) if acc.size else math.nan,
        "sd": float(acc.std(ddof=1)) if acc.size > 1 else math.nan,
        "min": float(acc.min()) if acc.size else math.nan,
        "max": float(acc.max()) if acc.size else math.nan,
        "n_pairs": float(acc.size),
    }
    return pd.DataFrame(
        {
            "statistic": list(ours),
            "ours": list(ours.values()),
            "paper": [paper.get(k, math.nan) for k in ours],
        }
    )


@dataclass(frozen=True)
class ModelPrediction:
    """Outcome of :func:`model_prediction`.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which decision was predicted.
    predictions : pandas.DataFrame
        Per trial, as :func:`predict_pickups` / :func:`predict_passes`.
    pairs : pandas.DataFrame
        Per session, as :func:`pair_accuracy`.
    summary : pandas.DataFrame
        As :func:`accuracy_summary` (the paper's figures exist for the pick-up only).
    """

    decision: str
    predictions: pd.DataFrame
    pairs: pd.DataFrame
    summary: pd.DataFrame


def model_prediction(
    data: Any,
    decision: Literal["pickup", "pass"] = "pickup",
    *,
    conditions: Sequence[str] | None = ("HHI",),
    sigma: float = 2.8,
    sigma_s: float | None = None,
    delta_s: float | None = None,
    params: DecisionParams | None = None,
) -> ModelPrediction:
    """The paper's validation of the decision model: predict, score per pair, summarise.

    Parameters
    ----------
    data : papa_analysis.io.Dataset or pandas.DataFrame
        A dataset, or a decision table already built for ``decision``.
    decision : {"pickup", "pass"}
        Which decision.
    conditions : sequence of str, optional
        With a dataset: keep these conditions (default HHI, as the paper validated on the
        human pairs; None keeps all).
    sigma : float
        ``sigma`` of equation (6), for the pick-up.
    sigma_s, delta_s : float, optional
        Parameters of equation (4), for the pass (default from ``params``).
    params : DecisionParams, optional
        Euler steps, reference height and pass defaults.

    Returns
    -------
    ModelPrediction
        Per-trial predictions, per-pair accuracies and their summary beside the paper's.

    Raises
    ------
    InputError
        For an unknown decision or invalid data.

    References
    ----------
    The paper's section 3.1: 78 % (SD 12.2 %, 59-96.7 %) of pick-ups predicted, per pair.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> result = model_prediction(load_dataset("tests/data/example-dataset"), conditions=None)
    >>> result.pairs["session_id"].tolist()
    ['S01', 'S02']
    """
    kind = decision_kind(decision)
    table = (
        data
        if isinstance(data, pd.DataFrame)
        else decision_table(data, kind.name, conditions=conditions)
    )
    given = {"sigma": sigma, "sigma_s": sigma_s, "delta_s": delta_s}
    predict, paper = _PREDICTIONS[kind.name]
    predictions = predict(table, **{name: given[name] for name in kind.parameters}, params=params)
    pairs = pair_accuracy(predictions)
    return ModelPrediction(kind.name, predictions, pairs, accuracy_summary(pairs, paper=paper))


#: Each decision's predictor and the paper's accuracy figures to compare with (None: the
#: pick-up's, from :func:`paper_pickup_accuracy`; the paper gives none for the pass).
_PREDICTIONS: dict[str, tuple[Callable[..., pd.DataFrame], dict[str, float] | None]] = {
    PICKUP.name: (predict_pickups, None),
    PASS.name: (predict_passes, {}),
}
