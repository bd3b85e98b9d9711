"""Two-dimensional histograms of recorded positions over the table (trajectory heat maps).

Grid orientation: a grid ``(nx, ny)`` has ``nx`` cells along the table's length (x, from the
disc-appearance end towards the targets) and ``ny`` cells across its width (y, from side A's
edge to side B's edge); ``counts[i, j]`` is the cell ``x_edges[i] <= x < x_edges[i + 1]``,
``y_edges[j] <= y < y_edges[j + 1]`` (the last cell of each axis also holds its upper edge).
The paper gives its grids as "125x108" (Figure 5), "150x133" (Figure 8) and "50x62"
(signatures) without saying which number belongs to which axis; this package reads the first
number as the count along the length, so ``GRIDS`` maps each name to ``(nx, ny)`` in that order.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.inputs import is_integer, require_columns

#: The paper's grids, ``(nx along x / length, ny along y / width)``; see the module docstring.
GRIDS: dict[str, tuple[int, int]] = {
    "figure5": (125, 108),  # paper, section 2.2.2: a 125x108 grid
    "figure8": (150, 133),  # paper, section 4.2.2: a 150x133 grid
    "signature": (50, 62),  # paper, section 4.2.2: signatures of 50x62 bins
}

#: Points counted by default: both actors' right hands.
HAND_POINTS: tuple[str, ...] = ("hand_A", "hand_B")


@dataclass(frozen=True, eq=False)
class Histogram2D:
    """Counts of recorded positions on a regular grid over the table.

    Attributes
    ----------
    counts : numpy.ndarray
        Read-only array of shape ``(nx, ny)`` (``int64`` when counted from frames):
        ``counts[i, j]`` is the number of samples in the cell between ``x_edges[i:i + 2]``
        and ``y_edges[j:j + 2]``.
    x_edges, y_edges : numpy.ndarray
        Read-only, evenly spaced cell edges along x (length ``nx + 1``) and y (``ny + 1``), m.
    points : tuple of str
        The tracked points that were counted (e.g. ``("hand_A", "hand_B")``).
    n_nan : int
        Samples not counted because x or y was missing (tracking drop-out).
    n_outside : int
        Samples not counted because they lay outside the grid's extent.

    Examples
    --------
    >>> h = Histogram2D.empty("signature")
    >>> h.shape, [round(v, 4) for v in h.cell_size]
    ((50, 62), [0.033, 0.0144])
    """

    counts: np.ndarray
    x_edges: np.ndarray
    y_edges: np.ndarray
    points: tuple[str, ...] = HAND_POINTS
    n_nan: int = 0
    n_outside: int = 0

    def __post_init__(self) -> None:
        counts = np.asarray(self.counts)
        x_edges = np.asarray(self.x_edges, dtype=np.float64)
        y_edges = np.asarray(self.y_edges, dtype=np.float64)
        if counts.ndim != 2:
            raise InputError(f"Histogram2D: counts must be 2-D, got shape {counts.shape}")
        if x_edges.shape != (counts.shape[0] + 1,) or y_edges.shape != (counts.shape[1] + 1,):
            raise InputError(
                f"Histogram2D: counts of shape {counts.shape} need {counts.shape[0] + 1} x "
                f"edges and {counts.shape[1] + 1} y edges, got {x_edges.size} and {y_edges.size}"
            )
        for name, edges in (("x_edges", x_edges), ("y_edges", y_edges)):
            widths = np.diff(edges)
            if not (np.all(np.isfinite(edges)) and np.all(widths > 0)):
                raise InputError(f"Histogram2D: {name} must be finite and increasing")
            if not np.allclose(widths, widths[0], rtol=1e-9, atol=0.0):
                raise InputError(f"Histogram2D: {name} must be evenly spaced")
        for name, array in (("counts", counts), ("x_edges", x_edges), ("y_edges", y_edges)):
            array = array.copy()
            array.setflags(write=False)
            object.__setattr__(self, name, array)
        object.__setattr__(self, "points", tuple(self.points))

    @classmethod
    def empty(
        cls,
        bins: tuple[int, int] | str = "signature",
        extent: Sequence[float] | None = None,
        geometry: TaskGeometry | None = None,
    ) -> Histogram2D:
        """A histogram with no counts on the grid ``bins`` over ``extent`` (see
        :func:`trajectory_histogram` for the arguments)."""
        nx, ny = grid_shape(bins)
        x_edges, y_edges = grid_edges((nx, ny), extent, geometry)
        return cls(np.zeros((nx, ny), np.int64), x_edges, y_edges)

    @property
    def shape(self) -> tuple[int, int]:
        """``(nx, ny)``."""
        return (int(self.counts.shape[0]), int(self.counts.shape[1]))

    @property
    def cell_size(self) -> tuple[float, float]:
        """``(dx, dy)``: width of a cell along x and along y, m."""
        return (
            float((self.x_edges[-1] - self.x_edges[0]) / self.shape[0]),
            float((self.y_edges[-1] - self.y_edges[0]) / self.shape[1]),
        )

    @property
    def extent(self) -> tuple[float, float, float, float]:
        """``(x_min, x_max, y_min, y_max)`` of the grid, m."""
        return (
            float(self.x_edges[0]),
            float(self.x_edges[-1]),
            float(self.y_edges[0]),
            float(self.y_edges[-1]),
        )

    @property
    def n_counted(self) -> int:
        """Samples counted in the grid."""
        return int(self.counts.sum())

    def same_grid(self, other: Histogram2D) -> bool:
        """Whether ``other`` has exactly the same cell edges."""
        return (
            self.shape == other.shape
            and np.array_equal(self.x_edges, other.x_edges)
            and np.array_equal(self.y_edges, other.y_edges)
        )


def grid_shape(bins: tuple[int, int] | str) -> tuple[int, int]:
    """``(nx, ny)`` of a grid given by name (a key of :data:`GRIDS`) or as two positive ints.

    Examples
    --------
    >>> grid_shape("figure8")
    (150, 133)
    """
    if isinstance(bins, str):
        if bins not in GRIDS:
            raise InputError(f"bins: unknown grid {bins!r}; expected one of {sorted(GRIDS)}")
        return GRIDS[bins]
    try:
        nx, ny = bins
    except (TypeError, ValueError):
        raise InputError(f"bins: expected (nx, ny) or a grid name, got {bins!r}") from None
    for name, value in (("nx", nx), ("ny", ny)):
        if not (is_integer(value) and value >= 1):
            raise InputError(f"bins: {name} must be a positive integer, got {value!r}")
    return (int(nx), int(ny))


def grid_edges(
    bins: tuple[int, int] | str,
    extent: Sequence[float] | None = None,
    geometry: TaskGeometry | None = None,
) -> tuple[np.ndarray, np.ndarray]:
    """Evenly spaced cell edges along x and y for the grid ``bins`` over ``extent``.

    ``extent`` is ``(x_min, x_max, y_min, y_max)`` in metres; by default the table top of
    ``geometry`` (the default :class:`~papa_analysis.geometry.TaskGeometry` when omitted).
    """
    nx, ny = grid_shape(bins)
    if extent is None:
        extent = (geometry or TaskGeometry()).extent
    try:
        x0, x1, y0, y1 = (float(v) for v in extent)
    except (TypeError, ValueError):
        raise InputError(
            f"extent: expected (x_min, x_max, y_min, y_max) in metres, got {extent!r}"
        ) from None
    if not (np.isfinite([x0, x1, y0, y1]).all() and x0 < x1 and y0 < y1):
        raise InputError(
            f"extent: expected finite (x_min, x_max, y_min, y_max) with x_min < x_max and "
            f"y_min < y_max, got {tuple(extent)}"
        )
    return np.linspace(x0, x1, nx + 1), np.linspace(y0, y1, ny + 1)


def bin_positions(
    x: np.ndarray, y: np.ndarray, x_edges: np.ndarray, y_edges: np.ndarray
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Flat cell index of each position, and masks of the missing and the outside ones.

    Returns ``(cell, missing, outside)``: ``cell`` is ``ix * ny + iy`` for counted positions
    and -1 otherwise.
    """
    nx, ny = x_edges.size - 1, y_edges.size - 1
    missing = np.isnan(x) | np.isnan(y)
    outside = ~missing & (
        (x < x_edges[0]) | (x > x_edges[-1]) | (y < y_edges[0]) | (y > y_edges[-1])
    )
    ix = np.clip(np.searchsorted(x_edges, x, side="right") - 1, 0, nx - 1)
    iy = np.clip(np.searchsorted(y_edges, y, side="right") - 1, 0, ny - 1)
    cell = np.where(missing | outside, -1, ix * ny + iy)
    return cell, missing, outside


def trajectory_histogram(
    frames: pd.DataFrame,
    bins: tuple[int, int] | str = "figure8",
    extent: Sequence[float] | None = None,
    geometry: TaskGeometry | None = None,
    points: Sequence[str] = HAND_POINTS,
) -> Histogram2D:
    """Count recorded positions of tracked points per cell of a grid over the table.

    Every sample (row of ``frames``) of the selected points counts once in the cell holding
    its ``(x, y)``: summed over the trials in ``frames``, this is the paper's tally of how often
    a location was recorded. Samples count equally whatever the spacing of their timestamps.

    Parameters
    ----------
    frames : pandas.DataFrame
        Frames table (columns ``point``, ``x``, ``y`` used), e.g. one block's or one
        condition's rows.
    bins : (int, int) or str, default "figure8"
        ``(nx, ny)``: cells along x (the table's length) and along y (its width), or a grid
        name from :data:`GRIDS`: ``"figure5"`` (125 x 108), ``"figure8"`` (150 x 133),
        ``"signature"`` (50 x 62).
    extent : (x_min, x_max, y_min, y_max), optional
        Region covered by the grid, m; default the table top of ``geometry``.
    geometry : TaskGeometry, optional
        Task geometry giving the default extent; default :class:`TaskGeometry()`.
    points : sequence of str, default ("hand_A", "hand_B")
        Tracked points to count.

    Returns
    -------
    Histogram2D
        Counts with their cell edges; samples with a missing coordinate are reported in
        ``n_nan`` and samples outside the extent in ``n_outside`` instead of being counted.

    Raises
    ------
    InputError
        If ``frames`` lacks a column, ``x``/``y`` are not numeric, or ``bins``, ``extent`` or
        ``points`` are malformed.

    References
    ----------
    Lamb, M. et al. (2019). A hierarchical behavioral dynamic approach for naturally adaptive
    human-agent pick-and-place interactions. Complexity. Sections 2.2.2 and 4.2.2.

    Examples
    --------
    >>> frames = pd.DataFrame({"point": ["hand_A", "hand_B", "hand_B"],
    ...                        "x": [0.1, 1.6, float("nan")], "y": [0.1, 0.8, 0.2]})
    >>> h = trajectory_histogram(frames, bins=(2, 2))
    >>> h.counts.tolist(), h.n_nan
    ([[1, 0], [0, 1]], 1)
    """
    x_edges, y_edges = grid_edges(bins, extent, geometry)
    points = check_points(points)
    rows = position_rows(frames, points)
    x = rows["x"].to_numpy(dtype=np.float64, na_value=np.nan)
    y = rows["y"].to_numpy(dtype=np.float64, na_value=np.nan)
    cell, missing, outside = bin_positions(x, y, x_edges, y_edges)
    nx, ny = x_edges.size - 1, y_edges.size - 1
    counts = np.bincount(cell[cell >= 0], minlength=nx * ny).reshape(nx, ny)
    return Histogram2D(
        counts.astype(np.int64),
        x_edges,
        y_edges,
        points=points,
        n_nan=int(missing.sum()),
        n_outside=int(outside.sum()),
    )


def check_points(points: Sequence[str]) -> tuple[str, ...]:
    if isinstance(points, str):
        points = (points,)
    points = tuple(points)
    if not points or not all(isinstance(p, str) for p in points):
        raise InputError(f"points: expected a non-empty sequence of point names, got {points!r}")
    return points


def position_rows(
    frames: pd.DataFrame, points: tuple[str, ...], keys: tuple[str, ...] = ()
) -> pd.DataFrame:
    """Columns ``keys``, ``point``, ``x``, ``y`` of the rows of ``frames`` for ``points``.

    Checks that the columns exist and that ``x`` and ``y`` are numeric.
    """
    columns = [*keys, "point", "x", "y"]
    require_columns(frames, "frames", columns)
    rows = frames.loc[frames["point"].isin(points), columns]
    for column in ("x", "y"):
        values = rows[column]
        numeric = pd.to_numeric(values, errors="coerce")
        bad = values.index[numeric.isna() & values.notna()]
        if pd.api.types.is_bool_dtype(values) or len(bad):
            where = f"value {values.loc[bad[0]]!r} in row {bad[0]!r}" if len(bad) else "booleans"
            raise InputError(f"frames: column {column!r} must be numeric (m), got {where}")
        rows = rows.assign(**{column: numeric})
    return rows
