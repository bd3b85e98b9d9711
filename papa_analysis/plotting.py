"""What every plot function returns, and where it draws.

Every public ``plot_*`` and ``draw_*`` function takes ``ax`` as its last, keyword-only
argument (a new figure when omitted) and returns a :class:`Plot`: the Axes drawn on and the
data drawn, as a tidy table, so a figure can be restyled or its numbers checked without
reading them back from the artists. A plot with more to hand back (the colour mesh of a heat
map, the patches of the table layout) returns a subclass with those as extra fields.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING, Any

import pandas as pd

if TYPE_CHECKING:
    from matplotlib.axes import Axes


@dataclass(frozen=True, eq=False)
class Plot:
    """The Axes a plot function drew on and the data it drew.

    Attributes
    ----------
    ax : matplotlib.axes.Axes
        The axes drawn on (``ax.figure`` is the figure).
    data : pandas.DataFrame
        The values drawn, one row per point, node or cell; each function documents its
        columns.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> from papa_analysis.model.plot import plot_potentials
    >>> drawn = plot_potentials([0.0])
    >>> type(drawn).__name__, list(drawn.data.columns)
    ('Plot', ['alpha', 'x', 'V'])
    """

    ax: Axes
    data: pd.DataFrame


def axes_or_new(ax: Any, figsize: tuple[float, float] | None = None) -> Axes:
    """``ax`` itself, or the axes of a new figure of ``figsize`` when ``ax`` is None.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> axes_or_new(None, (3, 2)).figure.get_size_inches().tolist()
    [3.0, 2.0]
    """
    if ax is not None:
        return ax
    import matplotlib.pyplot as plt  # deferred: importing pyplot is slow

    return plt.subplots(figsize=figsize)[1]
