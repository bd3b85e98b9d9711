"""``papa power``."""

from __future__ import annotations

import pandas as pd
import pytest

from papa_analysis.cli import build_parser, main
from papa_analysis.cli.power import TEST_NAMES, parse_sizes
from papa_analysis.errors import InputError
from papa_analysis.power import TESTS


def test_the_command_names_every_headline_test():
    assert set(TEST_NAMES) == set(TESTS)
    sub = build_parser()._subparsers._group_actions[0].choices["power"]
    assert "papa power --test emd-pairs" in sub.format_help()


def test_power_writes_its_table_replicates_and_curve(tmp_path, capsys, monkeypatch):
    # the CLI runs the paper's protocol; a shorter one keeps the test quick
    from papa_analysis.power import headline
    from papa_analysis.simulate import Protocol, StudyConfig

    small = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=10))
    real = headline.study_power
    monkeypatch.setattr(
        "papa_analysis.power.study_power", lambda *a, **k: real(*a, config=small, **k)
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


def test_bad_sizes_are_named(tmp_path, capsys):
    with pytest.raises(InputError, match="expected comma-separated whole numbers"):
        parse_sizes("4,x")
    out = str(tmp_path / "p")
    assert main(["power", "--test", "emd-pairs", "--pairs", "4,4", "--out", out]) == 1
    assert "sizes repeat" in capsys.readouterr().err
