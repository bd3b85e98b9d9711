"""fit_movement: recovery of simulated humans' movement gains and noise, determinism, inputs.

The study is small (three HHI pairs and one HAI session, one block of the paper's 150
trials) and is simulated and fitted once per module; the true parameters are the dataset's
provenance ``actors``. A block of 150 trials gives each person 22-56 clear-cut reaches to
the disc for the reaction delay: with 60 trials (12-18) the SD of the delays is off by
about 20 % from sampling alone (``benchmarks/bench_fit_movement.py``: median error 12 %,
bias +2 % over 42 people at 60 trials).
"""

from __future__ import annotations

import dataclasses
from dataclasses import fields

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, LeftOutWarning
from papa_analysis.fit import fit_movement, movement
from papa_analysis.fit.movement import COLUMNS, FIXED, GAINS, NOISE, PARAMETERS
from papa_analysis.fit.movement_paths import hand_movements
from papa_analysis.model.params import MovementParams
from papa_analysis.simulate import StudyConfig, simulate_study
from papa_analysis.simulate.actors import NoiseParams
from papa_analysis.simulate.protocol import Protocol


@pytest.fixture(scope="module")
def study():
    config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=150))
    return simulate_study(n_hhi=3, n_deception=0, n_informed=1, random_state=11, config=config)


@pytest.fixture(scope="module")
def fitted(study):
    return fit_movement(study, n_boot=20, random_state=3)


def _truth(study, pid: str, parameter: str) -> float:
    actor = study.meta.provenance["actors"][pid]
    for group in ("movement", "noise"):
        if parameter in actor[group]:
            return actor[group][parameter]
    return actor[parameter]


def _median_error(study, fitted, parameters) -> pd.Series:
    rows = fitted[fitted["parameter"].isin(parameters)]
    truth = [
        _truth(study, p, q) for p, q in zip(rows["participant_id"], rows["parameter"], strict=True)
    ]
    error = (rows["estimate"] / np.array(truth) - 1.0).abs()
    return error.groupby(rows["parameter"].to_numpy()).median()


def test_table_shape_and_names(study, fitted):
    assert list(fitted.columns) == list(COLUMNS)
    humans = study.participants.loc[study.participants["kind"] == "human", "participant_id"]
    assert sorted(fitted["participant_id"].unique()) == sorted(humans)  # PAPA is not fitted
    allowed = {f.name for f in fields(MovementParams)} | {f.name for f in fields(NoiseParams)}
    allowed.add("reaction_delay_s")
    assert set(fitted["parameter"]) == set(PARAMETERS) <= allowed
    fixed = fitted[~fitted["fitted"]]
    assert set(fixed["parameter"]) == set(FIXED)
    assert fixed["ci_low"].isna().all() and (fixed["estimate"] == 0.4).all()
    free = fitted[fitted["fitted"]]
    assert (free["n_boot"] > 0).all() and (free["n_segments"] >= 10).all()
    assert (free["ci_low"] <= free["ci_high"]).all()


def test_gains_recovered_within_10_percent(study, fitted):
    error = _median_error(study, fitted, GAINS)
    assert (error <= 0.10).all(), error.to_dict()


def test_noise_and_delay_recovered(study, fitted):
    error = _median_error(study, fitted, NOISE)
    assert (error <= 0.20).all(), error.to_dict()
    assert _median_error(study, fitted, ["reaction_delay_s"]).iat[0] <= 0.10


def test_intervals_cover_most_true_gains(study, fitted):
    rows = fitted[fitted["parameter"].isin(GAINS + NOISE)]
    truth = np.array(
        [
            _truth(study, p, q)
            for p, q in zip(rows["participant_id"], rows["parameter"], strict=True)
        ]
    )
    inside = (rows["ci_low"].to_numpy() <= truth) & (truth <= rows["ci_high"].to_numpy())
    assert inside.mean() >= 0.6


def test_deterministic_whatever_the_jobs(study):
    one = ["hhi01-p1", "hhi02-p2"]
    a = fit_movement(study, participants=one, n_boot=5, random_state=7)
    b = fit_movement(study, participants=one, n_boot=5, random_state=7, jobs=2)
    pd.testing.assert_frame_equal(a, b)
    c = fit_movement(study, participants=one, n_boot=5, random_state=8)
    assert not np.allclose(a["ci_low"].fillna(0), c["ci_low"].fillna(0))


def test_continuous_time_gains_are_the_euler_ones_stretched(study, fitted):
    cont = fit_movement(study, n_boot=0, update_rate_hz=None)
    euler = fitted.set_index(["participant_id", "parameter"])["estimate"]
    cont = cont.set_index(["participant_id", "parameter"])["estimate"]
    ratio = (euler / cont).groupby(level="parameter").median()
    stretch = 1 + cont.xs("b_g", level="parameter").median() / 80.0 / 2.0
    # the simulator's semi-implicit Euler step acts like a continuous damping b / (1 - b dt/2)
    # and stiffness k / (1 - b dt/2) (about 8 % more for b = 12 at 80 Hz); per person the two
    # fits also differ in the movements the speed fit keeps, so this holds for the medians
    for name in ("b_g", "k_g"):
        assert ratio[name] == pytest.approx(1 / stretch, abs=0.015), (name, ratio[name])
    # the speed's Euler gains also undo the step's lead of the drive by dt/2: lower still
    for name in ("b_v", "k_v"):
        assert 1 / stretch - 0.05 < ratio[name] < 1 / stretch - 0.01, (name, ratio[name])
    assert ratio["v_max_mps"] == pytest.approx(1.0, abs=0.02)
    assert np.isnan(fit_movement(study, participants=["hhi01-p1"], n_boot=0)["ci_low"]).all()


def test_goals_of_movements(study):
    moves = hand_movements(study, ["hhi01-p1"], 0.02)
    table = moves.table
    assert set(table["goal_kind"]) == {"disc", "target", "arrival"}
    # a placement's goal puts the disc on its target: the hand stopped within the arrival
    # tolerance of it (the model's stopping rule)
    gaps = []
    for r in np.flatnonzero((table["goal_kind"] == "target").to_numpy()):
        _, x, y = moves.samples(int(r))
        gaps.append(np.hypot(x[-1] - table["goal_x"].iat[r], y[-1] - table["goal_y"].iat[r]))
    assert len(gaps) >= 10 and max(gaps) <= 0.02 + 1e-9
    to_disc = table[table["goal_kind"] == "disc"]
    trials = study.trials
    goals = list(zip(to_disc["goal_x"].round(6), to_disc["goal_y"].round(6), strict=True))
    # a pick-up's disc lies where it appeared, a receive's where the coactor released it
    appeared = set(zip(trials["disc_x"].round(6), trials["disc_y"].round(6), strict=True))
    released = set(zip(trials["release_x"].round(6), trials["release_y"].round(6), strict=True))
    assert set(goals) <= appeared | released
    # a reach to a disc that appeared while the hand stood still starts after its appearance
    # (in the other reaches the hand was still returning to rest when the disc appeared)
    pickups = to_disc[[g in appeared for g in goals]]
    timed = pickups["event_time"].notna()
    assert timed.sum() >= 10
    assert (pickups.loc[timed, "event_time"] <= pickups.loc[timed, "t_start"] + 0.03).all()


def test_too_few_movements_are_left_out_with_a_warning():
    config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=4))
    tiny = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=2, config=config)
    with pytest.warns(LeftOutWarning, match="fewer than 10 usable movements"):
        fit = fit_movement(tiny, n_boot=2, random_state=0)
    assert "reaction_delay_s" not in set(fit["parameter"])


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"participants": ["nobody"]}, "participants \\['nobody'\\] are not in"),
        ({"participants": "hhi01-p1"}, "must be a list of participant ids"),
        ({"ci_level": 1.0}, "ci_level must be a number in \\(0, 1\\)"),
        ({"n_boot": -1}, "n_boot"),
        ({"update_rate_hz": 0}, "update_rate_hz"),
    ],
)
def test_bad_options_are_named(study, kwargs, message):
    with pytest.raises(InputError, match=message):
        fit_movement(study, **kwargs)


def test_not_a_dataset():
    with pytest.raises(InputError, match=r"fit_movement: dataset: expected a papa_analysis\.io"):
        fit_movement(pd.DataFrame())


def test_close_calls_would_inflate_the_reaction_delays(study, fitted, monkeypatch):
    # with every timed reach (also those where both hands were about as near the disc, and
    # the decision's own time adds to the reaction) the delays come out later and wider
    monkeypatch.setattr(movement, "CLEAR_ADVANTAGE", -np.inf)
    every = fit_movement(study, n_boot=0)
    names = ["reaction_delay_s", "reaction_delay_sd_s"]
    clear = fitted[fitted["parameter"].isin(names)].set_index(["participant_id", "parameter"])
    every = every[every["parameter"].isin(names)].set_index(["participant_id", "parameter"])
    assert (every["n_segments"] > clear["n_segments"]).all()
    shift = (every["estimate"] / clear["estimate"]).groupby(level="parameter").median()
    assert shift["reaction_delay_s"] > 1.02 and shift["reaction_delay_sd_s"] > 1.3, shift


def test_trials_without_logged_events_give_the_same_fit():
    # the events (and the colours and appearance times the movements need) then come from
    # the frames and the trials' own columns
    config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=40))
    ds = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=3, config=config)
    base = ["session_id", "block", "trial", "color", "appear_time", "disc_x", "disc_y"]
    bare = dataclasses.replace(ds, trials=ds.trials[base].copy())
    assert set(hand_movements(bare, ["hhi01-p1"], 0.02).table["goal_kind"]) == {
        "disc",
        "target",
        "arrival",
    }
    pd.testing.assert_frame_equal(fit_movement(bare, n_boot=0), fit_movement(ds, n_boot=0))
