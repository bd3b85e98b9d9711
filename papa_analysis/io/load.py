"""Load and validate datasets: every problem is collected before anything is reported."""

from __future__ import annotations

import warnings
from collections.abc import Iterable, Iterator, Mapping, Sequence
from pathlib import Path

import numpy as np
import pandas as pd
from pandas.api.types import union_categoricals

from papa_analysis.errors import InputError
from papa_analysis.io.checks import Origin, check_frames, check_keys, coerce_table
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.package import Descriptor, read_descriptor
from papa_analysis.io.problems import DatasetError, DatasetWarning, Problem
from papa_analysis.io.read import read_table_file
from papa_analysis.schema import TABLES, table_schema

ColumnSelection = Mapping[str, Sequence[str]] | None


def validate_dataset(path: str | Path) -> list[Problem]:
    """Check a dataset folder against ``data_schema/`` and return **every** problem found.

    Parameters
    ----------
    path : str or Path
        The dataset folder (holding ``datapackage.json``).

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
    _, problems = _load(Path(path), sessions=None, columns=None)
    return problems


def load_dataset(
    path: str | Path,
    *,
    sessions: Iterable[str] | None = None,
    columns: ColumnSelection = None,
) -> Dataset:
    """Load a dataset folder, validating it on the way.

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

    Returns
    -------
    Dataset

    Raises
    ------
    DatasetError
        When the dataset has any problem of severity ``"error"``; the message lists each
        with file, table, rows, column, value and what was expected.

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
    folder = Path(path)
    wanted = None if sessions is None else _session_list(sessions)
    dataset, problems = _load(folder, sessions=wanted, columns=columns)
    _raise_or_warn(str(folder), problems)
    assert dataset is not None  # no errors means every table was read
    return dataset


def iter_sessions(path: str | Path, *, columns: ColumnSelection = None) -> Iterator[Dataset]:
    """Yield the dataset one session at a time, so memory is bounded by the largest session.

    Each yielded :class:`Dataset` holds the full participants table and the rows of one
    session in every other table.
    """
    folder = Path(path)
    descriptor, problems = read_descriptor(folder)
    _raise_or_warn(str(folder), problems)
    assert descriptor is not None
    sessions, _, problems = _read_resource(folder, descriptor, "sessions", None, None)
    _raise_or_warn(str(folder), problems)
    assert sessions is not None
    for session in sessions["session_id"]:
        yield load_dataset(folder, sessions=[str(session)], columns=columns)


def validate_tables(dataset: Dataset) -> list[Problem]:
    """Check an in-memory :class:`Dataset` (e.g. fresh from the simulator) like a folder."""
    typed: dict[str, pd.DataFrame] = {}
    problems: list[Problem] = []
    for name, df in dataset.tables().items():
        schema = table_schema(name)
        table, found = coerce_table(df.reset_index(drop=True), schema, "")
        problems += found
        if table.empty:
            problems.append(Problem(name, "", "table has no rows"))
        typed[name] = table
    problems += _cross_checks(typed, dataset.meta, {n: Origin.single("") for n in typed})
    return problems


def _session_list(sessions: Iterable[str]) -> list[str]:
    if isinstance(sessions, str):
        raise InputError("sessions must be a list of session ids, not a single string")
    out = [str(s) for s in sessions]
    if not out:
        raise InputError("sessions must name at least one session")
    return out


def _raise_or_warn(where: str, problems: Sequence[Problem]) -> None:
    if any(p.severity == "error" for p in problems):
        raise DatasetError(where, problems)
    for p in problems:
        warnings.warn(str(p), DatasetWarning, stacklevel=3)


def _load(
    folder: Path, *, sessions: list[str] | None, columns: ColumnSelection
) -> tuple[Dataset | None, list[Problem]]:
    descriptor, problems = read_descriptor(folder)
    if descriptor is None:
        return None, problems
    tables: dict[str, pd.DataFrame] = {}
    origins: dict[str, Origin] = {}
    for name in TABLES:
        if name not in descriptor.resources:
            continue
        table, origin, found = _read_resource(folder, descriptor, name, sessions, columns)
        problems += found
        if table is not None:
            tables[name], origins[name] = table, origin
    if sessions is not None and "sessions" in tables:
        unknown = sorted(set(sessions) - set(tables["sessions"]["session_id"].astype(str)))
        if unknown:
            problems.append(
                Problem("sessions", "", f"requested sessions {unknown} are not in the dataset")
            )
    if any(p.severity == "error" for p in problems):
        return None, problems
    problems += _cross_checks(tables, descriptor.meta, origins)
    if any(p.severity == "error" for p in problems):
        return None, problems
    return Dataset(
        participants=tables["participants"],
        sessions=tables["sessions"],
        blocks=tables["blocks"],
        trials=tables["trials"],
        frames=tables["frames"],
        questionnaire=tables.get("questionnaire"),
        meta=descriptor.meta,
    ), problems


def _read_resource(
    folder: Path,
    descriptor: Descriptor,
    name: str,
    sessions: list[str] | None,
    columns: ColumnSelection,
) -> tuple[pd.DataFrame | None, Origin, list[Problem]]:
    schema = table_schema(name)
    resource = descriptor.resources[name]
    wanted_cols = None
    if columns is not None and name in columns:
        keys = set(schema.primary_key) | {c for fk in schema.foreign_keys for c in fk.fields}
        wanted_cols = [c for c in schema.field_names if c in keys or c in set(columns[name])]
    parts, files, problems = [], [], []
    for rel in resource.paths:
        part_session = resource.session_of(rel)
        if sessions is not None and part_session is not None and part_session not in sessions:
            continue
        raw, found = read_table_file(
            folder / rel, table=name, rel=rel, fmt=resource.format, columns=wanted_cols
        )
        problems += found
        if raw is None:
            continue
        typed, found = coerce_table(raw, schema, rel)
        if wanted_cols is not None:
            typed = typed[[c for c in typed.columns if c in wanted_cols]]
        problems += found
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
        parts.append(typed.reset_index(drop=True))
        files.append(rel)
    if not parts:
        return None, Origin.single(""), problems
    starts = np.cumsum([0] + [len(p) for p in parts[:-1]])
    table = parts[0] if len(parts) == 1 else _concat(parts)
    if table.empty and sessions is None:
        problems.append(Problem(name, files[0], "table has no rows"))
    return table, Origin(tuple(files), starts), problems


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


def _cross_checks(
    tables: dict[str, pd.DataFrame], meta: DatasetMeta, origins: Mapping[str, Origin]
) -> list[Problem]:
    problems: list[Problem] = []
    for name in tables:
        problems += check_keys(tables, table_schema(name), origins[name])
    if "frames" in tables:
        problems += check_frames(tables["frames"], meta.geometry, origins["frames"])
    return problems
