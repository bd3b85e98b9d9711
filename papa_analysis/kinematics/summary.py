"""Movement summaries as the paper reports them (section 2.2.2), beside the paper's values.

Peak speed over all subtask segments (mean, median, quartiles), the time of the peak as a
fraction of the movement (mean, SD), and the table of the 14 subtask types (7 subtasks x 2
table sides) with mean straight-line distance and mean peak speed, plus their Pearson
correlation across the 14 types.
"""

from __future__ import annotations

import numpy as np
import pandas as pd
from scipy import stats

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.events.segments import SUBTASKS
from papa_analysis.geometry import SIDES
from papa_analysis.inputs import require_columns
from papa_analysis.kinematics.profiles import SegmentProfiles

#: The paper's movement results (section 2.2.2), keyed like :func:`peak_summary` rows.
PAPER: dict[str, float] = {
    "peak_speed_mean": 1.231,  # m/s
    "peak_speed_median": 1.252,
    "peak_speed_q1": 0.924,
    "peak_speed_q3": 1.373,
    "peak_time_mean": 0.57,  # fraction of the movement's duration (57 %)
    "peak_time_sd": 0.15,
    "r_distance_peak_speed": 0.89,
    "r_df_printed": 14,  # printed as r(14); 14 is the number of subtask types
    "p_upper_bound": 0.001,  # p < .001
    "profile_samples": 512,
}

_UNITS = {
    "n_segments": "count",
    "peak_speed_mean": "m/s",
    "peak_speed_median": "m/s",
    "peak_speed_q1": "m/s",
    "peak_speed_q3": "m/s",
    "peak_time_mean": "fraction of duration",
    "peak_time_sd": "fraction of duration",
}


def peak_summary(profiles: SegmentProfiles | pd.DataFrame) -> pd.DataFrame:
    """Peak speed and peak timing over all segments, next to the paper's values.

    Parameters
    ----------
    profiles : SegmentProfiles or pandas.DataFrame
        From :func:`~papa_analysis.kinematics.segment_profiles` (or its ``segments`` table);
        segments with a note are left out.

    Returns
    -------
    pandas.DataFrame
        One row per statistic (``n_segments``, ``peak_speed_mean``, ``peak_speed_median``,
        ``peak_speed_q1``, ``peak_speed_q3``, ``peak_time_mean``, ``peak_time_sd``) with
        columns ``statistic``, ``value``, ``paper`` (NaN where the paper gives none) and
        ``unit``. Quartiles by linear interpolation between order statistics (numpy's
        default, R's type 7); SD with ``n - 1`` denominator.

    Raises
    ------
    InputError
        If the peak columns are missing.
    NotIdentifiableError
        If no segment has a peak.

    Examples
    --------
    >>> seg = pd.DataFrame({"peak_speed_m_s": [1.0, 1.2, 1.4], "peak_time_rel": [0.5, 0.6, 0.7],
    ...                     "note": ["", "", ""]})
    >>> float(peak_summary(seg).set_index("statistic").loc["peak_speed_mean", "value"])
    1.2
    """
    table = _valid_segments(profiles, (), ("peak_speed_m_s", "peak_time_rel"), "peak_summary")
    peak = table["peak_speed_m_s"].to_numpy(dtype=float)
    timing = table["peak_time_rel"].to_numpy(dtype=float)
    values = {
        "n_segments": float(len(table)),
        "peak_speed_mean": peak.mean(),
        "peak_speed_median": np.median(peak),
        "peak_speed_q1": np.quantile(peak, 0.25),
        "peak_speed_q3": np.quantile(peak, 0.75),
        "peak_time_mean": timing.mean(),
        "peak_time_sd": timing.std(ddof=1) if len(timing) > 1 else np.nan,
    }
    return pd.DataFrame(
        {
            "statistic": list(values),
            "value": list(values.values()),
            "paper": [PAPER.get(k, np.nan) for k in values],
            "unit": [_UNITS[k] for k in values],
        }
    )


def subtask_table(profiles: SegmentProfiles | pd.DataFrame) -> pd.DataFrame:
    """Mean straight-line distance and mean peak speed of the 14 subtask types.

    Parameters
    ----------
    profiles : SegmentProfiles or pandas.DataFrame
        Segments with ``side``, ``subtask``, ``distance_m``, ``peak_speed_m_s`` (and
        ``note``); segments with a note are left out.

    Returns
    -------
    pandas.DataFrame
        14 rows, sides A then B, subtasks in :data:`SUBTASKS` order: ``side, subtask,
        n_segments, mean_distance_m, mean_peak_speed_m_s`` (NaN means where a type has no
        segment).

    Raises
    ------
    InputError
        If a column is missing or a subtask or side is not one of the known ones.

    Examples
    --------
    >>> seg = pd.DataFrame({"side": ["A", "A"], "subtask": ["pickup-to-target"] * 2,
    ...     "distance_m": [1.0, 1.2], "peak_speed_m_s": [1.3, 1.5], "note": ["", ""]})
    >>> row = subtask_table(seg).iloc[1]
    >>> int(row["n_segments"]), float(row["mean_distance_m"])
    (2, 1.1)
    """
    numeric = ("distance_m", "peak_speed_m_s")
    table = _valid_segments(
        profiles, ("side", "subtask"), numeric, "subtask_table", allow_empty=True
    )
    for name, known in (("subtask", SUBTASKS), ("side", SIDES)):
        unknown = sorted(set(table[name].astype(str)) - set(known))
        if unknown:
            raise InputError(
                f"subtask_table: unknown {name} values {unknown}; expected {list(known)}"
            )
    means = table.groupby(["side", "subtask"]).agg(
        n_segments=("distance_m", "size"),
        mean_distance_m=("distance_m", "mean"),
        mean_peak_speed_m_s=("peak_speed_m_s", "mean"),
    )
    grid = pd.MultiIndex.from_product([SIDES, SUBTASKS], names=["side", "subtask"])
    out = means.reindex(grid).reset_index()
    return (
        out.astype({"n_segments": "float"})
        .fillna({"n_segments": 0})
        .astype({"n_segments": "int64"})
    )


def distance_speed_correlation(table: pd.DataFrame) -> pd.DataFrame:
    """Pearson correlation of mean straight-line distance and mean peak speed across types.

    Parameters
    ----------
    table : pandas.DataFrame
        :func:`subtask_table`; types without segments are left out.

    Returns
    -------
    pandas.DataFrame
        One row: ``n_types``, ``df`` (``n_types - 2``, the usual r(df)), ``r``, ``p``
        (two-sided, :func:`scipy.stats.pearsonr`), ``paper_r`` (0.89), ``paper_df_printed``
        (14: the paper prints the number of types) and ``paper_p_upper_bound`` (0.001).

    Raises
    ------
    InputError
        If columns are missing.
    NotIdentifiableError
        If fewer than 3 types have segments, or distance or speed is constant.

    Examples
    --------
    >>> t = pd.DataFrame({"mean_distance_m": [0.2, 0.5, 0.9, 1.1],
    ...                   "mean_peak_speed_m_s": [0.6, 0.9, 1.3, 1.4]})
    >>> round(float(distance_speed_correlation(t)["r"].iloc[0]), 3)
    0.995
    """
    require_columns(
        table, "distance_speed_correlation: table", ["mean_distance_m", "mean_peak_speed_m_s"]
    )
    both = table[["mean_distance_m", "mean_peak_speed_m_s"]].astype(float).dropna()
    if len(both) < 3:
        raise NotIdentifiableError(
            f"distance_speed_correlation: {len(both)} subtask types have segments; "
            "a correlation needs at least 3"
        )
    if (both.nunique() < 2).any():
        raise NotIdentifiableError(
            "distance_speed_correlation: distance or peak speed is the same for every type"
        )
    result = stats.pearsonr(both["mean_distance_m"], both["mean_peak_speed_m_s"])
    return pd.DataFrame(
        {
            "n_types": [len(both)],
            "df": [len(both) - 2],
            "r": [float(result.statistic)],
            "p": [float(result.pvalue)],
            "paper_r": [PAPER["r_distance_peak_speed"]],
            "paper_df_printed": [int(PAPER["r_df_printed"])],
            "paper_p_upper_bound": [PAPER["p_upper_bound"]],
        }
    )


def _valid_segments(
    profiles: SegmentProfiles | pd.DataFrame,
    labels: tuple[str, ...],
    numeric: tuple[str, ...],
    where: str,
    *,
    allow_empty: bool = False,
) -> pd.DataFrame:
    table = profiles.segments if isinstance(profiles, SegmentProfiles) else profiles
    if not isinstance(table, pd.DataFrame):
        raise InputError(
            f"{where}: expected SegmentProfiles or its segments table, got "
            f"{type(profiles).__name__}"
        )
    require_columns(table, f"{where}: segments", [*labels, *numeric])
    # segments with a note have NaN numbers; both tests leave them out
    keep = np.isfinite(table[list(numeric)].astype(float)).all(axis=1)
    if "note" in table.columns:
        keep &= table["note"] == ""
    table = table.loc[keep]
    if table.empty and not allow_empty:
        raise NotIdentifiableError(f"{where}: no segment has a speed profile")
    return table
