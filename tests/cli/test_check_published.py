"""``papa check-published``."""

from __future__ import annotations

import io

import pandas as pd
import pytest

from papa_analysis.cli import main


def test_prints_table_and_explains_disagreements(capsys):
    assert main(["check-published"]) == 0
    out = capsys.readouterr().out
    assert out.startswith("Check of the published statistics: A Hierarchical")
    assert "Disagreements: 8 of" in out
    assert "the two p-values look swapped" in out
    assert "the printed SD of HHI is the inconsistent number" in out


def test_csv_only_disagreements(capsys):
    assert main(["check-published", "--format", "csv", "--only-disagreements"]) == 0
    table = pd.read_csv(io.StringIO(capsys.readouterr().out))
    assert len(table) == 8 and not table["agrees"].any()
    assert table["note"].str.len().min() > 0


def test_help_has_example(capsys):
    with pytest.raises(SystemExit):
        main(["check-published", "--help"])
    assert "example:\n  papa check-published" in capsys.readouterr().out
