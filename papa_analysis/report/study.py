"""The study's report: every stage in the paper's order, and the default simulated study."""

from __future__ import annotations

import hashlib
import json
from pathlib import Path
from typing import Any

from papa_analysis import __version__
from papa_analysis.io import load_dataset, save_dataset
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
    seed: int = 0,
    jobs: int | None = None,
    executor: Any = None,
    progress: bool = True,
) -> ReportResult:
    """Load the dataset folder ``data`` and write its report.

    Parameters
    ----------
    data : str or Path
        Dataset folder.
    out : str or Path, optional
        Output folder; default ``reports/<dataset name>/``.
    seed : int
        Seed of every random step (gap-statistic reference sets, bootstrap, ...).
    jobs : int, optional
        Worker processes for the parallel steps; default all cores.
    executor : dask.distributed.Client, optional
        Run the pairwise EMDs, gap statistics and fits there instead of the local pool
        (:func:`papa_analysis.parallel.open_executor`); results are the same.
    progress : bool
        Progress bar per stage.

    Returns
    -------
    ReportResult
    """
    dataset = load_dataset(data)
    target = Path(out) if out is not None else Path("reports") / dataset.meta.name
    ctx = Context(seed=seed, jobs=jobs, executor=executor, options={"data": str(data)})
    return build_report(dataset, target, STAGES, context=ctx, dataset_path=data, progress=progress)


def ensure_default_study(
    path: str | Path, *, seed: int, jobs: int | None = None, executor: Any = None
) -> bool:
    """Simulate the default study into ``path`` unless the same one is already there.

    A stamp file beside the folder (``<path>.stamp.json``) records the seed and a hash of the
    model and simulator source; the cached study is reused only when both match, so editing
    the simulator invalidates it. Returns True when it simulated.
    """
    from papa_analysis.simulate import simulate_study  # the report itself never needs it

    target = Path(path)
    stamp = target.with_name(target.name + ".stamp.json")
    wanted = {"seed": seed, "papa_analysis": __version__, "source": _simulator_fingerprint()}
    if (target / "datapackage.json").is_file() and stamp.is_file():
        try:
            if json.loads(stamp.read_text()) == wanted:
                return False
        except json.JSONDecodeError:
            pass  # a damaged stamp only means simulating again
    dataset = simulate_study(
        seed=seed, jobs=jobs, executor=executor, progress=True, name="default-study"
    )
    save_dataset(dataset, target, overwrite=True)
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
