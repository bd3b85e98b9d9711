"""Saving never loses data: what --overwrite may replace, and a crash at each step of a swap."""

from __future__ import annotations

import os
import stat

import pytest

from papa_analysis.cli import main
from papa_analysis.errors import InputError
from papa_analysis.io import load_dataset, save_dataset, validate_dataset
from papa_analysis.io import save as save_module
from tests.conftest import EXAMPLE


@pytest.fixture(scope="module")
def example():
    return load_dataset(EXAMPLE)


def hidden_leftovers(parent):
    return sorted(p.name for p in parent.iterdir() if p.name.startswith("."))


def is_whole(path) -> bool:
    return [p for p in validate_dataset(path) if p.severity == "error"] == []


def test_overwrite_refuses_a_folder_that_is_not_a_dataset(tmp_path, example):
    home = tmp_path / "thesis"
    home.mkdir()
    (home / "chapter1.tex").write_text("months of work")
    with pytest.raises(InputError, match=r"refusing to replace .*no datapackage\.json"):
        save_dataset(example, home, overwrite=True)
    assert (home / "chapter1.tex").read_text() == "months of work"


def test_overwrite_refuses_a_dataset_folder_holding_other_files(tmp_path, example):
    out = save_dataset(example, tmp_path / "data")
    (out / "notes.txt").write_text("mine")
    with pytest.raises(InputError, match=r"does not list: notes\.txt"):
        save_dataset(example, out, overwrite=True)
    assert (out / "notes.txt").exists()


def test_overwrite_refuses_a_file_and_a_foreign_descriptor(tmp_path, example):
    (tmp_path / "file").write_text("x")
    with pytest.raises(InputError, match="not a folder"):
        save_dataset(example, tmp_path / "file", overwrite=True)
    other = tmp_path / "other"
    other.mkdir()
    (other / "datapackage.json").write_text('{"profile": "tabular-data-package"}')
    with pytest.raises(InputError, match="not a papa-analysis dataset"):
        save_dataset(example, other, overwrite=True)


def test_overwrite_replaces_a_dataset_and_an_empty_folder(tmp_path, example):
    (tmp_path / "empty").mkdir()
    assert is_whole(save_dataset(example, tmp_path / "empty", overwrite=True))
    out = save_dataset(example, tmp_path / "data", format="csv")
    save_dataset(example, out, overwrite=True)  # csv files replaced by parquet ones
    assert (out / "participants.parquet").exists() and not (out / "participants.csv").exists()
    assert hidden_leftovers(tmp_path) == []


def test_cli_refuses_before_simulating(tmp_path, capsys):
    home = tmp_path / "home"
    home.mkdir()
    (home / "keep.txt").write_text("x")
    args = ["simulate", "--out", str(home), "--overwrite", "--hhi", "1"]
    assert main([*args, "--hai-deception", "0", "--hai-informed", "0", "--trials", "2"]) == 1
    err = capsys.readouterr().err
    assert "refusing to replace" in err and "simulated" not in err
    assert (home / "keep.txt").exists()


def test_import_checks_out_before_importing(tmp_path, capsys):
    home = tmp_path / "home"
    home.mkdir()
    (home / "keep.txt").write_text("x")
    # the log file does not exist: the refusal must come first, before any import work
    args = ["import", "--mapping", "nowhere.toml", "--out", str(home), "--overwrite", "no.csv"]
    assert main(args) == 1
    assert "refusing to replace" in capsys.readouterr().err


class Crash(Exception):
    pass


def crash_on_rename(monkeypatch, n: int, *, then_all: bool = False) -> None:
    """Make the n-th rename of a save (1-based) raise; with then_all, every later one too."""
    real = save_module._rename
    calls = {"n": 0}

    def rename(src, dst):
        calls["n"] += 1
        if calls["n"] == n or (then_all and calls["n"] > n):
            raise Crash(f"crash at rename {calls['n']}")
        real(src, dst)

    monkeypatch.setattr(save_module, "_rename", rename)


@pytest.mark.parametrize("step", [1, 2])
def test_crash_at_a_rename_keeps_the_old_dataset(tmp_path, example, monkeypatch, step):
    out = save_dataset(example, tmp_path / "data", format="csv")
    crash_on_rename(monkeypatch, step)
    with pytest.raises(Crash):
        save_dataset(example, out, overwrite=True)
    assert (out / "participants.csv").exists() and is_whole(out)
    assert hidden_leftovers(tmp_path) == []


def test_crash_while_deleting_the_old_keeps_the_new(tmp_path, example, monkeypatch):
    out = save_dataset(example, tmp_path / "data", format="csv")
    real = save_module.shutil.rmtree

    def rmtree(path, ignore_errors=False):
        if ".papa-old-" in str(path):
            return  # as if the process died before the old copy was deleted
        real(path, ignore_errors=ignore_errors)

    monkeypatch.setattr(save_module.shutil, "rmtree", rmtree)
    save_dataset(example, out, overwrite=True)
    assert (out / "participants.parquet").exists() and is_whole(out)
    assert len(hidden_leftovers(tmp_path)) == 1
    monkeypatch.undo()
    save_dataset(example, tmp_path / "data", overwrite=True)
    assert hidden_leftovers(tmp_path) == []


def test_killed_between_the_renames_restores_the_old_on_next_save(tmp_path, example, monkeypatch):
    out = save_dataset(example, tmp_path / "data", format="csv")
    # every rename after the first fails, so not even the in-process rollback can run:
    # the state a kill -9 between the two renames leaves
    crash_on_rename(monkeypatch, 2, then_all=True)
    with pytest.raises(Crash):
        save_dataset(example, out, overwrite=True)
    monkeypatch.undo()
    assert not out.exists()
    old = [p for p in tmp_path.iterdir() if ".papa-old-" in p.name]
    assert len(old) == 1 and is_whole(old[0])
    problems = validate_dataset(out)
    assert "interrupted save left the previous dataset" in problems[0].message
    with pytest.raises(InputError, match="already exists"):
        save_dataset(example, out)  # the old dataset is back, so this is an overwrite
    assert (out / "participants.csv").exists() and is_whole(out)
    assert hidden_leftovers(tmp_path) == []


def test_crash_while_writing_leaves_nothing(tmp_path, example, monkeypatch):
    out = save_dataset(example, tmp_path / "data", format="csv")

    def fail(*args, **kwargs):
        raise Crash("disk full")

    monkeypatch.setattr(save_module, "_write", fail)
    with pytest.raises(Crash):
        save_dataset(example, out, overwrite=True)
    assert is_whole(out) and hidden_leftovers(tmp_path) == []


def test_long_id_is_a_validation_error_not_an_os_error(tmp_path, example):
    from papa_analysis.io import DatasetError

    long = "S" + "1" * 250
    ds = example.with_tables(
        sessions=example.sessions.replace({"session_id": {"S01": long}}),
        blocks=example.blocks.replace({"session_id": {"S01": long}}),
        trials=example.trials.replace({"session_id": {"S01": long}}),
        frames=example.frames.assign(
            session_id=example.frames["session_id"].astype(str).replace({"S01": long})
        ),
        questionnaire=example.questionnaire,
    )
    with pytest.raises(DatasetError, match="expected at most 64 characters"):
        save_dataset(ds, tmp_path / "long")


def test_a_saved_dataset_has_a_new_folders_usual_mode(tmp_path, example):
    # the swap builds the dataset in a private temporary folder; it must not stay private
    old = os.umask(0o022)
    try:
        out = save_dataset(example, tmp_path / "shared")
        (tmp_path / "plain").mkdir()
    finally:
        os.umask(old)
    assert stat.S_IMODE(out.stat().st_mode) == stat.S_IMODE((tmp_path / "plain").stat().st_mode)
    assert stat.S_IMODE(out.stat().st_mode) == 0o755
