"""The study's report: every stage in the paper's order, and the default simulated study."""

from __future__ import annotations

import hashlib
import json
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from papa_analysis import __version__
from papa_analysis.inputs import RandomState, check_integer, check_random_state, is_integer
from papa_analysis.io import load_dataset
from papa_analysis.io.load import read_small_tables
from papa_analysis.io.problems import DatasetError
from papa_analysis.report.runner import Context, ReportResult, Stage, build_report
from papa_analysis.report.sections import decisions, hai, model, movement, passes, published

STAGES: tuple[Stage, ...] = (
    *model.STAGES,
    *decisions.STAGES[:1],
    *passes.STAGES,
    *movement.STAGES,
    *decisions.STAGES[1:],
    *hai.STAGES,
    *published.STAGES,
)


def report_dataset(
    data: str | Path,
    out: str | Path | None = None,
    *,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
    extra_stages: Sequence[Stage] = (),
) -> ReportResult:
    """Load the dataset folder ``data`` and write its report.

    Memory: every file is checked on loading, one frames file at a time, and no frame is
    kept; the stages' per-session work reads one session's frames at a time (one per
    worker), so the peak is the small tables, the per-session results (segments, speed
    profiles, decision tables, histograms) and about one session's frames per process:
    about 5 MB more per session, mostly the HHI segments' speed profiles, where holding the
    frames cost about 28 MB a session (``benchmarks/bench_memory_study.py``).

    Parameters
    ----------
    data : str or Path
        Dataset folder.
    out : str or Path, optional
        Output folder; default ``reports/<dataset name>/``.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        The one seed of every random step: the gap statistic's reference sets, the C4.5
        cross-validation folds (Weka's ``-s``) and the fits' starts, folds and bootstrap all
        get this same integer. A Generator, a SeedSequence or ``None`` first draws that
        integer (:func:`report_seed`); either way it is printed in the report's
        methods and recorded in ``provenance.json`` as ``seed``, so the report can be
        rebuilt.
    jobs : int, optional
        Worker processes for the parallel steps (default 1, this process; ``None``: all
        cores).
    executor : dask.distributed.Client, optional
        Run the pairwise EMDs, gap statistics and fits there instead of the local pool
        (:func:`papa_analysis.parallel.open_executor`); results are the same.
    progress : bool, default False
        Progress bar per stage.
    extra_stages : sequence of Stage, optional
        Sections after the study's own (e.g. the model check of
        :func:`papa_analysis.calibrate.section.model_check_stage`, which the report does
        not import); ``ctx.options["data"]`` gives them the dataset folder.

    Returns
    -------
    ReportResult
    """
    # The stages' per-session work reads each session's frames from the folder when it
    # needs them; meanwhile every file is checked here, one frames file at a time (no frame
    # is kept), and a problem stops the report before any stage runs.
    try:
        dataset = read_small_tables(data)
    except DatasetError:
        load_dataset(data, frames=False)  # raises with every problem of the folder
        raise
    target = Path(out) if out is not None else Path("reports") / dataset.meta.name
    ctx = Context(
        random_state=report_seed(random_state),
        jobs=jobs,
        executor=executor,
        options={"data": str(data)},
    )
    return build_report(
        dataset,
        target,
        [*STAGES, *extra_stages],
        context=ctx,
        dataset_path=data,
        progress=progress,
        check=lambda: load_dataset(data, frames=False),
    )


def report_seed(random_state: RandomState) -> int:
    """The integer seed a report uses for every random step, from any ``random_state``.

    An int is used as given; a Generator, a SeedSequence or ``None`` (fresh entropy) draws
    one in ``[0, 2**31)``, which the report then records.

    Examples
    --------
    >>> import numpy as np
    >>> report_seed(2019)
    2019
    >>> report_seed(np.random.default_rng(5)) == report_seed(np.random.default_rng(5))
    True
    """
    if is_integer(random_state):
        return check_integer(random_state, "random_state", minimum=0)
    return int(check_random_state(random_state).integers(2**31))


def ensure_default_study(
    path: str | Path, *, random_state: int, jobs: int | None = 1, executor: Any = None
) -> bool:
    """Simulate the default study into ``path`` unless the same one is already there.

    A stamp file beside the folder (``<path>.stamp.json``) records the seed
    (``random_state``, an int so that the cache can be keyed on it) and a hash of the model
    and simulator source; the cached study is reused only when both match, so editing the
    simulator invalidates it. ``jobs`` is as in :func:`papa_analysis.simulate.simulate_study`.
    Returns True when it simulated.
    """
    from papa_analysis.simulate import save_simulated_study  # the report never needs it

    target = Path(path)
    stamp = target.with_name(target.name + ".stamp.json")
    seed = check_integer(random_state, "ensure_default_study: random_state", minimum=0)
    wanted = {"seed": seed, "papa_analysis": __version__, "source": _simulator_fingerprint()}
    if (target / "datapackage.json").is_file() and stamp.is_file():
        try:
            if json.loads(stamp.read_text()) == wanted:
                return False
        except json.JSONDecodeError:
            pass  # a damaged stamp only means simulating again
    save_simulated_study(
        target,
        random_state=seed,
        jobs=jobs,
        executor=executor,
        progress=True,
        name="default-study",
        overwrite=True,
    )
    stamp.write_text(json.dumps(wanted, indent=2) + "\n")
    return True


def _simulator_fingerprint() -> str:
    root = Path(__file__).resolve().parent.parent
    digest = hashlib.sha256()
    for package in ("model", "simulate", "geometry.py"):
        for file in (
            sorted((root / package).rglob("*.py"))
            if (root / package).is_dir()
            else [root / package]
        ):
            digest.update(file.read_bytes())
    return digest.hexdigest()
