"""Reading the log files of a mapped import: which files make one recording, and their columns.

A recording is one primary file (ids, time, events) and, for each point logged in files of
its own (``[points.<name>] file``), the file whose name matches that point's pattern and is
otherwise the primary's name: ``S01_T03_RightHand.csv`` and ``S01_T03_LeftHand.csv`` with
patterns ``_RightHand`` and ``_LeftHand`` are one recording, ``S01_T03``.
"""

from __future__ import annotations

import os
import re
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.importers.mapping import Mapping, closest
from papa_analysis.importers.mocap import read_mocap

#: Text read as a missing number.
MISSING_TEXT = ("", "NA", "NaN", "nan", "null", "NULL", "None")
#: Field separators a header row may betray when the mapping names another.
DELIMITERS = {";": '";"', "\t": '"\\t"', "|": '"|"', ",": '","'}


@dataclass(frozen=True)
class Recording:
    """The files of one recording: the primary file and each own-file point's file."""

    primary: Path
    points: dict[str, Path]

    @property
    def paths(self) -> list[Path]:
        """Every file of the recording, the primary first."""
        return [self.primary, *self.points.values()]


def group_files(paths: list[Path], m: Mapping) -> list[Recording]:
    """The recordings the files make, in the order of their primary files.

    Raises
    ------
    InputError
        When a file matches two points' patterns, a recording lacks a point's file, or a
        point's file has no primary file.
    """
    own = m.own_points()
    if not own:
        return [Recording(p, {}) for p in paths]
    primary_pattern = m.primary_pattern()
    primaries: dict[str, Path] = {}
    members: dict[str, dict[str, Path]] = {}
    for path in paths:
        hits = [p for p in own if p.file is not None and p.file.search(path.name)]
        if len({p.file.pattern for p in hits if p.file}) > 1:
            raise InputError(
                f"{path}: the file name matches the different file patterns of "
                f"{[f'[points.{p.name}]' for p in hits]} in mapping {m.path}; points logged "
                "in the same files need the same pattern"
            )
        if not hits:
            if primary_pattern is not None:
                raise InputError(
                    f"{path}: the file name matches no [points.<name>] file pattern of mapping "
                    f"{m.path} ({[p.file.pattern for p in own if p.file]})"
                )
            primaries[_recording_key(path.name, None)] = path
            continue
        pattern = hits[0].file
        assert pattern is not None
        key = _recording_key(path.name, pattern)
        if primary_pattern is not None and pattern.pattern == primary_pattern.pattern:
            primaries[key] = path
        else:
            members.setdefault(key, {}).update({p.name: path for p in hits})
    recordings = []
    for key, primary in primaries.items():
        found = members.pop(key, {})
        lacking = [p.name for p in _secondary(m) if p.name not in found]
        if lacking:
            raise InputError(
                f"{primary}: no file for point(s) {lacking} of this recording ({key!r}); "
                f"the files given are {sorted(p.name for p in paths)}"
            )
        recordings.append(Recording(primary, found))
    for key, found in members.items():
        raise InputError(
            f"{sorted(str(p) for p in found.values())}: no primary file of recording {key!r} "
            "(the file with its ids and time) among the files given"
        )
    return recordings


def _secondary(m: Mapping) -> list:
    """Points logged in files other than the primary ones."""
    primary = m.primary_pattern()
    return [
        p
        for p in m.own_points()
        if primary is None or p.file is None or p.file.pattern != primary.pattern
    ]


def _recording_key(name: str, pattern: re.Pattern[str] | None) -> str:
    """The file name without the pattern's match and without its extension."""
    hit = pattern.search(name) if pattern is not None else None
    rest = name if hit is None else name[: hit.start()] + name[hit.end() :]
    return os.path.splitext(rest)[0]


def read_log(path: Path, m: Mapping, columns: list[str]) -> pd.DataFrame:
    """``columns`` of one log: time and coordinates as float64, everything else as text."""
    if not path.is_file():
        raise InputError(f"log file {path} does not exist")
    numeric = [c for c in m.numeric_columns() if c in columns]
    if m.format != "csv":
        table, unit = read_mocap(path, m.format)
        if unit is not None and unit != m.transform.units:
            raise InputError(
                f"{path}: the export's coordinates are in {unit!r} but mapping {m.path} says "
                f'[transform] units = "{m.transform.units}": set units = "{unit}"'
            )
        _require_columns(path, m, columns, [str(c) for c in table.columns], None)
        return table[columns].reset_index(drop=True)
    options: dict[str, Any] = {"sep": m.delimiter, "comment": m.comment, "decimal": m.decimal}
    try:
        header = pd.read_csv(path, nrows=0, **options)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the header row: {exc}") from None
    _require_columns(path, m, columns, [str(c) for c in header.columns], options)
    text = [c for c in columns if c not in numeric]
    try:
        table = pd.read_csv(
            path,
            usecols=columns,
            dtype={**dict.fromkeys(numeric, "float64"), **dict.fromkeys(text, str)},
            keep_default_na=False,
            na_values={c: list(MISSING_TEXT) for c in numeric},
            **options,
        )
    except ValueError as exc:
        _bad_number(path, m, numeric, options)
        raise InputError(f"{path}: cannot read the file: {exc}") from None
    except (pd.errors.ParserError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the file: {exc}") from None
    if table.empty:
        raise InputError(f"{path}: the file has a header but no rows")
    return table[columns]


def _require_columns(
    path: Path, m: Mapping, columns: list[str], present: list[str], options: dict | None
) -> None:
    missing = [c for c in columns if c not in present]
    if not missing:
        return
    if options is not None:
        line = path.open(encoding="utf-8", errors="replace").readline()
        seen = [d for d in DELIMITERS if d != m.delimiter and d in line]
        if seen:
            raise InputError(
                f"{path}: the header row is separated by {seen[0]!r}, not by "
                f"{m.delimiter!r} as mapping {m.path} says: set [file] delimiter = "
                f"{DELIMITERS[seen[0]]}"
            )
    shown = present if len(present) <= 12 else [*present[:12], "..."]
    column = missing[0]
    raise InputError(
        f"{path}: column {column!r} named by {m.where(column)} of mapping {m.path} is not in "
        f"the file{closest(column, present)}; the file's columns are {shown}"
        + (
            f" ({len(missing)} mapped columns are missing: {missing[:8]})"
            if len(missing) > 1
            else ""
        )
    )


def _bad_number(path: Path, m: Mapping, numeric: list[str], options: dict[str, Any]) -> None:
    """Raise an error naming the rows of numeric columns that hold no number."""
    raw = pd.read_csv(path, usecols=numeric, dtype=str, keep_default_na=False, **options)
    for column in numeric:
        values = raw[column].str.strip()
        text = values.where(~values.isin(MISSING_TEXT))
        if m.decimal == ",":
            text = text.str.replace(",", ".", regex=False)
        parsed = pd.to_numeric(text, errors="coerce")
        bad = np.flatnonzero(parsed.isna().to_numpy() & ~values.isin(MISSING_TEXT).to_numpy())
        if bad.size:
            rows = ", ".join(str(int(r) + 1) for r in bad[:10])
            commas = values.iloc[bad].str.fullmatch(r"-?\d+,\d+").any() and m.decimal == "."
            hint = '; the values have decimal commas: set [file] decimal = ","' if commas else ""
            raise InputError(
                f"{path}: column {column!r} ({m.where(column)}) row {int(bad[0]) + 1} holds "
                f"{raw[column].iloc[bad[0]]!r}, not a number "
                f"({bad.size} such row(s): {rows}{', ...' if bad.size > 10 else ''}){hint}"
            )
