"""Signatures per pair and per actor and block."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError, LeftOutWarning
from papa_analysis.heatmaps.histogram import trajectory_histogram
from papa_analysis.heatmaps.signatures import Signatures, dataset_signatures, signatures
from papa_analysis.io.dataset import Dataset, DatasetMeta


def study() -> Dataset:
    """Two sessions, a practice block and two experimental blocks with sides switched."""
    participants = pd.DataFrame(
        {"participant_id": ["P1", "P2", "P3", "PAPA"], "kind": ["human"] * 3 + ["agent"]}
    )
    sessions = pd.DataFrame({"session_id": ["S1", "S2"], "condition": ["HHI", "HAI-informed"]})
    blocks = pd.DataFrame(
        {
            "session_id": ["S1", "S1", "S1", "S2", "S2"],
            "block": [1, 2, 3, 1, 2],
            "phase": ["practice", "experimental", "experimental", "experimental", "experimental"],
            "actor_A": ["P1", "P1", "P2", "P3", "PAPA"],
            "actor_B": ["P2", "P2", "P1", "PAPA", "P3"],
        }
    )
    rng = np.random.default_rng(0)
    parts = []
    for (session, block), n in zip(
        blocks[["session_id", "block"]].itertuples(index=False), [5, 40, 30, 20, 25], strict=True
    ):
        for point, y_range in (("hand_A", (0.0, 0.4)), ("hand_B", (0.5, 0.89))):
            parts.append(
                pd.DataFrame(
                    {
                        "session_id": session,
                        "block": block,
                        "trial": 1,
                        "time": np.arange(n) / 70,
                        "point": point,
                        "x": rng.uniform(0, 1.65, n),
                        "y": rng.uniform(*y_range, n),
                    }
                )
            )
    frames = pd.concat(parts, ignore_index=True)
    frames.loc[[3, 50, 51], "x"] = np.nan  # drop-outs in S1 block 1 (practice) and block 2
    frames.loc[[60], "y"] = 2.0  # outside the table, S1 block 2 hand_B
    disc = frames.iloc[:4].assign(point="disc")
    frames = pd.concat([frames, disc], ignore_index=True)
    return Dataset(participants, sessions, blocks, pd.DataFrame(), frames, DatasetMeta(name="t"))


def test_pair_signatures_count_both_hands_of_each_experimental_block():
    ds = study()
    s = dataset_signatures(ds, bins=(10, 8))
    assert s.counts.shape == (4, 10, 8)
    assert s.index[["session_id", "block", "unit", "condition"]].to_numpy().tolist() == [
        ["S1", 2, "S1", "HHI"],
        ["S1", 3, "S1", "HHI"],
        ["S2", 1, "S2", "HAI-informed"],
        ["S2", 2, "S2", "HAI-informed"],
    ]
    for i, row in s.index.iterrows():
        block = ds.frames[(ds.frames.session_id == row.session_id) & (ds.frames.block == row.block)]
        reference = trajectory_histogram(block, bins=(10, 8))
        assert np.array_equal(s.counts[i], reference.counts)
        assert (row.n_counted, row.n_nan, row.n_outside) == (
            reference.n_counted,
            reference.n_nan,
            reference.n_outside,
        )
    assert s.index.loc[0, ["n_counted", "n_nan", "n_outside"]].tolist() == [77, 2, 1]


def test_actor_signatures_follow_the_actor_across_sides():
    ds = study()
    s = dataset_signatures(ds, level="actor", bins=(10, 8))
    index = s.index
    assert len(index) == 8 and (index["level"] == "actor").all()
    p1 = index[index["participant_id"] == "P1"]
    assert p1["side"].tolist() == ["A", "B"] and p1["unit"].unique().tolist() == ["S1/P1"]
    assert p1["points"].tolist() == ["hand_A", "hand_B"]
    for i, row in index.iterrows():
        rows = ds.frames[(ds.frames.session_id == row.session_id) & (ds.frames.block == row.block)]
        reference = trajectory_histogram(rows, bins=(10, 8), points=(f"hand_{row.side}",))
        assert np.array_equal(s.counts[i], reference.counts)
    groups = index.groupby("agent_group")["unit"].unique().map(sorted).to_dict()
    assert groups == {
        "agent in HAI": ["S2/PAPA"],
        "human in HAI": ["S2/P3"],
        "human in HHI": ["S1/P1", "S1/P2"],
    }


def test_signatures_without_optional_tables_and_with_all_phases():
    ds = study()
    s = signatures(ds.frames, ds.blocks, level="actor", bins=(4, 4), phases=None)
    assert len(s) == 10
    assert not {"condition", "kind", "agent_group"} & set(s.index.columns)
    with pytest.warns(LeftOutWarning, match=r"1 session\(s\) left out \(no practice block\): S2"):
        only_practice = signatures(ds.frames, ds.blocks, bins=(4, 4), phases="practice")
    assert only_practice.index["block"].tolist() == [1]
    assert only_practice.index.loc[0, ["n_counted", "n_nan"]].tolist() == [9, 1]


def test_a_block_without_frames_has_an_empty_signature():
    ds = study()
    frames = ds.frames[~((ds.frames.session_id == "S2") & (ds.frames.block == 2))]
    s = signatures(frames, ds.blocks, bins=(4, 4))
    assert s.index.loc[3, "n_counted"] == 0 and s.counts[3].sum() == 0
    with pytest.warns(
        LeftOutWarning, match=r"1 unit\(s\) left out \(no sample counted\): S2 block 2"
    ):
        kept = s.without_empty()
    assert len(kept) == len(s) - 1 and (kept.counts.sum(axis=(1, 2)) > 0).all()


def test_histogram_view_of_one_signature():
    s = dataset_signatures(study(), level="actor", bins=(6, 5))
    h = s.histogram(1)
    assert np.array_equal(h.counts, s.counts[1]) and h.points == ("hand_B",)
    assert h.n_outside == 1 and s.cell_size == h.cell_size


@pytest.mark.parametrize(
    ("change", "message"),
    [
        ({"level": "team"}, "level: expected one of"),
        ({"phases": ("warm-up",)}, r"no block has phase in \['warm-up'\]"),
        ({"bins": (0, 3)}, "nx must be a positive integer"),
    ],
)
def test_bad_arguments_raise_input_error(change, message):
    ds = study()
    with pytest.raises(InputError, match=message):
        signatures(ds.frames, ds.blocks, **change)


def test_bad_tables_raise_input_error():
    ds = study()
    with pytest.raises(InputError, match=r"blocks lacks column\(s\) \['actor_B'\]"):
        signatures(ds.frames, ds.blocks.drop(columns="actor_B"))
    doubled = pd.concat([ds.blocks, ds.blocks.iloc[[1]]], ignore_index=True)
    with pytest.raises(InputError, match=r"blocks: duplicate \['session_id', 'block'\] in rows"):
        signatures(ds.frames, doubled)
    with pytest.raises(InputError, match=r"frames lacks column\(s\) \['block'\]"):
        signatures(ds.frames.drop(columns="block"), ds.blocks)
    with pytest.raises(InputError, match=r"sessions lacks column\(s\) \['condition'\]"):
        signatures(ds.frames, ds.blocks, sessions=ds.sessions[["session_id"]])
    twice = pd.concat([ds.participants, ds.participants.iloc[[0]]], ignore_index=True)
    with pytest.raises(InputError, match=r"participants: duplicate \['participant_id'\]"):
        signatures(ds.frames, ds.blocks, level="actor", participants=twice)


def test_signatures_object_checks_its_stack():
    with pytest.raises(InputError, match=r"counts must have shape \(len\(index\), nx, ny\)"):
        Signatures(pd.DataFrame({"unit": ["a", "b"]}), np.zeros((1, 2, 2)), [0, 1, 2], [0, 1, 2])
