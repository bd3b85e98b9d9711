"""Write a dataset folder: validated first, written to a temporary folder, then moved."""

from __future__ import annotations

import json
import re
import shutil
import tempfile
from pathlib import Path
from typing import Literal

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
    validate: bool = True,
) -> Path:
    """Write ``dataset`` as a dataset folder (``datapackage.json`` plus one file per table).

    The tables are validated first (unless ``validate=False``); an invalid dataset is not
    written. Output goes to a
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
    if validate:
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
            (folder / "frames").mkdir()
            paths = []
            ordered = df.sort_values(["session_id", *FRAME_ORDER], kind="stable")
            for session, part in ordered.groupby("session_id", observed=True, sort=True):
                rel = f"frames/session_id={session}.{fmt}"
                _write(part.reset_index(drop=True), folder / rel, fmt)
                paths.append(rel)
            resources[name] = Resource(name, tuple(paths), fmt)
        else:
            rel = f"{name}.{fmt}"
            _write(df.reset_index(drop=True), folder / rel, fmt)
            resources[name] = Resource(name, (rel,), fmt)
    return resources


def _write(df: pd.DataFrame, path: Path, fmt: str) -> None:
    if fmt == "parquet":
        pq.write_table(pa.Table.from_pandas(df, preserve_index=False), path)
    else:
        out = df.copy()
        for col in out.columns:
            if pd.api.types.is_bool_dtype(out[col].dtype):
                out[col] = out[col].map({True: "true", False: "false"}).astype(object)
        out.to_csv(path, index=False, na_rep="")
