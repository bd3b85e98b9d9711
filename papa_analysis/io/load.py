"""Load and validate datasets: every problem is collected before anything is reported."""

from __future__ import annotations

import warnings
from collections.abc import Collection, Iterable, Iterator, Mapping, Sequence
from dataclasses import dataclass, replace
from pathlib import Path

import numpy as np
import pandas as pd
from pandas.api.types import union_categoricals

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.io.checks import (
    Origin,
    check_frames,
    check_keys,
    close_matches,
    coerce_table,
    sample_intervals,
    trial_spans,
)
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.integrity import check_file, check_rows, unlisted_files
from papa_analysis.io.package import DESCRIPTOR, Descriptor, Resource, read_descriptor
from papa_analysis.io.paths import as_path
from papa_analysis.io.plausibility import (
    PLAUSIBILITY_CHECKS,
    TRIAL_KEY,
    check_actors,
    check_completeness,
    check_conditions,
    check_rates,
    check_recording,
    check_side_b,
    check_targets,
    check_trial_events,
)
from papa_analysis.io.problems import DatasetError, DatasetWarning, Problem
from papa_analysis.io.read import read_table_file
from papa_analysis.schema import TABLES, table_schema

ColumnSelection = Mapping[str, Sequence[str]] | None


def validate_dataset(
    path: str | Path, *, fast: bool = False, silence: Collection[str] = ()
) -> list[Problem]:
    """Check a dataset folder against ``data_schema/`` and return **every** problem found.

    Frames are read one file (one session) at a time, so memory stays bounded by the
    largest session, not the dataset.

    Parameters
    ----------
    path : str or Path
        The dataset folder (holding ``datapackage.json``).
    fast : bool
        Skip the SHA-256 of each file (sizes and row counts are still compared with what
        ``datapackage.json`` records).
    silence : collection of str
        Plausibility warnings to leave out, by check name (see
        :data:`papa_analysis.io.plausibility.PLAUSIBILITY_CHECKS`).

    Returns
    -------
    list of Problem
        Empty when the dataset is valid. Warnings (e.g. unknown extra columns) are included
        with ``severity == "warning"``.

    Examples
    --------
    >>> problems = validate_dataset("tests/data/example-dataset")
    >>> [p for p in problems if p.severity == "error"]
    []
    """
    return scan_dataset(path, fast=fast, silence=silence).problems


def load_dataset(
    path: str | Path,
    *,
    sessions: Iterable[str] | None = None,
    columns: ColumnSelection = None,
    fast: bool = False,
    silence: Collection[str] = (),
    frames: bool = True,
) -> Dataset:
    """Load a dataset folder, validating it on the way.

    Memory: the loaded tables, plus one frames file's raw rows while it is converted (CSV
    is read as text, a few times the typed size). The frames dominate (about 50 bytes a
    row: 13 MB for a session of the default study, 400 MB for its 30 sessions); select
    ``sessions`` and ``columns``, use :func:`iter_sessions`, or pass ``frames=False`` to
    hold less.

    Parameters
    ----------
    path : str or Path
        The dataset folder (holding ``datapackage.json``).
    sessions : iterable of str, optional
        Read only these sessions (frames are partitioned by session on disk, so only their
        files are opened).
    columns : mapping of table name to column names, optional
        Read only these columns of a table (``{"frames": ["x", "y"]}``); key columns are
        always read.
    fast : bool
        Skip the SHA-256 check of each file.
    silence : collection of str
        Plausibility warnings not to emit, by check name.
    frames : bool, default True
        ``False``: check every frames file as usual (one at a time) but keep none; the
        returned frames table has its columns and no rows. For a caller that then reads one
        session at a time (``sessions=[...]``), as the report does.

    Returns
    -------
    Dataset

    Raises
    ------
    DatasetError
        When the dataset has any problem of severity ``"error"``; the message lists each
        with file, table, rows, column, value and what was expected.
    InputError
        When ``sessions`` or ``columns`` name sessions, tables or columns the dataset does
        not have (the closest names are listed).

    Warns
    -----
    DatasetWarning
        For each warning-level problem (the data are kept).

    Examples
    --------
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> sorted(ds.sessions["condition"])
    ['HAI-informed', 'HHI']
    """
    wanted = None if sessions is None else _session_list(sessions)
    _check_columns_arg(columns)
    scan = scan_dataset(
        path, sessions=wanted, columns=columns, fast=fast, silence=silence, keep_frames=frames
    )
    _raise_or_warn(str(path), scan.problems)
    tables = scan.tables
    return Dataset(
        participants=tables["participants"],
        sessions=tables["sessions"],
        blocks=tables["blocks"],
        trials=tables["trials"],
        frames=tables["frames"] if frames else _empty_frames(),
        questionnaire=tables.get("questionnaire"),
        meta=scan.meta,
    )


def iter_sessions(path: str | Path, *, columns: ColumnSelection = None) -> Iterator[Dataset]:
    """Yield the dataset one session at a time, so memory is bounded by the largest session.

    Each yielded :class:`Dataset` holds the full participants table and the rows of one
    session in every other table.

    Examples
    --------
    >>> [len(ds.sessions) for ds in iter_sessions("tests/data/example-dataset")]
    [1, 1]
    """
    folder = _folder(path)
    _check_columns_arg(columns)
    descriptor, problems = read_descriptor(folder)
    _raise_or_warn(str(folder), problems)
    sessions, _, problems = _read_resource(folder, descriptor, "sessions", None, None, fast=True)
    _raise_or_warn(str(folder), problems)
    # checked above, when called; reading happens as the caller iterates
    return (
        load_dataset(folder, sessions=[str(session)], columns=columns)
        for session in sessions["session_id"]
    )


def read_small_tables(path: str | Path) -> Dataset:
    """Every table but frames, typed, and the metadata, with no check beyond reading.

    The frames table has its columns and no rows. For a caller that checks the folder at
    the same time, with :func:`load_dataset` (``frames=False``) or :func:`validate_dataset`,
    and must not trust the tables before that check passes, as the report does.

    Raises
    ------
    DatasetError
        When the descriptor or a table cannot be read at all.

    Examples
    --------
    >>> small = read_small_tables("tests/data/example-dataset")
    >>> len(small.sessions), len(small.frames)
    (2, 0)
    """
    folder = _folder(path)
    descriptor, problems = read_descriptor(folder)
    if descriptor is None:
        raise DatasetError(str(folder), problems)
    tables: dict[str, pd.DataFrame] = {}
    for name in TABLES:
        if name == "frames" or name not in descriptor.resources:
            continue
        table, _, found = _read_resource(folder, descriptor, name, None, None, fast=True)
        problems += found
        if table is not None:
            tables[name] = table
    missing = [n for n in ("participants", "sessions", "blocks", "trials") if n not in tables]
    if missing or any(p.severity == "error" for p in problems):
        raise DatasetError(str(folder), problems)
    return Dataset(
        participants=tables["participants"],
        sessions=tables["sessions"],
        blocks=tables["blocks"],
        trials=tables["trials"],
        frames=_empty_frames(),
        questionnaire=tables.get("questionnaire"),
        meta=descriptor.meta,
    )


def read_session_frames(path: str | Path, session_id: str, *, fast: bool = False) -> pd.DataFrame:
    """One session's frames, typed as :func:`load_dataset` types them, read alone.

    Only the session's own files are read and checked (their recorded rows, size and hash,
    and the column types); the checks against the other tables are
    :func:`load_dataset`'s. For a caller that validated the dataset once
    (``load_dataset(path, frames=False)``) and then reads it one session at a time.

    Parameters
    ----------
    path : str or Path
        The dataset folder.
    session_id : str
        The session.
    fast : bool
        Skip the SHA-256 of the file.

    Returns
    -------
    pandas.DataFrame
        The session's frames (no rows when it has none).

    Raises
    ------
    DatasetError
        When the descriptor or the session's file has an error.

    Examples
    --------
    >>> len(read_session_frames("tests/data/example-dataset", "S01")) > 0
    True
    """
    folder = _folder(path)
    descriptor, problems = read_descriptor(folder)
    if descriptor is None:
        raise DatasetError(str(folder), problems)
    _raise_or_warn(str(folder), problems)
    resource = descriptor.resources["frames"]
    parts = []
    for rel in resource.paths:
        if resource.session_of(rel) not in (session_id, None):
            continue
        part, found = _read_file(folder, resource, rel, [str(session_id)], None, fast)
        _raise_or_warn(str(folder), found)
        if part is not None:
            parts.append(part)
    if not parts:
        return _empty_frames()
    return parts[0] if len(parts) == 1 else _concat(parts)


def validate_tables(dataset: Dataset) -> list[Problem]:
    """Check an in-memory :class:`Dataset` (e.g. fresh from the simulator) like a folder.

    Examples
    --------
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> validate_tables(ds)
    []
    """
    return typed_tables(dataset)[1]


def typed_tables(dataset: Dataset) -> tuple[dict[str, pd.DataFrame], list[Problem]]:
    """The dataset's tables converted to their schema types, and every problem found."""
    if not isinstance(dataset, Dataset):
        raise InputError(f"expected a Dataset, got {type(dataset).__name__}")
    typed: dict[str, pd.DataFrame] = {}
    problems: list[Problem] = []
    for name, df in dataset.tables().items():
        if not isinstance(df, pd.DataFrame):
            raise InputError(
                f"table {name!r}: expected a pandas DataFrame, got {type(df).__name__}"
            )
        table, found = coerce_table(df, table_schema(name), "")
        problems += found
        if table.empty:
            problems.append(Problem(name, "", "table has no rows"))
        typed[name] = table
    if any(p.severity == "error" for p in problems):
        return typed, problems
    origins = {n: Origin.single("") for n in typed}
    small = {n: t for n, t in typed.items() if n != "frames"}
    problems += _single_table_checks(small, origins, dataset.meta.geometry)
    problems += _small_table_checks(small, origins)
    problems += check_keys(typed, table_schema("frames"), origins["frames"])
    problems += check_frames(typed["frames"], dataset.meta.geometry, origins["frames"])
    problems += check_side_b(typed["frames"], typed["blocks"], origins["frames"])
    problems += check_recording(
        typed["frames"], dataset.meta.geometry, dataset.meta.nominal_rate_hz, ""
    )
    if not any(p.severity == "error" for p in problems):
        spans = trial_spans(typed["frames"])
        problems += _completeness_checks(small, spans, origins, dataset.meta.nominal_rate_hz)
    return typed, problems


@dataclass(frozen=True)
class Scan:
    """What one pass over a dataset folder found (see :func:`scan_dataset`).

    Attributes
    ----------
    meta : DatasetMeta or None
        The metadata (``None`` when the descriptor is unusable).
    tables : dict
        The typed tables read; ``frames`` only when kept.
    rows : dict
        Row count of every table read, frames included.
    spans : pandas.DataFrame
        Each trial's frame time range (:func:`~papa_analysis.io.checks.trial_spans`).
    rates : pandas.DataFrame
        ``file, session_id, rate_hz``: each frames file's median measured sampling rate.
    problems : list of Problem
    """

    meta: DatasetMeta | None
    tables: dict[str, pd.DataFrame]
    rows: dict[str, int]
    spans: pd.DataFrame
    rates: pd.DataFrame
    problems: list[Problem]


def scan_dataset(
    path: str | Path,
    *,
    sessions: list[str] | None = None,
    columns: ColumnSelection = None,
    fast: bool = False,
    silence: Collection[str] = (),
    keep_frames: bool = False,
) -> Scan:
    """Read and check a dataset folder in one pass, frames one file at a time.

    The small tables are read whole; each frames file is read, converted, checked against
    the trials and summarised (its trials' time ranges and sampling intervals), then
    dropped unless ``keep_frames``. Peak memory is the small tables plus one frames file.
    """
    folder = _folder(path)
    silence = _silence_list(silence)
    empty = Scan(None, {}, {}, trial_spans(_no_frames()), file_rates([]), [])
    descriptor, problems = read_descriptor(folder)
    if descriptor is None:
        return replace(empty, problems=problems)
    if sessions is None:
        listed = [DESCRIPTOR, *(p for r in descriptor.resources.values() for p in r.paths)]
        problems += unlisted_files(folder, listed)
    tables: dict[str, pd.DataFrame] = {}
    origins: dict[str, Origin] = {}
    for name in TABLES:
        if name == "frames" or name not in descriptor.resources:
            continue
        # the sessions table is read whole so that unknown requested ids can be named
        only = None if name == "sessions" else sessions
        table, origin, found = _read_resource(folder, descriptor, name, only, columns, fast=fast)
        problems += found
        if table is not None and name == "sessions" and sessions is not None:
            _check_requested(sessions, table)
            table = table[table["session_id"].astype(object).isin(sessions)]
            table = table.reset_index(drop=True)
        if table is not None:
            tables[name], origins[name] = table, origin
    problems += _single_table_checks(tables, origins, descriptor.meta.geometry)
    small_ok = not any(p.severity == "error" for p in problems)
    if small_ok:
        problems += _small_table_checks(tables, origins)
        small_ok = not any(p.severity == "error" for p in problems)
    frames = _scan_frames(
        folder, descriptor, sessions, columns, fast, tables if small_ok else None, keep_frames
    )
    problems += merge_across_files(frames.problems)
    rows = {name: len(t) for name, t in tables.items()}
    rows["frames"] = frames.rows
    if frames.table is not None:
        tables["frames"] = frames.table
    if not any(p.severity == "error" for p in problems):
        problems += check_rates(frames.rates)
        problems += _completeness_checks(
            tables, frames.spans, origins, descriptor.meta.nominal_rate_hz
        )
    problems = [p for p in problems if p.check is None or p.check not in silence]
    return Scan(descriptor.meta, tables, rows, frames.spans, frames.rates, problems)


@dataclass(frozen=True)
class _Frames:
    table: pd.DataFrame | None
    rows: int
    spans: pd.DataFrame
    rates: pd.DataFrame
    problems: list[Problem]


def _scan_frames(
    folder: Path,
    descriptor: Descriptor,
    sessions: list[str] | None,
    columns: ColumnSelection,
    fast: bool,
    tables: dict[str, pd.DataFrame] | None,
    keep: bool,
) -> _Frames:
    """Frames file by file; cross-table checks only when the other tables are sound."""
    parts, spans, rates, problems, rows = [], [], [], [], 0
    for rel, part, found in _frame_files(folder, descriptor, sessions, columns, fast):
        problems += found
        if part is None:
            continue
        rows += len(part)
        if any(p.severity == "error" for p in found):
            continue  # values not of their types: spans and rates would be meaningless
        if tables is not None:
            origin = Origin.single(rel)
            problems += check_keys({**tables, "frames": part}, table_schema("frames"), origin)
            problems += check_frames(part, descriptor.meta.geometry, origin)
            if "blocks" in tables:
                problems += check_side_b(part, tables["blocks"], origin)
            meta = descriptor.meta
            problems += check_recording(part, meta.geometry, meta.nominal_rate_hz, rel)
        spans.append(trial_spans(part))
        session = descriptor.resources["frames"].session_of(rel) or ""
        rates.append((rel, session, median_rate_hz(part)))
        if keep:
            parts.append(part)
    table = None
    if keep and parts:
        table = parts[0] if len(parts) == 1 else _concat(parts)
    if rows == 0 and sessions is None and descriptor.resources["frames"].paths:
        first = descriptor.resources["frames"].paths[0]
        if not any(p.severity == "error" for p in problems):
            problems.append(Problem("frames", first, "table has no rows"))
    return _Frames(
        table,
        rows,
        pd.concat(spans, ignore_index=True) if spans else trial_spans(_no_frames()),
        file_rates(rates),
        problems,
    )


def _frame_files(
    folder: Path,
    descriptor: Descriptor,
    sessions: list[str] | None,
    columns: ColumnSelection,
    fast: bool,
) -> Iterator[tuple[str, pd.DataFrame | None, list[Problem]]]:
    resource = descriptor.resources["frames"]
    for rel in resource.paths:
        part_session = resource.session_of(rel)
        if sessions is not None and part_session is not None and part_session not in sessions:
            continue
        part, found = _read_file(folder, resource, rel, sessions, columns, fast)
        yield rel, part, found


def file_rates(rows: list[tuple[str, str, float]]) -> pd.DataFrame:
    """``file, session_id, rate_hz`` from one tuple per frames file."""
    return pd.DataFrame(rows, columns=["file", "session_id", "rate_hz"])


def median_rate_hz(frames: pd.DataFrame) -> float:
    """The sampling rate (Hz) of the median interval between consecutive samples."""
    dt = sample_intervals(frames)
    positive = dt[dt > 0]
    return float(1 / np.median(positive)) if positive.size else float("nan")


def _empty_frames() -> pd.DataFrame:
    return pd.DataFrame({c: pd.Series(dtype=object) for c in table_schema("frames").field_names})


def _no_frames() -> pd.DataFrame:
    return pd.DataFrame({c: pd.Series(dtype=object) for c in TRIAL_KEY} | {"time": []})


def merge_across_files(problems: list[Problem]) -> list[Problem]:
    """One problem per kind: the same message in several frames files is listed once.

    The first file's rows are shown; the count covers every file.
    """
    merged: dict[tuple, list[Problem]] = {}
    for p in problems:
        merged.setdefault((p.table, p.column, p.message, p.severity, p.check), []).append(p)
    out = []
    for same in merged.values():
        first = same[0]
        if len(same) > 1 and first.rows:
            first = replace(
                first,
                message=first.message + f" (rows in {len(same)} files; rows shown are from the "
                "first)",
                n_rows=sum(p.n_rows for p in same),
            )
        out.append(first)
        if len(same) > 1 and not first.rows:
            out += same[1:]
    return out


def _single_table_checks(
    tables: Mapping[str, pd.DataFrame], origins: Mapping[str, Origin], geometry: TaskGeometry
) -> list[Problem]:
    """Checks that read one table alone: they run even when another table has errors."""
    problems: list[Problem] = []
    if "blocks" in tables:
        problems += check_actors(tables["blocks"], origins["blocks"])
    if "trials" in tables:
        problems += check_targets(tables["trials"], geometry, origins["trials"])
    if "sessions" in tables:
        problems += check_conditions(tables["sessions"], origins["sessions"])
    return problems


def _small_table_checks(
    tables: Mapping[str, pd.DataFrame], origins: Mapping[str, Origin]
) -> list[Problem]:
    """The keys between the small tables: only once every one of them has parsed."""
    problems: list[Problem] = []
    for name in tables:
        problems += check_keys(tables, table_schema(name), origins[name])
    return problems


def _completeness_checks(
    tables: Mapping[str, pd.DataFrame],
    spans: pd.DataFrame,
    origins: Mapping[str, Origin],
    nominal_rate_hz: float,
) -> list[Problem]:
    if not {"sessions", "blocks", "trials"} <= set(tables):
        return []
    return check_completeness(tables, spans, origins) + check_trial_events(
        tables["trials"], spans, origins["trials"], nominal_rate_hz
    )


def _folder(path: str | Path) -> Path:
    return as_path(path, "dataset folder")


def _silence_list(silence: Collection[str]) -> frozenset[str]:
    if isinstance(silence, str):
        silence = [silence]
    unknown = [s for s in silence if s not in PLAUSIBILITY_CHECKS]
    if unknown:
        raise InputError(
            f"silence: unknown check {unknown[0]!r}"
            f"{close_matches(str(unknown[0]), list(PLAUSIBILITY_CHECKS))}; "
            f"the checks are {list(PLAUSIBILITY_CHECKS)}"
        )
    return frozenset(silence)


def _session_list(sessions: Iterable[str]) -> list[str]:
    if isinstance(sessions, str):
        raise InputError("sessions must be a list of session ids, not a single string")
    if not isinstance(sessions, Iterable):
        raise InputError(f"sessions must be a list of session ids, got {sessions!r}")
    out = [str(s) for s in sessions]
    if not out:
        raise InputError("sessions must name at least one session")
    return out


def _check_requested(sessions: list[str], table: pd.DataFrame) -> None:
    known = [str(s) for s in table["session_id"]]
    unknown = sorted(set(sessions) - set(known))
    if unknown:
        raise InputError(
            f"requested sessions {unknown} are not in the dataset{close_matches(unknown[0], known)}"
        )


def _check_columns_arg(columns: ColumnSelection) -> None:
    """Unknown tables or columns in ``load_dataset(columns=...)``, with the closest names."""
    if columns is None:
        return
    if not isinstance(columns, Mapping):
        raise InputError(
            f"columns must map table names to column lists, got {type(columns).__name__}"
        )
    for table, names in columns.items():
        if table not in TABLES:
            raise InputError(
                f"columns: unknown table {table!r}{close_matches(str(table), list(TABLES))}"
            )
        if isinstance(names, str) or not isinstance(names, Iterable):
            raise InputError(f"columns[{table!r}] must be a list of column names, got {names!r}")
        fields = table_schema(table).field_names
        for name in names:
            if name not in fields:
                raise InputError(
                    f"columns: table {table!r} has no column {name!r}"
                    f"{close_matches(str(name), list(fields))}"
                )


def _raise_or_warn(where: str, problems: Sequence[Problem]) -> None:
    if any(p.severity == "error" for p in problems):
        raise DatasetError(where, problems)
    for p in problems:
        warnings.warn(str(p), DatasetWarning, stacklevel=3)


def _read_resource(
    folder: Path,
    descriptor: Descriptor,
    name: str,
    sessions: list[str] | None,
    columns: ColumnSelection,
    *,
    fast: bool,
) -> tuple[pd.DataFrame | None, Origin, list[Problem]]:
    resource = descriptor.resources[name]
    parts, files, problems = [], [], []
    for rel in resource.paths:
        part_session = resource.session_of(rel)
        if sessions is not None and part_session is not None and part_session not in sessions:
            continue
        typed, found = _read_file(folder, resource, rel, sessions, columns, fast)
        problems += found
        if typed is not None:
            parts.append(typed)
            files.append(rel)
    if not parts:
        return None, Origin.single(""), problems
    starts = np.cumsum([0] + [len(p) for p in parts[:-1]])
    table = parts[0] if len(parts) == 1 else _concat(parts)
    if table.empty and sessions is None:
        problems.append(Problem(name, files[0], "table has no rows"))
    return table, Origin(tuple(files), starts), problems


def _read_file(
    folder: Path,
    resource: Resource,
    rel: str,
    sessions: list[str] | None,
    columns: ColumnSelection,
    fast: bool,
) -> tuple[pd.DataFrame | None, list[Problem]]:
    """One file of a table, checked against its record, typed, filtered to ``sessions``."""
    name = resource.name
    schema = table_schema(name)
    wanted_cols = None
    if columns is not None and name in columns:
        keys = set(schema.primary_key) | {c for fk in schema.foreign_keys for c in fk.fields}
        wanted_cols = [c for c in schema.field_names if c in keys or c in set(columns[name])]
    record = resource.records.get(rel)
    problems = check_file(folder, rel, name, record, fast=fast)
    if problems:
        return None, problems
    raw, found = read_table_file(
        folder / rel, table=name, rel=rel, fmt=resource.format, columns=wanted_cols
    )
    problems += found
    if raw is None:
        return None, problems
    problems += check_rows(name, rel, record, len(raw))
    typed, found = coerce_table(raw, schema, rel, stored_types=resource.format == "parquet")
    del raw
    if wanted_cols is not None:
        typed = typed[[c for c in typed.columns if c in wanted_cols]]
    problems += found
    part_session = resource.session_of(rel)
    if part_session is not None and "session_id" in typed:
        stray = _differs(typed["session_id"], part_session)
        if stray.any():
            problems.append(
                Origin.single(rel).locate(
                    name,
                    "session_id",
                    stray,
                    f"row of another session in the partition file of session {part_session!r}",
                    typed["session_id"].to_numpy(),
                )
            )
    if sessions is not None and "session_id" in typed and part_session is None:
        typed = typed[typed["session_id"].astype(object).isin(sessions).to_numpy()]
    return typed.reset_index(drop=True), problems


def _concat(parts: list[pd.DataFrame]) -> pd.DataFrame:
    """Concatenate partitions, keeping categorical columns categorical.

    Partitions hold different categories (one session id each); pandas would fall back to
    one Python object per row for those columns, so the categoricals are joined on the
    union of their categories (sorted, as pandas sorts them when building from text).
    """
    categorical = [
        col
        for col in parts[0].columns
        if all(isinstance(p[col].dtype, pd.CategoricalDtype) for p in parts if col in p)
    ]
    joined = {
        col: pd.Series(union_categoricals([p[col] for p in parts], sort_categories=True), name=col)
        for col in categorical
    }
    out = pd.concat([p.drop(columns=categorical) for p in parts], ignore_index=True)
    for col in categorical:
        out[col] = joined[col]
    return out[list(parts[0].columns)]


def _differs(values: pd.Series, value: str) -> np.ndarray:
    """``values != value`` per row (missing counts as different), without materialising a
    categorical's rows as Python objects."""
    if isinstance(values.dtype, pd.CategoricalDtype):
        codes = values.cat.codes.to_numpy()
        same = np.asarray(values.cat.categories == value, dtype=bool)
        if not same.any():
            return np.ones(len(values), dtype=bool)
        return (codes < 0) | ~same[np.maximum(codes, 0)]
    return (values.astype(object) != value).to_numpy()
