"""Compare derived trial events with the ones a logger recorded, trial by trial."""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.events._tracks import key_tuples, trial_keys
from papa_analysis.events.pickups import event_columns
from papa_analysis.inputs import is_finite_number, require_columns
from papa_analysis.schema import table_schema


@dataclass(frozen=True)
class EventComparison:
    """Result of :func:`compare_events`.

    Attributes
    ----------
    per_trial : pandas.DataFrame
        One row per trial in either table: ``session_id, block, trial``, ``agree`` (every
        compared field agrees), ``n_disagree``, ``disagreements`` (readable list, "" when
        none), ``max_time_error_frames`` (largest time difference in frames, NaN when no
        time was compared), and ``<field>_agree`` for each compared field.
    by_field : pandas.DataFrame
        One row per compared field: ``field, kind`` ("category", "time" or "position"),
        ``n_trials, n_agree, agreement``.
    agreement_rate : float
        Fraction of trials on which every compared field agrees.
    n_trials : int
        Trials compared.
    tolerance_frames : float
        Time tolerance used, in frames.
    frame_period : float
        Seconds per frame used to express times in frames.
    """

    per_trial: pd.DataFrame
    by_field: pd.DataFrame
    agreement_rate: float
    n_trials: int
    tolerance_frames: float
    frame_period: float

    def summary(self) -> str:
        """One line: how many trials agree, within what tolerance."""
        n_ok = int(self.per_trial["agree"].sum())
        return (
            f"derived events agree with logged ones on {n_ok} of {self.n_trials} trials "
            f"({100 * self.agreement_rate:.1f} %; times within {self.tolerance_frames:g} "
            f"frames of {1000 * self.frame_period:.2f} ms)"
        )


def compare_events(
    logged_trials: pd.DataFrame,
    derived_trials: pd.DataFrame,
    frame_period: float,
    *,
    tolerance_frames: float = 2.0,
    position_tolerance_m: float = 0.02,
) -> EventComparison:
    """Per-trial agreement of derived events with logged ones.

    Every event column of the trials schema that ``logged_trials`` has with at least one
    value is compared. Categorical fields (sides, ``passed``, ``outcome``) must be equal;
    times (schema unit ``s``) must differ by at most ``tolerance_frames * frame_period``;
    positions (unit ``m``) by at most ``position_tolerance_m``. A value missing on both
    sides agrees; missing on one side disagrees. A trial present in only one table
    disagrees on every field.

    Parameters
    ----------
    logged_trials : pandas.DataFrame
        Trials with logged events (e.g. ``dataset.trials``).
    derived_trials : pandas.DataFrame
        Trials with derived events (e.g. from :func:`derive_events`).
    frame_period : float
        Seconds per frame (``1 / nominal_rate_hz``).
    tolerance_frames : float
        Largest time difference that still agrees, in frames.
    position_tolerance_m : float
        Largest position difference that still agrees.

    Returns
    -------
    EventComparison

    Raises
    ------
    InputError
        If a table lacks the trial key, the logged table has no event values, or a
        tolerance is not a non-negative number.

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> from papa_analysis.events import derive_events
    >>> ds = load_dataset("tests/data/example-dataset")
    >>> cmp = compare_events(ds.trials, derive_events(ds), 1 / 70)
    >>> cmp.agreement_rate
    1.0
    """
    keys = trial_keys()
    require_columns(logged_trials, "logged_trials", keys)
    require_columns(derived_trials, "derived_trials", keys)
    for name, value in (
        ("frame_period", frame_period),
        ("tolerance_frames", tolerance_frames),
        ("position_tolerance_m", position_tolerance_m),
    ):
        if not (is_finite_number(value) and value >= 0):
            raise InputError(f"{name} must be a non-negative number, got {value!r}")
    if frame_period == 0:
        raise InputError("frame_period must be > 0 seconds")
    fields = [
        f for f in event_columns() if f in logged_trials.columns and logged_trials[f].notna().any()
    ]
    if not fields:
        raise InputError(
            "logged_trials has no event values to compare (columns "
            f"{event_columns()} are absent or empty)"
        )
    missing = [f for f in fields if f not in derived_trials.columns]
    if missing:
        raise InputError(f"derived_trials lacks event column(s) {missing}")
    merged = _merge(logged_trials, derived_trials, keys, fields)
    schema = table_schema("trials")
    per = merged[keys].copy()
    texts = [[] for _ in range(len(merged))]
    time_err = np.full(len(merged), np.nan)
    field_rows = []
    in_both = merged["_in_both"].to_numpy()
    for f in fields:
        a, b = merged[f"{f}_logged"], merged[f"{f}_derived"]
        unit = schema.field(f).unit
        kind = {"s": "time", "m": "position"}.get(unit or "", "category")
        ok, err = _agree(a, b, kind, tolerance_frames * frame_period, position_tolerance_m)
        ok &= in_both
        if kind == "time":
            frames_off = err / frame_period
            time_err = np.fmax(time_err, frames_off)
        for r in np.flatnonzero(~ok & in_both):
            texts[r].append(_describe(f, a.iloc[r], b.iloc[r], kind, frame_period))
        per[f"{f}_agree"] = ok
        field_rows.append((f, kind, len(ok), int(ok.sum())))
    for r in np.flatnonzero(~in_both):
        side = "derived" if merged["_side"].iloc[r] == "left_only" else "logged"
        texts[r].append(f"trial missing from the {side} table")
    agree_cols = [f"{f}_agree" for f in fields]
    per.insert(len(keys), "agree", per[agree_cols].all(axis=1).to_numpy())
    per.insert(len(keys) + 1, "n_disagree", (~per[agree_cols]).sum(axis=1).astype(int))
    per.insert(len(keys) + 2, "disagreements", ["; ".join(t) for t in texts])
    per.insert(len(keys) + 3, "max_time_error_frames", time_err)
    by_field = pd.DataFrame(field_rows, columns=["field", "kind", "n_trials", "n_agree"])
    by_field["agreement"] = by_field["n_agree"] / by_field["n_trials"].where(
        by_field["n_trials"] > 0
    )
    n = len(per)
    return EventComparison(
        per_trial=per,
        by_field=by_field,
        agreement_rate=float(per["agree"].mean()) if n else float("nan"),
        n_trials=n,
        tolerance_frames=float(tolerance_frames),
        frame_period=float(frame_period),
    )


def _merge(
    logged: pd.DataFrame, derived: pd.DataFrame, keys: list[str], fields: list[str]
) -> pd.DataFrame:
    def keyed(df: pd.DataFrame, suffix: str) -> pd.DataFrame:
        out = pd.DataFrame(key_tuples(df), columns=keys)
        for f in fields:
            out[f"{f}_{suffix}"] = df[f].astype(object).to_numpy()
        if out.duplicated(keys).any():
            dup = list(key_tuples(out.loc[out.duplicated(keys), keys])[0])
            raise InputError(f"{suffix} trials table repeats the trial {dup}")
        return out

    merged = keyed(logged, "logged").merge(
        keyed(derived, "derived"), on=keys, how="outer", indicator="_side", sort=True
    )
    merged["_in_both"] = merged["_side"] == "both"
    return merged


def _agree(
    a: pd.Series, b: pd.Series, kind: str, time_tol: float, pos_tol: float
) -> tuple[np.ndarray, np.ndarray]:
    na, nb = a.isna().to_numpy(), b.isna().to_numpy()
    both_missing = na & nb
    if kind == "category":
        ax, bx = a.astype(object).to_numpy(), b.astype(object).to_numpy()
        same = np.array(
            [not (na[i] or nb[i]) and bool(ax[i] == bx[i]) for i in range(len(ax))],
            dtype=bool,
        )
        return both_missing | same, np.full(len(a), np.nan)
    x = pd.to_numeric(a, errors="coerce").to_numpy(dtype="float64")
    y = pd.to_numeric(b, errors="coerce").to_numpy(dtype="float64")
    err = np.abs(x - y)
    tol = time_tol if kind == "time" else pos_tol
    # a tiny slack absorbs float noise in times written as decimals
    return both_missing | (err <= tol * (1 + 1e-9) + 1e-12), err


def _describe(field: str, a: object, b: object, kind: str, frame_period: float) -> str:
    if kind == "time" and not (pd.isna(a) or pd.isna(b)):
        frames = abs(float(a) - float(b)) / frame_period
        return f"{field}: logged {float(a):.4f}, derived {float(b):.4f} ({frames:.1f} frames)"
    shown = [
        "missing" if pd.isna(v) else repr(v.item() if hasattr(v, "item") else v) for v in (a, b)
    ]
    return f"{field}: logged {shown[0]}, derived {shown[1]}"
