"""Heat-map plotting: what is drawn and where."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.geometry import TaskGeometry
from papa_analysis.heatmaps.histogram import Histogram2D
from papa_analysis.heatmaps.plot import plot_heatmap
from papa_analysis.heatmaps.synthetic import synthetic_histogram


@pytest.fixture
def ax():
    fig, ax = plt.subplots()
    yield ax
    plt.close(fig)


def test_draws_counts_table_targets_and_rests(ax):
    hist = synthetic_histogram(0, "figure5", n_trials=10)
    out = plot_heatmap(hist, ax=ax)
    assert out.ax is ax and out.histogram is hist
    assert np.array_equal(out.mesh.get_array().reshape(108, 125), hist.counts.T)
    assert out.mesh.get_cmap().N == 64
    assert (out.outline.get_width(), out.outline.get_height()) == (1.65, 0.89)
    geometry = TaskGeometry()
    for code, circle in out.targets.items():
        assert circle.center == geometry.target(code)
    assert out.rests["A"].center == geometry.rest_A_m and out.rests["B"].center == (0.825, 0.74)
    assert out.colorbar is not None and out.mesh.norm.vmax == hist.counts.max()
    # the data drawn: one row per cell, counts where the mesh shows them
    assert len(out.data) == hist.counts.size and out.data["count"].sum() == hist.counts.sum()
    i, j = np.unravel_index(np.argmax(hist.counts), hist.counts.shape)
    top = out.data.loc[out.data["count"].idxmax()]
    assert (top["x_low"], top["y_low"]) == (hist.x_edges[i], hist.y_edges[j])


def test_vector_output_holds_the_mesh_as_one_image_not_quads(tmp_path):
    hist = synthetic_histogram(0, "figure8", n_trials=40)
    sizes = {}
    for colorbar in (False, True):
        out = plot_heatmap(hist, colorbar=colorbar)
        path = tmp_path / f"figure8-{colorbar}.svg"
        out.ax.figure.savefig(path, bbox_inches="tight")
        plt.close(out.ax.figure)
        sizes[colorbar] = path.stat().st_size
        if not colorbar:  # the colour bar is drawn as an image by matplotlib itself
            assert path.read_text().count("<image") == 1
    assert out.mesh.get_rasterized()
    assert max(sizes.values()) < 1_000_000, sizes  # 150 x 133 quads as paths: ~2 MB


def test_options_colours_log_scale_and_new_figure():
    hist = synthetic_histogram(1, (30, 20), n_trials=5)
    out = plot_heatmap(hist, n_colors=16, colorbar=False, title="pair S01, block 2")
    assert out.mesh.get_cmap().N == 16 and out.colorbar is None
    assert out.mesh.norm.vmin == 1 and out.ax.get_title() == "pair S01, block 2"
    assert np.ma.count_masked(out.mesh.get_array()) == (hist.counts == 0).sum()
    assert np.array_equal(out.mesh.get_cmap().get_bad(), out.mesh.get_cmap()(0))
    plt.close(out.ax.figure)
    linear = plot_heatmap(hist, log=False, colorbar=False)
    assert linear.mesh.norm.vmin == 0 and np.ma.count_masked(linear.mesh.get_array()) == 0
    plt.close(linear.ax.figure)
    empty = plot_heatmap(Histogram2D.empty((4, 3)), log=False, colorbar=False)
    assert empty.mesh.get_array().max() == 0
    plt.close(empty.ax.figure)


@pytest.mark.parametrize(
    ("kwargs", "message"),
    [
        ({"n_colors": 0}, "n_colors must be an integer >= 1"),
        ({"cmap": "no-such-map"}, "unknown matplotlib colour map"),
    ],
)
def test_bad_arguments_raise_input_error(ax, kwargs, message):
    with pytest.raises(InputError, match=message):
        plot_heatmap(Histogram2D.empty((4, 3)), ax=ax, **kwargs)
    with pytest.raises(InputError, match="expected a Histogram2D"):
        plot_heatmap(np.zeros((4, 3)), ax=ax)


def test_draw_layout_on_plain_axes():
    import matplotlib.pyplot as plt

    from papa_analysis.geometry import TaskGeometry
    from papa_analysis.heatmaps import draw_layout

    fig, ax = plt.subplots()
    g = TaskGeometry()
    layout = draw_layout(g, ax=ax)
    assert sorted(layout.targets) == ["B", "G", "M", "R", "Y"]
    assert layout.rests["B"].center == g.rest_B_m
    assert layout.outline.get_width() == g.table_length_m
    assert ax.get_aspect() == 1.0
    assert layout.ax is ax
    rests = layout.data[layout.data["shape"] == "rest"].set_index("name")
    assert tuple(rests.loc["B", ["x", "y"]]) == g.rest_B_m
    plt.close(fig)
