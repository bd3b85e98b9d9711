"""Simulate sessions and whole studies as datasets in the recorded format.

A session is two actors at sides A and B working through the protocol's blocks: in HHI two
simulated humans, in HAI a simulated human (always starting on side A, as in the paper,
section 4.1.3) and PAPA. Each session draws from its own random stream (spawned from the
study seed), so a study's tables do not depend on how many processes ran it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Literal

import numpy as np
import pandas as pd

from papa_analysis import __version__
from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TARGET_COLORS, TaskGeometry
from papa_analysis.inputs import (
    RandomState,
    is_finite_number,
    is_integer,
    require_columns,
    require_instance,
    seed_sequence,
)
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.save import DatasetWriter
from papa_analysis.parallel import parallel_iter, parallel_map, spawn_seeds
from papa_analysis.schema import STUDY_CONDITIONS
from papa_analysis.simulate import kernel as K
from papa_analysis.simulate.actors import ActorParams, HumanPopulation, papa_actor
from papa_analysis.simulate.protocol import Protocol, pass_points, trial_schedule
from papa_analysis.simulate.tables import (
    color_codes,
    concat_tables,
    frames_arrays,
    frames_table,
    ordered,
    trials_table,
)

CONDITIONS: tuple[str, ...] = STUDY_CONDITIONS
#: Session-id prefix per condition.
PREFIXES: dict[str, str] = {"HHI": "hhi", "HAI-deception": "dec", "HAI-informed": "inf"}


def _default_shifts() -> dict[str, float]:
    return {"HHI": 0.0, "HAI-deception": 0.0, "HAI-informed": -0.10}


@dataclass(frozen=True)
class StudyConfig:
    """Everything a simulated study depends on besides its design and seed.

    Attributes
    ----------
    protocol : Protocol
        Blocks, trials, timing, task mechanics.
    geometry : TaskGeometry
        Table, targets, rest positions, contact distance, lift height.
    papa : ActorParams
        PAPA, and the centre of the human population's parameters.
    population : HumanPopulation
        Distributions of the simulated humans.
    sigma_s_shift : dict
        Per condition, the shift of the humans' ``sigma_s`` (equation 4). Negative = the human
        passes more. Default: ``-0.10`` in HAI-informed (the paper, section 4.2.1: informed
        participants passed 33.0 % against 24.4 % in HHI), 0 otherwise.

    Examples
    --------
    >>> StudyConfig().sigma_s_shift["HAI-informed"]
    -0.1
    """

    protocol: Protocol = field(default_factory=Protocol)
    geometry: TaskGeometry = field(default_factory=TaskGeometry)
    papa: ActorParams = field(default_factory=papa_actor)
    population: HumanPopulation = field(default_factory=HumanPopulation)
    sigma_s_shift: Mapping[str, float] = field(default_factory=_default_shifts)

    def __post_init__(self) -> None:
        for name, cls in (
            ("protocol", Protocol),
            ("geometry", TaskGeometry),
            ("papa", ActorParams),
            ("population", HumanPopulation),
        ):
            value = getattr(self, name)
            if not isinstance(value, cls):
                raise InputError(
                    f"StudyConfig: {name} must be a {cls.__name__}, got {type(value).__name__}"
                )
        unknown = sorted(set(self.sigma_s_shift) - set(CONDITIONS))
        if unknown:
            raise InputError(
                f"StudyConfig: sigma_s_shift has unknown conditions {unknown}; "
                f"expected some of {list(CONDITIONS)}"
            )
        for cond, shift in self.sigma_s_shift.items():
            if not (is_finite_number(shift)):
                raise InputError(
                    f"StudyConfig: sigma_s_shift[{cond!r}] must be a finite number, got {shift!r}"
                )
        self.protocol.check_geometry(self.geometry)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary, as recorded in a simulated dataset's provenance."""
        return _jsonable(
            {
                "protocol": self.protocol.to_dict(),
                "geometry": self.geometry.to_dict(),
                "papa": self.papa.to_dict(),
                "population": self.population.to_dict(),
                "sigma_s_shift": dict(self.sigma_s_shift),
            }
        )


def simulate_session(
    session_id: str = "s01",
    condition: str = "HHI",
    *,
    random_state: RandomState = None,
    config: StudyConfig | None = None,
) -> Dataset:
    """Simulate one session.

    Parameters
    ----------
    session_id : str
        Identifier (letters, digits, ``_ . -``).
    condition : {"HHI", "HAI-deception", "HAI-informed"}
        Two simulated humans, or a simulated human with PAPA.
    random_state : int, numpy.random.Generator, SeedSequence or None
        Random state (:func:`papa_analysis.inputs.seed_sequence`); the root's entropy is
        recorded in the provenance as ``seed``, so ``None`` (fresh entropy) or a Generator
        still gives a dataset that can be simulated again.
    config : StudyConfig, optional
        Protocol, geometry and actors; default :class:`StudyConfig`.

    Returns
    -------
    Dataset
        One session's tables (``meta.simulated`` is True; ``meta.provenance`` records the
        seed, the configuration and every actor's parameters).

    Raises
    ------
    InputError
        For an unknown condition or a malformed session id.

    Examples
    --------
    >>> from papa_analysis.simulate.protocol import Protocol
    >>> ds = simulate_session("s01", "HAI-informed", random_state=1,
    ...                       config=StudyConfig(protocol=Protocol(n_blocks=1, n_trials=5)))
    >>> ds.participants["kind"].tolist()
    ['human', 'agent']
    """
    config = StudyConfig() if config is None else config
    _check_condition(condition)
    root = seed_sequence(random_state)
    tables, actors = _simulate(session_id, condition, root, config)
    design = {"sessions": [[session_id, condition]]}
    meta = _meta(actors, config, root, design, "simulated-session")
    return Dataset(meta=meta, **concat_tables([tables]))


def simulate_study(
    *,
    n_hhi: int = 10,
    n_deception: int = 10,
    n_informed: int = 10,
    random_state: RandomState = None,
    config: StudyConfig | None = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
    name: str = "simulated-study",
) -> Dataset:
    """Simulate a study: ``n_hhi`` HHI pairs and ``n_deception`` + ``n_informed`` HAI sessions.

    The default is the paper's design (10 + 10 + 10 sessions, 2 blocks of 150 trials).

    Parameters
    ----------
    n_hhi, n_deception, n_informed : int
        Sessions per condition (session ids ``hhi01...``, ``dec01...``, ``inf01...``).
    random_state : int, numpy.random.Generator, SeedSequence or None
        Study seed. Session ``k`` (in the order HHI, deception, informed) uses child ``k`` of
        :func:`papa_analysis.parallel.spawn_seeds`, so results do not depend on ``jobs``.
        The root's entropy is recorded in the provenance as ``seed`` (also for ``None``,
        fresh entropy, and for a Generator, which is advanced by one draw).
    config : StudyConfig, optional
        Protocol, geometry and actors.
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over sessions: ``jobs`` worker
        processes (default 1, this process; ``None`` all cores), or an ``executor`` such as
        a ``dask.distributed.Client``; ``progress`` shows a bar.
    name : str
        Dataset name.

    Returns
    -------
    Dataset
        All sessions' tables, ``meta.simulated`` True.

    Raises
    ------
    InputError
        If a count is negative or all are zero.

    Examples
    --------
    >>> from papa_analysis.simulate.protocol import Protocol
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=5))
    >>> ds = simulate_study(n_hhi=1, n_deception=1, n_informed=0, random_state=3, config=cfg)
    >>> ds.sessions["condition"].tolist()
    ['HHI', 'HAI-deception']
    """
    plan = _StudyPlan.of("simulate_study", n_hhi, n_deception, n_informed, random_state, config)
    return plan.simulate(jobs=jobs, executor=executor, progress=progress, name=name)


@dataclass(frozen=True)
class SavedStudy:
    """What :func:`save_simulated_study` wrote.

    Attributes
    ----------
    path : Path
        The dataset folder.
    meta : DatasetMeta
        Its metadata (``provenance`` records the seed, design, configuration and actors).
    tables : dict of str to DataFrame
        Every table but frames (participants, sessions, blocks, trials), as written.
    frame_rows : int
        Rows written to the frames files.
    """

    path: Path
    meta: DatasetMeta
    tables: dict[str, pd.DataFrame]
    frame_rows: int


def save_simulated_study(
    path: str | Path,
    *,
    n_hhi: int = 10,
    n_deception: int = 10,
    n_informed: int = 10,
    random_state: RandomState = None,
    config: StudyConfig | None = None,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
    name: str = "simulated-study",
    format: Literal["parquet", "csv"] = "parquet",
    overwrite: bool = False,
) -> SavedStudy:
    """Simulate a study straight into a dataset folder, one session at a time.

    The folder is the one ``save_dataset(simulate_study(...), path, validate=False)`` writes
    for the same arguments, file for file and byte for byte, but each session's frames are
    written as soon as the session is simulated and then dropped: memory holds the small
    tables and the few sessions in flight (one per worker, two being written), not the
    study, so it stays flat in the number of sessions. The write is atomic as
    :func:`papa_analysis.io.save_dataset`'s: the folder is built beside ``path`` and
    swapped in only when complete, so an interrupted simulation leaves the previous
    dataset (or nothing) at ``path``.

    Parameters
    ----------
    path : str or Path
        Dataset folder to create (checked first, so a refusal costs nothing).
    n_hhi, n_deception, n_informed, random_state, config, jobs, executor, progress, name
        As :func:`simulate_study`; the same ``random_state`` gives the same files whatever
        ``jobs`` or ``executor``.
    format : {"parquet", "csv"}
        Table file format.
    overwrite : bool
        Replace an existing dataset at ``path`` (never any other folder).

    Returns
    -------
    SavedStudy
        The folder, its metadata, the small tables and the number of frame rows.

    Raises
    ------
    InputError
        As :func:`simulate_study`, and when ``path`` may not be written.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.simulate.protocol import Protocol
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=5))
    >>> saved = save_simulated_study(tempfile.mkdtemp() + "/study", n_hhi=1, n_deception=0,
    ...                              n_informed=1, random_state=3, config=cfg)
    >>> sorted(p.name for p in (saved.path / "frames").iterdir())
    ['session_id=hhi01.parquet', 'session_id=inf01.parquet']
    """
    plan = _StudyPlan.of(
        "save_simulated_study", n_hhi, n_deception, n_informed, random_state, config
    )
    return plan.save(
        path,
        jobs=jobs,
        executor=executor,
        progress=progress,
        name=name,
        format=format,
        overwrite=overwrite,
    )


@dataclass(frozen=True)
class _StudyPlan:
    """A study's sessions, their seeds and what its provenance records."""

    config: StudyConfig
    counts: dict[str, int]
    specs: list[tuple[str, str]]
    root: np.random.SeedSequence
    #: Per session, its given actors and blocks (None: the protocol's, drawn actors).
    casts: tuple[SessionCast | None, ...] | None = None
    #: What the provenance's design also records (e.g. the dataset a twin study copies).
    origin: Mapping[str, Any] = field(default_factory=dict)

    @classmethod
    def of(
        cls,
        caller: str,
        n_hhi: int,
        n_deception: int,
        n_informed: int,
        random_state: RandomState,
        config: StudyConfig | None,
    ) -> _StudyPlan:
        config = StudyConfig() if config is None else config
        require_instance(config, f"{caller}: config", StudyConfig, "a StudyConfig")
        counts = {"HHI": n_hhi, "HAI-deception": n_deception, "HAI-informed": n_informed}
        for cond, n in counts.items():
            if not (is_integer(n) and n >= 0):
                raise InputError(
                    f"{caller}: the number of {cond} sessions must be an integer >= 0, got {n!r}"
                )
        if sum(counts.values()) == 0:
            raise InputError(f"{caller}: at least one session is needed (all counts are 0)")
        specs = [
            (f"{PREFIXES[cond]}{k + 1:02d}", cond) for cond, n in counts.items() for k in range(n)
        ]
        return cls(config, counts, specs, seed_sequence(random_state))

    def work(self, executor: Any) -> list[tuple[Any, ...]]:
        """One task per session: session ``k`` gets child ``k`` of the root seed."""
        if executor is None:
            _load_kernel(self.config)
        seeds = spawn_seeds(self.root, len(self.specs))
        casts = self.casts or (None,) * len(self.specs)
        return [
            (sid, cond, s, self.config, cast)
            for (sid, cond), s, cast in zip(self.specs, seeds, casts, strict=True)
        ]

    def simulate(self, *, jobs: int | None, executor: Any, progress: bool, name: str) -> Dataset:
        """Every session, in memory, as one dataset."""
        results = parallel_map(
            _simulate_task, self.work(executor), jobs=jobs, executor=executor,
            progress="simulating sessions" if progress else None,
        )  # fmt: skip
        tables = concat_tables([t for t, _ in results])
        return Dataset(meta=self.meta([a for _, a in results], name), **tables)

    def save(
        self,
        path: str | Path,
        *,
        jobs: int | None,
        executor: Any,
        progress: bool,
        name: str,
        format: Literal["parquet", "csv"],
        overwrite: bool,
    ) -> SavedStudy:
        """Every session straight into the dataset folder ``path``, one at a time."""
        # Each frames file stores its session_id column as a categorical over every session
        # of the study, as the frames of a whole study in memory are saved.
        ids = sorted(sid for sid, _ in self.specs)
        small: list[dict[str, pd.DataFrame]] = [{} for _ in self.specs]
        actors: list[dict[str, Any]] = [{} for _ in self.specs]
        rows = 0
        with DatasetWriter(path, format=format, overwrite=overwrite) as writer:
            for i, (tables, people) in parallel_iter(
                _simulate_task, self.work(executor), jobs=jobs, executor=executor,
                progress="simulating sessions" if progress else None,
            ):  # fmt: skip
                frames = tables.pop("frames")
                sid = self.specs[i][0]
                frames["session_id"] = frames["session_id"].cat.set_categories(ids)
                writer.add_frames(sid, frames)
                rows += len(frames)
                small[i], actors[i] = tables, people
            meta = self.meta(actors, name)
            tables = concat_tables(small)
            return SavedStudy(writer.commit(meta, tables), meta, tables, rows)

    def meta(self, actors: list[dict[str, Any]], name: str) -> DatasetMeta:
        """The dataset's metadata, from every session's actors in session order."""
        design = {"sessions": [list(s) for s in self.specs], "counts": self.counts, **self.origin}
        merged: dict[str, Any] = {}
        for people in actors:
            merged.update(people)
        return _meta(merged, self.config, self.root, design, name)


def _simulate_task(item: tuple[Any, ...]) -> tuple[dict[str, pd.DataFrame], dict[str, Any]]:
    return _simulate(*item)


def _load_kernel(config: StudyConfig) -> None:
    """Compile the kernel, or load it from numba's cache, here and once.

    The local worker processes are forked from this one and inherit the machine code;
    otherwise each would load it again, or, with an empty cache, compile it again.
    """
    schedule = trial_schedule(
        np.random.default_rng(0), config.geometry, config.protocol, 1, "random"
    )
    simulate_block(config.papa, config.papa, schedule, config, np.random.default_rng(0))


def _check_condition(condition: str) -> None:
    if condition not in CONDITIONS:
        raise InputError(f"unknown condition {condition!r}; expected one of {list(CONDITIONS)}")


@dataclass(frozen=True)
class SessionCast:
    """A session's given actors and blocks, instead of the protocol's and the population's.

    Attributes
    ----------
    people : dict of str to ActorParams
        The session's participants by id.
    blocks : tuple of tuple
        One ``(block, phase, actor_A, actor_B, n_trials, layout)`` per block, in order
        (``layout`` as :func:`~papa_analysis.simulate.protocol.trial_schedule`'s).
    """

    people: Mapping[str, ActorParams]
    blocks: tuple[tuple[int, str, str, str, int, str], ...]


def _protocol_cast(
    session_id: str, condition: str, rng: np.random.Generator, config: StudyConfig
) -> SessionCast:
    """The protocol's blocks, with humans drawn from the population (and PAPA in HAI)."""
    shift = float(config.sigma_s_shift.get(condition, 0.0))
    first = config.population.draw(rng, config.papa, sigma_s_shift=shift)
    if condition == "HHI":
        second = config.population.draw(rng, config.papa, sigma_s_shift=shift)
        ids = (f"{session_id}-p1", f"{session_id}-p2")
    else:
        second = config.papa
        ids = (f"{session_id}-p1", f"{session_id}-papa")
    blocks = tuple(
        (row.block, row.phase, *((ids[1], ids[0]) if row.swap else ids), row.n_trials, row.layout)
        for row in config.protocol.blocks().itertuples(index=False)
    )
    return SessionCast(dict(zip(ids, (first, second), strict=True)), blocks)


def _simulate(
    session_id: str,
    condition: str,
    seed: np.random.SeedSequence,
    config: StudyConfig,
    cast: SessionCast | None = None,
) -> tuple[dict[str, pd.DataFrame], dict[str, Any]]:
    """One session's tables (participants, sessions, blocks, trials, frames) and actors.

    Without ``cast`` the session follows the protocol with humans drawn from the
    population; with it, its actors and blocks are the cast's (a digital twin's session).
    """
    _check_condition(condition)
    n_blocks = len(config.protocol.blocks()) if cast is None else len(cast.blocks)
    streams = seed.spawn(1 + n_blocks)
    if cast is None:
        cast = _protocol_cast(session_id, condition, np.random.default_rng(streams[0]), config)
    people = cast.people
    block_rows, trial_parts, frame_parts = [], [], []
    for (block, phase, on_a, on_b, n_trials, layout), stream in zip(
        cast.blocks, streams[1:], strict=True
    ):
        block_rng = np.random.default_rng(stream)
        schedule = trial_schedule(block_rng, config.geometry, config.protocol, n_trials, layout)
        rec, arrays = simulate_block(people[on_a], people[on_b], schedule, config, block_rng)
        block_rows.append((session_id, block, phase, on_a, on_b))
        trial_parts.append(trials_table(session_id, block, schedule, rec))
        frame_parts.append((block, arrays))
    blocks = pd.DataFrame(
        block_rows, columns=["session_id", "block", "phase", "actor_A", "actor_B"]
    )
    tables = {
        "participants": _participants(people),
        "sessions": ordered(
            "sessions",
            {
                "session_id": pd.array([session_id], dtype="string"),
                "condition": pd.array([condition], dtype="string"),
            },
        ),
        "blocks": ordered(
            "blocks",
            {
                c: blocks[c].astype("string") if blocks[c].dtype != np.int64 else blocks[c]
                for c in blocks.columns
            },
        ),
        "trials": pd.concat(trial_parts, ignore_index=True),
        "frames": frames_table(session_id, frame_parts),
    }
    return tables, {pid: a.to_dict() for pid, a in people.items()}


def simulate_block(
    actor_a: ActorParams,
    actor_b: ActorParams,
    schedule: pd.DataFrame,
    config: StudyConfig,
    rng: np.random.Generator,
) -> tuple[np.ndarray, dict[str, np.ndarray]]:
    """Run the compiled kernel for one block.

    Parameters
    ----------
    actor_a, actor_b : ActorParams
        The actors on sides A and B.
    schedule : pandas.DataFrame
        From :func:`papa_analysis.simulate.protocol.trial_schedule`.
    config : StudyConfig
        Protocol and geometry.
    rng : numpy.random.Generator
        The block's stream (advanced).

    Returns
    -------
    tuple
        The kernel's trial records ``(n_trials, N_RECORD)`` and the block's frame columns
        (:func:`papa_analysis.simulate.tables.frames_arrays`).

    Raises
    ------
    InputError
        If an argument is of the wrong type or ``schedule`` lacks a column.
    """
    for side, actor in (("actor_a", actor_a), ("actor_b", actor_b)):
        require_instance(actor, f"simulate_block: {side}", ActorParams, "an ActorParams")
    require_columns(schedule, "simulate_block: schedule", ["color", "disc_x", "disc_y", "iti_s"])
    require_instance(config, "simulate_block: config", StudyConfig, "a StudyConfig")
    require_instance(rng, "simulate_block: rng", np.random.Generator, "a numpy Generator")
    g, p = config.geometry, config.protocol
    prm = np.vstack([K.actor_vector(actor_a, g.rest("A")), K.actor_vector(actor_b, g.rest("B"))])
    targets = np.array([g.target(c) for c in TARGET_COLORS], dtype=float)
    pass_sets = np.stack([pass_points(g, side, p) for side in SIDES])
    n = len(schedule)
    task = np.empty(K.N_TASK)
    task[K.T_CONTACT], task[K.T_LIFT_H] = g.contact_distance_m, g.lift_height_m
    task[K.T_LIFT_V], task[K.T_LIFT_PEAK] = p.lift_speed_mps, p.lift_peak_m
    task[K.T_LIMIT] = p.time_limit_s
    task[K.T_DT], task[K.T_DT_JIT] = 1.0 / p.update_rate_hz, p.update_jitter
    task[K.T_LOG_DT], task[K.T_LOG_JIT] = 1.0 / p.log_rate_hz, p.log_jitter
    task[K.T_FIRST] = p.first_appear_s
    task[K.T_MODE] = float(p.decision_mode == "per-trial")
    task[K.T_MAX_TIME] = p.first_appear_s + n * (p.time_limit_s + p.iti_s[1] + 1.0) + 10.0
    cap = math.ceil(task[K.T_MAX_TIME] * p.log_rate_hz / (1.0 - p.log_jitter)) + 16
    log_t = np.empty(cap)
    log_trial = np.empty(cap, dtype=np.int32)
    log_pos = np.empty((cap, K.N_LOGPOS))
    log_holder = np.empty(cap, dtype=np.int8)
    rec = np.full((n, K.N_RECORD), np.nan)
    fs, ist = K.initial_state(prm)
    n_log, status = K.run_block(
        prm,
        targets,
        pass_sets,
        color_codes(schedule["color"]),
        schedule[["disc_x", "disc_y"]].to_numpy(dtype=float),
        schedule["iti_s"].to_numpy(dtype=float),
        task,
        fs,
        ist,
        rng,
        log_t,
        log_trial,
        log_pos,
        log_holder,
        rec,
    )
    if status != K.STATUS_OK:
        raise RuntimeError(f"simulate_block: the kernel stopped with status {status} (a bug)")
    arrays = frames_arrays(log_t[:n_log], log_trial[:n_log], log_pos[:n_log], log_holder[:n_log])
    return rec, arrays


def _participants(people: dict[str, ActorParams]) -> pd.DataFrame:
    ids = list(people)
    actors = list(people.values())
    return ordered(
        "participants",
        {
            "participant_id": pd.array(ids, dtype="string"),
            "kind": pd.array([a.kind for a in actors], dtype="string"),
            "height_m": np.array([a.height_m for a in actors], dtype=float),
            "arm_length_m": np.array([a.arm_length_m for a in actors], dtype=float),
            "waist_height_m": np.array([a.waist_height_m for a in actors], dtype=float),
            "sex": pd.array([a.sex for a in actors], dtype="string"),
            "age": pd.array([a.age for a in actors], dtype="Int64"),
        },
    )


def _meta(
    actors: dict[str, Any],
    config: StudyConfig,
    root: np.random.SeedSequence,
    design: dict[str, Any],
    name: str,
) -> DatasetMeta:
    # a spawned SeedSequence is its entropy plus its spawn key: record both to redo it
    seed = {"seed_spawn_key": list(root.spawn_key)} if root.spawn_key else {}
    provenance = {
        "generator": "papa_analysis.simulate",
        "version": __version__,
        "seed": _jsonable(root.entropy),
        **_jsonable(seed),
        "design": _jsonable(design),
        "config": config.to_dict(),
        "actors": _jsonable(actors),
    }
    return DatasetMeta(
        name=name,
        geometry=config.geometry,
        nominal_rate_hz=config.protocol.log_rate_hz,
        evenly_spaced=config.protocol.log_jitter == 0,
        simulated=True,
        provenance=provenance,
    )


def _jsonable(value: Any) -> Any:
    if isinstance(value, dict):
        return {str(k): _jsonable(v) for k, v in value.items()}
    if isinstance(value, list | tuple):
        return [_jsonable(v) for v in value]
    if isinstance(value, np.integer):
        return int(value)
    if isinstance(value, np.floating):
        return float(value)
    return value
