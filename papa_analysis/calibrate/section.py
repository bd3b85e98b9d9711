"""The report's model-check section: the study against its calibrated twins, and before.

:func:`model_check_stage` is a report stage (``papa report DATA --actors actors.toml``);
the report does not import this package (it sits above the report), the command line
hands the stage to :func:`papa_analysis.report.study.report_dataset`.
"""

from __future__ import annotations

from functools import partial
from typing import Any

import pandas as pd

from papa_analysis.calibrate.calibrate import population_twins
from papa_analysis.calibrate.check import check_model
from papa_analysis.calibrate.plot import plot_check
from papa_analysis.inputs import check_integer, require_instance
from papa_analysis.io import load_dataset
from papa_analysis.report.document import Figure, Section, Table, Text
from papa_analysis.report.runner import Context, Stage
from papa_analysis.report.statistics import report_statistics
from papa_analysis.simulate import Actors, StudyConfig

#: The rows of the before/after table: EMD variability of each group.
_EMD = "trajectories"


def model_check_stage(
    actors: Actors,
    *,
    replicates: int = 20,
    random_state: int = 0,
    config: StudyConfig | None = None,
) -> Stage:
    """The report stage checking every statistic against the twins of ``actors``.

    The section holds the check's table (every statistic, observed vs the twins' 95 %
    prediction interval, with a verdict), its figure (:func:`plot_check`), and the EMD
    variability of each group before calibration (every human the population centre,
    :func:`~papa_analysis.calibrate.population_twins`) and after (``actors``), with the gap
    between humans and PAPA in HAI. It simulates ``2 x replicates`` twin studies.

    Parameters
    ----------
    actors : Actors
        Every participant's twin (:func:`~papa_analysis.simulate.read_actors`).
    replicates : int
        Twin studies per check (>= 2).
    random_state : int
        Seed of the twin studies (the analyses use the report's seed).
    config : StudyConfig, optional
        Protocol and geometry of the twin studies.

    Returns
    -------
    Stage

    Examples
    --------
    >>> from dataclasses import replace
    >>> from papa_analysis.simulate import papa_actor
    >>> stage = model_check_stage(Actors.of({"p1": replace(papa_actor(), kind="human")}))
    >>> stage.key
    'model-check'
    """
    require_instance(actors, "model_check_stage: actors", Actors, "an Actors (read_actors)")
    replicates = check_integer(replicates, "model_check_stage: replicates", minimum=2)
    random_state = check_integer(random_state, "model_check_stage: random_state", minimum=0)
    return Stage(
        "model-check",
        "Model check: the study against its digital twins",
        "issue 19 (not in the paper)",
        partial(_build, actors=actors, replicates=replicates, seed=random_state, config=config),
        alone=True,
    )


def _build(
    dataset: Any,
    ctx: Context,
    section: Section,
    *,
    actors: Actors,
    replicates: int,
    seed: int,
    config: StudyConfig | None,
) -> None:
    # the report holds the small tables; the check needs every frame
    full = load_dataset(ctx.options["data"]) if "data" in ctx.options else dataset
    run = partial(
        check_model,
        full,
        replicates=replicates,
        random_state=seed,
        report_seed=ctx.random_state,
        config=config,
        observed=report_statistics(full, random_state=ctx.random_state),
        jobs=ctx.jobs,
        executor=ctx.executor,
        progress=ctx.progress,
    )
    after = run(actors)
    before = run(population_twins(full, config=StudyConfig() if config is None else config))
    decided = after.table[after.table["verdict"] != "not computed"]
    inside = int((decided["verdict"] == "inside").sum())
    section.add(
        Text(
            f"Every statistic of this report computed on the study and on {replicates} twin "
            f"studies: the study's own design, each participant replaced by their twin from "
            f"the actors file (source *{actors.source}*). The interval is the 95 % prediction "
            "interval for one more study, mean ± t(0.975, R - 1) SD √(1 + 1/R) over the "
            f"replicates. **{inside} of {len(decided)}** computed statistics lie inside "
            "(the issue's criterion for a calibrated model: at least 90 %)."
        ),
        Table("model_check", after.table, "One row per statistic of the report.", fold=False),
        Figure(
            "model_check",
            plot_check(after).ax.figure,
            "Each statistic's observed value, in half-widths of its twins' interval from "
            "their mean: the grey band is the interval.",
        ),
        Text(
            "Before and after calibration: the EMD variability of each group on twin "
            "studies whose humans are the population centre (PAPA's gains, the default "
            "noise) and on the calibrated twins."
        ),
        Table(
            "model_check_emd_before_after",
            before_after(before, after),
            "EMD variability per group: observed, twins before and after calibration; the "
            "last rows are the gap between humans and PAPA in HAI.",
            fold=False,
        ),
    )


def before_after(before: Any, after: Any) -> pd.DataFrame:
    """The EMD rows of two checks side by side, and the human-minus-agent gap in HAI.

    Parameters
    ----------
    before, after : ModelCheck
        The checks of the uncalibrated and the calibrated twins of one study.

    Returns
    -------
    pandas.DataFrame
        ``statistic``, ``group``, ``observed``, ``before_mean``, ``before_verdict``,
        ``after_mean``, ``after_verdict``; one row per EMD statistic, then per level with
        both HAI groups the gap ``human in HAI - agent in HAI`` (verdicts empty).
    """
    keys = ["statistic", "group"]
    rows = {}
    for name, check in (("before", before), ("after", after)):
        emd = check.table[check.table["section"] == _EMD]
        rows[name] = emd[[*keys, "observed", "twins_mean", "verdict"]].rename(
            columns={"twins_mean": f"{name}_mean", "verdict": f"{name}_verdict"}
        )
    table = rows["after"].merge(rows["before"].drop(columns="observed"), on=keys, how="outer")
    table = table[[*keys, "observed", "before_mean", "before_verdict", "after_mean",
                   "after_verdict"]]  # fmt: skip
    gaps = []
    for statistic, part in table.groupby("statistic", sort=False):
        by = part.set_index("group")[["observed", "before_mean", "after_mean"]].astype(float)
        if {"human in HAI", "agent in HAI"} <= set(by.index):
            gap = by.loc["human in HAI"] - by.loc["agent in HAI"]
            gaps.append(
                {
                    "statistic": f"{statistic}: gap",
                    "group": "human in HAI - agent in HAI",
                    "observed": gap["observed"],
                    "before_mean": gap["before_mean"],
                    "before_verdict": "",
                    "after_mean": gap["after_mean"],
                    "after_verdict": "",
                }
            )
    return pd.concat([table, pd.DataFrame(gaps)], ignore_index=True)
