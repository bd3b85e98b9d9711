"""Read one table file (Parquet or CSV) into a raw DataFrame, or say why it cannot be read.

CSV files are read as text, every column, so that type problems are reported by the schema
checks with row numbers rather than guessed by a parser. Quoted fields are ordinary CSV and
are accepted as their content (``"1.5"`` is the number 1.5).
"""

from __future__ import annotations

import csv
from collections.abc import Sequence
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

from papa_analysis.io.checks import CATEGORICAL_TABLES
from papa_analysis.io.problems import Problem

BOM = b"\xef\xbb\xbf"


def read_table_file(
    path: Path,
    *,
    table: str,
    rel: str,
    fmt: str,
    columns: Sequence[str] | None = None,
) -> tuple[pd.DataFrame | None, list[Problem]]:
    """Read ``path``; return the raw table (``None`` if unreadable) and the problems found.

    Parameters
    ----------
    path : Path
        The file.
    table : str
        Table name, for messages.
    rel : str
        The file's path relative to the dataset folder, for messages.
    fmt : {"parquet", "csv"}
        File format.
    columns : sequence of str, optional
        Read only these columns (those absent from the file are ignored here and reported by
        the schema checks if required).
    """
    if not path.is_file():
        return None, [Problem(table, rel, "file listed in datapackage.json does not exist")]
    if fmt == "parquet":
        return _read_parquet(path, table, rel, columns)
    return _read_csv(path, table, rel, columns)


def _read_parquet(
    path: Path, table: str, rel: str, columns: Sequence[str] | None
) -> tuple[pd.DataFrame | None, list[Problem]]:
    try:
        schema = pq.read_schema(path)
        wanted = None if columns is None else [c for c in columns if c in schema.names]
        # Text columns of a categorical table (frames: session, point, holder) are read as
        # dictionaries, so they arrive as pandas categoricals without one Python string per
        # row; other tables keep plain text.
        text = [
            f.name
            for f in schema
            if table in CATEGORICAL_TABLES
            and (pa.types.is_string(f.type) or pa.types.is_large_string(f.type))
            and (wanted is None or f.name in wanted)
        ]
        arrow = pq.read_table(path, columns=wanted, read_dictionary=text or None)
    except (pa.ArrowException, OSError) as exc:
        return None, [
            Problem(table, rel, f"cannot read the Parquet file (truncated or not Parquet?): {exc}")
        ]
    df = arrow.to_pandas()
    for name in text:
        # categories sorted, as pandas orders them when it builds a categorical from text
        df[name] = df[name].cat.reorder_categories(sorted(df[name].cat.categories))
    # pandas stores a filtered frame's index; rows are read by position, never aligned on it.
    # A named index (``set_index("session_id")``) is a column the writer moved aside.
    named = [n for n in df.index.names if n is not None and n not in df.columns]
    if named:
        df = df.reset_index(level=named)
    return df.reset_index(drop=True), []


def _read_csv(
    path: Path, table: str, rel: str, columns: Sequence[str] | None
) -> tuple[pd.DataFrame | None, list[Problem]]:
    problems: list[Problem] = []
    with path.open("rb") as fh:
        head = fh.read(65536)
    encoding = "utf-8"
    if head.startswith(BOM):
        encoding = "utf-8-sig"
        problems.append(
            Problem(
                table,
                rel,
                "file starts with a UTF-8 byte-order mark; it was read as UTF-8 without it",
                severity="warning",
            )
        )
    try:
        first_line = head.decode(encoding).splitlines()[0] if head.strip() else ""
    except UnicodeDecodeError as exc:
        return None, [Problem(table, rel, f"not UTF-8 text: {exc}")]
    if not first_line.strip():
        return None, [Problem(table, rel, "file is empty: expected a header line of column names")]
    if "," not in first_line:
        for sep, name in ((";", "semicolons"), ("\t", "tabs"), ("|", "pipes")):
            if sep in first_line:
                return None, [
                    Problem(
                        table,
                        rel,
                        f"the header is separated by {name}; expected comma-separated values",
                    )
                ]
    try:
        df = pd.read_csv(
            path,
            dtype=str,
            keep_default_na=False,
            encoding=encoding,
            quoting=csv.QUOTE_MINIMAL,
            usecols=_usecols(columns),
        )
    except (pd.errors.ParserError, UnicodeDecodeError, ValueError) as exc:
        return None, [Problem(table, rel, f"cannot parse the CSV file: {exc}")]
    return df, problems


def _usecols(columns: Sequence[str] | None):
    if columns is None:
        return None
    wanted = set(columns)
    return lambda name: name in wanted
