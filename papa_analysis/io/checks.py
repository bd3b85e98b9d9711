"""Vectorised checks of tables against their Table Schema.

Two stages. :func:`coerce_table` runs on each file's rows alone (so row numbers are the file's
own), turns raw columns into the schema's types and checks per-value constraints.
:func:`check_keys` and :func:`check_frames` then run on the concatenated table (primary keys,
foreign keys, time order, plausible positions) and report rows back in their own files through
an :class:`Origin`. Checks look at unique values where they can, so a ten-million-row frames
table costs a few passes over its columns, not a Python loop over rows.
"""

from __future__ import annotations

import difflib
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, replace

import numpy as np
import pandas as pd
import pyarrow as pa
import pyarrow.compute as pc

from papa_analysis.geometry import TaskGeometry
from papa_analysis.io.problems import SHOW_ROWS, Problem, row_problem
from papa_analysis.schema import FieldSpec, TableSchema

TRUE_VALUES = frozenset({"true", "True", "TRUE", "1"})
FALSE_VALUES = frozenset({"false", "False", "FALSE", "0"})
#: Columns stored as pandas categoricals in memory: few distinct values, many rows.
CATEGORICAL_TABLES = frozenset({"frames"})
#: How far (m) outside the table top a tracked position may plausibly be (hands above the
#: edge, a disc dropped at the rim); beyond it a unit mistake is more likely than a real pose.
POSITION_MARGIN_M = 0.5
#: Heights (m, relative to the table top) a tracked point can take: from the floor below a
#: table to above a tall actor's raised hand.
HEIGHT_RANGE_M = (-1.5, 3.0)
#: A gap between consecutive samples longer than this many typical intervals (and at least
#: ``JUMP_MIN_S``) is a time jump: loggers mark drop-outs with missing positions, not gaps.
JUMP_FACTOR = 100
JUMP_MIN_S = 5.0


@dataclass(frozen=True)
class Origin:
    """Which file each row of a concatenated table came from."""

    files: tuple[str, ...]
    starts: np.ndarray  # first global row of each file, ascending

    @classmethod
    def single(cls, file: str) -> Origin:
        """All rows from one file."""
        return cls((file,), np.array([0]))

    def locate(
        self,
        table: str,
        column: str | None,
        bad: np.ndarray,
        message: str,
        values: np.ndarray | None = None,
    ) -> Problem | None:
        """A problem for the rows in mask ``bad``, numbered within the first bad row's file."""
        positions = np.flatnonzero(bad)
        if positions.size == 0:
            return None
        which = np.searchsorted(self.starts, positions, side="right") - 1
        in_first = positions[which == which[0]]
        local = in_first[:SHOW_ROWS] - self.starts[which[0]]
        value = None
        if values is not None:
            v = values[positions[0]]
            value = repr(v.item() if isinstance(v, np.generic) else v)
        files_hit = np.unique(which)
        if files_hit.size > 1:
            message += f" (rows in {files_hit.size} files; rows shown are from the first)"
        return Problem(
            table,
            self.files[which[0]],
            message,
            column,
            tuple(int(r) + 1 for r in local),
            int(positions.size),
            value,
        )


def close_matches(name: str, candidates: Sequence[str]) -> str:
    """``" (did you mean 'x'?)"`` when a candidate is close to ``name``, else ``""``."""
    hits = difflib.get_close_matches(name, list(candidates), n=3, cutoff=0.6)
    if not hits:
        hits = [c for c in candidates if c.lower() == name.lower().strip()]
    return f" (did you mean {', '.join(repr(h) for h in hits)}?)" if hits else ""


def check_columns(df: pd.DataFrame, schema: TableSchema, file: str) -> list[Problem]:
    """Missing required columns (with close names) and unknown extra columns (warnings)."""
    problems = []
    present = [str(c) for c in df.columns]
    for name in schema.required:
        if name not in present:
            problems.append(
                Problem(
                    schema.name,
                    file,
                    f"required column is missing{close_matches(name, present)}; "
                    f"the table has {present}",
                    name,
                )
            )
    for name in present:
        if name not in schema.field_names:
            problems.append(
                Problem(
                    schema.name,
                    file,
                    "column is not in the schema; it is kept but no analysis reads it"
                    f"{close_matches(name, schema.field_names)}",
                    name,
                    severity="warning",
                )
            )
    return problems


def coerce_table(
    df: pd.DataFrame, schema: TableSchema, file: str, *, stored_types: bool = False
) -> tuple[pd.DataFrame, list[Problem]]:
    """Convert ``df``'s schema columns to their types and check per-value constraints.

    Returns the converted table (unknown columns kept as they are) and the problems found.
    Missing optional columns are added, all missing, so every table has every schema column.
    Rows are taken by position: whatever index ``df`` carries (a pandas index stored in a
    Parquet file after filtering rows) is never aligned on. With ``stored_types`` (a typed
    file such as Parquet), a number or boolean column stored as text is an error rather than
    parsed, since a writer that stored it so has mixed up its columns.
    """
    df = df.reset_index(drop=True)
    problems = check_columns(df, schema, file)
    out = {}
    n = len(df)
    for spec in schema.fields:
        if spec.name not in df.columns:
            if spec.required:
                continue
            out[spec.name] = _empty_column(spec, n, schema.name)
            continue
        column, type_problem = _coerce(df[spec.name], spec, schema, file, stored_types)
        if type_problem is not None:
            problems.append(type_problem)
        problems.extend(_value_problems(column, spec, schema, file))
        out[spec.name] = column
    for name in df.columns:
        if name not in out and name not in schema.field_names:
            out[name] = df[name]
    return pd.DataFrame(out, index=pd.RangeIndex(n)), problems


def _empty_column(spec: FieldSpec, n: int, table: str) -> pd.Series:
    dtype = {"number": "float64", "integer": "Int64", "boolean": "boolean"}.get(spec.type)
    if dtype is None:
        dtype = "category" if table in CATEGORICAL_TABLES else "string"
    return pd.Series(pd.array([pd.NA] * n if dtype != "float64" else [np.nan] * n, dtype=dtype))


def _is_missing_text(raw: pd.Series, missing: Sequence[str]) -> np.ndarray:
    return (raw.isna() | raw.isin(list(missing))).to_numpy()


def _plain_numbers(raw: pd.Series, missing: np.ndarray) -> pd.Series | None:
    """The numbers of a text column every value of which is plain number text, or None.

    Arrow parses a column of text (as a CSV file is read) some twenty times faster than
    ``pandas.to_numeric``, and gives the same numbers wherever it accepts the text. It
    refuses anything else (padding, decimal commas, units), and it reads every spelling of
    not-a-number ("NAN") as one, where only the schema's missing values ("nan", "NaN", "NA",
    "") may be missing: for those columns None sends the caller to the judgement of each
    value, which reports them.
    """
    if not isinstance(raw.array, pd.arrays.ArrowStringArray):
        return None
    text = pa.array(raw.array)  # the column's own Arrow data, not a copy
    text = pc.if_else(pa.array(missing), pa.scalar(None, text.type), text)
    try:
        numbers = pc.cast(text, pa.float64()).to_numpy(zero_copy_only=False)
    except pa.ArrowInvalid:
        return None
    if np.isnan(numbers[~missing]).any():
        return None
    return pd.Series(numbers, index=raw.index)


def _coerce(
    raw: pd.Series, spec: FieldSpec, schema: TableSchema, file: str, stored_types: bool
) -> tuple[pd.Series, Problem | None]:
    """One column to its schema type; the problem lists values that are not of the type."""
    textual = raw.dtype == object or isinstance(raw.dtype, pd.StringDtype | pd.CategoricalDtype)
    kind = spec.type
    if stored_types and textual and kind != "string" and raw.notna().any():
        return raw, Problem(
            schema.name,
            file,
            f"stored as text in the file; expected a column of type {kind} (the writer "
            "converted the values to strings: store them with their own type)",
            spec.name,
        )
    if kind == "string":
        if not textual and len(raw) and not raw.isna().all():
            return raw, Problem(
                schema.name,
                file,
                f"expected text ({spec.description.rstrip('.')}), got a {raw.dtype} column",
                spec.name,
            )
        values = raw.astype("category" if schema.name in CATEGORICAL_TABLES else "string")
        if isinstance(values.dtype, pd.CategoricalDtype):
            keep = [c for c in values.cat.categories if c not in schema.missing_values]
            values = values.cat.set_categories(keep)
        else:
            values = values.mask(values.isin(list(schema.missing_values)))
        return values, None
    if kind in ("number", "integer"):
        if textual:
            missing = _is_missing_text(raw, schema.missing_values)
            values, problem = _plain_numbers(raw, missing), None
            if values is None:  # some value is not plain number text: judge every value
                text = raw.astype("string").str.strip()
                numbers = pd.to_numeric(text.mask(missing), errors="coerce")
                bad = numbers.isna().to_numpy() & ~missing
                hint = ""
                if bad.any() and text[bad].str.fullmatch(r"-?\d+,\d+").any():
                    hint = " (decimal commas? use '.' as decimal mark)"
                problem = row_problem(
                    schema.name,
                    file,
                    spec.name,
                    bad,
                    raw.to_numpy() if bad.any() else None,
                    f"expected a number{hint}",
                )
                values = numbers.astype("float64")
        elif pd.api.types.is_bool_dtype(raw.dtype) or not pd.api.types.is_numeric_dtype(raw.dtype):
            return raw, Problem(
                schema.name, file, f"expected a number, got a {raw.dtype} column", spec.name
            )
        else:
            values, problem = raw.astype("float64"), None
        if kind == "integer":
            arr = values.to_numpy()
            frac = np.isfinite(arr) & (arr != np.round(arr))
            frac_problem = row_problem(
                schema.name, file, spec.name, frac, arr, "expected a whole number"
            )
            problem = problem or frac_problem
            values = values.where(~frac)
            values = (
                values.astype("int64")
                if not values.isna().any()
                else values.round().astype("Int64")
            )
        return values, problem
    if kind == "boolean":
        if pd.api.types.is_bool_dtype(raw.dtype):
            return raw.astype("boolean"), None
        text = raw.astype("string")
        missing = _is_missing_text(raw, schema.missing_values)
        truthy = text.isin(list(TRUE_VALUES)).fillna(False).to_numpy()
        falsy = text.isin(list(FALSE_VALUES)).fillna(False).to_numpy()
        bad = ~(truthy | falsy | missing)
        values = pd.Series(pd.array(np.where(truthy, True, False), dtype="boolean"))
        values[missing] = pd.NA
        return values, row_problem(
            schema.name,
            file,
            spec.name,
            bad,
            raw.to_numpy() if bad.any() else None,
            "expected true or false",
        )
    raise NotImplementedError(f"schema type {kind!r} of {schema.name}.{spec.name} is not supported")


def _value_problems(
    values: pd.Series, spec: FieldSpec, schema: TableSchema, file: str
) -> list[Problem]:
    problems: list[Problem | None] = []
    isna = values.isna().to_numpy()
    if spec.required:
        problems.append(
            row_problem(
                schema.name, file, spec.name, isna, None, "missing value in a required field"
            )
        )
    if spec.enum is not None or spec.pattern is not None:
        allowed = _allowed_mask(values, spec)
        if allowed is not None:
            what = (
                f"one of {list(spec.enum)}"
                if spec.enum is not None
                else f"text matching {spec.pattern!r}"
            )
            bad = ~allowed & ~isna
            # a text column as an object array takes seconds at millions of rows: only to quote
            shown = values.to_numpy() if bad.any() else None
            problems.append(
                row_problem(schema.name, file, spec.name, bad, shown, f"expected {what}")
            )
    if spec.max_length is not None:
        long = _too_long(values, spec.max_length)
        problems.append(
            row_problem(
                schema.name,
                file,
                spec.name,
                long,
                values.to_numpy() if long.any() else None,
                f"expected at most {spec.max_length} characters (ids name files on disk)",
            )
        )
    if spec.type in ("number", "integer"):
        arr = values.to_numpy(dtype="float64", na_value=np.nan)
        if spec.type == "number":
            problems.append(
                row_problem(
                    schema.name, file, spec.name, np.isinf(arr), arr, "expected a finite number"
                )
            )
        unit = f" {spec.unit}" if spec.unit else ""
        if spec.minimum is not None:
            problems.append(
                row_problem(
                    schema.name,
                    file,
                    spec.name,
                    arr < spec.minimum,
                    arr,
                    f"expected at least {spec.minimum}{unit}",
                )
            )
        if spec.maximum is not None:
            problems.append(
                row_problem(
                    schema.name,
                    file,
                    spec.name,
                    arr > spec.maximum,
                    arr,
                    f"expected at most {spec.maximum}{unit}",
                )
            )
    return [p for p in problems if p is not None]


def _too_long(values: pd.Series, limit: int) -> np.ndarray:
    """Rows whose text is longer than ``limit``; categoricals are judged once per category."""
    if isinstance(values.dtype, pd.CategoricalDtype):
        return _per_category(values, [len(str(c)) > limit for c in values.cat.categories])
    return (values.astype("string").str.len() > limit).fillna(False).to_numpy(dtype=bool)


def _allowed_mask(values: pd.Series, spec: FieldSpec) -> np.ndarray | None:
    """Which rows hold an allowed value, judged once per distinct value."""
    if isinstance(values.dtype, pd.CategoricalDtype):
        uniques = np.asarray(values.cat.categories, dtype=object)
    else:
        uniques = pd.unique(values.dropna().to_numpy(dtype=object))
    if len(uniques) == 0:
        return None
    if spec.enum is not None:
        ok = np.array([u in spec.enum for u in uniques], dtype=bool)
    else:
        rx = re.compile(spec.pattern)  # type: ignore[arg-type]
        ok = np.array([isinstance(u, str) and rx.fullmatch(u) is not None for u in uniques])
    if isinstance(values.dtype, pd.CategoricalDtype):
        return _per_category(values, ok)
    return values.isin(uniques[ok].tolist()).to_numpy()


def _per_category(values: pd.Series, judged: Sequence[bool] | np.ndarray) -> np.ndarray:
    """Each row's category's judgement (False for a missing value), through the codes."""
    codes = values.cat.codes.to_numpy()
    return np.append(np.asarray(judged, dtype=bool), False)[codes]


def check_keys(
    tables: Mapping[str, pd.DataFrame], schema: TableSchema, origin: Origin
) -> list[Problem]:
    """Primary key, unique fields and foreign keys of one table against the others."""
    df = tables[schema.name]
    problems: list[Problem | None] = []
    pk = [c for c in schema.primary_key if c in df.columns]
    if pk and len(pk) == len(schema.primary_key) and schema.name != "frames":
        # frames' key is implied by strictly increasing time (check_frames), far cheaper
        dup = df.duplicated(pk, keep="first").to_numpy()
        problems.append(
            origin.locate(
                schema.name,
                ",".join(pk),
                dup,
                f"duplicate primary key {tuple(pk)}",
                _key_repr(df, pk, dup),
            )
        )
    for spec in schema.fields:
        if spec.unique and spec.name in df.columns and [spec.name] != pk:
            dup = df.duplicated([spec.name]).to_numpy()
            problems.append(
                origin.locate(
                    schema.name,
                    spec.name,
                    dup,
                    "duplicate value in a unique field",
                    df[spec.name].to_numpy(),
                )
            )
    for fk in schema.foreign_keys:
        target = tables.get(fk.resource)
        if target is None or not set(fk.fields) <= set(df.columns):
            continue
        if not set(fk.ref_fields) <= set(target.columns):
            continue
        bad = _dangling(df, list(fk.fields), target, list(fk.ref_fields))
        problems.append(
            origin.locate(
                schema.name,
                ",".join(fk.fields),
                bad,
                f"no matching row in table {fk.resource!r} ({', '.join(fk.ref_fields)})",
                _key_repr(df, list(fk.fields), bad),
            )
        )
    return [p for p in problems if p is not None]


def _key_repr(df: pd.DataFrame, cols: list[str], bad: np.ndarray) -> np.ndarray | None:
    if not bad.any():
        return None
    out = np.empty(len(df), dtype=object)
    first = int(np.flatnonzero(bad)[0])
    out[first] = tuple(_plain(df[c].iloc[first]) for c in cols)
    return out


def _plain(v: object) -> object:
    return v.item() if isinstance(v, np.generic) else v


def _dangling(
    df: pd.DataFrame, cols: list[str], target: pd.DataFrame, ref: list[str]
) -> np.ndarray:
    """Rows of ``df`` whose key is absent from ``target``; looks up each distinct key once."""
    # column by column: selecting the key columns of a table of frames as one DataFrame
    # copies them, which took most of this check's time
    has_na = np.logical_or.reduce([df[c].isna().to_numpy() for c in cols])
    codes, _ = pd.factorize(_group_codes(df, cols))
    first = np.full(codes.max() + 1 if codes.size else 0, -1, dtype=np.int64)
    first[codes[::-1]] = np.arange(len(codes) - 1, -1, -1)
    distinct = pd.MultiIndex.from_arrays([df[c].iloc[first].astype(object) for c in cols])
    present = distinct.isin(pd.MultiIndex.from_arrays([target[c].astype(object) for c in ref]))
    return ~present[codes] & ~has_na


def check_frames(frames: pd.DataFrame, geometry: TaskGeometry, origin: Origin) -> list[Problem]:
    """Time strictly increasing per trial and point, without isolated jumps; positions
    plausibly in metres."""
    problems: list[Problem | None] = []
    keys = ["session_id", "block", "trial", "point"]
    if not {*keys, "time"} <= set(frames.columns) or frames.empty:
        return []
    group = _group_codes(frames, keys)
    time = frames["time"].to_numpy(dtype="float64", na_value=np.nan)
    order = np.argsort(group, kind="stable")
    g, t = group[order], time[order]
    same = np.zeros(len(g), dtype=bool)
    same[1:] = g[1:] == g[:-1]
    bad_sorted = np.zeros(len(g), dtype=bool)
    bad_sorted[1:] = same[1:] & ~(t[1:] > t[:-1])
    bad = np.zeros(len(g), dtype=bool)
    bad[order[bad_sorted]] = True
    problems.append(
        origin.locate(
            "frames",
            "time",
            bad,
            "time does not increase within its trial and point (a repeated or earlier time stamp)",
            time,
        )
    )
    problems.append(_time_jumps(t, same, order, origin, time))
    bounds = (
        ("x", -POSITION_MARGIN_M, geometry.table_length_m + POSITION_MARGIN_M),
        ("y", -POSITION_MARGIN_M, geometry.table_width_m + POSITION_MARGIN_M),
        ("z", *HEIGHT_RANGE_M),
    )
    for axis, low, high in bounds:
        if axis not in frames.columns:
            continue
        v = frames[axis].to_numpy(dtype="float64", na_value=np.nan)
        outside = (v < low) | (v > high)
        if outside.any():
            where = "far from the table top" if axis == "z" else "far outside the table"
            problems.append(
                origin.locate(
                    "frames",
                    axis,
                    outside,
                    f"position {where} (expected metres within {low} to {high})"
                    f"{_unit_hint(v, high)}",
                    v,
                )
            )
    return [p for p in problems if p is not None]


def _time_jumps(
    t: np.ndarray, same: np.ndarray, order: np.ndarray, origin: Origin, time: np.ndarray
) -> Problem | None:
    """One gap between consecutive samples far longer than the file's typical interval."""
    dt = np.full(len(t), np.nan)
    dt[1:] = t[1:] - t[:-1]
    dt[~same] = np.nan
    positive = dt[np.isfinite(dt) & (dt > 0)]
    if positive.size == 0:
        return None
    limit = max(JUMP_FACTOR * float(np.median(positive)), JUMP_MIN_S)
    jump_sorted = np.isfinite(dt) & (dt > limit)
    if not jump_sorted.any():
        return None
    jump = np.zeros(len(t), dtype=bool)
    jump[order[jump_sorted]] = True
    found = origin.locate(
        "frames",
        "time",
        jump,
        f"time jumps by {float(np.nanmax(dt[jump_sorted])):.4g} s from the previous sample of its "
        f"trial and point (typical interval {float(np.median(positive)):.3g} s): a stray time "
        "stamp?",
        time,
    )
    return None if found is None else replace(found, severity="warning", check="time-jump")


def trial_spans(frames: pd.DataFrame) -> pd.DataFrame:
    """``session_id, block, trial, t_min, t_max, rows``: each trial's frame time range."""
    spans = frames.groupby(["session_id", "block", "trial"], observed=True, sort=False)["time"]
    out = spans.agg(t_min="min", t_max="max", rows="size").reset_index()
    out["session_id"] = out["session_id"].astype(str)
    return out


def sample_intervals(frames: pd.DataFrame) -> np.ndarray:
    """Intervals (s, float32) between consecutive samples of each trial and point."""
    if frames.empty:
        return np.zeros(0, dtype=np.float32)
    group = _group_codes(frames, ["session_id", "block", "trial", "point"])
    order = np.argsort(group, kind="stable")
    g = group[order]
    t = frames["time"].to_numpy(dtype="float64", na_value=np.nan)[order]
    return np.diff(t)[g[1:] == g[:-1]].astype(np.float32)


def _group_codes(df: pd.DataFrame, keys: list[str]) -> np.ndarray:
    codes = np.zeros(len(df), dtype=np.int64)
    for key in keys:
        c, uniques = pd.factorize(df[key], use_na_sentinel=False)
        codes = codes * (len(uniques) + 1) + c
    return codes


def _unit_hint(values: np.ndarray, size: float) -> str:
    finite = np.abs(values[np.isfinite(values)])
    if finite.size == 0:
        return ""
    top = float(np.quantile(finite, 0.99))
    if 20 * size < top <= 200 * size:
        return "; the values look like centimetres: set the import's units to cm"
    if 200 * size < top <= 2000 * size:
        return "; the values look like millimetres: set the import's units to mm"
    return ""
