"""Figures of movement kinematics (matplotlib)."""

from __future__ import annotations

from typing import Any

import pandas as pd

from papa_analysis.errors import InputError

_VALUE_COLUMNS = (
    "rel_time",
    "n_participants",
    "n_segments",
    "mean_speed_m_s",
    "sd_speed_m_s",
    "ci_low",
    "ci_high",
)


def plot_speed_profile(group_profile: pd.DataFrame, ax: Any = None) -> pd.DataFrame:
    """Mean speed over normalised time with its confidence band (the paper's Figure 5 right).

    Parameters
    ----------
    group_profile : pandas.DataFrame
        Output of :func:`~papa_analysis.kinematics.group_profiles`; one line and band is
        drawn per combination of its grouping columns (e.g. per subtask).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure.

    Returns
    -------
    pandas.DataFrame
        The rows drawn, with the grouping columns, ``rel_time``, ``mean_speed_m_s``,
        ``ci_low`` and ``ci_high`` (the band is left out where it is NaN: one participant).

    Raises
    ------
    InputError
        If a needed column is missing or the table is empty.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> g = pd.DataFrame({"subtask": "pickup-to-target", "rel_time": [0, 0.5, 1],
    ...     "mean_speed_m_s": [0, 1.2, 0], "ci_low": [0, 1.0, 0], "ci_high": [0, 1.4, 0]})
    >>> len(plot_speed_profile(g))
    3
    """
    if not isinstance(group_profile, pd.DataFrame):
        raise InputError(
            f"plot_speed_profile: group_profile must be a DataFrame, got "
            f"{type(group_profile).__name__}"
        )
    needed = ["rel_time", "mean_speed_m_s", "ci_low", "ci_high"]
    missing = [c for c in needed if c not in group_profile.columns]
    if missing:
        raise InputError(
            f"plot_speed_profile: group_profile lacks columns {missing}; pass group_profiles()"
        )
    if group_profile.empty:
        raise InputError("plot_speed_profile: group_profile has no rows")
    if ax is None:
        import matplotlib.pyplot as plt  # deferred: importing pyplot is slow

        _, ax = plt.subplots(figsize=(5, 3.5))
    keys = [c for c in group_profile.columns if c not in _VALUE_COLUMNS]
    groups = group_profile.groupby(keys, sort=True) if keys else [((), group_profile)]
    for key, g in groups:
        g = g.sort_values("rel_time")
        label = " / ".join(str(v) for v in (key if isinstance(key, tuple) else (key,)))
        pct = 100 * g["rel_time"]
        (line,) = ax.plot(pct, g["mean_speed_m_s"], label=label or None)
        ax.fill_between(pct, g["ci_low"], g["ci_high"], color=line.get_color(), alpha=0.25, lw=0)
    ax.set_xlabel("time (% of movement)")
    ax.set_ylabel("speed (m/s)")
    ax.set_xlim(0, 100)
    if keys:
        ax.legend(frameon=False, fontsize="small")
    return group_profile[[*keys, *needed]]
