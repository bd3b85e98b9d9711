"""Import wide per-frame logs (one row per frame, one column per coordinate) with a mapping.

Every file is checked against the mapping before anything is built, and every problem names
the file: unknown columns (with the closest names), values that do not parse, coordinates
that only make sense in another unit, time stamps that repeat or go backwards. Nothing is
written: the result is an in-memory :class:`~papa_analysis.io.Dataset` (``papa import``
saves it). What the import changed or found odd (dropped repeated samples, clock offsets,
plausibility warnings) is in ``meta.provenance`` and each warning is also issued as an
:class:`ImportCheckWarning`.
"""

from __future__ import annotations

import hashlib
import os
import re
import warnings
from collections.abc import Iterable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis import __version__
from papa_analysis.errors import InputError
from papa_analysis.importers.files import Recording, group_files, read_log
from papa_analysis.importers.mapping import (
    INTEGER_IDS,
    LENGTH_UNITS,
    Mapping,
    PointColumns,
    Source,
    TrialField,
    closest,
    read_mapping,
)
from papa_analysis.importers.plausibility import ImportCheckWarning, mapping_warnings
from papa_analysis.importers.timing import clock_offsets, order_rows, raw_time
from papa_analysis.io.dataset import Dataset, DatasetMeta
from papa_analysis.io.paths import as_path
from papa_analysis.schema import table_schema

#: How far (m) tracked points may stray outside the table before a mapping is suspect.
RANGE_MARGIN_M = 0.5
#: Highest plausible height (m) above the table of a hand or the disc.
MAX_HEIGHT_M = 0.5
#: Smallest plausible extent (m) of the tracked points' positions on the table over a log.
MIN_SPREAD_M = 0.05
TRIAL_KEY = ["session_id", "block", "trial"]


def import_wide(files: Sequence[str | Path], mapping: Mapping | str | Path) -> Dataset:
    """Build a dataset from wide per-frame log files and a mapping.

    Parameters
    ----------
    files : sequence of str or Path
        The log files (delimited text with a header row, one row per frame, or the
        motion-capture exports ``[file] format`` names). Points logged in files of their own
        (``[points.<name>] file``) are joined to their recording's primary file.
    mapping : Mapping, str or Path
        A parsed mapping or the path of its TOML file (see ``docs/importing.md``).

    Returns
    -------
    Dataset
        Participants (from the mapping's participants file, the actors only), sessions,
        blocks, trials (colour, appearance and any mapped event columns; ``disc_x/disc_y``
        and ``release_x/release_y`` from the disc's track) and frames in the table frame
        (metres, seconds on each block's clock). ``meta.provenance`` records the mapping,
        every file with its SHA-256, ``clock_offsets`` (per trial, with ``[time] restarts``),
        ``dropped`` (repeated time stamps) and ``warnings`` (plausibility after mapping).
        Validate with :func:`papa_analysis.io.validate_tables` or save with
        :func:`papa_analysis.io.save_dataset`.

    Raises
    ------
    InputError
        On any mapping or file problem (see the module docstring); the message names the
        file, the column or key, the rows and the offending values.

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
    built = [_recording(r, m) for r in group_files(paths, m)]
    trials_df = pd.concat([b.trials for b in built], ignore_index=True)
    ids_df = pd.concat([b.ids for b in built], ignore_index=True)
    _trials_once(trials_df, [b.recording.primary for b in built])
    frames_df = pd.concat([b.frames for b in built], ignore_index=True)
    offsets = _block_clock(frames_df, trials_df, m)
    sessions, blocks = _sessions_blocks(ids_df, m)
    actors = set(blocks["actor_A"]) | set(blocks["actor_B"].dropna())
    participants = _participants(m, sorted(actors))
    frames_df = frames_df.sort_values(
        ["session_id", "block", "trial", "point", "time"], kind="stable"
    ).reset_index(drop=True)
    nominal = m.nominal_rate_hz or m.rate_hz or _measured_rate(frames_df)
    named = trials_df.assign(_file=trials_df["_file"].map(lambda f: Path(f).name))
    found = mapping_warnings(frames_df, named, m, nominal)
    for message in found:
        warnings.warn(message, ImportCheckWarning, stacklevel=2)
    provenance: dict[str, Any] = {
        "importer": "papa_analysis.importers.wide",
        "papa_analysis_version": __version__,
        "mapping": {"name": m.path.name, "sha256": _sha256(m.path)},
        "files": [{"name": p.name, "sha256": _sha256(p)} for p in paths],
    }
    dropped = [b.note for b in built if b.note]
    if dropped:
        provenance["dropped"] = dropped
    if m.restarts:
        provenance["clock_offsets"] = offsets
    if found:
        provenance["warnings"] = found
    meta = DatasetMeta(
        name=m.name,
        geometry=m.geometry,
        nominal_rate_hz=nominal,
        evenly_spaced=m.rate_hz is not None and m.time_column is None,
        simulated=False,
        provenance=provenance,
    )
    return Dataset(
        participants=participants,
        sessions=sessions,
        blocks=blocks,
        trials=trials_df.drop(columns="_file"),
        frames=frames_df,
        meta=meta,
    )


@dataclass(frozen=True)
class _Built:
    recording: Recording
    ids: pd.DataFrame
    frames: pd.DataFrame
    trials: pd.DataFrame
    note: str


def _sha256(path: Path) -> str:
    digest = hashlib.sha256()
    with path.open("rb") as fh:
        for chunk in iter(lambda: fh.read(1 << 20), b""):
            digest.update(chunk)
    return digest.hexdigest()


def _point_columns(p: PointColumns) -> list[str]:
    return p.coordinates + ([p.occluded[0]] if p.occluded else [])


def _recording(rec: Recording, m: Mapping) -> _Built:
    """Frames, trials and ids of one recording (times still on the logger's clock)."""
    in_primary = [p for p in m.points if p.name not in rec.points]
    table = read_log(rec.primary, m, m.columns(in_primary))
    own = {}
    for path in dict.fromkeys(rec.points.values()):
        held = [p for p in m.points if rec.points.get(p.name) == path]
        cols = [c for p in held for c in _point_columns(p)]
        if m.join == "time" and m.time_column:
            cols = [m.time_column, *cols]
        own[path] = read_log(path, m, list(dict.fromkeys(cols)))
        if m.join == "row" and len(own[path]) != len(table):
            raise InputError(
                f"{path}: {len(own[path])} rows, but {rec.primary} has {len(table)}; files "
                'joined on the row ([file] join = "row") need one row per frame each (set '
                'join = "time" to match them on their time stamps)'
            )
    ids = _ids(table, rec.primary, m)
    time = raw_time(table, rec.primary, m)
    trial = ids.groupby(TRIAL_KEY, sort=True).ngroup().to_numpy()
    shared = [p.name for p in in_primary]
    if m.join == "row":
        shared += list(rec.points)
    keep, note = order_rows(time, trial, rec.primary, m, ", ".join(shared) or "ids")
    notes = [note] if note else []
    table, ids, time, trial = table[keep], ids[keep], time[keep], trial[keep]
    holder = _holder(table, rec.primary, m)
    ids_array = ids.reset_index(drop=True)
    tracks = []
    matched: dict[Path, tuple[pd.DataFrame, np.ndarray, np.ndarray]] = {}
    for p in m.points:
        if p.name in rec.points and m.join == "time":
            path = rec.points[p.name]
            if path not in matched:  # once per file, however many points it holds
                t = raw_time(own[path], path, m)
                rows = _nearest(time, t)
                held = ", ".join(q for q, f in rec.points.items() if f == path)
                keep_p, note_p = order_rows(t, trial[rows], path, m, held)
                notes += [note_p] if note_p else []
                matched[path] = (own[path][keep_p], t[keep_p], rows[keep_p])
            source, t, rows = matched[path]
        elif p.name in rec.points:
            path = rec.points[p.name]
            source = own[path][keep]
            t, rows = time, np.arange(time.size)
        else:
            source, path, t, rows = table, rec.primary, time, np.arange(time.size)
        tracks.append(_Track(p.name, _positions(source, p, path, m), t, rows))
    if m.check_ranges:
        _check_ranges(rec.primary, m, [(tr.name, tr.xyz) for tr in tracks])
    names = [p.name for p in m.points]
    frames = pd.concat([tr.frame(ids_array, holder, names) for tr in tracks], ignore_index=True)
    disc = next((tr for tr in tracks if tr.name == "disc"), None)
    trials = _trials(table, ids_array, time, trial, disc, rec.primary, m)
    return _Built(
        rec,
        ids_array.assign(_file=rec.primary.name),
        frames,
        trials.assign(_file=str(rec.primary)),
        "; ".join(notes),
    )


@dataclass(frozen=True)
class _Track:
    """One point's samples: table-frame positions, times and the primary row of each."""

    name: str
    xyz: np.ndarray
    time: np.ndarray
    rows: np.ndarray

    def frame(self, ids: pd.DataFrame, holder: pd.Categorical, points: list[str]) -> pd.DataFrame:
        """The track's frames rows; text columns are categoricals (no per-row strings)."""
        session = pd.Categorical(ids["session_id"])
        return pd.DataFrame(
            {
                "session_id": session.take(self.rows),
                "block": ids["block"].to_numpy()[self.rows],
                "trial": ids["trial"].to_numpy()[self.rows],
                "time": self.time,
                "point": pd.Categorical.from_codes(
                    np.full(self.time.size, points.index(self.name), dtype=np.int16), points
                ),
                "x": self.xyz[:, 0],
                "y": self.xyz[:, 1],
                "z": self.xyz[:, 2],
                "holder": holder.take(self.rows),
            }
        )


def _nearest(reference: np.ndarray, t: np.ndarray) -> np.ndarray:
    """For each time in ``t``, the row of ``reference`` (in file order) nearest in time."""
    order = np.argsort(reference, kind="stable")
    ref = reference[order]
    right = np.clip(np.searchsorted(ref, t), 0, ref.size - 1)
    left = np.clip(right - 1, 0, ref.size - 1)
    pick = np.where(np.abs(ref[left] - t) <= np.abs(ref[right] - t), left, right)
    return order[pick]


def _positions(source: pd.DataFrame, p: PointColumns, path: Path, m: Mapping) -> np.ndarray:
    """Table-frame positions of one point; occluded samples missing."""
    logged = np.column_stack(
        [
            source[c].to_numpy(dtype="float64") if c else np.full(len(source), np.nan)
            for c in (p.x, p.y, p.z)
        ]
    )
    xyz = m.transform.apply(logged)
    if p.occluded is not None:
        column, when = p.occluded
        flag = source[column].astype(str).str.strip().isin(when).to_numpy()
        xyz[flag] = np.nan
    return xyz


def _block_clock(frames: pd.DataFrame, trials: pd.DataFrame, m: Mapping) -> list[dict[str, Any]]:
    """Put every trial on its block's clock (in place); the offsets added, per trial."""
    time = frames["time"].to_numpy()
    grouped = frames.groupby(TRIAL_KEY, sort=True)
    spans = grouped["time"].agg(t_min="min", t_max="max").reset_index()
    # each point's rows are contiguous and in time order (order_rows checked them)
    trial = grouped.ngroup().to_numpy()
    point, _ = pd.factorize(frames["point"])
    step = np.diff(time, prepend=np.nan)
    step[1:][(trial[1:] != trial[:-1]) | (point[1:] != point[:-1])] = np.nan
    median = pd.Series(step).groupby(trial).median().reindex(range(len(spans)))
    spans["step"] = median.fillna(0.0).to_numpy()
    files = trials.set_index(TRIAL_KEY)["_file"].reindex(pd.MultiIndex.from_frame(spans[TRIAL_KEY]))
    offsets = clock_offsets(spans, files.reset_index(drop=True), m)
    if not m.restarts:
        return []
    frames["time"] = time + offsets.to_numpy()[trial]
    trial_key = pd.MultiIndex.from_frame(trials[TRIAL_KEY])
    shift = offsets.reindex(trial_key).to_numpy()
    for f in table_schema("trials").fields:
        if f.unit == "s" and f.name in trials.columns:
            trials[f.name] = pd.to_numeric(trials[f.name]).to_numpy(dtype="float64") + shift
    return [
        {"session_id": str(k[0]), "block": int(k[1]), "trial": int(k[2]), "offset_s": float(v)}
        for k, v in offsets.items()
    ]


def _trials_once(trials: pd.DataFrame, primaries: list[Path]) -> None:
    """Each trial in one file only; otherwise name every trial found twice and both files."""
    dup = trials.duplicated(TRIAL_KEY, keep=False)
    if not dup.any():
        return
    seen = trials[dup].groupby(TRIAL_KEY, sort=True)["_file"].apply(list)
    shown = [
        f"session {k[0]} block {int(k[1])} trial {int(k[2])} in {' and '.join(v)}"
        for k, v in list(seen.items())[:10]
    ]
    raise InputError(
        f"{len(seen)} trial(s) found in more than one file: {'; '.join(shown)}"
        f"{'; ...' if len(seen) > 10 else ''} (a file given twice, or a session id the "
        "mapping reads wrongly)"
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


def _holder(table: pd.DataFrame, path: Path, m: Mapping) -> pd.Categorical:
    """Who holds the disc on each row: A, B or missing."""
    n = len(table)
    if m.holder is None:
        return pd.Categorical.from_codes(np.full(n, -1, dtype=np.int8), ["A", "B"])
    codes, uniques = pd.factorize(table[m.holder.column], use_na_sentinel=False)
    values = [str(u).strip() for u in uniques]
    unknown = sorted(set(values) - set(m.holder.values))
    if unknown:
        raise InputError(
            f"{path}: [holder] column {m.holder.column!r} holds {unknown[:5]} that the "
            f"mapping does not assign to A, B or none (known: {sorted(m.holder.values)})"
        )
    side = {"A": 0, "B": 1, None: -1}
    per_value = np.asarray([side[m.holder.values[v]] for v in values], dtype=np.int8)
    return pd.Categorical.from_codes(per_value[codes], ["A", "B"])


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
    table: pd.DataFrame,
    ids: pd.DataFrame,
    time: np.ndarray,
    codes: np.ndarray,
    disc: _Track | None,
    path: Path,
    m: Mapping,
) -> pd.DataFrame:
    """One row per trial of a log, every mapped column computed for all trials at once.

    ``codes`` numbers each row's trial in sorted key order; the disc's track carries its own
    times, its rows' trials are those of the primary rows it was matched to.
    """
    out = ids.drop_duplicates(TRIAL_KEY).sort_values(TRIAL_KEY)[TRIAL_KEY].reset_index(drop=True)
    n = len(out)
    schema = table_schema("trials")
    for spec in m.trial_fields:
        out[spec.name] = _trial_column(table, time, codes, n, spec, out, path, schema)
    if disc is not None and disc.time.size:
        disc_xy, disc_t, disc_codes = disc.xyz[:, :2], disc.time, codes[disc.rows]
    else:
        disc_xy, disc_t, disc_codes = None, time, codes
    if "appear_time" not in out.columns:
        first = pd.Series(time).groupby(codes).min().to_numpy()
        seen = _disc_time_at(disc_xy, disc_t, disc_codes, np.full(n, -np.inf))
        out["appear_time"] = np.where(np.isfinite(seen), seen, first)
    appear = out["appear_time"].to_numpy(dtype="float64")
    at = _disc_rows_at(disc_xy, disc_t, disc_codes, appear)
    out["disc_x"], out["disc_y"] = _rows_xy(disc_xy, at)
    if "release_time" in out.columns:
        release = pd.to_numeric(out["release_time"], errors="coerce").to_numpy(dtype="float64")
        at = _disc_rows_at(disc_xy, disc_t, disc_codes, release)
        out["release_x"], out["release_y"] = _rows_xy(disc_xy, at)
    for f in schema.fields:
        # every schema column, as a loaded dataset has: analyses may read optional ones
        if f.name not in out.columns:
            empty = {"number": np.full(n, np.nan), "boolean": pd.array([pd.NA] * n, "boolean")}
            out[f.name] = empty.get(f.type, np.full(n, None, dtype=object))
    return out[list(schema.field_names)]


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


def _sessions_blocks(ids: pd.DataFrame, m: Mapping) -> tuple[pd.DataFrame, pd.DataFrame]:
    if "actor_B" not in ids.columns:
        ids = ids.assign(actor_B=None)  # a one-person task
    checks = (
        (["session_id"], "condition", "session"),
        (["session_id", "block"], "actor_A", "block"),
        (["session_id", "block"], "actor_B", "block"),
    )
    for cols, col, unit in checks:
        counts = ids.groupby(cols)[col].nunique()
        if (counts > 1).any():
            key = counts.index[counts.to_numpy() > 1][0]
            key = tuple(_plain(k) for k in (key if isinstance(key, tuple) else (key,)))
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
    if spec.path is None:
        where = f"[participants] of mapping {m.path}"
        raw = pd.DataFrame({"participant_id": actors}, dtype=str)
    else:
        where = f"participants file {spec.path} (mapping {m.path})"
        raw = _read_participants(spec.path, where)
    schema = table_schema("participants")
    present = [str(c) for c in raw.columns]
    out = pd.DataFrame(index=raw.index)
    for f in schema.fields:
        column = spec.columns.get(f.name, f.name)
        if f.name in spec.values:
            out[f.name] = spec.values[f.name]
        elif column in present:
            out[f.name] = raw[column].str.strip().replace("", None)
        elif f.required or f.name in spec.columns:  # a column the mapping names must exist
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


def _read_participants(path: Path, where: str) -> pd.DataFrame:
    if not path.is_file():
        raise InputError(f"{where} does not exist")
    try:
        return pd.read_csv(path, dtype=str, keep_default_na=False)
    except (pd.errors.ParserError, pd.errors.EmptyDataError, UnicodeDecodeError) as exc:
        raise InputError(f"{where} cannot be read: {exc}") from None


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


def _plain(value: Any) -> Any:
    """A numpy scalar as the Python value it holds (messages show ``3``, not ``np.int64(3)``)."""
    return value.item() if isinstance(value, np.generic) else value
