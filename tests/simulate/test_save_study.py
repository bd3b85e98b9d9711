"""``save_simulated_study``: a study written session by session is the in-memory one saved."""

from __future__ import annotations

import json

import pytest

from papa_analysis.errors import InputError
from papa_analysis.io import save_dataset, validate_dataset
from papa_analysis.simulate import Protocol, StudyConfig, save_simulated_study, simulate_study

SMALL = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=6))
DESIGN = {"n_hhi": 2, "n_deception": 1, "n_informed": 2, "random_state": 5, "config": SMALL}


def files(folder):
    return {
        p.relative_to(folder).as_posix(): p.read_bytes() for p in folder.rglob("*") if p.is_file()
    }


@pytest.mark.parametrize("fmt", ["parquet", "csv"])
def test_streamed_study_is_the_saved_study_byte_for_byte(tmp_path, fmt):
    whole = save_dataset(
        simulate_study(**DESIGN, name="s"), tmp_path / "whole", format=fmt, validate=False
    )
    saved = save_simulated_study(tmp_path / "streamed", **DESIGN, name="s", format=fmt, jobs=2)
    assert files(saved.path) == files(whole)
    assert validate_dataset(saved.path) == validate_dataset(whole) == []
    assert saved.frame_rows == sum(
        f["rows"]
        for r in json.loads((whole / "datapackage.json").read_text())["resources"]
        if r["name"] == "frames"
        for f in r["papa_files"]
    )
    assert list(saved.tables["sessions"]["session_id"]) == [
        "hhi01",
        "hhi02",
        "dec01",
        "inf01",
        "inf02",
    ]


def test_same_seed_same_files_whatever_the_jobs(tmp_path):
    one = save_simulated_study(tmp_path / "one", **DESIGN, jobs=1)
    two = save_simulated_study(tmp_path / "two", **DESIGN, jobs=2)
    assert files(one.path) == files(two.path)


def test_a_failed_simulation_leaves_the_old_dataset_and_no_leftovers(tmp_path, monkeypatch):
    old = save_simulated_study(tmp_path / "data", **DESIGN).path
    before = files(old)
    calls = {"n": 0}
    real = __import__("papa_analysis.simulate.study", fromlist=["_simulate"])._simulate

    def fail_on_third(*args):
        calls["n"] += 1
        if calls["n"] == 3:
            raise KeyboardInterrupt  # as if the user stopped it mid-study
        return real(*args)

    monkeypatch.setattr("papa_analysis.simulate.study._simulate", fail_on_third)
    with pytest.raises(KeyboardInterrupt):
        save_simulated_study(old, **{**DESIGN, "random_state": 6}, overwrite=True)
    assert files(old) == before
    assert sorted(p.name for p in tmp_path.iterdir()) == ["data"]


def test_refuses_before_simulating(tmp_path, monkeypatch):
    (tmp_path / "taken").mkdir()
    (tmp_path / "taken" / "notes.txt").write_text("mine")

    def never(*args):
        raise AssertionError("simulated although the folder is refused")

    monkeypatch.setattr("papa_analysis.simulate.study._simulate", never)
    with pytest.raises(InputError, match="already exists"):
        save_simulated_study(tmp_path / "taken", **DESIGN)
    with pytest.raises(InputError, match="so it is not a dataset"):
        save_simulated_study(tmp_path / "taken", **DESIGN, overwrite=True)
    with pytest.raises(InputError, match="at least one session"):
        save_simulated_study(tmp_path / "new", n_hhi=0, n_deception=0, n_informed=0)
