"""Draw a trajectory heat map over the table, with the targets and the rest positions."""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np
from matplotlib import colormaps
from matplotlib.colors import LogNorm, Normalize
from matplotlib.patches import Circle, Rectangle

from papa_analysis.errors import InputError
from papa_analysis.geometry import SIDES, TaskGeometry
from papa_analysis.heatmaps.histogram import Histogram2D
from papa_analysis.scalars import is_integer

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
class HeatmapPlot:
    """What :func:`plot_heatmap` drew.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        The axes drawn on.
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

    ax: Axes
    histogram: Histogram2D
    mesh: QuadMesh
    outline: Rectangle
    targets: dict[str, Circle]
    rests: dict[str, Circle]
    colorbar: Colorbar | None


def plot_heatmap(
    hist: Histogram2D,
    ax: Axes | None = None,
    geometry: TaskGeometry | None = None,
    n_colors: int = 64,
    *,
    cmap: str = "viridis",
    log: bool = True,
    colorbar: bool = True,
    title: str | None = None,
) -> HeatmapPlot:
    """Draw a histogram of positions as a heat map over the table.

    The table's length (x) runs left to right, with the discs appearing on the left and the
    targets on the right; its width (y) runs bottom (side A) to top (side B).

    Parameters
    ----------
    hist : Histogram2D
        Counts to show (e.g. from
        :func:`~papa_analysis.heatmaps.histogram.trajectory_histogram`).
    ax : matplotlib.axes.Axes, optional
        Axes to draw on; default a new figure.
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

    Returns
    -------
    HeatmapPlot
        The axes and every artist drawn, with the histogram.

    Raises
    ------
    InputError
        If ``hist`` is not a Histogram2D, ``n_colors`` is not a positive integer or ``cmap``
        is unknown.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> out = plot_heatmap(Histogram2D.empty("figure8"))
    >>> out.mesh.get_array().shape, sorted(out.targets)
    ((133, 150), ['B', 'G', 'M', 'R', 'Y'])
    """
    if not isinstance(hist, Histogram2D):
        raise InputError(f"hist: expected a Histogram2D, got {type(hist).__name__}")
    if not (is_integer(n_colors) and n_colors >= 1):
        raise InputError(f"n_colors: expected a positive integer, got {n_colors!r}")
    if cmap not in colormaps:
        raise InputError(f"cmap: unknown matplotlib colour map {cmap!r}")
    geometry = geometry or TaskGeometry()
    if ax is None:
        import matplotlib.pyplot as plt  # only when asked for a figure: pyplot picks a backend

        _, ax = plt.subplots(figsize=(8, 8 * geometry.table_width_m / geometry.table_length_m))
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
    layout = draw_layout(ax, geometry, rest_color="white")
    if title is not None:
        ax.set_title(title)
    bar = _colorbar(ax, mesh) if colorbar else None
    return HeatmapPlot(ax, hist, mesh, layout.outline, layout.targets, layout.rests, bar)


@dataclass(frozen=True, eq=False)
class Layout:
    """The table outline, target and rest-position circles drawn by :func:`draw_layout`."""

    outline: Rectangle
    targets: dict[str, Circle]
    rests: dict[str, Circle]


def draw_layout(ax: Axes, geometry: TaskGeometry, *, rest_color: str = "0.3") -> Layout:
    """Draw the table outline, the five targets and the two rest positions in table metres.

    Parameters
    ----------
    ax : matplotlib.axes.Axes
        Axes to draw on; its aspect is set equal and its axes labelled.
    geometry : TaskGeometry
        Where the table, targets and rest positions are.
    rest_color : str
        Edge colour of the rest-position circles (white reads best over a heat map).

    Returns
    -------
    Layout
        The artists drawn.
    """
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
    return Layout(outline, targets, rests)


def _colorbar(ax: Axes, mesh: QuadMesh) -> Colorbar:
    bar = ax.figure.colorbar(mesh, ax=ax, fraction=0.03, pad=0.02)
    bar.set_label("samples per cell")
    return bar
