"""The predictive check at a glance: each statistic's observed value within its interval."""

from __future__ import annotations

from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.calibrate.check import ModelCheck
from papa_analysis.inputs import require_instance
from papa_analysis.plotting import Plot, axes_or_new

#: Marker colour per verdict.
VERDICT_COLORS = {"inside": "tab:blue", "outside": "tab:red"}


def plot_check(check: ModelCheck, *, ax: Any = None) -> Plot:
    """Each computed statistic's observed value on the scale of its twins' interval.

    Every row of the check is drawn on one common scale, ``(observed - twins_mean) /
    half-width`` of its prediction interval, so the interval is [-1, 1] for every row (the
    grey band) and a dot beyond it is a statistic the twins do not reproduce. Rows not
    computed are left out.

    Parameters
    ----------
    check : ModelCheck
        From :func:`~papa_analysis.calibrate.check_model`.
    ax : matplotlib.axes.Axes, optional
        Where to draw (a new figure when omitted).

    Returns
    -------
    Plot
        ``data``: ``label`` (statistic and group), ``position`` (the standardised observed
        value), ``verdict``, one row per drawn statistic, top to bottom.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from papa_analysis.calibrate import compare
    >>> obs = pd.DataFrame({"section": ["a"], "statistic": ["s"], "group": ["g"],
    ...                     "value": [1.0], "unit": ["m"], "note": [""]})
    >>> sim = pd.concat([obs.assign(value=v, replicate=r) for r, v in enumerate([0.9, 1.3])])
    >>> drawn = plot_check(ModelCheck(compare(obs, sim), sim, 0.95))
    >>> drawn.data["verdict"].tolist()
    ['inside']
    """
    require_instance(check, "plot_check: check", ModelCheck, "a ModelCheck (check_model)")
    table = check.table[check.table["verdict"] != "not computed"]
    half = (table["interval_high"] - table["interval_low"]) / 2
    with np.errstate(divide="ignore", invalid="ignore"):
        position = (table["observed"] - table["twins_mean"]) / half
    data = pd.DataFrame(
        {
            "label": (table["statistic"] + " · " + table["group"].astype(str)).to_numpy(),
            "position": position.to_numpy(float),
            "verdict": table["verdict"].to_numpy(),
        }
    )
    ax = axes_or_new(ax, (7, 0.28 * len(data) + 1.2))
    y = np.arange(len(data))[::-1]
    ax.axvspan(-1, 1, color="0.9", zorder=0, label=f"twins' {100 * check.level:.0f} % interval")
    ax.axvline(0, color="0.6", lw=0.8, zorder=1)
    for verdict, color in VERDICT_COLORS.items():
        rows = (data["verdict"] == verdict).to_numpy()
        ax.scatter(data["position"][rows], y[rows], color=color, s=22, zorder=2, label=verdict)
    ax.set_yticks(y, data["label"], fontsize=8)
    ax.set_xlabel("observed - twins' mean, in half-widths of the interval")
    inside = int((data["verdict"] == "inside").sum())
    ax.set_title(f"Predictive check: {inside} of {len(data)} statistics inside", fontsize=10)
    ax.legend(loc="lower right", fontsize=8, frameon=False)
    return Plot(ax, data)
