"""Write a dataset folder: validated first, written to a temporary folder, then moved."""

from __future__ import annotations

import json
import re
import shutil
import tempfile
from collections import deque
from concurrent.futures import Future, ThreadPoolExecutor
from pathlib import Path
from typing import Literal

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from papa_analysis.errors import InputError
from papa_analysis.io.dataset import Dataset
from papa_analysis.io.load import validate_tables
from papa_analysis.io.package import DESCRIPTOR, Resource, descriptor_json
from papa_analysis.io.problems import DatasetError
from papa_analysis.schema import table_schema

NAME_RE = re.compile(r"^[a-z0-9][a-z0-9._-]*$")
#: Stored order of frames: the order the time checks and the per-trial analyses read them in.
FRAME_ORDER = ["block", "trial", "point", "time"]


def save_dataset(
    dataset: Dataset,
    path: str | Path,
    *,
    format: Literal["parquet", "csv"] = "parquet",
    overwrite: bool = False,
) -> Path:
    """Write ``dataset`` as a dataset folder (``datapackage.json`` plus one file per table).

    The tables are validated first; an invalid dataset is not written. Output goes to a
    temporary folder beside ``path`` and is moved into place only when complete, so a failure
    never leaves a partial dataset. Frames are partitioned by session
    (``frames/session_id=<id>.parquet``) and stored sorted by block, trial, point and time.

    Parameters
    ----------
    dataset : Dataset
        The tables and metadata.
    path : str or Path
        Folder to create.
    format : {"parquet", "csv"}
        File format of the tables.
    overwrite : bool
        Replace an existing folder at ``path``.

    Returns
    -------
    Path
        The folder written.

    Raises
    ------
    DatasetError
        If the tables do not satisfy the schema.
    InputError
        If ``path`` exists and ``overwrite`` is false, or the name or format is not valid.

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
    if not NAME_RE.match(dataset.meta.name):
        raise InputError(
            f"save_dataset: dataset name {dataset.meta.name!r} must be lower case "
            "letters, digits, '.', '_' or '-', starting with a letter or digit"
        )
    target = Path(path)
    if target.exists() and not overwrite:
        raise InputError(
            f"save_dataset: {target} already exists (pass overwrite=True to replace it)"
        )
    problems = validate_tables(dataset)
    if any(p.severity == "error" for p in problems):
        raise DatasetError(f"{dataset.meta.name} (in memory)", problems)
    target.parent.mkdir(parents=True, exist_ok=True)
    tmp = Path(tempfile.mkdtemp(prefix=f".{target.name}.", dir=target.parent))
    try:
        resources = _write_tables(dataset, tmp, format)
        schemas = {name: table_schema(name).to_json() for name in resources}
        (tmp / DESCRIPTOR).write_text(
            json.dumps(descriptor_json(dataset.meta, resources, schemas), indent=2) + "\n",
            encoding="utf-8",
        )
        if target.exists():
            shutil.rmtree(target)
        tmp.rename(target)
    except BaseException:
        shutil.rmtree(tmp, ignore_errors=True)
        raise
    return target


def _write_tables(dataset: Dataset, folder: Path, fmt: str) -> dict[str, Resource]:
    resources: dict[str, Resource] = {}
    for name, df in dataset.tables().items():
        columns = [c for c in table_schema(name).field_names if c in df.columns]
        columns += [c for c in df.columns if c not in columns]
        df = df[columns]
        if name == "frames":
            resources[name] = Resource(name, _write_frames(df, folder, fmt), fmt)
        else:
            rel = f"{name}.{fmt}"
            _write(df.reset_index(drop=True), folder / rel, fmt)
            resources[name] = Resource(name, (rel,), fmt)
    return resources


def _write_frames(df: pd.DataFrame, folder: Path, fmt: str) -> tuple[str, ...]:
    """One file per session, sorted by ``FRAME_ORDER``; returns their relative paths."""
    (folder / "frames").mkdir()
    paths = []
    # Parquet encoding releases the GIL: two sessions are written at a time, and no more
    # are held in memory at once.
    with ThreadPoolExecutor(max_workers=2) as pool:
        writing: deque[Future[None]] = deque()
        for session, part in df.groupby("session_id", observed=True, sort=True):
            if not _in_order(part, FRAME_ORDER):
                part = part.sort_values(FRAME_ORDER, kind="stable")
            rel = f"frames/session_id={session}.{fmt}"
            writing.append(pool.submit(_write, part.reset_index(drop=True), folder / rel, fmt))
            paths.append(rel)
            if len(writing) == 2:
                writing.popleft().result()
        for future in writing:
            future.result()
    return tuple(paths)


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
