"""Drawing a C4.5 tree returns the nodes it drew, matching export_text."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from papa_analysis.decisions import C45Classifier
from papa_analysis.decisions.plot import plot_tree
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
