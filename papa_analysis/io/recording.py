"""How the hands were recorded: findings that parse but look wrongly mapped or logged.

One implementation, phrased twice: the importer names the log files and the mapping keys to
fix (``papa_analysis.importers.plausibility``), validation names the dataset's sessions and
trials and its columns (``papa validate``). Each finding is one of :data:`RECORDING_CHECKS`:

- a hand that starts its trials nearer the other side's rest position, or both hands on one
  side of the table;
- hands resting far below or above the table top;
- a sampling rate more than 20 % from the nominal one, or changing within a trial;
- a hand repeating its previous position exactly in many samples while it moves (a
  partner's hand replicated over the network at a lower rate than the log's).
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.geometry import TaskGeometry

#: The checks, and what each one flags (``papa validate --silence CHECK`` drops one).
RECORDING_CHECKS: dict[str, str] = {
    "hand-side": "a hand that starts most trials nearer the other side's rest position",
    "hands-one-side": "both hands starting most trials on the same side of the table",
    "rest-height": "hands resting far below or above the table top",
    "rate-nominal": "a trial sampled more than 20 % off the nominal rate",
    "rate-change": "a sampling rate that changes within a trial",
    "repeated-samples": "a moving hand that often repeats its previous position exactly",
}
#: Relative difference from the nominal rate (or between a trial's halves) worth a warning.
RATE_TOLERANCE = 0.2
#: Heights (m) a resting hand may have above the table top (a hand-held tracker, a glove).
REST_HEIGHT_M = (-0.1, 0.25)
#: Fraction of a hand's moving samples that may repeat the previous position exactly.
MAX_REPEATED = 0.25
#: A hand moves past a sample when its neighbours lie more than this (m) apart on an axis.
MOVING_M = 0.001
#: Places (files, trials) named at most in one finding.
SHOW = 10
TRIAL_KEY = ["session_id", "block", "trial"]


@dataclass(frozen=True)
class Finding:
    """One recording finding: its check (a key of :data:`RECORDING_CHECKS`) and message."""

    check: str
    message: str


def recording_findings(
    frames: pd.DataFrame,
    labels: pd.DataFrame,
    geometry: TaskGeometry,
    nominal_rate_hz: float | None,
    remedies: Mapping[str, str],
) -> list[Finding]:
    """Every finding of the frames' recording (see the module docstring).

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames in the table frame, sorted by trial, point and time.
    labels : pandas.DataFrame
        ``session_id, block, trial, label``: how a message names each trial (its log file
        when importing, the trial itself when validating a dataset).
    geometry : TaskGeometry
        The rest positions and the table's width.
    nominal_rate_hz : float or None
        The rate the data declare; None skips the two rate checks (times made from a rate).
    remedies : mapping
        Per check, what the reader should look at, appended to the message after ": ".

    Returns
    -------
    list of Finding
        In the order of :data:`RECORDING_CHECKS`.

    Examples
    --------
    >>> frames = pd.DataFrame({"session_id": "S1", "block": 1, "trial": 1, "point": "hand_A",
    ...                        "time": [0.0, 0.01, 0.02], "x": 0.8, "y": 0.74, "z": 0.02})
    >>> labels = pd.DataFrame({"session_id": ["S1"], "block": [1], "trial": [1],
    ...                        "label": ["log.csv"]})
    >>> [f.check for f in recording_findings(frames, labels, TaskGeometry(), 100.0, {})]
    ['hand-side']
    """
    if frames.empty:
        return []
    tracks = _Tracks.of(frames, labels)
    starts = tracks.starts()
    found = _sides(starts, geometry) + _rest_heights(starts)
    if nominal_rate_hz is not None:
        found += _rates(tracks, nominal_rate_hz)
    found += _repeats(tracks)
    return [
        Finding(check, f"{text}: {remedies[check]}" if remedies.get(check) else text)
        for check, text in found
    ]


@dataclass(frozen=True)
class _Tracks:
    """The frames cut into tracks (one trial and point each, contiguous, in time order)."""

    frames: pd.DataFrame
    code: np.ndarray  # each row's track
    first: np.ndarray  # each track's first row
    trial: np.ndarray  # each track's trial (numbered in order)
    label: np.ndarray  # each track's trial label
    point: np.ndarray  # each track's point

    @classmethod
    def of(cls, frames: pd.DataFrame, labels: pd.DataFrame) -> _Tracks:
        # The frames are sorted by trial, point and time: a track starts on the first row
        # and wherever the trial or the point differs from the row before.
        new_trial = _starts_of_runs([frames[c] for c in TRIAL_KEY])
        new = new_trial | _starts_of_runs([frames["point"]])
        first = np.flatnonzero(new)
        trial = np.cumsum(new_trial) - 1
        present = frames[TRIAL_KEY].iloc[np.flatnonzero(new_trial)]
        named = present.merge(labels, on=TRIAL_KEY, how="left")["label"].to_numpy(dtype=object)
        return cls(
            frames,
            np.cumsum(new) - 1,
            first,
            trial[first],
            named[trial[first]],
            frames["point"].iloc[first].astype(str).to_numpy(),
        )

    def starts(self) -> pd.DataFrame:
        """Each hand's first valid sample of each trial: where it rests."""
        xy = self.frames[["x", "y"]].to_numpy(dtype="float64")
        valid = np.isfinite(xy).all(axis=1) & np.isin(self.point, ["hand_A", "hand_B"])[self.code]
        tracks, at = np.unique(self.code[valid], return_index=True)
        rows = np.flatnonzero(valid)[at]
        out = self.frames.iloc[rows][[*TRIAL_KEY, "point", "x", "y", "z"]].reset_index(drop=True)
        out["point"] = self.point[tracks]
        return out.assign(_trial=self.trial[tracks], _label=self.label[tracks])


def _starts_of_runs(columns: list[pd.Series]) -> np.ndarray:
    """Whether each row starts a run of rows equal in every one of ``columns``."""
    new = np.zeros(len(columns[0]), dtype=bool)
    new[:1] = True
    for column in columns:
        codes, _ = pd.factorize(column)  # missing values are one code, -1
        new[1:] |= codes[1:] != codes[:-1]
    return new


def places(values: pd.Series | np.ndarray) -> str:
    """The distinct labels, sorted, the first :data:`SHOW` named and the rest counted.

    Examples
    --------
    >>> places(["b.csv", "a.csv", "b.csv"])
    'a.csv, b.csv'
    """
    names = sorted(set(map(str, values)))
    shown = ", ".join(names[:SHOW])
    return shown + (f" and {len(names) - SHOW} more" if len(names) > SHOW else "")


def _sides(starts: pd.DataFrame, g: TaskGeometry) -> list[tuple[str, str]]:
    rest = {"hand_A": np.asarray(g.rest_A_m), "hand_B": np.asarray(g.rest_B_m)}
    other = {"hand_A": rest["hand_B"], "hand_B": rest["hand_A"]}
    out = []
    xy = starts[["x", "y"]].to_numpy(dtype="float64")
    point, trial = starts["point"].to_numpy(), starts["_trial"].to_numpy()
    # each trial's starting y of either hand (one track per trial and hand: frames sorted)
    start_y = np.full((2, trial.max() + 1 if trial.size else 0), np.nan)
    label = np.empty(start_y.shape[1], dtype=object)
    label[trial] = starts["_label"].to_numpy()
    for i, (hand, side) in enumerate((("hand_A", "A"), ("hand_B", "B"))):
        mine = point == hand
        start_y[i, trial[mine]] = xy[mine, 1]
        if not mine.any():
            continue
        near = np.linalg.norm(xy[mine] - rest[hand], axis=1)
        far = np.linalg.norm(xy[mine] - other[hand], axis=1)
        wrong = far < near
        if wrong.mean() > 0.5:
            out.append(
                (
                    "hand-side",
                    f"{hand} starts {int(wrong.sum())} of {wrong.size} trials nearer side "
                    f"{'B' if side == 'A' else 'A'}'s rest position than side {side}'s, in "
                    f"{places(starts['_label'].to_numpy()[mine][wrong])}",
                )
            )
    both = np.isfinite(start_y).all(axis=0)
    same = np.sign(start_y[0, both] - g.table_width_m / 2) == np.sign(
        start_y[1, both] - g.table_width_m / 2
    )
    if both.any() and same.mean() > 0.5:
        out.append(
            (
                "hands-one-side",
                f"both hands start on the same side of the table in {int(same.sum())} of "
                f"{same.size} trials, in {places(label[both][same])}",
            )
        )
    return out


def _span(low: float, high: float, spec: str, unit: str) -> str:
    """``"from 1 to 2 Hz"``, or ``"1 Hz"`` when both ends print the same."""
    a, b = format(low, spec), format(high, spec)
    return f"{a}{unit}" if a == b else f"from {a} to {b}{unit}"


def _rest_heights(starts: pd.DataFrame) -> list[tuple[str, str]]:
    z = starts["z"].to_numpy(dtype="float64")
    if not np.isfinite(z).any():
        return []
    per_label = starts.assign(z=z).groupby("_label")["z"].median().dropna()
    low, high = REST_HEIGHT_M
    odd = per_label[(per_label < low) | (per_label > high)]
    if odd.empty:
        return []
    shown = ", ".join(f"{f} ({v:+.3g} m)" for f, v in list(odd.items())[:SHOW])
    if len(odd) > SHOW:
        shown += f" and {len(odd) - SHOW} more"
    return [
        (
            "rest-height",
            f"the hands rest at heights {_span(odd.min(), odd.max(), '+.3g', ' m')} above the "
            f"table top, expected {low:g} to {high:g} m, in {shown}",
        )
    ]


def _rates(tracks: _Tracks, nominal: float) -> list[tuple[str, str]]:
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
            (
                "rate-nominal",
                f"{len(off)} trial track(s) are sampled at "
                f"{_span(off.min(), off.max(), '.3g', ' Hz')}, more than "
                f"{RATE_TOLERANCE:.0%} from the nominal {nominal:g} Hz, in "
                f"{places(tracks.label[off.index])}",
            )
        )
    halves = steps.groupby(["track", "late"])["dt"].median().unstack("late").dropna()
    if {False, True} <= set(halves.columns):
        first, second = halves[False], halves[True]
        change = np.abs(second - first) > RATE_TOLERANCE * np.minimum(first, second)
        if change.any():
            changed = halves[change]
            out.append(
                (
                    "rate-change",
                    f"the sampling rate changes within {int(change.sum())} trial track(s) "
                    f"(e.g. from {1 / changed[False].iloc[0]:.3g} to "
                    f"{1 / changed[True].iloc[0]:.3g} Hz between its halves), in "
                    f"{places(tracks.label[changed.index])}",
                )
            )
    return out


def _repeats(tracks: _Tracks) -> list[tuple[str, str]]:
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
            "_label": tracks.label,
            "counted": np.bincount(tracks.code[counted], minlength=n),
            "repeat": np.bincount(tracks.code[counted & equal], minlength=n),
        }
    )
    per_track = per_track[per_track["point"].str.startswith("hand_")]
    totals = per_track.groupby(["point", "_label"])[["counted", "repeat"]].sum()
    share = totals["repeat"] / totals["counted"].where(totals["counted"] > 0)
    odd = share[share > MAX_REPEATED]
    return [
        (
            "repeated-samples",
            f"{point} repeats its previous position exactly in "
            f"{_span(part.min(), part.max(), '.0%', '')} of its samples while it moves, in "
            f"{places(part.index.get_level_values('_label'))}",
        )
        for point, part in odd.groupby(level="point")
    ]
