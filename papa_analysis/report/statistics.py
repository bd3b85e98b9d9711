"""Every statistic of the report as one tidy table, for comparing studies (the model check).

The numbers are the report's own: the same per-session work (:class:`SessionWork` of the
sections), the same analysis calls with the same options and seed, so a statistic here is
the one its section prints. Only the figures and the comparison with the paper are left
out. A statistic that cannot be computed on a study (no pass, no HAI session, ...) is NaN
with the reason in ``note``, as the report lists what it could not compute.
"""

from __future__ import annotations

import warnings
from collections.abc import Callable
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.clustering import mean_pass_location, pass_location_clusters
from papa_analysis.decisions import decision_tree_analysis
from papa_analysis.errors import PapaError
from papa_analysis.inputs import check_integer, require_dataset
from papa_analysis.io.dataset import Dataset
from papa_analysis.kinematics import peak_summary
from papa_analysis.report.runner import Context, Stage, _session_phase
from papa_analysis.report.sections import decisions, hai, movement
from papa_analysis.report.sections._common import by_session, sessions_of
from papa_analysis.stats import division_of_labour, pass_percentages

#: Columns of :func:`report_statistics`'s table.
STATISTIC_COLUMNS: tuple[str, ...] = ("section", "statistic", "group", "value", "unit", "note")

#: The report stages whose per-session work the statistics need.
_STAGES: tuple[Stage, ...] = (*decisions.STAGES, *movement.STAGES, *hai.STAGES)


def _group_means(result: Any, section: str, statistic: str, unit: str) -> list[dict[str, Any]]:
    groups = result.groups
    return [
        _row(section, statistic, str(g[result.between]), float(g["mean"]), unit)
        for _, g in groups.iterrows()
    ]


def _row(section: str, statistic: str, group: str, value: float, unit: str, note: str = ""):
    return {
        "section": section,
        "statistic": statistic,
        "group": group,
        "value": value,
        "unit": unit,
        "note": note,
    }


def _division(dataset: Dataset, ctx: Context) -> list[dict[str, Any]]:
    result = division_of_labour(dataset.trials, dataset.blocks, dataset.sessions)
    return _group_means(result, "division", "division of labour (mean per pair)", "%")


def _passes(dataset: Dataset, ctx: Context) -> list[dict[str, Any]]:
    result = pass_percentages(
        dataset.trials, dataset.blocks, dataset.sessions, dataset.participants
    )
    return _group_means(result, "pass-percentages", "passes per pick-up (mean per actor)", "%")


def _trees(dataset: Dataset, ctx: Context) -> list[dict[str, Any]]:
    rows = []
    for decision in ("pickup", "pass"):
        table = decisions.hhi_table(dataset, ctx, decision)
        result = decision_tree_analysis(
            table, decision, random_state=ctx.random_state, jobs=ctx.jobs
        )
        rows.append(
            _row("trees", f"{decision} tree CV accuracy", "HHI", 100 * result.accuracy, "%")
        )
    return rows


def _movement(dataset: Dataset, ctx: Context) -> list[dict[str, Any]]:
    if not sessions_of(dataset, "HHI"):
        raise PapaError("the dataset has no HHI sessions")
    parts = by_session(ctx.session_results(movement.MOVEMENT))
    if any(p["why"] for p in parts):
        raise PapaError(next(p["why"] for p in parts if p["why"]))
    profiles = movement._joined_profiles([p["profiles"] for p in parts])
    stat = peak_summary(profiles).set_index("statistic")["value"]
    return [
        _row("movement", "peak speed (mean)", "HHI", float(stat["peak_speed_mean"]), "m/s"),
        _row("movement", "peak speed (median)", "HHI", float(stat["peak_speed_median"]), "m/s"),
        _row("movement", "time of peak (mean)", "HHI", 100 * float(stat["peak_time_mean"]), "%"),
        _row("movement", "time of peak (SD)", "HHI", 100 * float(stat["peak_time_sd"]), "%"),
    ]


def _pass_locations(dataset: Dataset, ctx: Context) -> list[dict[str, Any]]:
    hhi = sessions_of(dataset, "HHI")
    trials = dataset.trials[dataset.trials["session_id"].isin(hhi)]
    if not hhi or not trials["passed"].fillna(False).any():
        raise PapaError("no HHI trial has a pass")
    clusters = pass_location_clusters(
        trials, blocks=dataset.blocks, random_state=ctx.random_state, jobs=ctx.jobs
    )
    decided = clusters.choice.dropna(subset=["k_globalmax"])
    share = 100 * float((decided["k_globalmax"] == 1).mean()) if len(decided) else np.nan
    rows = [_row("passes", "pair-sides with one pass cluster", "HHI", share, "%")]
    for r in mean_pass_location(trials, dataset.geometry, blocks=dataset.blocks).itertuples():
        rows += [
            _row("passes", "mean pass location x", f"from side {r.side}", float(r.x), "m"),
            _row("passes", "mean pass location y", f"from side {r.side}", float(r.y), "m"),
        ]
    return rows


def _emd(dataset: Dataset, ctx: Context) -> list[dict[str, Any]]:
    _, _, results = hai.emd_levels(ctx)
    rows = []
    for level, result in results.items():
        rows += _group_means(result, "trajectories", f"EMD variability ({level} level)", "m")
    return rows


#: Each group of statistics: the report section it comes from, and how it is computed.
STATISTICS: dict[str, Callable[[Dataset, Context], list[dict[str, Any]]]] = {
    "division": _division,
    "pass-percentages": _passes,
    "trees": _trees,
    "movement": _movement,
    "passes": _pass_locations,
    "trajectories": _emd,
}


def report_statistics(dataset: Any, *, random_state: int = 0) -> pd.DataFrame:
    """Every statistic the report computes on ``dataset``, one row each.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        A study with its frames.
    random_state : int, default 0
        The report's seed (gap statistic, tree folds), as ``papa report --seed``.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`STATISTIC_COLUMNS`: ``section`` (the report section's key),
        ``statistic``, ``group`` (condition, EMD group, passing side or ``HHI``), ``value``
        (NaN when it cannot be computed), ``unit`` and ``note`` (why not computed). The
        statistics: division of labour per condition, passes per pick-up per condition,
        the pick-up and pass trees' CV accuracy, peak speed (mean, median) and time of
        peak (mean, SD) of the HHI subtask movements, the share of HHI pair-sides with one
        pass cluster and the mean pass location per side, and the mean EMD per group at
        pair and individual level. Warnings of the analyses are not raised (the report lists them).

    Raises
    ------
    InputError
        If ``dataset`` is not a dataset.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> table = report_statistics(load_dataset("tests/data/example-dataset"))
    >>> table.columns.tolist()
    ['section', 'statistic', 'group', 'value', 'unit', 'note']
    """
    require_dataset(dataset, "report_statistics: dataset")
    ctx = Context(random_state=check_integer(random_state, "random_state", minimum=0), jobs=1)
    rows: list[dict[str, Any]] = []
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        _session_phase(dataset, _STAGES, ctx, None, 1, None)
        for section, compute in STATISTICS.items():
            try:
                rows += compute(dataset, ctx)
            except PapaError as exc:
                rows.append(_row(section, section, "", np.nan, "", str(exc)))
    return pd.DataFrame(rows, columns=list(STATISTIC_COLUMNS))
