"""Digital twins: a study's own design simulated with each person replaced by their twin.

:func:`study_design` reads the design of a dataset (sessions and their conditions, each
block's phase, who stood on which side and its number of trials); :func:`simulate_twins`
and :func:`save_twin_studies` simulate that design with the parameters of an actors file
(:mod:`papa_analysis.simulate.actors_file`), so every participant of the study meets the
same partner, on the same sides, for as many trials, but with fresh discs and noise.
Replicate ``r`` uses child ``r`` of the root seed and session ``k`` of it child ``k`` of
that, so replicates do not depend on how many there are nor on how many workers run them.
"""

from __future__ import annotations

from dataclasses import dataclass, replace
from pathlib import Path
from typing import Any, Literal

import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import RandomState, check_integer, require_dataset, require_instance
from papa_analysis.io.dataset import Dataset
from papa_analysis.io.save import check_target
from papa_analysis.parallel import spawn_seeds
from papa_analysis.simulate.actors_file import Actors
from papa_analysis.simulate.study import SavedStudy, SessionCast, StudyConfig, _StudyPlan


@dataclass(frozen=True)
class StudyDesign:
    """A study's design: sessions, conditions and blocks (who, where, how many trials).

    Attributes
    ----------
    name : str
        The dataset it was read from.
    blocks : pandas.DataFrame
        One row per block: ``session_id``, ``condition``, ``block``, ``phase``,
        ``actor_A``, ``actor_B``, ``n_trials``, ``layout`` (``centre-green`` for a practice
        block whose discs are all green at one place, else ``random``), in session and
        block order.
    """

    name: str
    blocks: pd.DataFrame

    @property
    def participants(self) -> list[str]:
        """Every participant id of the design, sorted."""
        return sorted(set(self.blocks["actor_A"]) | set(self.blocks["actor_B"]))

    def casts(self, actors: Actors) -> list[tuple[str, str, SessionCast]]:
        """Each session's id, condition and cast with the twins of ``actors``.

        Raises
        ------
        InputError
            If the actors file lacks a participant of the design (every one missing is
            named).
        """
        require_instance(actors, "StudyDesign.casts: actors", Actors, "an Actors")
        missing = [p for p in self.participants if p not in actors.participants]
        if missing:
            raise InputError(
                f"the actors file ({actors.source or 'no source'}) has no parameters for "
                f"{len(missing)} participant(s) of {self.name!r}: {missing[:10]}"
                + (" ..." if len(missing) > 10 else "")
            )
        out = []
        for (sid, cond), rows in self.blocks.groupby(["session_id", "condition"], sort=False):
            ids = list(dict.fromkeys([*rows["actor_A"], *rows["actor_B"]]))
            blocks = tuple(
                (int(r.block), str(r.phase), str(r.actor_A), str(r.actor_B), int(r.n_trials),
                 str(r.layout))
                for r in rows.itertuples(index=False)
            )  # fmt: skip
            out.append(
                (str(sid), str(cond), SessionCast({p: actors.participants[p] for p in ids}, blocks))
            )
        return out


def study_design(dataset: Any) -> StudyDesign:
    """The design of ``dataset``: what a twin study simulates again.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        A study (frames are not needed).

    Returns
    -------
    StudyDesign

    Raises
    ------
    InputError
        If the dataset has no block with trials.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> design = study_design(load_dataset("tests/data/example-dataset", frames=False))
    >>> design.blocks.columns.tolist()[:4]
    ['session_id', 'condition', 'block', 'phase']
    """
    require_dataset(dataset, "study_design: dataset")
    trials = dataset.trials.astype({"session_id": str})
    keys = ["session_id", "block"]
    counts = trials.groupby(keys).size().rename("n_trials").reset_index()
    green = (
        trials.assign(
            g=trials["color"].astype(str) == "G",
            xy=trials["disc_x"].round(3).astype(str) + "," + trials["disc_y"].round(3).astype(str),
        )
        .groupby(keys)
        .agg(all_green=("g", "all"), places=("xy", "nunique"))
        .reset_index()
    )
    blocks = (
        dataset.blocks.astype({"session_id": str, "actor_A": str, "actor_B": str, "phase": str})
        .merge(dataset.sessions.astype({"session_id": str, "condition": str}), on="session_id")
        .merge(counts, on=keys)
        .merge(green, on=keys)
    )
    if blocks.empty:
        raise InputError(f"study_design: dataset {dataset.meta.name!r} has no block with trials")
    centre = (blocks["phase"] == "practice") & blocks["all_green"] & (blocks["places"] == 1)
    blocks["layout"] = centre.map({True: "centre-green", False: "random"})
    columns = ["session_id", "condition", "block", "phase", "actor_A", "actor_B", "n_trials"]
    table = blocks[[*columns, "layout"]].sort_values(["session_id", "block"], ignore_index=True)
    return StudyDesign(dataset.meta.name, table)


def _plan(
    design: StudyDesign, actors: Actors, root: Any, config: StudyConfig | None, caller: str
) -> _StudyPlan:
    require_instance(design, f"{caller}: design", StudyDesign, "a StudyDesign (study_design)")
    config = StudyConfig() if config is None else config
    require_instance(config, f"{caller}: config", StudyConfig, "a StudyConfig")
    # the twins' parameters already hold any condition effect (fitted per person)
    config = replace(config, sigma_s_shift={})
    casts = design.casts(actors)
    counts = pd.Series([c for _, c, _ in casts]).value_counts().to_dict()
    return _StudyPlan(
        config,
        {str(k): int(v) for k, v in counts.items()},
        [(sid, cond) for sid, cond, _ in casts],
        root,
        tuple(c for _, _, c in casts),
        {"twin_of": design.name, "actors_source": actors.source},
    )


def _replicate_seeds(random_state: RandomState, replicates: int) -> list[Any]:
    check_integer(replicates, "replicates", minimum=1)
    return spawn_seeds(random_state, replicates)


def simulate_twins(
    design: StudyDesign,
    actors: Actors,
    *,
    replicates: int = 1,
    random_state: RandomState = None,
    config: StudyConfig | None = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> list[Dataset]:
    """Simulate ``design`` ``replicates`` times with every participant's twin, in memory.

    Parameters
    ----------
    design : StudyDesign
        From :func:`study_design`.
    actors : Actors
        Every participant's parameters (:func:`~papa_analysis.simulate.read_actors`).
    replicates : int
        Studies to simulate.
    random_state : int, numpy.random.Generator, SeedSequence or None
        Root seed; replicate ``r`` uses its child ``r``.
    config : StudyConfig, optional
        Protocol (timing, decision mode) and geometry; its actors are not used.
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over each replicate's sessions.

    Returns
    -------
    list of Dataset
        One per replicate, named ``<design>-twins-<r>`` (from 1); each provenance records
        its seed and ``design.twin_of``.

    Raises
    ------
    InputError
        For a participant without parameters, or invalid arguments.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol, simulate_study
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=4))
    >>> study = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=1, config=cfg)
    >>> twins = simulate_twins(study_design(study), Actors.from_simulated(study), replicates=2,
    ...                        random_state=5, config=cfg)
    >>> [len(t.trials) for t in twins]
    [4, 4]
    """
    require_instance(actors, "simulate_twins: actors", Actors, "an Actors (read_actors)")
    seeds = _replicate_seeds(random_state, replicates)
    return [
        _plan(design, actors, seed, config, "simulate_twins").simulate(
            jobs=jobs, executor=executor, progress=progress, name=f"{design.name}-twins-{r + 1}"
        )
        for r, seed in enumerate(seeds)
    ]


def save_twin_studies(
    out: str | Path,
    design: StudyDesign,
    actors: Actors,
    *,
    replicates: int = 1,
    random_state: RandomState = None,
    config: StudyConfig | None = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
    format: Literal["parquet", "csv"] = "parquet",
    overwrite: bool = False,
) -> list[SavedStudy]:
    """Simulate the twins of ``design`` into ``out/replicate-001``, ``replicate-002``, ...

    Each replicate is written session by session, as
    :func:`~papa_analysis.simulate.save_simulated_study` writes a study (memory flat in the
    number of sessions, each folder swapped in only when whole); the same ``random_state``
    gives the datasets :func:`simulate_twins` returns.

    Parameters
    ----------
    out : str or Path
        Folder to hold the replicates (created; its parent must exist).
    design, actors, replicates, random_state, config, jobs, executor, progress
        As :func:`simulate_twins`.
    format : {"parquet", "csv"}
        Table file format.
    overwrite : bool
        Replace existing replicate datasets (never any other folder).

    Returns
    -------
    list of SavedStudy

    Raises
    ------
    InputError
        As :func:`simulate_twins`, and when a replicate's folder may not be written.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.simulate import Protocol, simulate_study
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=4))
    >>> study = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=1, config=cfg)
    >>> saved = save_twin_studies(tempfile.mkdtemp() + "/twins", study_design(study),
    ...                           Actors.from_simulated(study), random_state=5, config=cfg)
    >>> saved[0].path.name
    'replicate-001'
    """
    require_instance(actors, "save_twin_studies: actors", Actors, "an Actors (read_actors)")
    seeds = _replicate_seeds(random_state, replicates)
    plans = [_plan(design, actors, seed, config, "save_twin_studies") for seed in seeds]
    root = Path(out)
    if not root.parent.is_dir():
        raise InputError(f"{root}: its folder {root.parent} does not exist")
    targets = [root / f"replicate-{r + 1:03d}" for r in range(len(plans))]
    root.mkdir(exist_ok=True)
    for target in targets:  # every refusal before any simulation
        check_target(target, overwrite=overwrite, flag="--overwrite")
    return [
        plan.save(
            target,
            jobs=jobs,
            executor=executor,
            progress=progress,
            name=f"{design.name}-twins-{r + 1}",
            format=format,
            overwrite=overwrite,
        )
        for r, (plan, target) in enumerate(zip(plans, targets, strict=True))
    ]
