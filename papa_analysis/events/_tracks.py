"""Per-trial, per-point views of a long frames table, sorted once for every event routine."""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import require_columns
from papa_analysis.schema import table_schema

#: Holder codes used internally: 0 nobody, 1 side A, 2 side B.
SIDE_CODE = {"A": 1, "B": 2}
CODE_SIDE = {1: "A", 2: "B"}


def trial_keys() -> list[str]:
    """Primary key of the trials table (the key that frames and trials share)."""
    return list(table_schema("trials").primary_key)


def key_tuples(table: pd.DataFrame) -> list[tuple]:
    """The trial keys of ``table``'s rows as plain Python tuples (ids str, numbers int).

    Frames and trials may hold the same key with different dtypes (categorical, int32,
    object); normalising makes them comparable as dictionary keys.
    """
    schema = table_schema("trials")
    columns = []
    for key in schema.primary_key:
        values = table[key].astype(object).to_numpy()
        if schema.field(key).type == "integer":
            columns.append([int(v) for v in values])
        else:
            columns.append([str(v) for v in values])
    return list(zip(*columns, strict=True)) if columns and len(table) else []


@dataclass(frozen=True)
class Track:
    """One tracked point within one trial: sample times and coordinates (NaN = drop-out)."""

    time: np.ndarray
    xyz: np.ndarray
    holder: np.ndarray

    @property
    def size(self) -> int:
        """Number of samples."""
        return int(self.time.size)


@dataclass(frozen=True)
class TrialTracks:
    """Every point of one trial."""

    key: tuple
    points: dict[str, Track]


class FrameTracks:
    """A frames table sorted by trial, point and time, sliced without copying.

    Parameters
    ----------
    frames : pandas.DataFrame
        Long frames table (``session_id, block, trial, time, point, x, y, z`` and optionally
        ``holder``).
    name : str
        How to call the table in error messages.
    """

    def __init__(self, frames: pd.DataFrame, name: str = "frames") -> None:
        keys = trial_keys()
        require_columns(frames, name, [*keys, "time", "point", "x", "y"])
        self.keys = keys
        n = len(frames)
        trial_code = frames.groupby(keys, sort=True, observed=True).ngroup().to_numpy()
        point_code, point_names = pd.factorize(frames["point"].astype(str), sort=True)
        time = frames["time"].to_numpy(dtype="float64", na_value=np.nan)
        if np.isnan(time).any():
            rows = np.flatnonzero(np.isnan(time))[:5] + 1
            raise InputError(f"{name}: column 'time' is missing in row(s) {rows.tolist()}")
        order = np.lexsort((time, point_code, trial_code))
        self.time = time[order]
        self.xyz = np.column_stack(
            [
                frames[c].to_numpy(dtype="float64", na_value=np.nan)[order]
                if c in frames.columns
                else np.full(n, np.nan)
                for c in ("x", "y", "z")
            ]
        )
        self.holder = _holder_codes(frames, name)[order]
        self.has_holder = bool("holder" in frames.columns and (self.holder > 0).any())
        self.point_names = [str(p) for p in point_names]
        self._trial = trial_code[order]
        self._point = point_code[order]
        starts = np.flatnonzero(np.r_[True, self._trial[1:] != self._trial[:-1]])
        self._starts = starts
        self._stops = np.r_[starts[1:], n]
        self.key_tuples = key_tuples(frames[keys].iloc[order[starts]])

    def __len__(self) -> int:
        return len(self.key_tuples)

    def __iter__(self) -> Iterator[TrialTracks]:
        for i in range(len(self.key_tuples)):
            yield self.trial(i)

    def trial(self, i: int) -> TrialTracks:
        """The tracks of the ``i``-th trial in key order."""
        a, b = int(self._starts[i]), int(self._stops[i])
        codes = self._point[a:b]
        cuts = np.flatnonzero(np.r_[True, codes[1:] != codes[:-1]]) + a
        ends = np.r_[cuts[1:], b]
        points = {
            self.point_names[self._point[s]]: Track(self.time[s:e], self.xyz[s:e], self.holder[s:e])
            for s, e in zip(cuts, ends, strict=True)
        }
        return TrialTracks(self.key_tuples[i], points)


def _holder_codes(frames: pd.DataFrame, name: str) -> np.ndarray:
    if "holder" not in frames.columns:
        return np.zeros(len(frames), dtype=np.int8)
    raw = frames["holder"].astype(object)
    missing = raw.isna().to_numpy()
    text = raw.where(~missing, "").astype(str).to_numpy()
    codes = np.zeros(len(frames), dtype=np.int8)
    codes[text == "A"] = 1
    codes[text == "B"] = 2
    bad = ~missing & (codes == 0)
    if bad.any():
        rows = np.flatnonzero(bad)[:5] + 1
        raise InputError(
            f"{name}: column 'holder' must be 'A', 'B' or missing; row(s) {rows.tolist()} "
            f"hold {text[bad][0]!r}"
        )
    return codes


def align(src: Track, times: np.ndarray, max_dt: float) -> np.ndarray:
    """Coordinates of ``src`` at ``times``: exact when the clocks agree, else linear.

    A time farther than ``max_dt`` from any valid sample of ``src`` gets NaN, so a drop-out
    is never bridged by interpolation here.
    """
    if src.size == times.size and np.array_equal(src.time, times):
        return src.xyz
    out = np.full((times.size, 3), np.nan)
    for k in range(3):
        ok = np.isfinite(src.xyz[:, k])
        if ok.sum() == 0:
            continue
        t, v = src.time[ok], src.xyz[ok, k]
        out[:, k] = np.interp(times, t, v)
        pos = np.clip(np.searchsorted(t, times), 1, max(t.size - 1, 1))
        nearest = np.minimum(
            np.abs(times - t[pos - 1]), np.abs(t[np.minimum(pos, t.size - 1)] - times)
        )
        out[nearest > max_dt, k] = np.nan
    return out
