"""Run the report's stages over a dataset and write everything under one folder.

A stage is a function ``(dataset, context) -> Section``. A stage that cannot run on this
dataset raises a :class:`~papa_analysis.errors.PapaError` subclass (no passes, no HAI
sessions, ...): the report then shows the section with the reason instead of its content.
Warnings raised inside a stage are recorded and listed together at the end, so nothing an
analysis excluded or doubted is lost. Any other exception is a bug and propagates.

Frames are never needed all at once. A stage names the :class:`SessionWork` it needs, work
done on one session's data at a time (its frames read from the dataset folder, or sliced
from the dataset in memory); the runner does each of them once per session, before the
stages, in worker processes when ``jobs`` > 1, and the stages combine the small per-session
results (:meth:`Context.session_results`). A stage may also be split into ``parts``, each
its own task, whose blocks are joined in order. Results never depend on the number of
workers.
"""

from __future__ import annotations

import contextlib
import hashlib
import itertools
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
from papa_analysis.parallel import default_jobs, share_cores
from papa_analysis.report.document import Comparison, Figure, Missing, Section, Table, Text
from papa_analysis.report.render import FIGURE_STYLE, drawn, write_outputs


@dataclass
class Context:
    """What stages share: options, and the per-session work done before them.

    ``random_state`` is the one integer seed every stage passes, unchanged, to each random
    step (see :func:`papa_analysis.report.study.report_dataset`).
    """

    random_state: int = 0
    jobs: int | None = 1
    #: A ``dask.distributed.Client`` for the parallel steps instead of the local pool.
    executor: Any = None
    #: Whether a stage shows a progress bar of its own work: only a stage built ``alone``
    #: is told the report's ``progress`` (bars of side-by-side workers would garble).
    progress: bool = False
    options: dict[str, Any] = field(default_factory=dict)
    shared: dict[str, Any] = field(default_factory=dict)

    def session_results(self, work: SessionWork) -> list[tuple[str, Any]]:
        """``(session_id, result)`` of ``work`` for each session it ran on, in the order of
        the sessions table.

        Raises
        ------
        PapaError
            The first error the work raised on a session (e.g. no disc to derive events
            from), so the stage reports it as it would have on the whole dataset.
        InputError
            If no stage of this report declared ``work``.
        """
        results = self.shared.get(_SESSION_KEY, {})
        if work.key not in results:
            raise InputError(f"session work {work.key!r} was not declared by any stage")
        for _, result in results[work.key]:
            if isinstance(result, PapaError):
                raise result
        return list(results[work.key])


@dataclass(frozen=True)
class SessionWork:
    """Work on one session's data: ``compute(session_dataset, ctx) -> result``.

    The session dataset holds every participant and one session's rows of the other
    tables, frames included. ``conditions`` limits the work to sessions of those
    conditions (None: every session). The result should be small: it travels back from a
    worker process.
    """

    key: str
    compute: Callable[[Dataset, Context], Any]
    conditions: tuple[str, ...] | None = None


@dataclass(frozen=True)
class Stage:
    """One section of the report and the function that builds it.

    ``sessions`` is the per-session work the stage reads; with ``parts``, ``build`` is
    called as ``build(dataset, ctx, section, part)`` once per part, each in its own task,
    and the parts' blocks, comparisons and warnings are joined in order. ``weight`` is the
    relative cost of one task, for scheduling only: side by side, heavier tasks start
    first, so that a long one does not start last (the report does not depend on it).
    A stage ``alone`` is built after all others, in this process with the report's own
    ``jobs`` and executor: one whose work is itself parallel (the model check's twin
    studies), which as one task among the others would run on a single core.
    """

    key: str
    title: str
    paper_ref: str
    build: Callable[..., None]
    sessions: tuple[SessionWork, ...] = ()
    parts: tuple[Any, ...] = ()
    weight: float = 1.0
    alone: bool = False


_SESSION_KEY = "__sessions__"


def _frame_facts(one: Dataset, ctx: Context) -> tuple[int, set[str]]:
    return len(one.frames), set(one.frames["point"].astype(str).unique())


#: Every session's frame rows and tracked points, for the report's first screen.
FRAME_FACTS = SessionWork("frame-facts", _frame_facts)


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
    check: Callable[[], Any] | None = None,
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
        Folder the dataset was loaded from, hashed into the provenance. When ``dataset``
        holds no frames (``load_dataset(..., frames=False)``), the per-session work reads
        each session's frames from there, one session at a time.
    progress : bool, default False
        Show a progress bar per stage.
    check : callable, optional
        A check of the dataset (``lambda: load_dataset(folder, frames=False)``), run in this
        process while the workers do the per-session work (before it, with one job); an
        exception from it stops the report before any stage runs.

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
        path = None if dataset_path is None else as_path(dataset_path, "dataset folder")
        sections, caught, timings = _stage_results(dataset, stages, ctx, progress, path, check)
        warnings_df = pd.DataFrame(
            _skipped(sections) + caught, columns=["stage", "category", "message"]
        ).drop_duplicates(ignore_index=True)
        facts = [f for _, f in ctx.session_results(FRAME_FACTS)]
        sections.insert(0, _summary_section(sections, dataset, warnings_df, facts))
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
    dataset: Dataset,
    stages: Sequence[Stage],
    ctx: Context,
    progress: bool,
    path: Path | None,
    check: Callable[[], Any] | None,
) -> tuple[list[Section], list[dict[str, str]], list[dict[str, Any]]]:
    n_jobs = default_jobs() if ctx.jobs is None else ctx.jobs
    fork = "fork" in multiprocessing.get_all_start_methods()
    # Stage workers run their inner loops with one job: those results do not depend on the
    # number of workers, so neither does the report. A Dask executor, one job or a platform
    # without fork runs everything here, one task after the other.
    workers = n_jobs if n_jobs > 1 and ctx.executor is None and fork else 1
    inner = ctx if workers == 1 else replace(ctx, jobs=1, shared={})
    start = time.perf_counter()
    session_warnings = _session_phase(dataset, stages, inner, path, workers, check)
    ctx.shared[_SESSION_KEY] = inner.shared[_SESSION_KEY]
    timings: list[dict[str, Any]] = [
        {"stage": "per-session work", "seconds": time.perf_counter() - start}
    ]
    every = [(i, part) for i, stage in enumerate(stages) for part in (stage.parts or (_WHOLE,))]
    tasks = [task for task in every if not stages[task[0]].alone]
    alone = [task for task in every if stages[task[0]].alone]
    if workers > 1:  # heaviest first (stable): the last task to start is a short one
        tasks.sort(key=lambda task: -stages[task[0]].weight)
    bar = tqdm(total=len(tasks) + len(alone), desc="report", disable=not progress, leave=False)
    done: dict[tuple[int, int], tuple[Section, list[dict[str, str]], float]] = {}
    forked = _fork_map(_stage_task, len(tasks), (dataset, stages, inner, tasks), workers)
    told = replace(ctx, progress=progress)
    here = (_run_stage(stages[i], dataset, told, part) for i, part in alone)
    for (i, part), result in zip([*tasks, *alone], itertools.chain(forked, here), strict=True):
        bar.set_postfix_str(stages[i].key)
        bar.update()
        done[i, (stages[i].parts or (_WHOLE,)).index(part)] = result
    bar.close()
    sections: list[Section] = []
    caught: list[dict[str, str]] = []
    for i, stage in enumerate(stages):
        parts = [done[i, k] for k in range(len(stage.parts or (_WHOLE,)))]
        section = _joined(stage, [r[0] for r in parts])
        caught += session_warnings.get(stage.key, []) + [w for r in parts for w in r[1]]
        timings.append({"stage": stage.key, "seconds": sum(r[2] for r in parts)})
        sections.append(section)
    return sections, caught, timings


#: The part of a stage built whole (a stage without ``parts``).
_WHOLE = object()


def _joined(stage: Stage, parts: list[Section]) -> Section:
    """One section from its parts' blocks and comparisons, in part order.

    A reason a part could not be computed that an earlier part already gave (both parts
    need HHI sessions, say) is shown once.
    """
    if len(parts) == 1:
        return parts[0]
    section = Section(stage.key, stage.title, stage.paper_ref)
    for part in parts:
        for block in part.blocks:
            if not (isinstance(block, Missing) and block in section.blocks):
                section.add(block)
        section.comparisons += part.comparisons
    return section


def _run_stage(
    stage: Stage, dataset: Dataset, ctx: Context, part: Any = _WHOLE
) -> tuple[Section, list[dict[str, str]], float]:
    """Build one section (or one part of it); its warnings, and its time in seconds."""
    section = Section(stage.key, stage.title, stage.paper_ref)
    start = time.perf_counter()
    with _recording() as recorded:
        try:
            if part is _WHOLE:
                stage.build(dataset, ctx, section)
            else:
                stage.build(dataset, ctx, section, part)
        except PapaError as exc:
            section.add(Missing(stage.title, str(exc)))
        # drawn here, in the stage's worker: side by side, and no figure is sent back
        section.blocks = [drawn(b) if isinstance(b, Figure) else b for b in section.blocks]
    return section, _recorded(stage.key, recorded), time.perf_counter() - start


@contextlib.contextmanager
def _recording() -> Iterator[list[warnings.WarningMessage]]:
    """Record every warning the work raises, each time it is raised.

    ResourceWarning is left out: it is the garbage collector finding a socket or file some
    earlier code left open (Python hides it by default), not a remark on the data, and which
    stage happens to be running when it fires is chance.
    """
    with warnings.catch_warnings(record=True) as recorded:
        warnings.simplefilter("always")
        warnings.simplefilter("ignore", ResourceWarning)
        yield recorded


def _recorded(key: str, recorded: list[warnings.WarningMessage]) -> list[dict[str, str]]:
    return [
        {"stage": key, "category": w.category.__name__, "message": str(w.message)} for w in recorded
    ]


def _stage_task(index: int) -> tuple[Section, list[dict[str, str]], float]:
    dataset, stages, ctx, tasks = _payload()
    i, part = tasks[index]
    return _run_stage(stages[i], dataset, ctx, part)


def _session_phase(
    dataset: Dataset,
    stages: Sequence[Stage],
    ctx: Context,
    path: Path | None,
    workers: int,
    check: Callable[[], Any] | None,
) -> dict[str, list[dict[str, str]]]:
    """Run every stage's :class:`SessionWork` once per session; results into ``ctx.shared``.

    ``check`` runs here meanwhile. Returns the warnings raised, under the first stage that
    declared the work.
    """
    works: dict[str, tuple[SessionWork, str]] = {FRAME_FACTS.key: (FRAME_FACTS, "summary")}
    for stage in stages:
        for work in stage.sessions:
            works.setdefault(work.key, (work, stage.key))
    conditions = dict(
        zip(
            dataset.sessions["session_id"].astype(str),
            dataset.sessions["condition"].astype(str),
            strict=True,
        )
    )
    todo = [
        (sid, [w for w, _ in works.values() if w.conditions is None or c in w.conditions])
        for sid, c in conditions.items()
    ]
    todo = [(sid, w) for sid, w in todo if w]
    # sessions with the most work first (stable), so that a heavy one does not start last;
    # results and warnings are then taken in the sessions table's order
    submitted = sorted(range(len(todo)), key=lambda k: -len(todo[k][1]))
    from_disk = path is not None and dataset.frames.empty
    payload = (dataset, path if from_disk else None, [todo[k] for k in submitted], ctx)
    tasks = _fork_map(_session_task, len(todo), payload, workers, meanwhile=check)
    outputs = dict(zip(submitted, tasks, strict=True))
    results: dict[str, list[tuple[str, Any]]] = {key: [] for key in works}
    caught: dict[str, list[dict[str, str]]] = {}
    for k, (sid, _) in enumerate(todo):
        values, recorded = outputs[k]
        for key, value in values.items():
            results[key].append((sid, value))
            stage_key = works[key][1]
            caught.setdefault(stage_key, []).extend(
                {"stage": stage_key, "category": c, "message": m} for c, m in recorded[key]
            )
    ctx.shared[_SESSION_KEY] = results
    return caught


def _session_task(index: int) -> tuple[dict[str, Any], dict[str, list[tuple[str, str]]]]:
    """One session's data, then each work on it: results (or the PapaError) and warnings."""
    dataset, path, todo, ctx = _payload()
    sid, works = todo[index]
    one = session_dataset(dataset, sid, path)
    values: dict[str, Any] = {}
    caught: dict[str, list[tuple[str, str]]] = {}
    for work in works:
        with _recording() as recorded:
            try:
                values[work.key] = work.compute(one, ctx)
            except PapaError as exc:
                values[work.key] = exc
        caught[work.key] = [(w.category.__name__, str(w.message)) for w in recorded]
    return values, caught


def session_dataset(dataset: Dataset, session_id: str, path: Path | None = None) -> Dataset:
    """Every participant and one session's rows of the other tables.

    The small tables are cut from ``dataset``; the frames too, or, when ``path`` is given,
    read from the session's file in that dataset folder (whose files the report checked
    when it loaded the dataset, so the hash is not computed again).

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> one = session_dataset(load_dataset("tests/data/example-dataset"), "S01")
    >>> one.sessions["session_id"].tolist(), one.frames["session_id"].astype(str).unique().tolist()
    (['S01'], ['S01'])
    """

    def rows(table: pd.DataFrame) -> pd.DataFrame:
        # compared as stored: a categorical column compares its codes, where converting the
        # frames' column to strings first took longer than cutting the session out
        return table[(table["session_id"] == session_id).to_numpy()].reset_index(drop=True)

    if path is None:
        frames = rows(dataset.frames)
    else:
        from papa_analysis.io.load import read_session_frames
        from papa_analysis.io.problems import DatasetWarning

        with warnings.catch_warnings():
            # the report's load already listed every warning of this dataset
            warnings.simplefilter("ignore", DatasetWarning)
            frames = read_session_frames(path, session_id, fast=True)
    return dataset.with_tables(
        sessions=rows(dataset.sessions),
        blocks=rows(dataset.blocks),
        trials=rows(dataset.trials),
        frames=frames,
    )


#: What forked workers read (inherited, so the dataset is never pickled).
_FORKED: tuple[Any, ...] | None = None


def _payload() -> tuple[Any, ...]:
    if _FORKED is None:
        raise PapaError("report worker started without its data (a bug)")
    return _FORKED


def _fork_map(
    func: Callable[[int], Any],
    n: int,
    payload: tuple[Any, ...],
    workers: int,
    meanwhile: Callable[[], Any] | None = None,
) -> Any:
    """``func(i)`` for ``i`` in ``range(n)``, in order; forked workers inherit ``payload``.

    ``meanwhile`` runs here while the workers start on the tasks (first, with one worker);
    an exception from it stops the tasks.
    """
    global _FORKED
    _FORKED = payload
    try:
        if workers <= 1 or n <= 1:
            if meanwhile is not None:
                meanwhile()
            for i in range(n):
                yield func(i)
            return
        n_workers = min(workers, n)
        pool = ProcessPoolExecutor(
            max_workers=n_workers,
            mp_context=multiprocessing.get_context("fork"),
            initializer=share_cores,
            initargs=(n_workers,),
        )
        try:
            futures = [pool.submit(func, i) for i in range(n)]
            if meanwhile is not None:
                meanwhile()
            for future in futures:
                yield future.result()
        finally:
            pool.shutdown(wait=True, cancel_futures=True)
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
    sections: Sequence[Section],
    dataset: Dataset,
    warnings_df: pd.DataFrame,
    facts: list[tuple[int, set[str]]],
) -> Section:
    """The first screen: what the dataset is, what was and was not computed, the verdicts."""
    section = Section("summary", "At a glance: this dataset and the paper", "")
    section.add(Text(_dataset_facts(dataset, facts)))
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


def _dataset_facts(dataset: Dataset, facts: list[tuple[int, set[str]]]) -> str:
    kind = "simulated" if dataset.meta.simulated else "recorded"
    conditions = dataset.sessions["condition"].value_counts()
    per_condition = ", ".join(f"{n} {c}" for c, n in conditions.sort_index().items())
    points = ", ".join(sorted(set().union(*(p for _, p in facts))))
    n_frames = sum(n for n, _ in facts)
    kinds = dataset.participants["kind"].value_counts()
    actors = ", ".join(f"{n} {k}{'s' if n != 1 else ''}" for k, n in kinds.sort_index().items())
    return (
        f"*{dataset.meta.name}*, {kind}: {len(dataset.sessions)} sessions ({per_condition}), "
        f"{len(dataset.participants)} actors ({actors}), {len(dataset.blocks)} blocks, "
        f"{len(dataset.trials):,} trials and {n_frames:,} frame rows "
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
