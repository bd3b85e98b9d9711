"""BIDS motion export and import (papa_analysis.importers.bids)."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.importers import export_bids, import_bids, read_bids_frames
from papa_analysis.io import load_dataset
from tests.conftest import EXAMPLE
from tests.events.synthetic import synthetic_dataset

FRAME_KEYS = ["session_id", "block", "trial", "point", "time"]


def _plain(frames: pd.DataFrame) -> pd.DataFrame:
    out = frames.astype({"session_id": str, "point": str, "block": "int64", "trial": "int64"})
    out["holder"] = out["holder"].astype(object).where(out["holder"].notna(), None)
    cols = ["session_id", "block", "trial", "time", "point", "x", "y", "z", "holder"]
    return out.sort_values(FRAME_KEYS).reset_index(drop=True)[cols]


@pytest.fixture(scope="module")
def synthetic():
    # jittered (uneven) sampling, tracker noise, NaN-free but full-precision floats
    return synthetic_dataset(4, seed=2)


@pytest.mark.parametrize("which", ["example", "synthetic"])
def test_round_trip_preserves_frames_exactly(which, synthetic, tmp_path):
    ds = load_dataset(EXAMPLE) if which == "example" else synthetic
    frames = ds.frames.copy()
    frames.loc[frames.index[::97], "x"] = np.nan  # drop-outs survive as n/a
    ds = ds.with_tables(frames=frames)
    back = import_bids(export_bids(ds, tmp_path / "bids"))
    pd.testing.assert_frame_equal(_plain(back.frames), _plain(ds.frames), check_exact=True)
    for name in ("participants", "sessions", "blocks", "trials"):
        original = ds.tables()[name].reset_index(drop=True)
        pd.testing.assert_frame_equal(
            back.tables()[name][original.columns],
            original,
            check_dtype=False,
            check_categorical=False,
        )
    assert back.meta == ds.meta


def test_layout_follows_bids_motion(synthetic, tmp_path):
    root = export_bids(synthetic, tmp_path / "bids", task="pickplace", tracksys="vr")
    stem = root / "sub-S01" / "motion" / "sub-S01_task-pickplace_tracksys-vr_run-1"
    description = json.loads((root / "dataset_description.json").read_text())
    assert description["BIDSVersion"] == "1.9.0" and description["DatasetType"] == "raw"
    sidecar = json.loads(stem.with_name(stem.name + "_motion.json").read_text())
    # REQUIRED by BIDS 1.9 motion: TaskName, TrackingSystemName, SamplingFrequency
    assert sidecar["TaskName"] == "pickplace" and sidecar["TrackingSystemName"] == "vr"
    assert sidecar["SamplingFrequency"] == 70.0
    assert sidecar["POSChannelCount"] == 9 and sidecar["LATENCYChannelCount"] == 1
    channels = pd.read_csv(stem.with_name(stem.name + "_channels.tsv"), sep="\t")
    assert channels.columns[:5].tolist() == ["name", "component", "type", "tracked_point", "units"]
    assert channels["type"].tolist()[:3] == ["LATENCY", "MISC", "POS"]
    first = stem.with_name(stem.name + "_motion.tsv").read_text().splitlines()[0].split("\t")
    assert len(first) == len(channels)  # no header row: the first line is data
    float(first[0])
    latency = pd.read_csv(stem.with_name(stem.name + "_motion.tsv"), sep="\t", header=None)[0]
    steps = np.diff(latency.to_numpy())
    assert steps.min() < steps.max() * 0.7  # uneven sampling kept in the LATENCY channel
    assert (root / ".bidsignore").read_text() == "papa/\n"
    participants = pd.read_csv(root / "participants.tsv", sep="\t")
    assert participants["participant_id"].tolist() == ["sub-S01"]


def test_third_party_recording_without_latency(tmp_path):
    folder = tmp_path / "sub-01" / "ses-a" / "motion"
    folder.mkdir(parents=True)
    stem = folder / "sub-01_ses-a_task-reach_tracksys-optical_run-2"
    pd.DataFrame(
        {
            "name": ["rh_x", "rh_y", "rh_z", "other_x"],
            "component": ["x", "y", "z", "x"],
            "type": ["POS", "POS", "POS", "POS"],
            "tracked_point": ["RightHand", "RightHand", "RightHand", "Other"],
            "units": ["mm", "mm", "mm", "mm"],
        }
    ).to_csv(f"{stem}_channels.tsv", sep="\t", index=False)
    np.savetxt(f"{stem}_motion.tsv", [[100, 200, 30, 1], [110, 205, 31, 2]], delimiter="\t")
    (folder / f"{stem.name}_motion.json").write_text(
        json.dumps({"SamplingFrequency": 100, "TaskName": "reach", "TrackingSystemName": "o"})
    )
    frames = read_bids_frames(tmp_path, points={"RightHand": "hand_A"})
    assert frames["session_id"].unique().tolist() == ["01-a"] and frames["block"].eq(2).all()
    assert frames["time"].tolist() == [0.0, 0.01]
    np.testing.assert_allclose(frames[["x", "y", "z"]], [[0.1, 0.2, 0.03], [0.11, 0.205, 0.031]])
    with pytest.raises(
        InputError, match=r"tracked point 'RightHand' maps to 'RightHand', not a frames point name"
    ):
        read_bids_frames(tmp_path)
    with pytest.raises(
        InputError, match=r"no papa/meta\.json, so this is not a papa-analysis BIDS export"
    ):
        import_bids(tmp_path)
    (folder / f"{stem.name}_motion.json").write_text(json.dumps({"TaskName": "reach"}))
    with pytest.raises(
        InputError, match="SamplingFrequency must be a positive number when there is no LATENCY"
    ):
        read_bids_frames(tmp_path, points={"RightHand": "hand_A"})


def test_malformed_recordings(synthetic, tmp_path):
    root = export_bids(synthetic, tmp_path / "bids")
    stem = root / "sub-S01" / "motion" / "sub-S01_task-pickandplace_tracksys-papa_run-1"
    channels = stem.with_name(stem.name + "_channels.tsv")
    table = pd.read_csv(channels, sep="\t")
    table.drop(columns="tracked_point").rename(columns={"units": "unit"}).to_csv(
        channels, sep="\t", index=False
    )
    with pytest.raises(
        InputError,
        match=r"lacks the required column\(s\) \['tracked_point', 'units'\] \(closest: 'unit'\)",
    ):
        read_bids_frames(root)
    table.iloc[:-1].to_csv(channels, sep="\t", index=False)
    with pytest.raises(InputError, match=r"data columns but .*_channels.tsv describes"):
        read_bids_frames(root)
    channels.unlink()
    with pytest.raises(InputError, match=r"its channels.tsv file .*_channels.tsv is missing"):
        read_bids_frames(root)
    with pytest.raises(InputError, match=r"BIDS folder .*nowhere does not exist"):
        read_bids_frames(tmp_path / "nowhere")


def test_export_errors(synthetic, tmp_path):
    with pytest.raises(InputError, match="task must be letters and digits"):
        export_bids(synthetic, tmp_path / "a", task="pick-place")
    export_bids(synthetic, tmp_path / "b")
    with pytest.raises(InputError, match="exists; pass overwrite=True"):
        export_bids(synthetic, tmp_path / "b")
    assert export_bids(synthetic, tmp_path / "b", overwrite=True).is_dir()
    uneven = synthetic.frames.copy()
    uneven = uneven.drop(uneven.index[(uneven["point"] == "disc")][:1])
    with pytest.raises(
        InputError, match="point 'hand_A' is not sampled at the same times as 'disc'"
    ):
        export_bids(synthetic.with_tables(frames=uneven), tmp_path / "c")
    twin = synthetic.sessions.assign(session_id=["S-1"])
    two = pd.concat([synthetic.sessions.assign(session_id="S1"), twin])
    with pytest.raises(
        InputError, match="sessions 'S1' and 'S-1' both become BIDS subject label 'S1'"
    ):
        export_bids(synthetic.with_tables(sessions=two), tmp_path / "d")
    assert not (tmp_path / "c").exists() and not (tmp_path / "d").exists()
