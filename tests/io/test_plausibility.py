"""Completeness and plausibility: each check, its severity and how to silence a warning."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from papa_analysis.cli import main
from papa_analysis.errors import InputError
from papa_analysis.io import load_dataset, save_dataset, validate_dataset, validate_tables
from tests.conftest import EXAMPLE


@pytest.fixture(scope="module")
def example():
    return load_dataset(EXAMPLE)


def found(ds, severity="error") -> list[str]:
    return [str(p) for p in validate_tables(ds) if p.severity == severity]


def test_example_has_no_plausibility_warnings(example):
    assert validate_tables(example) == []


def test_trial_without_frames(example):
    frames = example.frames[
        ~((example.frames["session_id"] == "S01") & (example.frames["trial"] == 2))
    ]
    assert any(
        "[trials]" in m and "trial has no frames" in m
        for m in found(example.with_tables(frames=frames.reset_index(drop=True)))
    )


def test_session_with_trials_but_no_frames(example, tmp_path):
    out = save_dataset(example, tmp_path / "d", format="csv")
    pkg = json.loads((out / "datapackage.json").read_text())
    for res in pkg["resources"]:
        if res["name"] == "frames":
            res["path"] = [p for p in res["path"] if "S02" not in p]
            res["papa_files"] = [f for f in res["papa_files"] if "S02" not in f["path"]]
    (out / "datapackage.json").write_text(json.dumps(pkg))
    (out / "frames" / "session_id=S02.csv").unlink()
    errors = [str(p) for p in validate_dataset(out) if p.severity == "error"]
    assert any("[sessions]" in m and "trials but no frames" in m for m in errors)


def test_session_without_blocks(example):
    sessions = pd.concat(
        [example.sessions, pd.DataFrame({"session_id": ["S09"], "condition": ["HHI"]})],
        ignore_index=True,
    )
    assert any(
        "row 3: value 'S09'" in m and "session has no blocks" in m
        for m in found(example.with_tables(sessions=sessions))
    )


def test_block_without_trials_is_a_silenceable_warning(example, tmp_path):
    extra = example.blocks.iloc[[0]].assign(block=9)
    ds = example.with_tables(blocks=pd.concat([example.blocks, extra], ignore_index=True))
    assert found(ds) == []
    assert any("block has no trials" in m for m in found(ds, "warning"))
    out = save_dataset(ds, tmp_path / "d")
    assert [p.check for p in validate_dataset(out)] == ["block-without-trials"]
    assert validate_dataset(out, silence=["block-without-trials"]) == []
    with pytest.raises(InputError, match=r"unknown check 'block-without-trial'.*did you mean"):
        validate_dataset(out, silence=["block-without-trial"])


def with_trial(example, **values):
    trials = example.trials.copy()
    for col, v in values.items():
        trials.loc[0, col] = v
    return example.with_tables(trials=trials)


def test_events_out_of_order(example):
    t = example.trials.loc[0]
    ds = with_trial(example, release_time=t["pickup_time"] - 0.1)
    assert any(
        "column 'release_time', row 1" in m and "earlier than pickup_time" in m for m in found(ds)
    )


def test_passed_needs_release_and_receive(example):
    trials = example.trials.copy()
    for row in (0, 1):  # two passes logged; the first lost its receipt
        pickup, place = trials.loc[row, "pickup_time"], trials.loc[row, "place_time"]
        trials.loc[row, ["passed", "release_time", "receive_time"]] = [
            True,
            pickup + 0.2,
            place - 0.2,
        ]
    trials.loc[0, "receive_time"] = np.nan
    errors = found(example.with_tables(trials=trials))
    assert len(errors) == 1
    assert "column 'receive_time', row 1" in errors[0]
    assert "passed is true but receive_time is missing" in errors[0]


def test_event_outside_the_frames_is_a_warning(example):
    ds = with_trial(example, place_time=example.trials.loc[0, "place_time"] + 50.0)
    assert found(ds) == []
    assert any("place_time lies outside" in m for m in found(ds, "warning"))


def test_same_actor_on_both_sides(example):
    blocks = example.blocks.copy()
    blocks.loc[0, "actor_B"] = blocks.loc[0, "actor_A"]
    assert any(
        "same participant stands on both sides" in m
        for m in found(example.with_tables(blocks=blocks))
    )


def test_isolated_time_jump_is_a_warning(example):
    frames = example.frames.copy()
    last = frames.index[(frames["trial"] == 1) & (frames["point"] == "hand_A")][-1]
    frames.loc[last, "time"] = 1e7
    ds = example.with_tables(frames=frames)
    assert any("time jumps by 1e+07 s" in m for m in found(ds, "warning"))


def test_position_far_above_the_table(example):
    frames = example.frames.copy()
    frames.loc[10, "z"] = 250.0
    assert any(
        "column 'z', row 11" in m and "far from the table top" in m
        for m in found(example.with_tables(frames=frames))
    )


def test_session_at_another_sampling_rate(example, tmp_path):
    frames = example.frames.copy()
    s2 = frames["session_id"] == "S02"
    frames.loc[s2, "time"] = frames.loc[s2, "time"] * 3  # a third of the rate
    trials = example.trials.copy()
    t2 = trials["session_id"] == "S02"
    for col in ("appear_time", "pickup_time", "release_time", "receive_time", "place_time"):
        trials.loc[t2, col] = trials.loc[t2, col] * 3
    out = save_dataset(example.with_tables(frames=frames, trials=trials), tmp_path / "d")
    problems = validate_dataset(out)
    # against the nominal rate (the recording check) and against the other sessions
    assert [p.check for p in problems] == ["rate-nominal", "sampling-rate", "sampling-rate"]
    assert (
        "18 trial track(s) are sampled at 23.3 Hz, more than 20% from the nominal 70 Hz, in "
        "session S02" in str(problems[0])
    )
    assert "session S02 is sampled at 23.3 Hz" in str(problems[2])


def test_descriptor_missing_a_table_names_it(example, tmp_path):
    out = save_dataset(example.with_tables(questionnaire=None), tmp_path / "d")
    pkg = json.loads((out / "datapackage.json").read_text())
    pkg["resources"] = [r for r in pkg["resources"] if r["name"] != "blocks"]
    (out / "datapackage.json").write_text(json.dumps(pkg))
    errors = [str(p) for p in validate_dataset(out)]
    assert errors == [
        "error: datapackage.json [blocks] — table 'blocks' is missing from datapackage.json"
    ]


def test_unknown_sessions_and_columns_list_the_closest(example):
    with pytest.raises(InputError, match=r"requested sessions \['S1'\].*did you mean 'S01'"):
        load_dataset(EXAMPLE, sessions=["S1"])
    with pytest.raises(InputError, match=r"table 'frames' has no column 'X'.*did you mean 'x'"):
        load_dataset(EXAMPLE, columns={"frames": ["X"]})
    with pytest.raises(InputError, match=r"unknown table 'frame'.*did you mean 'frames'"):
        load_dataset(EXAMPLE, columns={"frame": ["x"]})


def test_validate_cli_silence(example, tmp_path, capsys):
    extra = example.blocks.iloc[[0]].assign(block=9)
    out = save_dataset(
        example.with_tables(blocks=pd.concat([example.blocks, extra], ignore_index=True)),
        tmp_path / "d",
    )
    assert main(["validate", str(out)]) == 0
    assert "1 warning(s)" in capsys.readouterr().out
    assert main(["validate", "--silence", "block-without-trials", str(out)]) == 0
    assert "0 warning(s)" in capsys.readouterr().out


def test_a_condition_outside_the_study_is_a_warning_with_the_closest(example, tmp_path):
    sessions = example.sessions.assign(condition=["hhi", "joint-reach"])
    out = save_dataset(example.with_tables(sessions=sessions), tmp_path / "d")
    problems = validate_dataset(out)
    assert [p.check for p in problems] == ["condition-label", "condition-label"]
    said = " ".join(map(str, problems))
    assert "condition 'hhi' is not one of the study's" in said and "did you mean 'HHI'" in said
    assert "condition 'joint-reach'" in said and "leave these sessions out" in said
    assert validate_dataset(out, silence=["condition-label"]) == []
