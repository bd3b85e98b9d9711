"""The paper's figures drawn from a dataset: the task layout (Figure 3), gap values per
passing side (Figure 4), group means with their spread (Figure 7) and trajectory heat maps
per condition (Figure 8).

Each function draws into a new figure sized for the report's text column
(:data:`~papa_analysis.report.render.PAGE_WIDTH_IN`) and returns it with the table it drew,
so a notebook gets the numbers behind every mark.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import replace

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.figure import Figure
from matplotlib.patches import Rectangle

from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TaskGeometry
from papa_analysis.heatmaps import Histogram2D, plot_heatmap
from papa_analysis.heatmaps.plot import draw_layout
from papa_analysis.report.render import PAGE_WIDTH_IN

#: Fewest units (pairs, actors, participants) over which a spread or interval is drawn;
#: with fewer, an SD or a t interval says nothing a reader should rely on.
MIN_UNITS = 3


def task_layout_figure(geometry: TaskGeometry) -> tuple[Figure, pd.DataFrame]:
    """The task layout from the dataset's own geometry, seen from above (cf. Figure 3).

    Parameters
    ----------
    geometry : TaskGeometry
        Table, appearance box, targets and rest positions.

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        The figure, and one row per drawn place: ``what``, ``x``, ``y`` (m, table frame).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> fig, places = task_layout_figure(TaskGeometry())
    >>> places["what"].tolist()[:3]
    ['appearance box (centre)', 'target M', 'target Y']
    """
    if not isinstance(geometry, TaskGeometry):
        raise InputError(
            f"task_layout_figure: expected a TaskGeometry, got {type(geometry).__name__}"
        )
    fig, ax = plt.subplots(figsize=(PAGE_WIDTH_IN * 0.8, 3.6), layout="constrained")
    draw_layout(geometry, ax=ax)
    (x0, x1), (y0, y1) = geometry.appearance_x_m, geometry.appearance_y_m
    ax.add_patch(Rectangle((x0, y0), x1 - x0, y1 - y0, fc="#fde7b0", ec="#b07800", lw=1))
    ax.text((x0 + x1) / 2, y1 + 0.03, "discs appear", ha="center", va="bottom")
    rows = [{"what": "appearance box (centre)", "x": (x0 + x1) / 2, "y": (y0 + y1) / 2}]
    for code, (x, y) in geometry.targets.items():
        ax.text(x + 0.06, y, code, va="center")
        rows.append({"what": f"target {code}", "x": x, "y": y})
    for side in SIDES:
        x, y = geometry.rest(side)
        below = y < geometry.table_width_m / 2
        ax.annotate(
            f"side {side}: rest of the right hand",
            (x, y),
            xytext=(x, -0.12 if below else geometry.table_width_m + 0.12),
            ha="center",
            va="top" if below else "bottom",
            arrowprops={"arrowstyle": "-", "color": "0.4"},
        )
        rows.append({"what": f"rest {side}", "x": x, "y": y})
    ax.set_ylim(-0.25, geometry.table_width_m + 0.25)
    ax.set_title(f"Table {geometry.table_length_m:g} m x {geometry.table_width_m:g} m")
    return fig, pd.DataFrame(rows)


def gap_figure(
    fig4: pd.DataFrame, centres: pd.DataFrame, geometry: TaskGeometry
) -> tuple[Figure, pd.DataFrame]:
    """Mean gap per k for each passing side, and the cluster centres on the table (Figure 4).

    Parameters
    ----------
    fig4 : pandas.DataFrame
        :func:`~papa_analysis.clustering.figure4_data`: ``side, k, n_sessions, mean_gap,
        sd_gap``.
    centres : pandas.DataFrame
        Cluster centres with ``side, x, y, n``.
    geometry : TaskGeometry
        For the table drawn under the centres.

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        The figure and the bars drawn: ``side, k, n_sessions, mean_gap, sd_gap`` with
        ``sd_drawn`` False where fewer than :data:`MIN_UNITS` pairs give the SD.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> f4 = pd.DataFrame({"side": ["A", "A"], "k": [1, 2], "n_sessions": [2, 2],
    ...                    "mean_gap": [0.5, 0.3], "sd_gap": [0.1, 0.1]})
    >>> c = pd.DataFrame({"side": ["A"], "x": [0.3], "y": [0.6], "n": [10]})
    >>> gap_figure(f4, c, TaskGeometry())[1]["sd_drawn"].tolist()
    [False, False]
    """
    fig = plt.figure(figsize=(PAGE_WIDTH_IN, 4.6), layout="constrained")
    grid = fig.add_gridspec(2, 2, height_ratios=[1, 1.25])
    drawn = fig4.assign(sd_drawn=fig4["n_sessions"] >= MIN_UNITS)
    for i, side in enumerate(SIDES):
        ax = fig.add_subplot(grid[0, i])
        rows = drawn[drawn["side"] == side]
        err = rows["sd_gap"].where(rows["sd_drawn"], 0.0).fillna(0.0)
        ax.bar(rows["k"], rows["mean_gap"], yerr=err, color="0.6", capsize=4)
        ax.set(xlabel="number of clusters k", ylabel="mean gap", xticks=[1, 2, 3])
        ax.set_title(f"passes from side {side}")
    ax = fig.add_subplot(grid[1, :])
    draw_layout(geometry, ax=ax)
    for side, marker in zip(SIDES, ("o", "s"), strict=True):
        pts = centres[centres["side"] == side]
        ax.scatter(
            pts["x"], pts["y"], s=12 + 2 * pts["n"], marker=marker, alpha=0.7,
            label=f"passes from {side}",
        )  # fmt: skip
    ax.legend(loc="center left", bbox_to_anchor=(1.0, 0.5), frameon=False)
    ax.set_title("cluster centres (chosen k), marker area by number of passes")
    return fig, drawn


def group_values_axes(
    ax: plt.Axes,
    values: pd.DataFrame,
    group: str,
    dv: str,
    order: Sequence[str],
    *,
    ylabel: str,
    title: str,
) -> pd.DataFrame:
    """Bars of each group's mean with ± SD and every unit as a dot (the panels of Figure 7).

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Where to draw.
    values : pandas.DataFrame
        One row per unit (pair or actor) with the ``group`` and ``dv`` columns.
    group, dv : str
        Grouping column and measured value.
    order : sequence of str
        Groups in drawing order; absent groups are left out.
    ylabel, title : str
        Axis label and title.

    Returns
    -------
    pandas.DataFrame
        One row per group drawn: ``group, n, mean, sd, sd_drawn`` (False below
        :data:`MIN_UNITS` units, where only the dots are shown).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> v = pd.DataFrame({"condition": ["HHI"] * 3 + ["HAI-informed"] * 2,
    ...                   "pct": [10.0, 20.0, 30.0, 5.0, 7.0]})
    >>> _, ax = plt.subplots()
    >>> group_values_axes(ax, v, "condition", "pct", ["HHI", "HAI-informed"],
    ...                   ylabel="%", title="t")["sd_drawn"].tolist()
    [True, False]
    """
    missing = [c for c in (group, dv) if c not in values.columns]
    if missing:
        raise InputError(f"group_values_axes: values lacks column(s) {missing}")
    present = set(values[group].astype(str))
    groups = [g for g in order if g in present]
    rows = []
    for i, name in enumerate(groups):
        v = values.loc[values[group].astype(str) == name, dv].dropna().to_numpy(float)
        sd = float(np.std(v, ddof=1)) if len(v) > 1 else np.nan
        enough = len(v) >= MIN_UNITS
        ax.bar(i, v.mean(), yerr=sd if enough else None, color="0.7", capsize=4)
        ax.scatter(i + np.linspace(-0.2, 0.2, len(v)), v, s=9, color="k", zorder=3)
        rows.append({"group": name, "n": len(v), "mean": v.mean(), "sd": sd, "sd_drawn": enough})
    ax.set_xticks(range(len(groups)), groups)
    ax.set(ylabel=ylabel, title=title)
    return pd.DataFrame(rows, columns=["group", "n", "mean", "sd", "sd_drawn"])


def condition_heatmaps(
    histograms: Mapping[str, tuple[Histogram2D, int]],
    sessions: pd.DataFrame,
    geometry: TaskGeometry,
    order: Sequence[str],
) -> tuple[Figure, pd.DataFrame]:
    """One heat map of every hand position per condition, all sessions pooled (Figure 8).

    Parameters
    ----------
    histograms : mapping of session id to (Histogram2D, int)
        Per session, the :func:`~papa_analysis.heatmaps.trajectory_histogram` of its frames
        (all on one grid) and its number of frame rows; a condition's map is the sum of its
        sessions' histograms, so the frames are never needed all at once.
    sessions : pandas.DataFrame
        ``session_id, condition``.
    geometry : TaskGeometry
        The layout drawn over the maps.
    order : sequence of str
        Conditions in drawing order; conditions without frames are left out.

    Returns
    -------
    (matplotlib.figure.Figure, pandas.DataFrame)
        The figure and one row per panel: ``condition, n_sessions, n_samples``.

    Raises
    ------
    InputError
        If no condition of ``order`` has frames.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from papa_analysis.heatmaps import trajectory_histogram
    >>> frames = pd.DataFrame({"point": "hand_A", "x": [0.5, 0.6], "y": [0.2, 0.3]})
    >>> hist = trajectory_histogram(frames, geometry=TaskGeometry())
    >>> sessions = pd.DataFrame({"session_id": ["S1", "S2"], "condition": ["HHI", "HHI"]})
    >>> condition_heatmaps({"S1": (hist, 2), "S2": (hist, 2)}, sessions, TaskGeometry(),
    ...                    ["HHI", "HAI-informed"])[1]
      condition  n_sessions  n_samples
    0       HHI           2          4
    """
    ids = sessions.set_index("session_id")["condition"].astype(str)
    pooled: dict[str, list[tuple[Histogram2D, int]]] = {}
    for sid, (hist, rows) in histograms.items():
        if rows:
            pooled.setdefault(str(ids.get(sid)), []).append((hist, rows))
    present = [c for c in order if c in pooled]
    if not present:
        raise InputError(f"condition_heatmaps: no frames in any of the conditions {list(order)}")
    ncols = 1 if len(present) == 1 else 2
    nrows = -(-len(present) // ncols)
    width = PAGE_WIDTH_IN * (0.75 if ncols == 1 else 1.0)
    fig, axes = plt.subplots(
        nrows, ncols, figsize=(width, 2.0 * nrows * (2 if ncols == 1 else 1) + 0.3),
        squeeze=False, layout="constrained",
    )  # fmt: skip
    rows = []
    for ax, name in zip(axes.flat, present, strict=False):
        parts = [h for h, _ in pooled[name]]
        hist = replace(
            parts[0],
            counts=sum(h.counts for h in parts),
            n_nan=sum(h.n_nan for h in parts),
            n_outside=sum(h.n_outside for h in parts),
        )
        n_sessions = len(parts)
        plot_heatmap(hist, ax=ax, geometry=geometry, title=f"{name} ({n_sessions} sessions)")
        n_samples = sum(n for _, n in pooled[name])
        rows.append({"condition": name, "n_sessions": n_sessions, "n_samples": n_samples})
    for ax in axes.flat[len(present) :]:
        ax.axis("off")
    return fig, pd.DataFrame(rows)
