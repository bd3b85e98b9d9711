"""Import wide per-frame logs (one row per frame, one column per coordinate) with a mapping.

Every file is checked against the mapping before anything is built, and every problem names
the file: unknown columns (with the closest names), values that do not parse, coordinates
that only make sense in another unit, repeated time stamps. Nothing is written: the result
is an in-memory :class:`~papa_analysis.io.Dataset` (``papa import`` saves it).
"""

from __future__ import annotations

import hashlib
import os
import re
from collections.abc import Iterable, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis import __version__
from papa_analysis.errors import InputError
from papa_analysis.importers.mapping import (
    INTEGER_IDS,
    LENGTH_UNITS,
    Mapping,
    Source,
    TrialField,
    closest,
    read_mapping,
)
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.paths import as_path
from papa_analysis.schema import table_schema

#: How far (m) tracked points may stray outside the table before a mapping is suspect.
RANGE_MARGIN_M = 0.5
#: Highest plausible height (m) above the table of a hand or the disc.
MAX_HEIGHT_M = 0.5
#: Smallest plausible extent (m) of the tracked points' positions on the table over a log.
MIN_SPREAD_M = 0.05
#: Text read as a missing number.
MISSING_TEXT = ("", "NA", "NaN", "nan", "null", "NULL", "None")


def import_wide(files: Sequence[str | Path], mapping: Mapping | str | Path) -> Dataset:
    """Build a dataset from wide per-frame log files and a mapping.

    Parameters
    ----------
    files : sequence of str or Path
        The log files (delimited text, a header row, one row per frame).
    mapping : Mapping, str or Path
        A parsed mapping or the path of its TOML file (see ``docs/importing.md``).

    Returns
    -------
    Dataset
        Participants (from the mapping's participants file, the actors only), sessions,
        blocks, trials (colour, appearance and any mapped event columns; ``disc_x/disc_y``
        and ``release_x/release_y`` from the disc's track) and frames in the table frame
        (metres, seconds). ``meta.provenance`` records the mapping and every file with its
        SHA-256. Validate with :func:`papa_analysis.io.validate_tables` or save with
        :func:`papa_analysis.io.save_dataset`.

    Raises
    ------
    InputError
        On any mapping or file problem (see the module docstring); the message names the
        file, the column or key and the offending value.

    Examples
    --------
    >>> from pathlib import Path
    >>> logs = sorted(Path("tests/importers/data/unity").glob("pickplace_*.csv"))
    >>> ds = import_wide(logs, "examples/mappings/unity.toml")
    >>> sorted(ds.frames["point"].unique())
    ['disc', 'hand_A', 'hand_B']
    """
    m = mapping if isinstance(mapping, Mapping) else read_mapping(mapping)
    if isinstance(files, str | os.PathLike) or not isinstance(files, Iterable):
        raise InputError(f"import_wide: files must be a list of log file paths, got {files!r}")
    paths = [as_path(f, "log file") for f in files]
    if not paths:
        raise InputError("import_wide: no log files given")
    frames, trials, ids, hashes = [], [], [], []
    for path in paths:
        table = _read(path, m)
        key_ids = _ids(table, path, m)
        f = _frames(table, key_ids, path, m)
        frames.append(f)
        trials.append(_trials(table, key_ids, f, path, m))
        ids.append(key_ids.assign(_file=path.name))
        hashes.append({"name": path.name, "sha256": _sha256(path)})
    frames_df = pd.concat(frames, ignore_index=True)
    trials_df = pd.concat(trials, ignore_index=True)
    _unique_keys(trials_df, ["session_id", "block", "trial"], "trial", "trials", paths)
    ids_df = pd.concat(ids, ignore_index=True)
    sessions, blocks = _sessions_blocks(ids_df, m)
    participants = _participants(m, sorted(set(blocks["actor_A"]) | set(blocks["actor_B"])))
    meta = DatasetMeta(
        name=m.name,
        geometry=m.geometry,
        nominal_rate_hz=m.nominal_rate_hz or _measured_rate(frames_df),
        evenly_spaced=False,
        simulated=False,
        provenance={
            "importer": "papa_analysis.importers.wide",
            "papa_analysis_version": __version__,
            "mapping": {"name": m.path.name, "sha256": _sha256(m.path)},
            "files": hashes,
        },
    )
    return Dataset(
        participants=participants,
        sessions=sessions,
        blocks=blocks,
        trials=trials_df,
        frames=frames_df.sort_values(
            ["session_id", "block", "trial", "point", "time"], kind="stable"
        ).reset_index(drop=True),
        meta=meta,
    )


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def _read(path: Path, m: Mapping) -> pd.DataFrame:
    """The mapped columns of one log: numbers as float64, everything else as text."""
    if not path.is_file():
        raise InputError(f"log file {path} does not exist")
    options: dict[str, Any] = {"sep": m.delimiter, "comment": m.comment}
    try:
        header = pd.read_csv(path, nrows=0, **options)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"{path}: cannot read the header row: {exc}") from None
    present = [str(c) for c in header.columns]
    for column in m.columns():
        if column not in present:
            shown = present if len(present) <= 12 else [*present[:12], "..."]
            raise InputError(
                f"{path}: column {column!r} named by {m.where(column)} of mapping {m.path} is "
                f"not in the file{closest(column, present)}; the file's columns are {shown}"
            )
    numeric = m.numeric_columns()
    text = [c for c in m.columns() if c not in numeric]
    try:
        table = pd.read_csv(
            path,
            usecols=m.columns(),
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
    return table


def _bad_number(path: Path, m: Mapping, numeric: list[str], options: dict[str, Any]) -> None:
    """Raise an error naming the first value of a numeric column that is not a number."""
    raw = pd.read_csv(path, usecols=numeric, dtype=str, keep_default_na=False, **options)
    for column in numeric:
        values = raw[column].str.strip()
        parsed = pd.to_numeric(values.where(~values.isin(MISSING_TEXT)), errors="coerce")
        bad = np.flatnonzero(parsed.isna().to_numpy() & ~values.isin(MISSING_TEXT).to_numpy())
        if bad.size:
            row = int(bad[0])
            raise InputError(
                f"{path}: column {column!r} ({m.where(column)}) row {row + 1} holds "
                f"{raw[column].iloc[row]!r}, not a number ({bad.size} such row(s))"
            )


def _distinct(table: pd.DataFrame, src: Source, path: Path, m: Mapping) -> tuple[np.ndarray, list]:
    """``(codes, values)``: each row's index into its source's distinct, stripped values.

    Checks then run once per distinct value instead of once per row.
    """
    n = len(table)
    if src.column is not None:
        codes, uniques = pd.factorize(table[src.column], use_na_sentinel=False)
        return codes, [str(u).strip() for u in uniques]
    value = src.from_name(path.name, m.path) if src.pattern is not None else src.value
    return np.zeros(n, dtype=np.int64), [value]


def _first_row(codes: np.ndarray, k: int) -> int:
    return int(np.flatnonzero(codes == k)[0]) + 1


def _ids(table: pd.DataFrame, path: Path, m: Mapping) -> pd.DataFrame:
    """Session, block, trial, actors and condition of every row."""
    out = {}
    pattern = re.compile(table_schema("sessions").field("session_id").pattern or ".*")
    for name, src in m.ids.items():
        codes, values = _distinct(table, src, path, m)
        for k, v in enumerate(values):
            if str(v) == "":
                row = _first_row(codes, k)
                raise InputError(f"{path}: {src.where} is empty in row {row} ({src.column!r})")
        if name in INTEGER_IDS:
            numbers = []
            for k, v in enumerate(values):
                number = pd.to_numeric(v, errors="coerce")
                if pd.isna(number) or number != round(number):
                    raise InputError(
                        f"{path}: {src.where} must be a whole number, row "
                        f"{_first_row(codes, k)} holds {v!r}"
                    )
                number = int(number) + src.offset
                if number < 1:
                    raise InputError(
                        f"{path}: {src.where} gives {number} in row {_first_row(codes, k)}; "
                        "blocks and trials are numbered from 1 (set offset = 1 for a logger "
                        "that counts from 0)"
                    )
                numbers.append(number)
            out[name] = np.asarray(numbers, dtype="int64")[codes]
        else:
            for k, v in enumerate(values):
                if name != "condition" and not pattern.fullmatch(str(v)):
                    raise InputError(
                        f"{path}: {src.where} value {v!r} (row {_first_row(codes, k)}) is not "
                        "a valid id: letters, digits, '_', '.', '-', starting with a letter "
                        "or digit"
                    )
            out[name] = np.asarray([str(v) for v in values], dtype=object)[codes]
    return pd.DataFrame(out).rename(columns={"session": "session_id"})


def _frames(table: pd.DataFrame, ids: pd.DataFrame, path: Path, m: Mapping) -> pd.DataFrame:
    time = table[m.time_column].to_numpy(dtype="float64") * _time_factor(m)
    if np.isnan(time).any():
        row = int(np.flatnonzero(np.isnan(time))[0]) + 1
        raise InputError(f"{path}: time column {m.time_column!r} is empty in row {row}")
    holder = _holder(table, path, m)
    parts = []
    for p in m.points:
        logged = np.column_stack(
            [
                table[c].to_numpy(dtype="float64") if c else np.full(len(table), np.nan)
                for c in (p.x, p.y, p.z)
            ]
        )
        parts.append((p.name, m.transform.apply(logged)))
    if m.check_ranges:
        _check_ranges(path, m, parts)
    n = len(table)
    frames = pd.concat(
        [
            pd.DataFrame(
                {
                    "session_id": ids["session_id"].to_numpy(),
                    "block": ids["block"].to_numpy(),
                    "trial": ids["trial"].to_numpy(),
                    "time": time,
                    "point": np.full(n, name, dtype=object),
                    "x": xyz[:, 0],
                    "y": xyz[:, 1],
                    "z": xyz[:, 2],
                    "holder": holder,
                }
            )
            for name, xyz in parts
        ],
        ignore_index=True,
    )
    _unique_keys(
        frames, ["session_id", "block", "trial", "point", "time"], "sample", "frames", [path]
    )
    return frames


def _time_factor(m: Mapping) -> float:
    return {"s": 1.0, "ms": 1e-3}[m.time_unit]


def _holder(table: pd.DataFrame, path: Path, m: Mapping) -> np.ndarray:
    n = len(table)
    if m.holder is None:
        return np.full(n, None, dtype=object)
    codes, uniques = pd.factorize(table[m.holder.column], use_na_sentinel=False)
    values = [str(u).strip() for u in uniques]
    unknown = sorted(set(values) - set(m.holder.values))
    if unknown:
        raise InputError(
            f"{path}: [holder] column {m.holder.column!r} holds {unknown[:5]} that the "
            f"mapping does not assign to A, B or none (known: {sorted(m.holder.values)})"
        )
    return np.asarray([m.holder.values[v] for v in values], dtype=object)[codes]


def _check_ranges(path: Path, m: Mapping, parts: list[tuple[str, np.ndarray]]) -> None:
    """Tracked points must lie near the table and move; if not, say which unit or axis fits.

    Heights are checked for the hands and the disc only (a head is far above the table).
    """
    g = m.geometry
    allowed = (
        (-RANGE_MARGIN_M, g.table_length_m + RANGE_MARGIN_M),
        (-RANGE_MARGIN_M, g.table_width_m + RANGE_MARGIN_M),
        (-RANGE_MARGIN_M, MAX_HEIGHT_M),
    )
    spans = []
    for k in range(3):
        chosen = [xyz[:, k] for name, xyz in parts if k < 2 or name.startswith(("hand_", "disc"))]
        values = np.concatenate(chosen) if chosen else np.empty(0)
        values = values[np.isfinite(values)]
        spans.append(np.quantile(values, [0.01, 0.99]) if values.size else None)

    def problem(factor: float) -> str | None:
        for k, axis in enumerate("xyz"):
            if spans[k] is None:
                continue
            lo, hi = spans[k] * factor
            if not (allowed[k][0] <= lo and hi <= allowed[k][1]):
                return (
                    f"table {axis} spans {lo:.4g} to {hi:.4g} m (1st to 99th percentile), "
                    f"but the table's {axis} range is {allowed[k][0]:g} to {allowed[k][1]:g} m"
                )
        moved = max((s[1] - s[0]) * factor for s in spans[:2] if s is not None)
        if moved < MIN_SPREAD_M:
            return f"the tracked points stay within {moved:.3g} m of each other on the table"
        return None

    found = problem(1.0)
    if found is None:
        return
    declared = LENGTH_UNITS[m.transform.units]
    fits = [
        u
        for u, size in LENGTH_UNITS.items()
        if u != m.transform.units and problem(size / declared) is None
    ]
    if fits:
        hint = (
            f"the values fit the table if the logger's unit is {fits[0]!r}, not "
            f'{m.transform.units!r}: set [transform] units = "{fits[0]}"'
        )
    else:
        hint = (
            "no other unit fits: check [transform] origin (the table-frame origin in logged "
            "coordinates) and the axes (Unity is y-up: table z is usually logged +y)"
        )
    raise InputError(
        f"{path}: after mapping {m.path}, {found}; {hint} (or set [dataset] check_ranges = false)"
    )


def _trials(
    table: pd.DataFrame, ids: pd.DataFrame, frames: pd.DataFrame, path: Path, m: Mapping
) -> pd.DataFrame:
    """One row per trial of a log, every mapped column computed for all trials at once."""
    keys = ["session_id", "block", "trial"]
    time = table[m.time_column].to_numpy(dtype="float64") * _time_factor(m)
    grouped = ids.groupby(keys, sort=True)
    codes = grouped.ngroup().to_numpy()
    out = grouped.size().reset_index()[keys]
    n = len(out)
    schema = table_schema("trials")
    for spec in m.trial_fields:
        out[spec.name] = _trial_column(table, time, codes, n, spec, out, path, schema)
    disc = frames[frames["point"].to_numpy() == "disc"]
    # frames hold each point's rows in the log's row order, so disc rows align with codes
    disc_xy = disc[["x", "y"]].to_numpy() if len(disc) else None
    if "appear_time" not in out.columns:
        first = pd.Series(time).groupby(codes).min().to_numpy()
        seen = _disc_time_at(disc_xy, time, codes, np.full(n, -np.inf))
        out["appear_time"] = np.where(np.isfinite(seen), seen, first)
    at = _disc_rows_at(disc_xy, time, codes, out["appear_time"].to_numpy(dtype="float64"))
    out["disc_x"], out["disc_y"] = _rows_xy(disc_xy, at)
    if "release_time" in out.columns:
        release = pd.to_numeric(out["release_time"], errors="coerce").to_numpy(dtype="float64")
        at = _disc_rows_at(disc_xy, time, codes, release)
        out["release_x"], out["release_y"] = _rows_xy(disc_xy, at)
    order = [f for f in schema.field_names if f in out.columns]
    return out[order]


def _disc_rows_at(
    disc_xy: np.ndarray | None, time: np.ndarray, codes: np.ndarray, when: np.ndarray
) -> np.ndarray:
    """Per trial, the row of its first valid disc sample at or after ``when`` (-1 if none)."""
    rows = np.full(when.size, -1, dtype=np.int64)
    if disc_xy is None:
        return rows
    with np.errstate(invalid="ignore"):
        ok = np.isfinite(disc_xy).all(axis=1) & (time >= when[codes])
    candidates = np.flatnonzero(ok)
    order = candidates[np.lexsort((time[candidates], codes[candidates]))]
    trial, first = np.unique(codes[order], return_index=True)
    rows[trial] = order[first]
    return rows


def _disc_time_at(
    disc_xy: np.ndarray | None, time: np.ndarray, codes: np.ndarray, when: np.ndarray
) -> np.ndarray:
    rows = _disc_rows_at(disc_xy, time, codes, when)
    return np.where(rows >= 0, time[np.maximum(rows, 0)], np.nan)


def _rows_xy(disc_xy: np.ndarray | None, rows: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
    if disc_xy is None:
        return np.full(rows.size, np.nan), np.full(rows.size, np.nan)
    xy = np.where((rows >= 0)[:, None], disc_xy[np.maximum(rows, 0)], np.nan)
    return xy[:, 0], xy[:, 1]


def _trial_column(
    table: pd.DataFrame,
    time: np.ndarray,
    codes: np.ndarray,
    n: int,
    spec: TrialField,
    trials: pd.DataFrame,
    path: Path,
    schema: Any,
) -> Any:
    where = f"[trials.{spec.name}]"
    if spec.column is None:
        return [spec.value] * n
    values = table[spec.column].str.strip().to_numpy(dtype=object)
    if spec.when is not None:
        hits = values == spec.when
        first = pd.Series(time[hits]).groupby(codes[hits]).min()
        return first.reindex(range(n)).to_numpy(dtype="float64")
    present = values != ""
    if spec.map is not None:
        unknown = sorted(set(values[present]) - set(spec.map))
        if unknown:
            row = int(np.flatnonzero(present & (values == unknown[0]))[0])
            raise InputError(
                f"{path}: {where} column {spec.column!r} holds {unknown[:5]} in trial "
                f"{_trial_key(trials, codes[row])}, which its map does not translate (map: "
                f'{sorted(spec.map)}; map a value to "" to mean missing)'
            )
        value_codes, distinct_values = pd.factorize(values, use_na_sentinel=False)
        translated = [spec.map.get(v, v) for v in distinct_values]
        mapped = np.asarray(translated, dtype=object)[value_codes]
        values, present = mapped, present & (mapped != "")
    kept = pd.Series(values[present])
    groups = kept.groupby(codes[present], sort=True)
    several = groups.nunique()
    if (several > 1).any():
        code = int(several.index[several.to_numpy() > 1][0])
        distinct = list(dict.fromkeys(kept[codes[present] == code]))
        raise InputError(
            f"{path}: {where} column {spec.column!r} takes several values within trial "
            f"{_trial_key(trials, code)}: {distinct[:5]}; map the ones that are not the "
            'trial\'s value to ""'
        )
    first = groups.first().reindex(range(n))
    return _typed(first, schema.field(spec.name).type, where, spec.column, trials, path)


def _trial_key(trials: pd.DataFrame, code: int) -> tuple:
    row = trials.iloc[int(code)]
    return (str(row["session_id"]), int(row["block"]), int(row["trial"]))


def _typed(
    values: pd.Series, kind: str, where: str, column: str, trials: pd.DataFrame, path: Path
) -> Any:
    missing = values.isna().to_numpy()
    if kind == "number":
        number = pd.to_numeric(values, errors="coerce")
        bad = number.isna().to_numpy() & ~missing
        what = "not a number"
        result: Any = number.to_numpy(dtype="float64")
    elif kind == "boolean":
        words = {"true": True, "1": True, "yes": True, "false": False, "0": False, "no": False}
        as_bool = values.map(lambda v: v if isinstance(v, bool) else words.get(str(v).lower()))
        bad = as_bool.isna().to_numpy() & ~missing
        what = "not true/false (give a map)"
        result = pd.array(as_bool.where(~missing, None), dtype="boolean")
    else:
        return values.astype(object).where(~missing, None).to_numpy()
    if bad.any():
        code = int(np.flatnonzero(bad)[0])
        raise InputError(
            f"{path}: {where} column {column!r} holds {values.iloc[code]!r} in trial "
            f"{_trial_key(trials, code)}, {what}"
        )
    return result


def _unique_keys(
    table: pd.DataFrame, keys: list[str], what: str, name: str, paths: list[Path]
) -> None:
    dup = table.duplicated(keys)
    if dup.any():
        first = dict(zip(keys, table.loc[dup, keys].iloc[0].tolist(), strict=True))
        where = paths[0] if len(paths) == 1 else "the log files"
        raise InputError(
            f"{where}: the {what} {first} occurs more than once in the imported {name} "
            "(a repeated time stamp, or the same trial in two files)"
        )


def _sessions_blocks(ids: pd.DataFrame, m: Mapping) -> tuple[pd.DataFrame, pd.DataFrame]:
    checks = (
        (["session_id"], "condition", "session"),
        (["session_id", "block"], "actor_A", "block"),
        (["session_id", "block"], "actor_B", "block"),
    )
    for cols, col, unit in checks:
        counts = ids.groupby(cols)[col].nunique()
        if (counts > 1).any():
            key = counts.index[counts.to_numpy() > 1][0]
            key = key if isinstance(key, tuple) else (key,)
            mask = (ids[cols] == pd.Series(key, index=cols)).all(axis=1).to_numpy()
            seen = sorted(ids.loc[mask, col].astype(str).unique())
            raise InputError(
                f"[ids] {col} of mapping {m.path} takes several values {seen[:5]} in "
                f"{dict(zip(cols, key, strict=True))}; it must be constant within a {unit}"
            )
    sessions = ids.drop_duplicates("session_id")[["session_id", "condition"]]
    blocks = ids.drop_duplicates(["session_id", "block"])[
        ["session_id", "block", "actor_A", "actor_B"]
    ].copy()
    blocks.insert(
        2,
        "phase",
        np.where(blocks["block"].isin(m.practice_blocks), "practice", "experimental"),
    )
    return (
        sessions.sort_values("session_id").reset_index(drop=True),
        blocks.sort_values(["session_id", "block"]).reset_index(drop=True),
    )


def _participants(m: Mapping, actors: list[str]) -> pd.DataFrame:
    spec = m.participants
    where = f"participants file {spec.path} (mapping {m.path})"
    if not spec.path.is_file():
        raise InputError(f"{where} does not exist")
    try:
        raw = pd.read_csv(spec.path, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"{where} cannot be read: {exc}") from None
    schema = table_schema("participants")
    present = [str(c) for c in raw.columns]
    out = pd.DataFrame(index=raw.index)
    for f in schema.fields:
        column = spec.columns.get(f.name, f.name)
        if f.name in spec.values:
            out[f.name] = spec.values[f.name]
        elif column in present:
            out[f.name] = raw[column].str.strip().replace("", None)
        elif f.required:
            raise InputError(
                f"{where} has no column {column!r} for participants.{f.name}"
                f"{closest(column, present)}; map it in [participants.columns]"
            )
    for f in schema.fields:
        if f.name not in out.columns or f.type not in ("number", "integer"):
            continue
        number = pd.to_numeric(out[f.name], errors="coerce")
        bad = number.isna() & out[f.name].notna()
        if bad.any():
            row = int(np.flatnonzero(bad.to_numpy())[0])
            raise InputError(
                f"{where}: participants.{f.name} row {row + 1} holds "
                f"{out[f.name].iloc[row]!r}, not a number"
            )
        if f.unit == "m":
            number = number * LENGTH_UNITS[spec.length_unit]
            _check_length(number, f, where, spec.length_unit)
        out[f.name] = number.astype("Int64") if f.type == "integer" else number
    ids = out["participant_id"].astype(str)
    missing = sorted(set(actors) - set(ids))
    if missing:
        raise InputError(
            f"{where} lacks the actor(s) {missing[:10]} named in the logs "
            f"(it lists {sorted(ids)[:10]})"
        )
    out = out[ids.isin(actors).to_numpy()]
    return out.sort_values("participant_id").reset_index(drop=True)


def _check_length(values: pd.Series, spec: Any, where: str, unit: str) -> None:
    finite = values.dropna()
    if finite.empty or spec.maximum is None:
        return
    top = float(finite.max())
    if top <= spec.maximum:
        return
    fits = [
        u
        for u, size in LENGTH_UNITS.items()
        if u != unit
        and top * size / LENGTH_UNITS[unit] <= spec.maximum
        and float(finite.min()) * size / LENGTH_UNITS[unit] >= (spec.minimum or 0)
    ]
    hint = (
        f'; the values look like {fits[0]}: set [participants] length_unit = "{fits[0]}"'
        if fits
        else ""
    )
    raise InputError(
        f"{where}: participants.{spec.name} reaches {top:g} m, above its maximum "
        f"{spec.maximum:g} m{hint}"
    )


def _measured_rate(frames: pd.DataFrame) -> float:
    """Median sampling rate (Hz) over every trial and point, to 0.1 Hz."""
    ordered = frames.sort_values(["session_id", "block", "trial", "point", "time"])
    same = (
        ordered[["session_id", "block", "trial", "point"]]
        .eq(ordered[["session_id", "block", "trial", "point"]].shift())
        .all(axis=1)
    )
    steps = ordered["time"].diff()[same.to_numpy()]
    steps = steps[steps > 0]
    if steps.empty:
        raise InputError(
            "cannot measure the sampling rate (no trial has two samples): set "
            "[dataset] nominal_rate_hz"
        )
    return round(1.0 / float(steps.median()), 1)
