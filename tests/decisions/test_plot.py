"""Drawing a C4.5 tree returns the nodes it drew, matching export_text."""

from __future__ import annotations

import itertools

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions import C45Classifier
from papa_analysis.decisions.plot import plot_tree, tree_figure
from papa_analysis.errors import InputError


def test_nodes_match_the_text_tree():
    rng = np.random.default_rng(0)
    x = pd.DataFrame({"a": rng.uniform(size=200), "kind": rng.choice(["p", "q"], size=200)})
    y = np.where((x["a"] > 0.5) & (x["kind"] == "p"), "yes", "no")
    clf = C45Classifier(min_num_obj=5).fit(x, y)
    fig, ax = plt.subplots()
    drawn = plot_tree(clf, ax=ax)
    assert drawn.ax is ax
    nodes = drawn.data
    leaves = nodes[nodes["kind"] == "leaf"]
    assert len(leaves) == clf.n_leaves_
    assert len(nodes) == clf.tree_size_
    # every line of Weka's text is one edge of the drawing, in the same order
    lines = [line.replace("|   ", "").split(":")[0] for line in clf.export_text().splitlines()]
    assert nodes["edge"].iloc[1:].tolist() == lines
    # children sit one level below their parents
    parents = nodes.set_index("node").loc[nodes["parent"].iloc[1:], "depth"].to_numpy()
    assert (nodes["depth"].iloc[1:].to_numpy() == parents + 1).all()
    plt.close(fig)


def test_single_leaf_and_bad_input():
    clf = C45Classifier().fit([[0.0], [0.0], [1.0]], ["a", "a", "a"])
    nodes = plot_tree(clf).data
    assert nodes["kind"].tolist() == ["leaf"]
    with pytest.raises(InputError, match="expected a C45Classifier"):
        plot_tree("tree")
    plt.close("all")


def test_tree_figure_grows_with_the_tree_and_keeps_its_text_size():
    rng = np.random.default_rng(1)
    x = pd.DataFrame({"a": rng.uniform(size=600), "b": rng.uniform(size=600)})
    y = np.where(np.sin(12 * x["a"]) + np.cos(9 * x["b"]) > 0, "yes", "no")
    small = C45Classifier(min_num_obj=150).fit(x, y)
    large = C45Classifier(min_num_obj=5).fit(x, y)
    assert large.n_leaves_ >= 3 * small.n_leaves_
    heights = []
    for clf in (small, large):
        drawn = tree_figure(clf, fontsize=9)
        fig = drawn.ax.figure
        assert len(drawn.data) == clf.tree_size_
        fig.canvas.draw()
        texts = [t for t in fig.findobj(plt.Text) if t.get_text()]
        assert {t.get_fontsize() for t in texts} == {9}
        # no two rows of labels overlap: the drawing grew instead of shrinking its text
        boxes = sorted(
            (t.get_window_extent() for t in texts if t.get_bbox_patch() is not None),
            key=lambda b: -b.y1,
        )
        assert all(a.y0 >= b.y1 - 0.5 for a, b in itertools.pairwise(boxes))
        heights.append(fig.get_size_inches()[1] / clf.tree_size_)
        plt.close(fig)
    assert heights[0] == pytest.approx(heights[1], rel=0.2)
