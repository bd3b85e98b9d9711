"""Trajectory histograms: binning, orientation, named grids, missing and outside samples."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.heatmaps.histogram import (
    GRIDS,
    Histogram2D,
    grid_shape,
    trajectory_histogram,
)


def frames_of(x, y, point="hand_A") -> pd.DataFrame:
    return pd.DataFrame({"point": point, "x": np.asarray(x, float), "y": np.asarray(y, float)})


def test_counts_match_numpy_histogram2d_including_edges():
    rng = np.random.default_rng(0)
    x = np.concatenate([rng.uniform(0, 1.65, 5000), np.linspace(0, 1.65, 151), [1.65, 0.0]])
    y = np.concatenate([rng.uniform(0, 0.89, 5000), np.linspace(0, 0.89, 151), [0.0, 0.89]])
    h = trajectory_histogram(frames_of(x, y), bins=(150, 133))
    # numpy 2.4 np.histogram2d on the same edges (last cell closed on the right)
    reference, _, _ = np.histogram2d(x, y, bins=(h.x_edges, h.y_edges))
    assert np.array_equal(h.counts, reference)
    assert h.counts.dtype == np.int64 and h.n_counted == x.size


def test_axes_are_x_along_the_length_and_y_across():
    h = trajectory_histogram(frames_of([1.6], [0.05]), bins=(10, 4))
    assert h.counts[9, 0] == 1 and h.counts.sum() == 1
    assert h.x_edges[-1] == 1.65 and h.y_edges[-1] == 0.89
    assert h.cell_size == pytest.approx((0.165, 0.2225))


@pytest.mark.parametrize(
    ("name", "shape"), [("figure5", (125, 108)), ("figure8", (150, 133)), ("signature", (50, 62))]
)
def test_named_grids_are_the_papers(name, shape):
    # paper: 125x108 (section 2.2.2), 150x133 and 50x62 (section 4.2.2), first along x
    assert GRIDS[name] == shape == grid_shape(name)
    h = trajectory_histogram(frames_of([0.3], [0.3]), bins=name)
    assert h.shape == shape and h.extent == (0.0, 1.65, 0.0, 0.89)


def test_missing_and_outside_samples_are_reported_not_counted():
    x = [0.1, np.nan, 0.2, -0.01, 1.7, 0.5, 0.5]
    y = [0.1, 0.3, np.nan, 0.2, 0.2, 0.95, np.nan]
    h = trajectory_histogram(frames_of(x, y), bins=(5, 5))
    assert (h.n_counted, h.n_nan, h.n_outside) == (1, 3, 3)


def test_only_the_chosen_points_count():
    frames = pd.concat(
        [
            frames_of([0.1], [0.1], "hand_A"),
            frames_of([1.0, 1.1], [0.8, 0.8], "hand_B"),
            frames_of([0.5], [0.5], "disc"),
        ]
    )
    assert trajectory_histogram(frames, bins=(4, 4)).n_counted == 3
    assert trajectory_histogram(frames, bins=(4, 4), points=("hand_B",)).n_counted == 2
    assert trajectory_histogram(frames, bins=(4, 4), points="disc").points == ("disc",)


def test_extent_comes_from_the_geometry_or_the_argument():
    wide = TaskGeometry(table_length_m=2.0, table_width_m=1.0)
    h = trajectory_histogram(frames_of([1.9], [0.95]), bins=(4, 2), geometry=wide)
    assert h.extent == (0.0, 2.0, 0.0, 1.0) and h.counts[3, 1] == 1
    h = trajectory_histogram(frames_of([0.55], [0.25]), bins=(2, 2), extent=(0.5, 0.6, 0.2, 0.3))
    assert h.counts[1, 1] == 1


def test_many_rows_are_binned_in_one_pass():
    rng = np.random.default_rng(1)
    n = 2_000_000
    frames = frames_of(rng.uniform(0, 1.65, n), rng.uniform(0, 0.89, n))
    assert trajectory_histogram(frames, bins="figure8").n_counted == n


def test_histogram_is_immutable():
    h = trajectory_histogram(frames_of([0.1], [0.1]), bins=(2, 2))
    with pytest.raises(ValueError, match="read-only"):
        h.counts[0, 0] = 5
    with pytest.raises(AttributeError):
        h.n_nan = 3


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"bins": (0, 5)}, "nx must be a positive integer"),
        ({"bins": (5, 2.5)}, "ny must be a positive integer"),
        ({"bins": (5,)}, r"expected \(nx, ny\)"),
        ({"bins": "figure9"}, "unknown grid 'figure9'"),
        ({"extent": (1, 0, 0, 1)}, "x_min < x_max"),
        ({"extent": (0, 1, 0, np.nan)}, "finite"),
        ({"extent": (0, 1)}, r"expected \(x_min, x_max, y_min, y_max\)"),
        ({"points": ()}, "non-empty sequence"),
    ],
)
def test_bad_arguments_raise_input_error(kwargs, message):
    with pytest.raises(InputError, match=message):
        trajectory_histogram(frames_of([0.1], [0.1]), **kwargs)


def test_bad_frames_raise_input_error():
    with pytest.raises(InputError, match=r"lacks column\(s\) \['y'\]"):
        trajectory_histogram(pd.DataFrame({"point": ["hand_A"], "x": [0.1]}))
    bad = pd.DataFrame({"point": ["hand_A", "hand_A"], "x": [0.1, "left"], "y": [0.1, 0.2]})
    with pytest.raises(InputError, match=r"column 'x' must be numeric.*'left' in row 1"):
        trajectory_histogram(bad)
    with pytest.raises(InputError, match="expected a pandas DataFrame"):
        trajectory_histogram(np.zeros((3, 3)))


@pytest.mark.parametrize(
    ("edges", "message"),
    [
        ((np.linspace(0, 1, 4), np.linspace(0, 1, 3)), "need 4 x edges and 4 y edges"),
        ((np.array([0, 0.1, 0.5, 1.0]), np.linspace(0, 1, 4)), "x_edges must be evenly spaced"),
        ((np.linspace(0, 1, 4), np.linspace(1, 0, 4)), "y_edges must be finite and increasing"),
    ],
)
def test_histogram_checks_its_grid(edges, message):
    with pytest.raises(InputError, match=message):
        Histogram2D(np.zeros((3, 3), np.int64), *edges)
