"""Run the report's stages over a dataset and write everything under one folder.

A stage is a function ``(dataset, context) -> Section``. A stage that cannot run on this
dataset raises a :class:`~papa_analysis.errors.PapaError` subclass (no passes, no HAI
sessions, ...): the report then shows the section with the reason instead of its content.
Warnings raised inside a stage are recorded and listed together at the end, so nothing an
analysis excluded or doubted is lost. Any other exception is a bug and propagates.
"""

from __future__ import annotations

import hashlib
import json
import multiprocessing
import platform
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass, field, replace
from pathlib import Path
from typing import Any

import matplotlib.pyplot as plt
import pandas as pd
from tqdm.auto import tqdm

from papa_analysis import __version__
from papa_analysis.errors import InputError, PapaError
from papa_analysis.inputs import require_instance
from papa_analysis.io.dataset import Dataset
from papa_analysis.io.paths import as_path
from papa_analysis.parallel import default_jobs
from papa_analysis.report.document import Comparison, Missing, Section, Table, Text
from papa_analysis.report.render import FIGURE_STYLE, write_outputs


@dataclass
class Context:
    """What stages share: options, and results one stage computes for later ones.

    ``random_state`` is the one integer seed every stage passes, unchanged, to each random
    step (see :func:`papa_analysis.report.study.report_dataset`).
    """

    random_state: int = 0
    jobs: int | None = 1
    #: A ``dask.distributed.Client`` for the parallel steps instead of the local pool.
    executor: Any = None
    options: dict[str, Any] = field(default_factory=dict)
    shared: dict[str, Any] = field(default_factory=dict)

    def cached(self, key: str, compute: Callable[[], Any]) -> Any:
        """``compute()`` once per report; later stages get the same object."""
        if key not in self.shared:
            self.shared[key] = compute()
        return self.shared[key]


@dataclass(frozen=True)
class Stage:
    """One section of the report and the function that builds it."""

    key: str
    title: str
    paper_ref: str
    build: Callable[[Dataset, Context, Section], None]


@dataclass(frozen=True)
class ReportResult:
    """Where the report went and what happened while building it."""

    out: Path
    sections: tuple[Section, ...]
    warnings: pd.DataFrame
    timings: pd.DataFrame


def build_report(
    dataset: Dataset,
    out: str | Path,
    stages: Sequence[Stage],
    *,
    context: Context | None = None,
    dataset_path: str | Path | None = None,
    progress: bool = False,
) -> ReportResult:
    """Run ``stages`` on ``dataset`` and write the report under ``out``.

    Parameters
    ----------
    dataset : Dataset
        The data to report on.
    out : str or Path
        Output folder (created); ``index.html``, ``report.md``, ``figures/``, ``tables/`` and
        ``provenance.json`` are written there.
    stages : sequence of Stage
        Sections in order.
    context : Context, optional
        Seed, jobs and options shared by the stages. With ``jobs`` > 1 (None: all
        cores) the stages run side by side in that many processes; the report is the same.
    dataset_path : str or Path, optional
        Folder the dataset was loaded from, hashed into the provenance.
    progress : bool, default False
        Show a progress bar per stage.

    Returns
    -------
    ReportResult

    Raises
    ------
    InputError
        If ``dataset`` is not a Dataset, ``out`` not a path or ``stages`` not a sequence of
        Stage.
    """
    require_instance(dataset, "build_report: dataset", Dataset, "a Dataset (from load_dataset)")
    out = as_path(out, "report folder")
    if isinstance(stages, str) or not (
        isinstance(stages, Sequence) and all(isinstance(s, Stage) for s in stages)
    ):
        raise InputError(
            f"build_report: stages: expected a sequence of Stage, got {type(stages).__name__}"
        )
    ctx = context or Context()
    # Figures drawn by every stage, and their rendering, share the report's text sizes.
    with plt.rc_context(FIGURE_STYLE):
        sections, caught, timings = _stage_results(dataset, stages, ctx, progress)
        warnings_df = pd.DataFrame(
            _skipped(sections) + caught, columns=["stage", "category", "message"]
        ).drop_duplicates(ignore_index=True)
        sections.insert(0, _summary_section(sections, dataset, warnings_df))
        sections.append(_warnings_section(warnings_df))
        title = f"papa-analysis report: {dataset.meta.name}"
        write_outputs(out, title, _banner(dataset, ctx), sections)
    timings_df = pd.DataFrame(timings)
    provenance = {
        "papa_analysis_version": __version__,
        "python": platform.python_version(),
        "dataset": dataset.meta.name,
        "dataset_simulated": dataset.meta.simulated,
        "dataset_hash": dataset_hash(dataset_path) if dataset_path else None,
        "dataset_provenance": dataset.meta.provenance,
        "seed": ctx.random_state,
        "options": ctx.options,
        "timings_s": {r["stage"]: round(r["seconds"], 3) for r in timings},
    }
    (out / "provenance.json").write_text(json.dumps(provenance, indent=2, default=str) + "\n")
    return ReportResult(out, tuple(sections), warnings_df, timings_df)


def _stage_results(
    dataset: Dataset, stages: Sequence[Stage], ctx: Context, progress: bool
) -> tuple[list[Section], list[dict[str, str]], list[dict[str, Any]]]:
    sections: list[Section] = []
    caught: list[dict[str, str]] = []
    timings: list[dict[str, Any]] = []
    bar = tqdm(total=len(stages), desc="report", disable=not progress, leave=False)
    for stage, (section, recorded, seconds) in zip(
        stages, _run_stages(dataset, stages, ctx), strict=True
    ):
        bar.set_postfix_str(stage.key)
        bar.update()
        timings.append({"stage": stage.key, "seconds": seconds})
        caught += recorded
        sections.append(section)
    bar.close()
    return sections, caught, timings


def _run_stage(
    stage: Stage, dataset: Dataset, ctx: Context
) -> tuple[Section, list[dict[str, str]], float]:
    """Build one section; its warnings, and its time in seconds."""
    section = Section(stage.key, stage.title, stage.paper_ref)
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as recorded:
        warnings.simplefilter("always")
        try:
            stage.build(dataset, ctx, section)
        except PapaError as exc:
            section.add(Missing(stage.title, str(exc)))
    caught = [
        {"stage": stage.key, "category": w.category.__name__, "message": str(w.message)}
        for w in recorded
    ]
    return section, caught, time.perf_counter() - start


#: What forked stage workers read (inherited, so the dataset is never pickled).
_FORKED: tuple[Dataset, Sequence[Stage], Context] | None = None


def _run_forked(index: int) -> tuple[Section, list[dict[str, str]], float]:
    from threadpoolctl import threadpool_limits

    assert _FORKED is not None  # set by _run_stages before the pool forks
    dataset, stages, ctx = _FORKED
    # one core per stage: BLAS threads of side-by-side stages would contend for the same cores
    with threadpool_limits(1):
        return _run_stage(stages[index], dataset, ctx)


def _run_stages(
    dataset: Dataset, stages: Sequence[Stage], ctx: Context
) -> Iterator[tuple[Section, list[dict[str, str]], float]]:
    """Every stage's result, in stage order.

    The stages are independent, so with more than one job they run side by side in forked
    worker processes, each stage on one core (its inner loops with ``jobs=1``: their results
    do not depend on the number of workers, so the report is the same). Stages sharing
    ``ctx.cached`` values recompute them in each worker that needs them. A Dask executor, one
    job, or a platform without ``fork`` runs them here one after the other.
    """
    n_jobs = default_jobs() if ctx.jobs is None else ctx.jobs
    fork = "fork" in multiprocessing.get_all_start_methods()
    if n_jobs <= 1 or len(stages) <= 1 or ctx.executor is not None or not fork:
        for stage in stages:
            yield _run_stage(stage, dataset, ctx)
        return
    global _FORKED
    _FORKED = (dataset, stages, replace(ctx, jobs=1, shared={}))
    try:
        with ProcessPoolExecutor(
            max_workers=min(n_jobs, len(stages)), mp_context=multiprocessing.get_context("fork")
        ) as pool:
            futures = [pool.submit(_run_forked, i) for i in range(len(stages))]
            for future in futures:
                yield future.result()
    finally:
        _FORKED = None


def dataset_hash(path: str | Path) -> str:
    """SHA-256 over every file of a dataset folder (names and contents, in sorted order).

    Raises :class:`InputError` unless ``path`` names an existing folder.
    """
    root = as_path(path, "dataset folder")
    if not root.is_dir():
        raise InputError(f"dataset_hash: {str(root)!r} is not a folder")
    digest = hashlib.sha256()
    for file in sorted(p for p in root.rglob("*") if p.is_file()):
        digest.update(str(file.relative_to(root)).encode())
        digest.update(file.read_bytes())
    return digest.hexdigest()


def _banner(dataset: Dataset, ctx: Context) -> str:
    seeds = f"Every random step of the analyses uses seed {ctx.random_state}."
    if dataset.meta.simulated:
        seed = dataset.meta.provenance.get("seed", "?")
        return (
            f"These are SIMULATED data (papa_analysis.simulate, seed {seed}), not the study's "
            "recordings: agreement with the paper shows the model and the analyses are "
            f"consistent, not that the study replicates. {seeds}"
        )
    return (
        "These are recorded data; the paper's values are shown beside them for comparison. " + seeds
    )


def _summary_section(
    sections: Sequence[Section], dataset: Dataset, warnings_df: pd.DataFrame
) -> Section:
    """The first screen: what the dataset is, what was and was not computed, the verdicts."""
    section = Section("summary", "At a glance: this dataset and the paper", "")
    section.add(Text(_dataset_facts(dataset)))
    done = [s.title for s in sections if not any(isinstance(b, Missing) for b in s.blocks)]
    partial = [s for s in sections if any(isinstance(b, Missing) for b in s.blocks)]
    if done:
        section.add(Text("Computed: " + "; ".join(done) + "."))
    for s in partial:
        for block in s.blocks:
            if isinstance(block, Missing):
                where = "" if block.what == s.title else f" ({s.title})"
                section.add(Missing(block.what + where, block.why))
    if not warnings_df.empty:
        section.add(
            Text(
                f"{len(warnings_df)} warning(s) from the analyses are listed in the last "
                "section, *Warnings from the analyses*."
            )
        )
    rows = [c for s in sections for c in s.comparisons]
    if not rows:
        return section.add(Missing("the comparison with the paper", "no section produced one"))
    table = pd.DataFrame([c.__dict__ for c in rows], columns=list(Comparison.__dataclass_fields__))
    section.add(
        Text(_headline(table, dataset)),
        Table("paper_vs_dataset", table, _TABLE_CAPTION, fold=False),
    )
    return section


_TABLE_CAPTION = (
    "One row per published result; from_data is False for statements about the model alone."
)


def _dataset_facts(dataset: Dataset) -> str:
    kind = "simulated" if dataset.meta.simulated else "recorded"
    conditions = dataset.sessions["condition"].value_counts()
    per_condition = ", ".join(f"{n} {c}" for c, n in conditions.sort_index().items())
    points = ", ".join(sorted(dataset.frames["point"].astype(str).unique()))
    kinds = dataset.participants["kind"].value_counts()
    actors = ", ".join(f"{n} {k}{'s' if n != 1 else ''}" for k, n in kinds.sort_index().items())
    return (
        f"*{dataset.meta.name}*, {kind}: {len(dataset.sessions)} sessions ({per_condition}), "
        f"{len(dataset.participants)} actors ({actors}), {len(dataset.blocks)} blocks, "
        f"{len(dataset.trials):,} trials and {len(dataset.frames):,} frame rows "
        f"(tracked points: {points})."
    )


def _headline(table: pd.DataFrame, dataset: Dataset) -> str:
    """Count only what this dataset decided; say what the rest is."""
    kind = "simulated" if dataset.meta.simulated else "recorded"
    data = table[table["from_data"].astype(bool)]
    n_model = len(table) - len(data)
    model_note = (
        f" {n_model} further row(s) state properties of the model alone and are not counted."
        if n_model
        else ""
    )
    if data.empty:
        return (
            f"No published result could be computed from this {kind} dataset, so it neither "
            f"agrees nor disagrees with the paper.{model_note}"
        )
    n_same = int((data["verdict"] == "same").sum())
    n_diff = int((data["verdict"] == "differs").sum())
    return (
        f"On this {kind} dataset, {n_same} of the {len(data)} published results computed from "
        f"its data lead to the same conclusion (same direction, same significance decision "
        f"at alpha = .05), {n_diff} differ{'s' if n_diff == 1 else ''}.{model_note}"
    )


def _warnings_section(df: pd.DataFrame) -> Section:
    section = Section("warnings", "Warnings from the analyses", "")
    if df.empty:
        return section.add(Text("No analysis raised a warning and every analysis ran."))
    return section.add(
        Table(
            "warnings",
            df,
            "Every analysis not computed, and every warning raised while building the report.",
        )
    )


def _skipped(sections: Sequence[Section]) -> list[dict[str, str]]:
    """Each part a section could not compute, as a row of the warnings table."""
    return [
        {"stage": s.key, "category": "not computed", "message": f"{b.what}: {b.why}"}
        for s in sections
        for b in s.blocks
        if isinstance(b, Missing)
    ]
