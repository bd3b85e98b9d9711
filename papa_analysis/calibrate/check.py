"""The predictive check of the whole model: the study's statistics against its twins'.

For each replicate the study's design is simulated with every participant replaced by
their twin (:func:`papa_analysis.simulate.twin_study`) and every statistic of the report is
computed on it (:func:`papa_analysis.report.statistics.report_statistics`, the report's
own analyses); the observed value of each statistic is then set against the replicates'
distribution. The interval is the 95 % *prediction interval* for one more study,
``mean +- t(0.975, R - 1) * sd * sqrt(1 + 1/R)`` over the R replicates: the observed study
is one more draw from the same process if the model is right, and unlike the replicates'
2.5-97.5 % quantiles (also given) this interval keeps its coverage with a few replicates.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd
from scipy.stats import t as student_t

from papa_analysis.errors import InputError
from papa_analysis.inputs import (
    RandomState,
    check_fraction,
    check_integer,
    require_columns,
    require_dataset,
    require_instance,
)
from papa_analysis.parallel import parallel_map, spawn_seeds
from papa_analysis.report.statistics import report_statistics
from papa_analysis.simulate import Actors, StudyConfig, study_design, twin_study

#: Columns of :attr:`ModelCheck.table`.
CHECK_COLUMNS: tuple[str, ...] = (
    "section",
    "statistic",
    "group",
    "unit",
    "observed",
    "twins_mean",
    "twins_sd",
    "n_replicates",
    "interval_low",
    "interval_high",
    "q_low",
    "q_high",
    "verdict",
    "note",
)
_KEYS = ["section", "statistic", "group"]


@dataclass(frozen=True)
class ModelCheck:
    """A predictive check.

    Attributes
    ----------
    table : pandas.DataFrame
        One row per statistic (columns :data:`CHECK_COLUMNS`): ``observed`` (the
        study's value), ``twins_mean`` and ``twins_sd`` over the ``n_replicates``
        replicates where it could be computed, ``interval_low``/``interval_high`` (the
        prediction interval at ``level``), ``q_low``/``q_high`` (the replicates' quantiles
        at (1 -+ level) / 2), ``verdict`` (``inside``, ``outside``, or ``not computed``
        with the reason in ``note``).
    replicates : pandas.DataFrame
        Every replicate's statistics: ``replicate`` and the columns of
        :func:`~papa_analysis.report.statistics.report_statistics`.
    level : float
        Coverage of the intervals.
    """

    table: pd.DataFrame
    replicates: pd.DataFrame
    level: float

    @property
    def share_inside(self) -> float:
        """Share of the computed rows whose observed value lies inside the interval."""
        decided = self.table[self.table["verdict"] != "not computed"]
        return float((decided["verdict"] == "inside").mean()) if len(decided) else float("nan")


def _replicate(item: tuple[Any, ...]) -> pd.DataFrame:
    design, actors, seed, config, r = item
    study = twin_study(design, actors, seed, config=config, name=f"{design.name}-twins-{r + 1}")
    # The analyses' own seed, drawn from the replicate's: with one seed for every twin, the
    # twins (one design, so as many rows) would share their tree folds, and the spread of a
    # cross-validated accuracy would leave out the folds' share, which the observed value has.
    analyses_seed = int(seed.generate_state(1)[0])
    return report_statistics(study, random_state=analyses_seed).assign(replicate=r)


def check_model(
    dataset: Any,
    actors: Actors,
    *,
    replicates: int = 20,
    random_state: RandomState = 0,
    report_seed: int = 0,
    config: StudyConfig | None = None,
    level: float = 0.95,
    observed: pd.DataFrame | None = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> ModelCheck:
    """Every statistic of the report, observed vs simulated from the twins.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study, with its frames.
    actors : Actors
        Every participant's parameters (:func:`~papa_analysis.simulate.read_actors`).
    replicates : int
        Twin studies (>= 2).
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Root seed of the twin studies: replicate ``r`` is replicate ``r`` of
        :func:`~papa_analysis.simulate.simulate_twins` with the same seed.
    report_seed : int, default 0
        The seed of the study's own analyses (gap statistic, tree folds), as ``papa report
        --seed``. Each twin's analyses draw their seed from the replicate's, so that the
        twins' spread holds the analyses' randomness as the observed value does.
    config : StudyConfig, optional
        Protocol (timing, decision mode) and geometry of the twin studies.
    level : float
        Coverage of the intervals (default 0.95).
    observed : pandas.DataFrame, optional
        The study's own statistics, :func:`~papa_analysis.report.statistics.report_statistics`
        of ``dataset`` with ``report_seed``, when already computed (checking two sets of
        actors against one study); computed here if None.
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over replicates; the result does
        not depend on them.

    Returns
    -------
    ModelCheck

    Raises
    ------
    InputError
        For invalid arguments, or a participant of ``dataset`` without parameters.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol, simulate_study
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=6))
    >>> study = simulate_study(n_hhi=2, n_deception=1, n_informed=0, random_state=1, config=cfg)
    >>> check = check_model(study, Actors.from_simulated(study), replicates=2, config=cfg)
    >>> check.table.columns[:5].tolist()
    ['section', 'statistic', 'group', 'unit', 'observed']
    """
    require_dataset(dataset, "check_model: dataset")
    require_instance(actors, "check_model: actors", Actors, "an Actors (read_actors)")
    check_integer(replicates, "check_model: replicates", minimum=2)
    level = check_fraction(level, "check_model: level")
    report_seed = check_integer(report_seed, "check_model: report_seed", minimum=0)
    if observed is not None:  # refused before simulating, as a missing twin is
        require_columns(observed, "check_model: observed", [*_KEYS, "value", "unit", "note"])
    design = study_design(dataset)
    design.casts(actors)  # every participant has a twin: refuse before simulating
    work = [
        (design, actors, seed, config, r)
        for r, seed in enumerate(spawn_seeds(random_state, replicates))
    ]
    simulated = pd.concat(
        parallel_map(
            _replicate, work, jobs=jobs, executor=executor,
            progress="twin studies" if progress else None,
        ),
        ignore_index=True,
    )  # fmt: skip
    if observed is None:
        observed = report_statistics(dataset, random_state=report_seed)
    return ModelCheck(compare(observed, simulated, level), simulated, level)


def compare(observed: pd.DataFrame, simulated: pd.DataFrame, level: float = 0.95) -> pd.DataFrame:
    """Set each observed statistic against its replicates (the table of :class:`ModelCheck`).

    Parameters
    ----------
    observed : pandas.DataFrame
        :func:`~papa_analysis.report.statistics.report_statistics` of the study.
    simulated : pandas.DataFrame
        The same for every replicate, with a ``replicate`` column.
    level : float
        Coverage of the intervals.

    Returns
    -------
    pandas.DataFrame
        Columns :data:`CHECK_COLUMNS`, rows in the observed table's order (then statistics
        only the replicates have).

    Examples
    --------
    >>> obs = pd.DataFrame({"section": ["a"], "statistic": ["s"], "group": ["g"],
    ...                     "value": [1.0], "unit": ["m"], "note": [""]})
    >>> sim = pd.concat([obs.assign(value=v, replicate=r) for r, v in enumerate([0.9, 1.2, 1.0])])
    >>> compare(obs, sim)["verdict"].tolist()
    ['inside']
    """
    for name, table, extra in (("observed", observed, []), ("simulated", simulated, ["replicate"])):
        if not isinstance(table, pd.DataFrame):
            raise InputError(f"compare: {name} must be a DataFrame, got {type(table).__name__}")
        missing = [c for c in (*_KEYS, "value", "unit", "note", *extra) if c not in table.columns]
        if missing:
            raise InputError(f"compare: {name} lacks the column(s) {missing}")
    level = check_fraction(level, "compare: level")
    sims = simulated.dropna(subset=["value"])
    stats = (
        sims.groupby(_KEYS, sort=False)["value"]
        .agg(
            twins_mean="mean",
            twins_sd="std",
            n_replicates="count",
            q_low=lambda v: float(np.quantile(v, (1 - level) / 2)),
            q_high=lambda v: float(np.quantile(v, (1 + level) / 2)),
        )
        .reset_index()
    )
    keys = pd.concat([observed[_KEYS], simulated[_KEYS]]).drop_duplicates(ignore_index=True)
    obs = observed.rename(columns={"value": "observed"})[[*_KEYS, "observed", "unit", "note"]]
    units = simulated.drop_duplicates(_KEYS)[[*_KEYS, "unit"]].rename(columns={"unit": "sim_unit"})
    notes = (
        simulated[simulated["note"].fillna("") != ""]
        .drop_duplicates(_KEYS)[[*_KEYS, "note"]]
        .rename(columns={"note": "sim_note"})
    )
    out = (
        keys.merge(obs, on=_KEYS, how="left")
        .merge(units, on=_KEYS, how="left")
        .merge(notes, on=_KEYS, how="left")
        .merge(stats, on=_KEYS, how="left")
    )
    out["unit"] = out["unit"].fillna(out["sim_unit"]).fillna("")
    out["n_replicates"] = out["n_replicates"].fillna(0).astype(int)
    n = out["n_replicates"].to_numpy(float)
    with np.errstate(invalid="ignore", divide="ignore"):
        q = student_t.ppf((1 + level) / 2, np.maximum(n - 1, 1))
        half = q * out["twins_sd"].to_numpy(float) * np.sqrt(1 + 1 / n)
    half = np.where(n >= 2, half, np.nan)
    out["interval_low"] = out["twins_mean"] - half
    out["interval_high"] = out["twins_mean"] + half
    value = out["observed"].to_numpy(float)
    computed = np.isfinite(value) & np.isfinite(half)
    inside = (value >= out["interval_low"]) & (value <= out["interval_high"])
    out["verdict"] = np.where(computed, np.where(inside, "inside", "outside"), "not computed")
    out["note"] = [
        _why(o, n_rep, obs_note, sim_note)
        for o, n_rep, obs_note, sim_note in zip(
            value, n, out["note"].fillna(""), out["sim_note"].fillna(""), strict=True
        )
    ]
    return out[list(CHECK_COLUMNS)]


def _why(observed: float, n: float, obs_note: str, sim_note: str) -> str:
    if not np.isfinite(observed):
        return f"not computed on the study: {obs_note}" if obs_note else "not computed on the study"
    if n < 2:
        return f"computed on {int(n)} twin studies (need 2): {sim_note}".rstrip(": ")
    return ""
