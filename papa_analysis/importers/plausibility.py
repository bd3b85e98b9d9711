"""Plausibility of a mapped import: warnings for data that parse but look wrongly mapped.

These run on the frames in the table frame, after the mapping's transform. None of them is
an error, since each can be a lab's real design, but each names every file it concerns:

- a hand that starts its trials nearer the other side's rest position, or both hands on one
  side of the table;
- a transform whose handedness does not match ``[transform] logger_handedness`` (a
  mirror-image mapping);
- hands resting far below or above the table top (an origin off by the table's height);
- a sampling rate more than 20 % from the nominal one, or changing within a trial;
- a hand repeating its previous position exactly in many samples (a partner's hand
  replicated over the network at a lower rate than the log's).
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.importers.mapping import Mapping

#: Relative difference from the nominal rate (or between a trial's halves) worth a warning.
RATE_TOLERANCE = 0.2
#: Heights (m) a resting hand may have above the table top (a hand-held tracker, a glove).
REST_HEIGHT_M = (-0.1, 0.25)
#: Fraction of a hand's moving samples that may repeat the previous position exactly.
MAX_REPEATED = 0.25
#: A hand moves past a sample when its neighbours lie more than this (m) apart on an axis.
MOVING_M = 0.001
#: Files named at most in one warning.
SHOW = 10
TRIAL_KEY = ["session_id", "block", "trial"]


class ImportCheckWarning(UserWarning):
    """A mapped import parsed, but something in it looks wrongly mapped or recorded."""


def mapping_warnings(
    frames: pd.DataFrame,
    trial_files: pd.DataFrame,
    m: Mapping,
    nominal_rate_hz: float,
) -> list[str]:
    """Every plausibility warning of an import's frames (see the module docstring).

    Parameters
    ----------
    frames : pandas.DataFrame
        The imported frames, table frame, sorted by trial, point and time.
    trial_files : pandas.DataFrame
        ``session_id, block, trial, _file``: each trial's primary file.
    m : Mapping
        The mapping (its geometry, transform and time settings).
    nominal_rate_hz : float
        The rate the dataset declares.

    Returns
    -------
    list of str
        One message per finding, naming the files concerned.

    Examples
    --------
    >>> from pathlib import Path
    >>> from papa_analysis.importers import import_wide
    >>> logs = sorted(Path("tests/importers/data/unity").glob("pickplace_*.csv"))
    >>> import_wide(logs, "examples/mappings/unity.toml").meta.provenance.get("warnings", [])
    []
    """
    out = _handedness(m)
    if frames.empty:
        return out
    tracks = _Tracks.of(frames, trial_files)
    starts = tracks.starts()
    out += _sides(starts, m)
    out += _rest_heights(starts)
    if m.time_column is not None:
        out += _rates(tracks, nominal_rate_hz)
    out += _repeats(tracks)
    return out


@dataclass(frozen=True)
class _Tracks:
    """The frames cut into tracks (one trial and point each, contiguous, in time order)."""

    frames: pd.DataFrame
    code: np.ndarray  # each row's track
    first: np.ndarray  # each track's first row
    file: np.ndarray  # each track's primary file
    point: np.ndarray  # each track's point

    @classmethod
    def of(cls, frames: pd.DataFrame, trial_files: pd.DataFrame) -> _Tracks:
        trial = frames.groupby(TRIAL_KEY, sort=True, observed=True).ngroup().to_numpy()
        point, _ = pd.factorize(frames["point"])
        new = np.ones(len(frames), dtype=bool)
        new[1:] = (trial[1:] != trial[:-1]) | (point[1:] != point[:-1])
        first = np.flatnonzero(new)
        files = trial_files.sort_values(TRIAL_KEY)["_file"].to_numpy(dtype=object)
        return cls(
            frames,
            np.cumsum(new) - 1,
            first,
            files[trial[first]],
            frames["point"].astype(str).to_numpy()[first],
        )

    def starts(self) -> pd.DataFrame:
        """Each hand's first valid sample of each trial: where it rests."""
        xy = self.frames[["x", "y"]].to_numpy(dtype="float64")
        valid = np.isfinite(xy).all(axis=1) & np.isin(self.point, ["hand_A", "hand_B"])[self.code]
        tracks, at = np.unique(self.code[valid], return_index=True)
        rows = np.flatnonzero(valid)[at]
        out = self.frames.iloc[rows][[*TRIAL_KEY, "point", "x", "y", "z"]].reset_index(drop=True)
        out["point"] = self.point[tracks]
        return out.assign(_file=self.file[tracks])


def _files(values: pd.Series | np.ndarray) -> str:
    names = sorted(set(map(str, values)))
    shown = ", ".join(names[:SHOW])
    return shown + (f" and {len(names) - SHOW} more" if len(names) > SHOW else "")


def _handedness(m: Mapping) -> list[str]:
    t = m.transform
    if t.logger_handedness is None or t.handedness == t.logger_handedness:
        return []
    axes = ", ".join(
        f"{k} = {'-' if sign < 0 else '+'}{'xyz'[axis]}"
        for k, (axis, sign) in zip("xyz", t.axes, strict=True)
    )
    does = "keeps" if t.handedness == "right" else "mirrors"
    return [
        f"mapping {m.path}: [transform] ({axes}) {does} handedness, but the logger is "
        f"{t.logger_handedness}-handed, so the table comes out mirror-imaged (sides or the "
        "targets' order reversed): swap two axes or flip one axis's sign"
    ]


def _sides(starts: pd.DataFrame, m: Mapping) -> list[str]:
    g = m.geometry
    rest = {"hand_A": np.asarray(g.rest_A_m), "hand_B": np.asarray(g.rest_B_m)}
    other = {"hand_A": rest["hand_B"], "hand_B": rest["hand_A"]}
    out = []
    xy = starts[["x", "y"]].to_numpy(dtype="float64")
    for hand, side in (("hand_A", "A"), ("hand_B", "B")):
        mine = starts["point"].to_numpy() == hand
        if not mine.any():
            continue
        near = np.linalg.norm(xy[mine] - rest[hand], axis=1)
        far = np.linalg.norm(xy[mine] - other[hand], axis=1)
        wrong = far < near
        if wrong.mean() > 0.5:
            files = starts.loc[mine, "_file"].to_numpy()[wrong]
            out.append(
                f"{hand} starts {int(wrong.sum())} of {wrong.size} trials nearer side "
                f"{'B' if side == 'A' else 'A'}'s rest position than side {side}'s, in "
                f"{_files(files)}: are the hands' columns, the actors or [transform] y "
                "swapped?"
            )
    pivot = starts.pivot_table(index=[*TRIAL_KEY, "_file"], columns="point", values="y")
    if {"hand_A", "hand_B"} <= set(pivot.columns):
        mid = g.table_width_m / 2
        both = pivot.dropna(subset=["hand_A", "hand_B"])
        same = np.sign(both["hand_A"] - mid) == np.sign(both["hand_B"] - mid)
        if same.mean() > 0.5:
            out.append(
                f"both hands start on the same side of the table in {int(same.sum())} of "
                f"{same.size} trials, in {_files(both.index.get_level_values('_file')[same])}: "
                "check [transform] y and origin (table y runs from side A's edge to side B's)"
            )
    return out


def _rest_heights(starts: pd.DataFrame) -> list[str]:
    z = starts["z"].to_numpy(dtype="float64")
    if not np.isfinite(z).any():
        return []
    per_file = starts.assign(z=z).groupby("_file")["z"].median().dropna()
    low, high = REST_HEIGHT_M
    odd = per_file[(per_file < low) | (per_file > high)]
    if odd.empty:
        return []
    shown = ", ".join(f"{f} ({v:+.3g} m)" for f, v in list(odd.items())[:SHOW])
    return [
        f"the hands rest at heights from {odd.min():+.3g} to {odd.max():+.3g} m above the table "
        f"top, expected {low:g} to {high:g} m, in {shown}: is [transform] origin on the table "
        "top and table z the logger's up axis?"
    ]


def _rates(tracks: _Tracks, nominal: float) -> list[str]:
    time = tracks.frames["time"].to_numpy(dtype="float64")
    inside = np.ones(time.size, dtype=bool)
    inside[tracks.first] = False
    dt = np.diff(time, prepend=np.nan)
    ok = inside & (dt > 0)
    if not ok.any():
        return []
    code = tracks.code[ok]
    rank = (np.arange(time.size) - tracks.first[tracks.code])[ok]
    size = np.bincount(tracks.code, minlength=tracks.first.size)[code]
    steps = pd.DataFrame({"track": code, "dt": dt[ok], "late": rank >= size / 2})
    out = []
    rate = 1.0 / steps.groupby("track")["dt"].median()
    off = rate[np.abs(rate - nominal) > RATE_TOLERANCE * nominal]
    if len(off):
        out.append(
            f"{len(off)} trial track(s) are sampled at {off.min():.3g} to {off.max():.3g} Hz, "
            f"more than {RATE_TOLERANCE:.0%} from the nominal {nominal:g} Hz, in "
            f"{_files(tracks.file[off.index])}: check [time] unit or rate_hz and "
            "[dataset] nominal_rate_hz"
        )
    halves = steps.groupby(["track", "late"])["dt"].median().unstack("late").dropna()
    if {False, True} <= set(halves.columns):
        first, second = halves[False], halves[True]
        change = np.abs(second - first) > RATE_TOLERANCE * np.minimum(first, second)
        if change.any():
            changed = halves[change]
            out.append(
                f"the sampling rate changes within {int(change.sum())} trial track(s) (e.g. "
                f"from {1 / changed[False].iloc[0]:.3g} to {1 / changed[True].iloc[0]:.3g} "
                f"Hz between its halves), in {_files(tracks.file[changed.index])}"
            )
    return out


def _repeats(tracks: _Tracks) -> list[str]:
    """Hands that, while moving, often repeat the previous position exactly.

    A sample is counted when the hand moves past it (its neighbours differ by more than
    ``MOVING_M``): a hand at rest may hold still exactly (a simulator, a filtered tracker),
    but a moving hand that repeats every other sample was sent at half the log's rate.
    """
    xyz = tracks.frames[["x", "y", "z"]].to_numpy(dtype="float64")
    n_rows = len(xyz)
    inside = np.zeros(n_rows, dtype=bool)  # rows with a previous and a next row in the track
    inside[1:-1] = tracks.code[2:] == tracks.code[:-2]
    finite = np.isfinite(xyz[:, :2]).all(axis=1)
    moving = np.zeros(n_rows, dtype=bool)
    moving[1:-1] = (np.abs(xyz[2:] - xyz[:-2]) > MOVING_M).any(axis=1)  # NaN: not moving
    counted = inside & finite & np.roll(finite, 1) & moving
    equal = np.zeros(len(xyz), dtype=bool)
    same = (xyz[1:] == xyz[:-1]) | (np.isnan(xyz[1:]) & np.isnan(xyz[:-1]))
    equal[1:] = same.all(axis=1)
    n = tracks.first.size
    per_track = pd.DataFrame(
        {
            "point": tracks.point,
            "_file": tracks.file,
            "counted": np.bincount(tracks.code[counted], minlength=n),
            "repeat": np.bincount(tracks.code[counted & equal], minlength=n),
        }
    )
    per_track = per_track[per_track["point"].str.startswith("hand_")]
    totals = per_track.groupby(["point", "_file"])[["counted", "repeat"]].sum()
    share = totals["repeat"] / totals["counted"].where(totals["counted"] > 0)
    odd = share[share > MAX_REPEATED]
    out = []
    for point, part in odd.groupby(level="point"):
        out.append(
            f"{point} repeats its previous position exactly in {part.min():.0%} to "
            f"{part.max():.0%} of its samples while it moves, in "
            f"{_files(part.index.get_level_values('_file'))}"
            ": a partner's hand replicated over the network at a lower rate than the log's?"
        )
    return out
