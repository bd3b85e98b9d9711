"""Compile the numerical kernels into numba's on-disk cache before they are first needed.

The simulator, the C4.5 trees, the decision likelihood, the exact EMD, k-means and the
event detection are compiled by numba on their first call and cached on disk
(:func:`papa_analysis.jit.njit_cached`); the first call after an installation therefore
pays one to two minutes of CPU, and every process that reaches a kernel before the cache
exists compiles it again, side by side. :func:`precompile` pays that once, on a tiny
simulated study: the simulator beside the trees and clusters on plain numbers, then the
analyses of that study in one process. ``make install`` runs it (``papa compile``).
"""

from __future__ import annotations

import time
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.parallel import parallel_map

#: The tiny study's seed (its values do not matter; its code paths do).
_SEED = 0


def _simulator(_: Any) -> Any:
    from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

    config = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=20))
    return simulate_study(n_hhi=2, n_deception=1, n_informed=1, random_state=_SEED, config=config)


def _trees_and_clusters(_: Any) -> None:
    from papa_analysis.clustering.gap import gap_statistic
    from papa_analysis.decisions import C45Classifier

    rng = np.random.default_rng(_SEED)
    x = rng.normal(size=(200, 3))
    C45Classifier(min_num_obj=5).fit(x, np.where(x[:, 0] + 0.3 * rng.normal(size=200) > 0, 1, 0))
    # a tiny study may have too few passes to cluster; these points are enough
    gap_statistic(x[:, :2], k_max=3, n_refs=5, random_state=_SEED)


def _report_statistics(study: Any) -> None:
    import warnings

    from papa_analysis.report.statistics import report_statistics

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")  # a tiny study leaves units out; nothing is reported
        report_statistics(study, random_state=_SEED)


def _decisions(study: Any) -> None:
    import warnings

    from papa_analysis.decisions import decision_tree_analysis
    from papa_analysis.fit import fit_pass, fit_pickup

    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        fit_pickup(study, cv_folds=0, n_starts=1)
        fit_pass(study, cv_folds=0, n_starts=1)
        # trees on decision tables (nominal attributes, missing values, elimination and
        # cross-validation): code paths that trees on plain numbers do not reach
        for decision in ("pickup", "pass"):
            decision_tree_analysis(study, decision, min_num_obj=2, n_folds=2, conditions=None)


def _timed(task: tuple[str, Callable[[Any], Any], Any]) -> tuple[str, float, Any]:
    name, func, arg = task
    start = time.perf_counter()
    value = func(arg)
    return name, time.perf_counter() - start, value


def precompile(*, jobs: int | None = 1, progress: bool = False) -> pd.DataFrame:
    """Run every compiled kernel once, so that numba's cache holds its machine code.

    Parameters
    ----------
    jobs : int or None, default 1
        Worker processes (None: all cores); two is enough.
    progress : bool, default False
        Show a progress bar.

    Returns
    -------
    pandas.DataFrame
        One row per task: ``task`` (``simulator``, ``trees and clusters``, ``report
        statistics``, ``decisions``: fits and trees) and ``seconds`` (wall time; about a
        second each when the cache was already there).

    Examples
    --------
    On the command line, ``papa compile --jobs 2``; in Python::

        from papa_analysis.precompile import precompile
        precompile(jobs=2)  # about a minute after installing, seconds afterwards
    """
    first = [("simulator", _simulator, None), ("trees and clusters", _trees_and_clusters, None)]
    bar = "compiling" if progress else None
    done = parallel_map(_timed, first, jobs=jobs, progress=bar)
    # One process for the analyses: both would compile C4.5's decision-table paths, and
    # two processes writing one function's cache index at once can each drop the other's
    # entry, leaving it to be compiled again later.
    study = done[0][2]
    done += [_timed(("report statistics", _report_statistics, study))]
    done += [_timed(("decisions", _decisions, study))]
    rows = [{"task": name, "seconds": seconds} for name, seconds, _ in done]
    return pd.DataFrame(rows, columns=["task", "seconds"])
