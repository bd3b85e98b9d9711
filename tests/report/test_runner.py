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
from papa_analysis.report.document import Missing
from papa_analysis.report.runner import SessionWork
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
    assert set(prov["timings_s"]) == {"per-session work", "ok", "nopass"}


def test_missing_section_says_why_and_warnings_are_listed(tmp_path):
    ds = load_dataset(EXAMPLE)
    result = build_report(ds, tmp_path / "r", STAGES, progress=False)
    md = (result.out / "report.md").read_text()
    assert "**Not computed:** Pass locations — the dataset has no passes" in md
    # a skipped analysis is listed with the warnings, so nothing left out goes unmentioned
    assert result.warnings[["category", "message"]].values.tolist() == [
        ["not computed", "Pass locations: the dataset has no passes"],
        ["UserWarning", "3 trials excluded for tracking gaps"],
    ]
    assert "3 trials excluded for tracking gaps" in md
    assert [s.key for s in result.sections] == ["summary", "ok", "nopass", "warnings"]
    table = pd.read_csv(result.out / "tables" / "paper_vs_dataset.csv")
    assert table.loc[0, "value"] == 4800 and table.loc[0, "verdict"] == "same"


def test_a_socket_left_open_elsewhere_is_not_a_warning_of_the_report(tmp_path):
    # the garbage collector fires ResourceWarning in whichever stage runs at the time
    def leaky(dataset, ctx, section):
        warnings.warn("unclosed socket", ResourceWarning, stacklevel=1)
        _ok(dataset, ctx, section)

    result = build_report(
        load_dataset(EXAMPLE), tmp_path / "r", [Stage("ok", "Working", "", leaky)], progress=False
    )
    assert result.warnings["message"].tolist() == ["3 trials excluded for tracking gaps"]


def test_bugs_in_a_stage_are_not_hidden(tmp_path):
    def broken(dataset, ctx, section):
        raise ZeroDivisionError("bug")

    ds = load_dataset(EXAMPLE)
    with pytest.raises(ZeroDivisionError):
        build_report(ds, tmp_path / "r", [Stage("b", "B", "", broken)], progress=False)


def _model_only(dataset, ctx, section):
    section.comparisons.append(
        Comparison("critical drive", "Section 1", "0.35", "0.385", "same", from_data=False)
    )


def test_headline_counts_only_statistics_from_the_data(tmp_path):
    ds = load_dataset(EXAMPLE)
    stages = [Stage("model", "Model", "", _model_only)]
    result = build_report(ds, tmp_path / "model", stages, progress=False)
    md = (result.out / "report.md").read_text()
    assert "No published result could be computed from this" in md
    assert "1 further row(s) state properties of the model alone" in md
    assert " of 1 published results" not in md
    both = build_report(ds, tmp_path / "both", [*STAGES, *stages], progress=False)
    md = (both.out / "report.md").read_text()
    assert "1 of the 1 published results computed from its data" in md


def test_long_tables_fold_and_wide_tables_scroll_in_their_box(tmp_path):
    def tables(dataset, ctx, section):
        section.add(
            Table("long", pd.DataFrame({"i": range(40)}), "Forty rows."),
            Table("short", pd.DataFrame({"i": range(3)}), "Three rows."),
        )

    ds = load_dataset(EXAMPLE)
    out = build_report(ds, tmp_path / "r", [Stage("t", "T", "", tables)], progress=False).out
    page = (out / "index.html").read_text()
    long_at, short_at = page.index("Forty rows."), page.index("Three rows.")
    assert page.rfind("<details>", 0, long_at) > page.rfind("</details>", 0, long_at)
    assert "40 rows (<a href='tables/long.csv'>" in page
    assert page.rfind("<details>", 0, short_at) < page.rfind("</details>", 0, short_at)
    assert page.count("<div class='scroll'>") >= 2
    md = (out / "report.md").read_text()
    assert "40 rows in [`tables/long.csv`]" in md and "| 2 |" in md


def _frames_seen(one, ctx):
    """Per-session work: which sessions' frames it was given, and how many rows."""
    if one.sessions["session_id"].iloc[0] == "S02" and ctx.options.get("fail"):
        raise NotIdentifiableError("S02 has no disc")
    warnings.warn(f"looked at {one.sessions['session_id'].iloc[0]}", UserWarning, stacklevel=1)
    return sorted(one.frames["session_id"].astype(str).unique()), len(one.frames)


SEEN = SessionWork("seen", _frames_seen)


def _uses_seen(dataset, ctx, section, part):
    results = ctx.session_results(SEEN)
    section.add(Text(f"part {part}: {results}"))


def test_session_work_sees_one_session_at_a_time_from_memory_or_disk(tmp_path):
    stages = [Stage("s", "S", "", _uses_seen, sessions=(SEEN,), parts=("a", "b"))]
    whole = load_dataset(EXAMPLE)
    lean = load_dataset(EXAMPLE, frames=False)
    assert lean.frames.empty and list(lean.frames.columns) == list(whole.frames.columns)
    reports = [
        build_report(whole, tmp_path / "memory", stages, progress=False),
        build_report(lean, tmp_path / "disk", stages, dataset_path=EXAMPLE, progress=False),
        build_report(
            lean, tmp_path / "two", stages, dataset_path=EXAMPLE, progress=False,
            context=Context(jobs=2),
        ),
    ]  # fmt: skip
    texts = [[b.text for b in r.sections[1].blocks] for r in reports]
    rows = len(whole.frames[whole.frames["session_id"] == "S01"])
    assert texts[0] == [
        f"part a: [('S01', (['S01'], {rows})), ('S02', (['S02'], {len(whole.frames) - rows}))]",
        f"part b: [('S01', (['S01'], {rows})), ('S02', (['S02'], {len(whole.frames) - rows}))]",
    ]
    assert texts[1] == texts[0] and texts[2] == texts[0]
    md = [(r.out / "report.md").read_text() for r in reports]
    assert md[1] == md[0] and md[2] == md[0]
    assert f"and {len(whole.frames):,} frame rows" in md[1]
    # the work's warnings are listed under the stage that declared it
    assert reports[1].warnings.values.tolist() == [
        ["s", "UserWarning", "looked at S01"],
        ["s", "UserWarning", "looked at S02"],
    ]


def test_an_error_of_the_session_work_is_the_stages_reason(tmp_path):
    stages = [Stage("s", "S", "", _uses_seen, sessions=(SEEN,), parts=("a", "b"))]
    ctx = Context(options={"fail": True})
    result = build_report(load_dataset(EXAMPLE), tmp_path / "r", stages, context=ctx)
    blocks = result.sections[1].blocks
    assert blocks == [Missing("S", "S02 has no disc")]  # both parts failed: said once


def _pid_and_jobs(dataset, ctx, section):
    import os

    section.add(Text(f"{os.getpid()} {ctx.jobs} {ctx.progress}"))


def test_a_stage_alone_runs_last_here_with_every_job(tmp_path):
    import os

    stages = [
        Stage("alone", "Alone", "", _pid_and_jobs, alone=True),
        Stage("side", "Side", "", _pid_and_jobs),
    ]
    result = build_report(
        load_dataset(EXAMPLE, frames=False), tmp_path / "r", stages, dataset_path=EXAMPLE,
        context=Context(jobs=2), progress=True,
    )  # fmt: skip
    alone, side = (s.blocks[0].text.split() for s in result.sections[1:3])
    # in the report's process, with its jobs, and its own progress bar
    assert alone == [str(os.getpid()), "2", "True"]
    assert side[1:] == ["1", "False"]  # as every stage worker: one job, no bar
    assert [s.key for s in result.sections[1:3]] == ["alone", "side"]  # the report's order
