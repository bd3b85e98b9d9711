"""The report machinery: stages, missing sections, warnings, outputs."""

from __future__ import annotations

import json
import re
import warnings

import matplotlib.pyplot as plt
import pandas as pd
import pytest

from papa_analysis.errors import NotIdentifiableError
from papa_analysis.io import load_dataset
from papa_analysis.report import Comparison, Context, Figure, Stage, Table, Text, build_report
from tests.conftest import EXAMPLE


def _ok(dataset, ctx, section):
    fig, ax = plt.subplots()
    ax.plot([0, 1], [0, 1])
    section.add(
        Text("A *figure* and a `table`."),
        Figure("line", fig, "A line."),
        Table(
            "counts",
            pd.DataFrame({"table": ["frames"], "rows": [len(dataset.frames)]}),
            "Rows per table.",
        ),
    )
    section.comparisons.append(Comparison("rows", "nowhere", "1", str(len(dataset.frames)), "same"))
    warnings.warn("3 trials excluded for tracking gaps", UserWarning, stacklevel=1)


def _cannot(dataset, ctx, section):
    raise NotIdentifiableError("the dataset has no passes")


STAGES = [
    Stage("ok", "Working section", "Figure 1", _ok),
    Stage("nopass", "Pass locations", "Figure 4", _cannot),
]


def test_report_writes_every_output(tmp_path):
    ds = load_dataset(EXAMPLE)
    result = build_report(
        ds,
        tmp_path / "r",
        STAGES,
        context=Context(random_state=3),
        dataset_path=EXAMPLE,
        progress=False,
    )
    out = result.out
    page = (out / "index.html").read_text()
    assert "src='data:image/png;base64," in page
    assert not re.search(r"(src|href)=['\"]https?:", page)  # self-contained
    assert (out / "figures" / "line.png").stat().st_size > 0
    assert (out / "figures" / "line.svg").exists()
    assert pd.read_csv(out / "tables" / "counts.csv")["rows"].tolist() == [4800]
    md = (out / "report.md").read_text()
    assert "## Working section" in md and "![A line.](figures/line.png)" in md
    prov = json.loads((out / "provenance.json").read_text())
    assert prov["seed"] == 3 and len(prov["dataset_hash"]) == 64
    assert set(prov["timings_s"]) == {"ok", "nopass"}


def test_missing_section_says_why_and_warnings_are_listed(tmp_path):
    ds = load_dataset(EXAMPLE)
    result = build_report(ds, tmp_path / "r", STAGES, progress=False)
    md = (result.out / "report.md").read_text()
    assert "**Not computed:** Pass locations — the dataset has no passes" in md
    assert result.warnings["message"].tolist() == ["3 trials excluded for tracking gaps"]
    assert "3 trials excluded for tracking gaps" in md
    assert [s.key for s in result.sections] == ["paper-vs-dataset", "ok", "nopass", "warnings"]
    table = pd.read_csv(result.out / "tables" / "paper_vs_dataset.csv")
    assert table.loc[0, "value"] == 4800 and table.loc[0, "verdict"] == "same"


def test_bugs_in_a_stage_are_not_hidden(tmp_path):
    def broken(dataset, ctx, section):
        raise ZeroDivisionError("bug")

    ds = load_dataset(EXAMPLE)
    with pytest.raises(ZeroDivisionError):
        build_report(ds, tmp_path / "r", [Stage("b", "B", "", broken)], progress=False)
