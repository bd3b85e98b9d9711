"""Figures of movement kinematics (matplotlib)."""

from __future__ import annotations

from typing import Any

import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import require_columns
from papa_analysis.plotting import Plot, axes_or_new

_VALUE_COLUMNS = (
    "rel_time",
    "n_participants",
    "n_segments",
    "mean_speed_m_s",
    "sd_speed_m_s",
    "ci_low",
    "ci_high",
)
_DRAWN_COLUMNS = ("rel_time", "mean_speed_m_s", "ci_low", "ci_high")


def plot_speed_profile(group_profile: pd.DataFrame, *, ax: Any = None) -> Plot:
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
    Plot
        The axes, and the rows drawn: the grouping columns, ``rel_time``,
        ``mean_speed_m_s``, ``ci_low`` and ``ci_high`` (the band is left out where it is
        NaN: one participant).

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
    >>> len(plot_speed_profile(g).data)
    3
    """
    require_columns(
        group_profile,
        "plot_speed_profile: group_profile (pass group_profiles())",
        _DRAWN_COLUMNS,
    )
    if group_profile.empty:
        raise InputError("plot_speed_profile: group_profile has no rows")
    ax = axes_or_new(ax, (5, 3.5))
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
    return Plot(ax, group_profile[[*keys, *_DRAWN_COLUMNS]])
