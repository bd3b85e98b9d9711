"""Write a dataset folder: validated first, written beside the target, then swapped in.

Replacing a dataset never passes through a moment without one: the new folder is written in
full under a hidden name, the old one is renamed aside, the new one renamed in, and only then
is the old one deleted (see :func:`save_dataset`).
"""

from __future__ import annotations

import glob
import json
import os
import re
import shutil
import tempfile
import uuid
from collections import deque
from collections.abc import Mapping
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from papa_analysis.errors import InputError
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.files import new_mode
from papa_analysis.io.integrity import FileRecord
from papa_analysis.io.load import typed_tables
from papa_analysis.io.package import DESCRIPTOR, Resource, descriptor_json
from papa_analysis.io.paths import as_path
from papa_analysis.io.problems import DatasetError
from papa_analysis.schema import TABLES, table_schema

NAME_RE = re.compile(r"^[a-z0-9][a-z0-9._-]*$")
#: Stored order of frames: the order the time checks and the per-trial analyses read them in.
FRAME_ORDER = ["block", "trial", "point", "time"]
#: Name tags of the hidden folders beside the target while a save swaps datasets.
NEW_TAG, OLD_TAG = ".papa-new-", ".papa-old-"


def save_dataset(
    dataset: Dataset,
    path: str | Path,
    *,
    format: Literal["parquet", "csv"] = "parquet",
    overwrite: bool = False,
    validate: bool = True,
) -> Path:
    """Write ``dataset`` as a dataset folder (``datapackage.json`` plus one file per table).

    The tables are validated first (unless ``validate=False``); an invalid dataset is not
    written. Output goes to a hidden folder beside ``path`` (``.<name>.papa-new-*``); when it
    is complete, an existing dataset at ``path`` is renamed aside (``.<name>.papa-old-*``),
    the new one renamed in, and the old one deleted. A crash at any step leaves the old or
    the new dataset whole, and the next save of ``path`` removes the hidden leftovers
    (restoring the old dataset if the crash came between the two renames). Frames are
    partitioned by session (``frames/session_id=<id>.parquet``) and stored sorted by block,
    trial, point and time.
    ``datapackage.json`` records each file's row count, size and SHA-256, which validation
    checks.

    Parameters
    ----------
    dataset : Dataset
        The tables and metadata.
    path : str or Path
        Folder to create.
    format : {"parquet", "csv"}
        File format of the tables.
    overwrite : bool
        Replace an existing dataset at ``path``. A folder that holds anything else (no
        ``datapackage.json`` of a papa-analysis dataset, or files it does not list) is never
        replaced.
    validate : bool, default True
        Check the tables against the schema before writing. ``False`` is for tables the
        toolkit has just built itself (the simulator, whose output the test suite
        validates), where a second check only costs time (seconds on a large study).

    Returns
    -------
    Path
        The folder written.

    Raises
    ------
    DatasetError
        If the tables do not satisfy the schema.
    InputError
        If ``path`` exists and ``overwrite`` is false, ``path`` is not a dataset, or the name
        or format is not valid.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> out = save_dataset(ds, tempfile.mkdtemp() + "/copy", format="csv")
    >>> (out / "datapackage.json").exists()
    True
    """
    if format not in ("parquet", "csv"):
        raise InputError(f"save_dataset: format must be 'parquet' or 'csv', got {format!r}")
    if not isinstance(dataset, Dataset):
        raise InputError(f"save_dataset: expected a Dataset, got {type(dataset).__name__}")
    if not NAME_RE.match(dataset.meta.name):
        raise InputError(
            f"save_dataset: dataset name {dataset.meta.name!r} must be lower case "
            "letters, digits, '.', '_' or '-', starting with a letter or digit"
        )
    target = check_target(path, overwrite=overwrite)
    if validate:
        typed, problems = typed_tables(dataset)
        if any(p.severity == "error" for p in problems):
            raise DatasetError(f"{dataset.meta.name} (in memory)", problems)
    else:
        typed = dataset.tables()
    with DatasetWriter(target, format=format, overwrite=overwrite) as writer:
        frames = typed.pop("frames")
        for session, part in frames.groupby("session_id", observed=True, sort=True):
            writer.add_frames(str(session), part)
        return writer.commit(dataset.meta, typed)


class DatasetWriter:
    """Write a dataset folder one session's frames at a time, swapped in whole at the end.

    :func:`save_dataset` writes through it; the simulator uses it to write each session as
    soon as it is simulated, so a study never has to fit in memory. Everything goes to a
    hidden folder beside ``path``; :meth:`commit` writes the small tables and the descriptor
    last and swaps the folder in as :func:`save_dataset` describes. Leaving the ``with``
    block without a commit (an exception, an interrupted simulation) deletes the hidden
    folder, and an existing dataset at ``path`` is left untouched.

    Parameters
    ----------
    path : str or Path
        Folder to create (checked at once with :func:`check_target`, so a refusal costs
        nothing).
    format : {"parquet", "csv"}
        File format of the tables.
    overwrite : bool
        Replace an existing dataset at ``path`` (never any other folder).

    Raises
    ------
    InputError
        If ``format`` is unknown or ``path`` may not be written.

    Examples
    --------
    >>> import tempfile
    >>> from papa_analysis.io import load_dataset
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> with DatasetWriter(tempfile.mkdtemp() + "/copy") as writer:
    ...     for session, part in ds.frames.groupby("session_id", observed=True):
    ...         writer.add_frames(str(session), part)
    ...     tables = {n: t for n, t in ds.tables().items() if n != "frames"}
    ...     out = writer.commit(ds.meta, tables)
    >>> sorted(p.name for p in (out / "frames").iterdir())
    ['session_id=S01.parquet', 'session_id=S02.parquet']
    """

    def __init__(
        self,
        path: str | Path,
        *,
        format: Literal["parquet", "csv"] = "parquet",
        overwrite: bool = False,
    ) -> None:
        if format not in ("parquet", "csv"):
            raise InputError(f"DatasetWriter: format must be 'parquet' or 'csv', got {format!r}")
        self._target = check_target(path, overwrite=overwrite)
        self._format = format
        self._tmp: Path | None = None
        self._pool: ThreadPoolExecutor | None = None
        self._writing: deque[tuple[str, str, Future[FileRecord]]] = deque()
        #: session id -> (file, record) of every frames file written
        self._frames: dict[str, tuple[str, FileRecord]] = {}

    def __enter__(self) -> DatasetWriter:
        self._target.parent.mkdir(parents=True, exist_ok=True)
        tmp = Path(
            tempfile.mkdtemp(prefix=f".{self._target.name}{NEW_TAG}", dir=self._target.parent)
        )
        self._tmp = tmp
        # mkdtemp makes the folder private (0o700); the dataset gets a new folder's usual mode
        tmp.chmod(new_mode(0o777))
        (tmp / "frames").mkdir()
        # Parquet encoding releases the GIL: a session is written while the caller prepares
        # the next, and no more than two wait in memory.
        self._pool = ThreadPoolExecutor(max_workers=2)
        return self

    def __exit__(self, *exc: object) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None
        if self._tmp is not None:  # not committed
            shutil.rmtree(self._tmp, ignore_errors=True)
            self._tmp = None

    def add_frames(self, session_id: str, frames: pd.DataFrame) -> None:
        """Write one session's frames (``frames/session_id=<id>.<format>``).

        The rows are stored sorted by block, trial, point and time; sessions may come in any
        order (the descriptor lists them by session id).

        Raises
        ------
        InputError
            If the session was added already or the writer is not open.
        """
        if self._tmp is None or self._pool is None:
            raise InputError("DatasetWriter.add_frames: use the writer in a with block")
        rel = f"frames/session_id={session_id}.{self._format}"
        if session_id in self._frames or any(s == session_id for s, _, _ in self._writing):
            raise InputError(
                f"DatasetWriter: the frames of session {session_id!r} were added twice"
            )
        frames = _schema_order(frames, "frames")
        if not _in_order(frames, FRAME_ORDER):
            frames = frames.sort_values(FRAME_ORDER, kind="stable")
        future = self._pool.submit(_write_recorded, frames, self._tmp / rel, self._format)
        self._writing.append((session_id, rel, future))
        while len(self._writing) >= 2:
            self._collect()

    def commit(self, meta: DatasetMeta, tables: Mapping[str, pd.DataFrame]) -> Path:
        """Write the other tables and the descriptor, then swap the folder in.

        Parameters
        ----------
        meta : DatasetMeta
            Name, geometry, sampling and provenance.
        tables : mapping of str to DataFrame
            Every table but frames (participants, sessions, blocks, trials, and optionally
            questionnaire).

        Returns
        -------
        Path
            The dataset folder.
        """
        if self._tmp is None:
            raise InputError("DatasetWriter.commit: use the writer in a with block, once")
        while self._writing:
            self._collect()
        tmp = self._tmp
        files = [self._frames[session] for session in sorted(self._frames)]
        frames = Resource("frames", tuple(rel for rel, _ in files), self._format, dict(files))
        resources: dict[str, Resource] = {}
        for name in (n for n in TABLES if n in tables or n == "frames"):
            if name == "frames":
                resources[name] = frames
                continue
            rel = f"{name}.{self._format}"
            record = _write_recorded(_schema_order(tables[name], name), tmp / rel, self._format)
            resources[name] = Resource(name, (rel,), self._format, {rel: record})
        schemas = {name: table_schema(name).to_json() for name in resources}
        # the descriptor is written last: a folder that has one holds every table file
        (tmp / DESCRIPTOR).write_text(
            json.dumps(descriptor_json(meta, resources, schemas), indent=2) + "\n",
            encoding="utf-8",
        )
        self._tmp = None
        _swap_in(tmp, self._target)
        return self._target

    def _collect(self) -> None:
        session, rel, future = self._writing.popleft()
        self._frames[session] = (rel, future.result())


def check_target(path: str | Path, *, overwrite: bool, flag: str = "overwrite=True") -> Path:
    """Check that a dataset may be written at ``path``; return it as a ``Path``.

    An interrupted earlier save of the same folder is finished first (see
    :func:`recover_interrupted_save`). An existing folder is replaced only when ``overwrite``
    is true **and** it holds a papa-analysis dataset and nothing else (or is empty), so a
    mistyped ``--out`` never deletes unrelated files. Command-line tools call this before
    doing their work, so a refusal costs nothing.

    Parameters
    ----------
    path : str or Path
        The folder to write.
    overwrite : bool
        Whether an existing dataset there may be replaced.
    flag : str
        How the caller spells the overwrite option, for the message.

    Returns
    -------
    Path

    Raises
    ------
    InputError
        When ``path`` exists and may not be replaced, saying why.

    Examples
    --------
    >>> import tempfile
    >>> check_target(tempfile.mkdtemp() + "/new", overwrite=False).name
    'new'
    """
    target = as_path(path, "dataset folder")
    recover_interrupted_save(target)
    if not target.exists() and not target.is_symlink():
        return target
    if not overwrite:
        raise InputError(f"{target} already exists (pass {flag} to replace it)")
    if target.is_symlink() or not target.is_dir():
        raise InputError(f"refusing to replace {target}: it is not a folder")
    reason = _not_a_dataset(target)
    if reason:
        raise InputError(
            f"refusing to replace {target}: {reason}. Only a folder holding a papa-analysis "
            "dataset (and nothing else) is replaced; choose another output folder or move "
            "the files away"
        )
    return target


def recover_interrupted_save(target: Path) -> None:
    """Finish what a save of ``target`` killed mid-way left beside it.

    A save writes ``.<name>.papa-new-*``, renames the old dataset to ``.<name>.papa-old-*``,
    renames the new one in and deletes the old. If the process died after the first rename,
    ``target`` is missing and the old dataset is whole under its hidden name: it is put back
    (the interrupted save never completed). Every other leftover is deleted.
    """
    parent = target.parent
    if not parent.is_dir():
        return
    old = sorted(parent.glob(f".{glob.escape(target.name)}{OLD_TAG}*"))
    if old and not target.exists() and (old[-1] / DESCRIPTOR).is_file():
        _rename(old[-1], target)
        old = old[:-1]
    for leftover in [*old, *parent.glob(f".{glob.escape(target.name)}{NEW_TAG}*")]:
        shutil.rmtree(leftover, ignore_errors=True)


def _not_a_dataset(folder: Path) -> str:
    """Why ``folder`` must not be replaced, or ``""`` when it is a dataset (or empty)."""
    entries = list(folder.rglob("*"))
    if not entries:
        return ""
    try:
        raw = json.loads((folder / DESCRIPTOR).read_text(encoding="utf-8"))
    except FileNotFoundError:
        return f"it holds no {DESCRIPTOR}, so it is not a dataset"
    except (OSError, UnicodeDecodeError, json.JSONDecodeError):
        return f"its {DESCRIPTOR} cannot be read"
    if not isinstance(raw, dict) or raw.get("profile") != "papa-dataset":
        return f"its {DESCRIPTOR} is not a papa-analysis dataset (profile 'papa-dataset')"
    listed = {DESCRIPTOR}
    for res in raw.get("resources", []):
        paths = res.get("path", []) if isinstance(res, dict) else []
        listed |= {paths} if isinstance(paths, str) else set(paths)
    stray = sorted(
        p.relative_to(folder).as_posix()
        for p in entries
        if (p.is_file() or p.is_symlink()) and p.relative_to(folder).as_posix() not in listed
    )
    if stray:
        shown = ", ".join(stray[:5]) + (f" (+{len(stray) - 5} more)" if len(stray) > 5 else "")
        return f"it holds files its {DESCRIPTOR} does not list: {shown}"
    return ""


def _swap_in(new: Path, target: Path) -> None:
    """Move ``new`` to ``target``; at every instant one whole dataset is on disk."""
    old = None
    if target.exists():
        old = target.with_name(f".{target.name}{OLD_TAG}{uuid.uuid4().hex[:12]}")
        try:
            _rename(target, old)
        except BaseException:
            shutil.rmtree(new, ignore_errors=True)
            raise
    try:
        _rename(new, target)
    except BaseException:
        if old is not None:
            _rename(old, target)
        shutil.rmtree(new, ignore_errors=True)
        raise
    if old is not None:
        # the new dataset is in place; a failure here leaves only a hidden folder that the
        # next save of this target deletes
        shutil.rmtree(old, ignore_errors=True)


def _rename(src: Path, dst: Path) -> None:
    """One rename, on its own so that tests can interrupt a save at each step."""
    os.rename(src, dst)


def _schema_order(df: pd.DataFrame, name: str) -> pd.DataFrame:
    """``df`` with its schema's columns first, in schema order, then any others."""
    columns = [c for c in table_schema(name).field_names if c in df.columns]
    columns += [c for c in df.columns if c not in columns]
    return df[columns]


def _write_recorded(df: pd.DataFrame, path: Path, fmt: str) -> FileRecord:
    """Write ``df`` (rows by position) to ``path`` and return its size, rows and hash."""
    _write(df.reset_index(drop=True), path, fmt)
    return FileRecord.of_file(path, len(df))


def _in_order(df: pd.DataFrame, keys: list[str]) -> bool:
    """Whether the rows are already sorted by ``keys`` as ``sort_values`` would sort them.

    Simulated frames arrive in order; checking is linear, sorting millions of rows is not.
    """
    if len(df) < 2:
        return True
    decided = np.zeros(len(df) - 1, dtype=bool)  # an earlier key already increases here
    for key in keys:
        column = df[key]
        if isinstance(column.dtype, pd.CategoricalDtype):
            values = column.cat.codes.to_numpy()  # sort_values orders categories by code
        elif column.hasnans or not pd.api.types.is_numeric_dtype(column.dtype):
            return False  # missing values and text: leave the order to sort_values
        else:
            values = column.to_numpy()
        step = np.diff(values)
        if (step[~decided] < 0).any():
            return False
        decided |= step > 0
    return True


def _write(df: pd.DataFrame, path: Path, fmt: str) -> None:
    if fmt == "parquet":
        table = pa.Table.from_pandas(df, preserve_index=False)
        # Dictionary-encoding the (nearly all distinct) float columns only costs time: it
        # tripled the write of a session's frames for a 3% smaller file.
        coded = [f.name for f in table.schema if not pa.types.is_floating(f.type)]
        pq.write_table(table, path, use_dictionary=coded)
    else:
        out = df.copy()
        for col in out.columns:
            if pd.api.types.is_bool_dtype(out[col].dtype):
                out[col] = out[col].map({True: "true", False: "false"}).astype(object)
        out.to_csv(path, index=False, na_rep="")
