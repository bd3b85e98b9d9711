"""``papa power``."""

from __future__ import annotations

from dataclasses import replace

import pandas as pd
import pytest

from papa_analysis.cli import build_parser, main
from papa_analysis.cli.power import TEST_NAMES, parse_sizes
from papa_analysis.errors import InputError
from papa_analysis.power import TESTS
from papa_analysis.simulate import (
    Actors,
    FittedPopulation,
    Protocol,
    StudyConfig,
    simulate_study,
    write_actors,
)


def test_the_command_names_every_headline_test():
    assert set(TEST_NAMES) == set(TESTS)
    sub = build_parser()._subparsers._group_actions[0].choices["power"]
    assert "papa power --test emd-pairs" in sub.format_help()


def test_power_writes_its_table_replicates_and_curve(tmp_path, capsys, monkeypatch):
    # the CLI runs the paper's protocol; a shorter one keeps the test quick
    from papa_analysis.power import headline

    small = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=10))
    real = headline.study_power
    monkeypatch.setattr(
        "papa_analysis.power.study_power",
        lambda *a, config=None, **k: real(*a, config=small, **k),
    )
    out = tmp_path / "pw"
    args = ["power", "--test", "division-equivalence", "--pairs", "2,3", "--replicates", "2"]
    assert main([*args, "--seed", "1", "--jobs", "1", "--no-progress", "--out", str(out)]) == 0
    printed = capsys.readouterr().out
    assert "power of division-equivalence" in printed and "mc_se" in printed
    table = pd.read_csv(out / "power.csv")
    assert table["n"].tolist() == [2, 3] and table["replicates"].tolist() == [2, 2]
    assert len(pd.read_csv(out / "replicates.csv")) == 4
    assert (out / "power_curve.png").stat().st_size > 1000


def test_actors_file_gives_the_simulated_population(tmp_path, capsys, monkeypatch):
    tiny = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=3))
    study = simulate_study(n_hhi=2, n_deception=0, n_informed=0, random_state=4, config=tiny)
    actors = Actors.from_simulated(study)
    path = write_actors(actors, tmp_path / "actors.toml")
    seen = {}

    def spy(*args, config=None, **kwargs):
        seen["config"] = config
        from papa_analysis.power.headline import study_power

        return study_power(*args, config=replace(config, protocol=tiny.protocol), **kwargs)

    monkeypatch.setattr("papa_analysis.power.study_power", spy)
    args = ["power", "--test", "division-equivalence", "--pairs", "2", "--replicates", "1"]
    out = str(tmp_path / "pw")
    assert main([*args, "--actors", str(path), "--no-progress", "--out", out]) == 0
    assert isinstance(seen["config"].population, FittedPopulation)
    assert seen["config"].population.mean == actors.population.mean
    assert f"humans from {path}" in capsys.readouterr().out
    path.write_text(path.read_text().replace('format = "papa-actors"', 'format = "other"'))
    assert main([*args, "--actors", str(path), "--out", out]) == 1
    assert str(path) in capsys.readouterr().err


def test_bad_sizes_are_named(tmp_path, capsys):
    with pytest.raises(InputError, match="expected comma-separated whole numbers"):
        parse_sizes("4,x")
    out = str(tmp_path / "p")
    assert main(["power", "--test", "emd-pairs", "--pairs", "4,4", "--out", out]) == 1
    assert "sizes repeat" in capsys.readouterr().err
