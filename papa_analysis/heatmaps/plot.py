"""Draw a trajectory heat map over the table, with the targets and the rest positions."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
import pandas as pd
from matplotlib import colormaps
from matplotlib.colors import LogNorm, Normalize
from matplotlib.patches import Circle, Rectangle

from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TaskGeometry
from papa_analysis.heatmaps.histogram import Histogram2D
from papa_analysis.inputs import check_integer, require_instance
from papa_analysis.plotting import Plot, axes_or_new

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.collections import QuadMesh
    from matplotlib.colorbar import Colorbar

#: Drawing colour of each target (the disc colours: magenta, yellow, green, blue, red).
TARGET_DRAW_COLORS: dict[str, str] = {
    "M": "magenta",
    "Y": "gold",
    "G": "limegreen",
    "B": "deepskyblue",
    "R": "red",
}


@dataclass(frozen=True, eq=False)
class HeatmapPlot(Plot):
    """What :func:`plot_heatmap` drew: a :class:`~papa_analysis.plotting.Plot` with artists.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        The axes drawn on.
    data : pandas.DataFrame
        One row per cell: ``x_low, x_high, y_low, y_high`` (m) and ``count``.
    histogram : Histogram2D
        The histogram shown.
    mesh : matplotlib.collections.QuadMesh
        The coloured cells (``mesh.get_array()`` holds the counts, transposed to y by x),
        rasterised in vector output (one image at the saving dpi).
    outline : matplotlib.patches.Rectangle
        The table's outline.
    targets : dict of str to matplotlib.patches.Circle
        Target outlines by colour code.
    rests : dict of str to matplotlib.patches.Circle
        Rest-position outlines by side.
    colorbar : matplotlib.colorbar.Colorbar or None
        The colour bar, when drawn.
    """

    histogram: Histogram2D
    mesh: QuadMesh
    outline: Rectangle
    targets: dict[str, Circle]
    rests: dict[str, Circle]
    colorbar: Colorbar | None


def plot_heatmap(
    hist: Histogram2D,
    *,
    geometry: TaskGeometry | None = None,
    n_colors: int = 64,
    cmap: str = "viridis",
    log: bool = True,
    colorbar: bool = True,
    title: str | None = None,
    ax: Axes | None = None,
) -> HeatmapPlot:
    """Draw a histogram of positions as a heat map over the table.

    The table's length (x) runs left to right, with the discs appearing on the left and the
    targets on the right; its width (y) runs bottom (side A) to top (side B).

    Parameters
    ----------
    hist : Histogram2D
        Counts to show (e.g. from
        :func:`~papa_analysis.heatmaps.histogram.trajectory_histogram`).
    geometry : TaskGeometry, optional
        Where the table, targets and rest positions are; default :class:`TaskGeometry()`.
    n_colors : int, default 64
        Number of levels of the colour map (the paper's figures use 64).
    cmap : str, default "viridis"
        Name of a matplotlib colour map, resampled to ``n_colors`` levels.
    log : bool, default True
        Logarithmic colour scale from 1 sample (empty cells take the lowest colour). The hands
        dwell at their rest positions, so a linear scale shows little but the two rests;
        ``False`` gives the linear scale from 0.
    colorbar : bool, default True
        Add a colour bar labelled "samples per cell".
    title : str, optional
        Axes title.
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure.

    Returns
    -------
    HeatmapPlot
        The axes, the cells drawn and every artist, with the histogram.

    Raises
    ------
    InputError
        If ``hist`` is not a Histogram2D, ``geometry`` neither None nor a TaskGeometry,
        ``n_colors`` is not a positive integer or ``cmap`` is unknown.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> out = plot_heatmap(Histogram2D.empty("figure8"))
    >>> out.mesh.get_array().shape, sorted(out.targets), len(out.data)
    ((133, 150), ['B', 'G', 'M', 'R', 'Y'], 19950)
    """
    if not isinstance(hist, Histogram2D):
        raise InputError(f"hist: expected a Histogram2D, got {type(hist).__name__}")
    check_integer(n_colors, "n_colors", minimum=1)
    if cmap not in colormaps:
        raise InputError(f"cmap: unknown matplotlib colour map {cmap!r}")
    geometry = _geometry(geometry, "plot_heatmap")
    ax = axes_or_new(ax, (8, 8 * geometry.table_width_m / geometry.table_length_m))
    values = hist.counts.T.astype(np.float64)
    top = max(float(values.max()), 1.0)
    norm: Normalize = Normalize(vmin=0, vmax=top)
    if log:
        values = np.ma.masked_less_equal(values, 0)
        norm = LogNorm(vmin=1, vmax=top)
    levels = colormaps[cmap].resampled(n_colors)
    levels = levels.with_extremes(bad=levels(0))
    # Tens of thousands of cells as vector quads make multi-megabyte SVGs; rasterised, the
    # mesh is one image inside the vector frame (axes, circles and text stay vector).
    mesh = ax.pcolormesh(
        hist.x_edges, hist.y_edges, values, cmap=levels, norm=norm, rasterized=True
    )
    layout = draw_layout(geometry, rest_color="white", ax=ax)
    if title is not None:
        ax.set_title(title)
    bar = _colorbar(ax, mesh) if colorbar else None
    nx, ny = hist.counts.shape
    cells = pd.DataFrame(
        {
            "x_low": np.repeat(hist.x_edges[:-1], ny),
            "x_high": np.repeat(hist.x_edges[1:], ny),
            "y_low": np.tile(hist.y_edges[:-1], nx),
            "y_high": np.tile(hist.y_edges[1:], nx),
            "count": hist.counts.ravel(),
        }
    )
    return HeatmapPlot(ax, cells, hist, mesh, layout.outline, layout.targets, layout.rests, bar)


@dataclass(frozen=True, eq=False)
class Layout(Plot):
    """What :func:`draw_layout` drew: a :class:`~papa_analysis.plotting.Plot` with patches.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        The axes drawn on.
    data : pandas.DataFrame
        One row per shape: ``shape`` ("table", "target", "rest"), ``name`` (target colour
        code or side), ``x``, ``y`` (its centre, or the table's corner at the origin) and
        ``size`` (a circle's radius, the table's length), metres.
    outline : matplotlib.patches.Rectangle
        The table's outline.
    targets : dict of str to matplotlib.patches.Circle
        Target outlines by colour code.
    rests : dict of str to matplotlib.patches.Circle
        Rest-position outlines by side.
    """

    outline: Rectangle
    targets: dict[str, Circle]
    rests: dict[str, Circle]


def draw_layout(
    geometry: TaskGeometry | None = None, *, rest_color: str = "0.3", ax: Axes | None = None
) -> Layout:
    """Draw the table outline, the geometry's targets and the two rest positions in table metres.

    Parameters
    ----------
    geometry : TaskGeometry, optional
        Where the table, targets and rest positions are; default :class:`TaskGeometry()`.
    rest_color : str
        Edge colour of the rest-position circles (white reads best over a heat map).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on (default a new figure); its aspect is set equal and its axes
        labelled.

    Returns
    -------
    Layout
        The axes, a table of the shapes drawn, and their patches.

    Raises
    ------
    InputError
        If ``geometry`` is neither None nor a TaskGeometry.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> drawn = draw_layout()
    >>> drawn.data["shape"].value_counts().to_dict()
    {'target': 5, 'rest': 2, 'table': 1}
    """
    geometry = _geometry(geometry, "draw_layout")
    ax = axes_or_new(ax, (8, 8 * geometry.table_width_m / geometry.table_length_m))
    outline = Rectangle(
        (0.0, 0.0), geometry.table_length_m, geometry.table_width_m, fill=False, ec="black", lw=1.5
    )
    ax.add_patch(outline)
    targets = {
        code: ax.add_patch(
            Circle((x, y), geometry.disc_radius_m, fill=False, ec=TARGET_DRAW_COLORS.get(code, "k"))
        )
        for code, (x, y) in geometry.targets.items()
    }
    rests = {
        side: ax.add_patch(
            Circle(geometry.rest(side), geometry.hand_radius_m, fill=False, ec=rest_color, ls="--")
        )
        for side in SIDES
    }
    ax.set_xlim(-0.05, geometry.table_length_m + 0.05)
    ax.set_ylim(-0.05, geometry.table_width_m + 0.05)
    ax.set_aspect("equal")
    ax.set_xlabel("x (m): along the table")
    ax.set_ylabel("y (m): side A to side B")
    shapes = [("table", "", 0.0, 0.0, geometry.table_length_m)]
    shapes += [
        ("target", code, x, y, geometry.disc_radius_m) for code, (x, y) in geometry.targets.items()
    ]
    shapes += [("rest", side, *geometry.rest(side), geometry.hand_radius_m) for side in SIDES]
    data = pd.DataFrame(shapes, columns=["shape", "name", "x", "y", "size"])
    return Layout(ax, data, outline, targets, rests)


def _geometry(geometry: object, function: str) -> TaskGeometry:
    """``geometry``, the default layout for None, else InputError naming ``function``."""
    geometry = TaskGeometry() if geometry is None else geometry
    return require_instance(geometry, f"{function}: geometry", TaskGeometry, "a TaskGeometry")


def _colorbar(ax: Axes, mesh: QuadMesh) -> Colorbar:
    bar = ax.figure.colorbar(mesh, ax=ax, fraction=0.03, pad=0.02)
    bar.set_label("samples per cell")
    return bar
