"""Whole sessions and studies: schema-valid tables, protocol, provenance, determinism."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.io import load_dataset, save_dataset, validate_dataset, validate_tables
from papa_analysis.simulate import Protocol, StudyConfig, simulate_session, simulate_study

SMALL = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=20))
TWO_BLOCKS = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=10))


def table_hashes(ds) -> dict[str, int]:
    """One number per table: the sum of pandas' row hashes (order-sensitive via the index)."""
    return {
        name: int(pd.util.hash_pandas_object(df, index=True).sum())
        for name, df in ds.tables().items()
    }


@pytest.fixture(scope="module")
def small_study():
    return simulate_study(
        n_hhi=1, n_deception=0, n_informed=1, random_state=11, config=SMALL, jobs=1
    )


def test_tables_satisfy_the_schema(small_study):
    assert validate_tables(small_study) == []
    assert small_study.meta.simulated is True
    assert len(small_study.trials) == 2 * 20
    assert set(small_study.frames["point"].unique()) == {"hand_A", "hand_B", "disc"}


def test_saved_dataset_validates_and_round_trips(small_study, tmp_path):
    out = save_dataset(small_study, tmp_path / "sim")
    assert validate_dataset(out) == []
    back = load_dataset(out)
    pd.testing.assert_frame_equal(back.trials, small_study.trials)
    assert back.meta.provenance == json.loads(json.dumps(small_study.meta.provenance))


def test_provenance_records_seed_design_and_parameters(small_study):
    prov = small_study.meta.provenance
    assert prov["seed"] == 11
    assert prov["design"]["counts"] == {"HHI": 1, "HAI-deception": 0, "HAI-informed": 1}
    assert prov["config"]["protocol"]["n_trials"] == 20
    assert set(prov["actors"]) == set(small_study.participants["participant_id"])
    assert prov["actors"]["inf01-papa"]["noise"]["drive_noise_sd"] == 0.0
    json.dumps(prov)  # JSON-ready


def test_conditions_and_participants(small_study):
    ds = small_study
    assert ds.sessions.set_index("session_id")["condition"].to_dict() == {
        "hhi01": "HHI",
        "inf01": "HAI-informed",
    }
    kinds = ds.participants.set_index("participant_id")["kind"].to_dict()
    assert kinds == {
        "hhi01-p1": "human",
        "hhi01-p2": "human",
        "inf01-p1": "human",
        "inf01-papa": "agent",
    }
    papa = ds.participants.set_index("participant_id").loc["inf01-papa"]
    assert pd.isna(papa["sex"]) and pd.isna(papa["age"])


def test_sides_switch_between_blocks_and_the_hai_human_starts_on_a():
    ds = simulate_session("inf07", "HAI-deception", random_state=3, config=TWO_BLOCKS)
    blocks = ds.blocks.set_index("block")
    assert blocks.loc[1, "actor_A"] == "inf07-p1" and blocks.loc[1, "actor_B"] == "inf07-papa"
    assert blocks.loc[2, "actor_A"] == "inf07-papa" and blocks.loc[2, "actor_B"] == "inf07-p1"
    assert ds.blocks["phase"].tolist() == ["experimental", "experimental"]


def test_practice_blocks_are_optional():
    cfg = StudyConfig(
        protocol=Protocol(n_blocks=1, n_trials=5, practice=True, practice_trials=(3, 5))
    )
    ds = simulate_session("s", "HHI", random_state=2, config=cfg)
    assert ds.blocks["phase"].tolist() == ["practice", "practice", "experimental"]
    first = ds.trials[ds.trials["block"] == 1]
    assert (first["color"] == "G").all() and first["disc_y"].nunique() == 1
    assert validate_tables(ds) == []


def test_generator_and_spawned_random_states_are_recorded_and_reproducible():
    kwargs = {"n_hhi": 1, "n_deception": 0, "n_informed": 0, "config": SMALL}
    from_generator = simulate_study(random_state=np.random.default_rng(3), **kwargs)
    again = simulate_study(random_state=np.random.default_rng(3), **kwargs)
    assert table_hashes(from_generator) == table_hashes(again)
    # the recorded seed (the root's entropy) simulates the same study again
    redo = simulate_study(random_state=from_generator.meta.provenance["seed"], **kwargs)
    assert table_hashes(redo) == table_hashes(from_generator)
    child = np.random.SeedSequence(4).spawn(2)[1]
    spawned = simulate_study(random_state=child, **kwargs)
    prov = spawned.meta.provenance
    assert (prov["seed"], prov["seed_spawn_key"]) == (4, [1])
    rebuilt = np.random.SeedSequence(prov["seed"], spawn_key=tuple(prov["seed_spawn_key"]))
    assert table_hashes(simulate_study(random_state=rebuilt, **kwargs)) == table_hashes(spawned)


def test_same_seed_gives_identical_tables_whatever_the_jobs():
    kwargs = {
        "n_hhi": 1,
        "n_deception": 1,
        "n_informed": 0,
        "random_state": 5,
        "config": TWO_BLOCKS,
    }
    one = simulate_study(jobs=1, **kwargs)
    again = simulate_study(jobs=1, **kwargs)
    two = simulate_study(jobs=2, **kwargs)
    assert table_hashes(one) == table_hashes(again) == table_hashes(two)
    other = simulate_study(jobs=1, **{**kwargs, "random_state": 6})
    assert table_hashes(other)["frames"] != table_hashes(one)["frames"]


def test_sessions_do_not_depend_on_the_rest_of_the_study():
    # a session's stream depends only on the study seed and its position in the design
    big = simulate_study(n_hhi=2, n_deception=0, n_informed=0, random_state=9, config=SMALL, jobs=1)
    small = simulate_study(
        n_hhi=1, n_deception=0, n_informed=0, random_state=9, config=SMALL, jobs=1
    )
    first = big.trials[big.trials["session_id"] == "hhi01"].reset_index(drop=True)
    pd.testing.assert_frame_equal(first, small.trials)


@pytest.mark.parametrize(
    ("kwargs", "match"),
    [
        ({"n_hhi": -1}, "number of HHI sessions must be an integer >= 0"),
        ({"n_hhi": 0, "n_deception": 0, "n_informed": 0}, "at least one session"),
        ({"random_state": -3}, "random_state: expected a non-negative int"),
        ({"random_state": 1.5}, "random_state: expected a non-negative int"),
        ({"jobs": 0}, "jobs must be >= 1"),
    ],
)
def test_bad_study_arguments(kwargs, match):
    args = {
        "n_hhi": 1,
        "n_deception": 0,
        "n_informed": 0,
        "random_state": 1,
        "config": SMALL,
        "jobs": 1,
    }
    with pytest.raises(InputError, match=match):
        simulate_study(**{**args, **kwargs})


def test_bad_session_and_config():
    with pytest.raises(InputError, match="unknown condition 'HRI'"):
        simulate_session("s", "HRI", random_state=1, config=SMALL)
    with pytest.raises(InputError, match="sigma_s_shift has unknown conditions"):
        StudyConfig(sigma_s_shift={"HAI": -0.1})
    with pytest.raises(InputError, match="protocol must be a Protocol"):
        StudyConfig(protocol={"n_trials": 5})
    with pytest.raises(InputError, match=r"sigma_s_shift\['HHI'\] must be a finite number"):
        StudyConfig(sigma_s_shift={"HHI": float("nan")})


def test_frames_are_tidy_and_ordered(small_study):
    f = small_study.frames
    assert list(f.columns) == [
        "session_id",
        "block",
        "trial",
        "time",
        "point",
        "x",
        "y",
        "z",
        "holder",
    ]
    keys = f[["session_id", "block", "trial", "point", "time"]]
    assert not keys.duplicated().any()
    grouped = f.groupby(["session_id", "block", "trial", "point"], observed=True)["time"]
    assert grouped.apply(lambda s: bool(np.all(np.diff(s.to_numpy()) > 0))).all()
    t = small_study.trials.set_index(["session_id", "block", "trial"])
    first = grouped.min()
    first = first.droplevel("point").groupby(level=[0, 1, 2]).min()
    assert (first >= t["appear_time"].reindex(first.index) - 1e-12).all()
