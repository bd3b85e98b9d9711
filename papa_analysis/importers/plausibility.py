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

import numpy as np
import pandas as pd

from papa_analysis.importers.mapping import Mapping

#: Relative difference from the nominal rate (or between a trial's halves) worth a warning.
RATE_TOLERANCE = 0.2
#: Heights (m) a resting hand may have above the table top (a hand-held tracker, a glove).
REST_HEIGHT_M = (-0.1, 0.25)
#: Fraction of a point's samples that may repeat the previous position exactly.
MAX_REPEATED = 0.25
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
    files = trial_files[[*TRIAL_KEY, "_file"]].astype({"session_id": str})
    frames = frames.astype({"session_id": str}).merge(files, on=TRIAL_KEY, how="left")
    starts = _starts(frames)
    out += _sides(starts, m)
    out += _rest_heights(starts)
    if m.time_column is not None:
        out += _rates(frames, nominal_rate_hz)
    out += _repeats(frames)
    return out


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


def _starts(frames: pd.DataFrame) -> pd.DataFrame:
    """Each hand's first valid sample of each trial: where it rests."""
    hands = frames[frames["point"].isin(["hand_A", "hand_B"]).to_numpy()]
    valid = hands[np.isfinite(hands[["x", "y"]].to_numpy(dtype="float64")).all(axis=1)]
    return valid.groupby([*TRIAL_KEY, "point"], sort=False, observed=True).first().reset_index()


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


def _steps(frames: pd.DataFrame) -> pd.DataFrame:
    """Consecutive sample intervals with their trial, point, file and position in the trial."""
    group = frames.groupby([*TRIAL_KEY, "point"], sort=False, observed=True)
    dt = group["time"].diff()
    rank = group.cumcount()
    size = group["time"].transform("size")
    return frames.assign(dt=dt, half=rank >= size / 2)[dt.notna().to_numpy()]


def _rates(frames: pd.DataFrame, nominal: float) -> list[str]:
    steps = _steps(frames)
    steps = steps[steps["dt"] > 0]
    if steps.empty:
        return []
    out = []
    by_trial = steps.groupby([*TRIAL_KEY, "point", "_file"], observed=True)["dt"].median()
    rate = 1.0 / by_trial
    off = rate[np.abs(rate - nominal) > RATE_TOLERANCE * nominal]
    if len(off):
        out.append(
            f"{len(off)} trial track(s) are sampled at {off.min():.3g} to {off.max():.3g} Hz, "
            f"more than {RATE_TOLERANCE:.0%} from the nominal {nominal:g} Hz, in "
            f"{_files(off.index.get_level_values('_file'))}: check [time] unit or rate_hz and "
            "[dataset] nominal_rate_hz"
        )
    halves = steps.groupby([*TRIAL_KEY, "point", "_file", "half"], observed=True)["dt"].median()
    halves = halves.unstack("half").dropna()
    if {False, True} <= set(halves.columns):
        first, second = halves[False], halves[True]
        change = np.abs(second - first) > RATE_TOLERANCE * np.minimum(first, second)
        if change.any():
            changed = halves[change]
            out.append(
                f"the sampling rate changes within {int(change.sum())} trial track(s) (e.g. "
                f"from {1 / changed[False].iloc[0]:.3g} to {1 / changed[True].iloc[0]:.3g} "
                f"Hz between its halves), in {_files(changed.index.get_level_values('_file'))}"
            )
    return out


def _repeats(frames: pd.DataFrame) -> list[str]:
    frames = frames[frames["point"].astype(str).str.startswith("hand_").to_numpy()]
    xyz = frames[["x", "y", "z"]].to_numpy(dtype="float64")
    same_track = np.zeros(len(frames), dtype=bool)
    codes = frames.groupby([*TRIAL_KEY, "point"], sort=False, observed=True).ngroup().to_numpy()
    same_track[1:] = codes[1:] == codes[:-1]
    finite = np.isfinite(xyz[:, :2]).all(axis=1)
    repeat = np.zeros(len(frames), dtype=bool)
    with np.errstate(invalid="ignore"):
        equal = (xyz[1:] == xyz[:-1]) | (np.isnan(xyz[1:]) & np.isnan(xyz[:-1]))
    repeat[1:] = same_track[1:] & finite[1:] & finite[:-1] & equal.all(axis=1)
    counted = pd.DataFrame(
        {"point": frames["point"].astype(str), "_file": frames["_file"], "repeat": repeat}
    )[same_track & finite]
    share = counted.groupby(["point", "_file"])["repeat"].mean()
    odd = share[share > MAX_REPEATED]
    out = []
    for point, part in odd.groupby(level="point"):
        out.append(
            f"{point} repeats its previous position exactly in {part.min():.0%} to "
            f"{part.max():.0%} of its samples, in {_files(part.index.get_level_values('_file'))}"
            ": a partner's hand replicated over the network at a lower rate than the log's?"
        )
    return out
