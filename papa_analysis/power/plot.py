"""The power curve: power against sample size, with Monte-Carlo error bars."""

from __future__ import annotations

from typing import TYPE_CHECKING

import pandas as pd

from papa_analysis.inputs import require_columns
from papa_analysis.plotting import Plot, axes_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes


def plot_power_curve(
    summary: pd.DataFrame,
    *,
    title: str | None = None,
    target: float | None = 0.8,
    xlabel: str = "pairs per condition",
    ax: Axes | None = None,
) -> Plot:
    """Draw power against ``n`` with ±2 Monte-Carlo standard errors, cut at 0 and 1.

    Parameters
    ----------
    summary : pandas.DataFrame
        :attr:`~papa_analysis.power.engine.PowerResult.summary` (columns ``n``, ``power``,
        ``mc_se``, ``replicates``).
    title : str, optional
        Axes title.
    target : float or None, default 0.8
        Draw this power as a dashed line (None: none).
    xlabel : str
        Label of the size axis.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure.

    Returns
    -------
    Plot
        The axes, and the rows drawn (``n``, ``power``, ``mc_se``, ``replicates``), by ``n``.

    Raises
    ------
    InputError
        If ``summary`` is not a DataFrame or a column is missing.

    Examples
    --------
    >>> s = pd.DataFrame({"n": [4, 10], "power": [0.3, 0.9], "mc_se": [0.1, 0.07],
    ...                   "replicates": [20, 20]})
    >>> drawn = plot_power_curve(s, title="example")
    >>> drawn.ax.get_ylabel()
    'power'
    """
    columns = ["n", "power", "mc_se", "replicates"]
    require_columns(summary, "plot_power_curve: summary", columns)
    ax = axes_or_new(ax, (5.5, 3.8))
    rows = summary.sort_values("n")
    # a power is a share: its bars end at 0 and 1 even where the normal approximation doesn't
    low = rows["power"] - (rows["power"] - 2 * rows["mc_se"]).clip(lower=0.0)
    high = (rows["power"] + 2 * rows["mc_se"]).clip(upper=1.0) - rows["power"]
    ax.errorbar(rows["n"], rows["power"], yerr=[low, high], marker="o", color="k", capsize=3)
    if target is not None:
        ax.axhline(target, color="0.5", linestyle="--", linewidth=1)
    counts = sorted(set(rows["replicates"]))
    ax.set(
        xlabel=xlabel,
        ylabel="power",
        ylim=(-0.02, 1.02),
        title=title,
    )
    ax.set_xticks(rows["n"])
    note = "error bars: ±2 Monte-Carlo SE; replicates per size: " + ", ".join(map(str, counts))
    ax.annotate(note, (0.01, 0.01), xycoords="axes fraction", fontsize=7, color="0.4")
    return Plot(ax, rows[columns].reset_index(drop=True))
