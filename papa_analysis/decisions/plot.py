"""Draw a fitted C4.5 tree: tests at the inner nodes, class and weight at the leaves."""

from __future__ import annotations

import pandas as pd
from matplotlib.axes import Axes
from sklearn.utils.validation import check_is_fitted

from papa_analysis.decisions._format import _leaf_label, weka_threshold
from papa_analysis.decisions._tree import Node
from papa_analysis.decisions.c45 import C45Classifier
from papa_analysis.errors import InputError
from papa_analysis.plotting import Plot, axes_or_new


def plot_tree(tree: C45Classifier, *, fontsize: float = 8, ax: Axes | None = None) -> Plot:
    """Draw ``tree`` top-down, leaves evenly spaced, each edge labelled with its test.

    Parameters
    ----------
    tree : C45Classifier
        A fitted tree.
    fontsize : float
        Size of the node and edge labels.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    Plot
        The axes, and what was drawn, one row per node: ``node`` (pre-order number),
        ``parent`` (-1 at the root), ``depth``, ``x``, ``y``, ``kind`` ("test" or "leaf"),
        ``label`` (attribute tested, or ``class (weight/errors)`` as Weka prints a leaf),
        ``edge`` (the branch test leading to the node, "" at the root).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> clf = C45Classifier(min_num_obj=1).fit([[0.0], [1.0]], ["a", "b"])
    >>> plot_tree(clf).data[["kind", "label", "edge"]].values.tolist()
    [['test', 'x0', ''], ['leaf', 'a (1.0)', 'x0 <= 0'], ['leaf', 'b (1.0)', 'x0 > 0']]
    """
    if not isinstance(tree, C45Classifier):
        raise InputError(f"plot_tree: expected a C45Classifier, got {type(tree).__name__}")
    check_is_fitted(tree)
    classes = [str(c) for c in tree.classes_]
    rows: list[dict[str, object]] = []
    next_leaf = [0]

    def visit(node: Node, parent: int, depth: int, edge: str, leaf_label: str | None) -> float:
        me = len(rows)
        rows.append({"node": me, "parent": parent, "depth": depth, "edge": edge})
        if node.is_leaf:
            x = float(next_leaf[0])
            next_leaf[0] += 1
            label = leaf_label or _leaf_label(node.dist, 0, classes)
            rows[me].update(x=x, kind="leaf", label=label)
            return x
        feature = tree.attributes_[node.feature]
        xs = []
        for i, child in enumerate(node.children or []):
            if feature.values is not None:
                test = f"{feature.name} = {feature.values[i]}"
            else:
                test = f"{feature.name} {'<=' if i == 0 else '>'} {weka_threshold(node.threshold)}"
            label = _leaf_label(node.dist, i, classes) if child.is_leaf else None
            xs.append(visit(child, me, depth + 1, test, label))
        x = sum(xs) / len(xs)
        rows[me].update(x=x, kind="test", label=feature.name)
        return x

    visit(tree.tree_, -1, 0, "", None)
    nodes = pd.DataFrame(rows)
    nodes["y"] = -nodes["depth"].astype(float)
    nodes = nodes[["node", "parent", "depth", "x", "y", "kind", "label", "edge"]]
    ax = axes_or_new(ax, (max(4.0, 1.6 * next_leaf[0]), 1.4 * (nodes["depth"].max() + 1)))
    by_id = nodes.set_index("node")
    for row in nodes.itertuples():
        if row.parent >= 0:
            px, py = by_id.loc[row.parent, ["x", "y"]]
            ax.plot([px, row.x], [py, row.y], color="0.5", lw=1, zorder=1)
            ax.text(
                (px + row.x) / 2,
                (py + row.y) / 2,
                row.edge,
                fontsize=fontsize * 0.85,
                ha="center",
                va="center",
                color="0.25",
                bbox={"fc": "white", "ec": "none", "pad": 0.5},
            )
        style = (
            {"fc": "#e8f0fe", "ec": "#3a6fd8"}
            if row.kind == "test"
            else {"fc": "#f2f2f2", "ec": "0.4"}
        )
        ax.text(
            row.x,
            row.y,
            row.label,
            fontsize=fontsize,
            ha="center",
            va="center",
            zorder=2,
            bbox={"boxstyle": "round,pad=0.3", **style},
        )
    ax.set_xlim(-0.7, max(next_leaf[0] - 0.3, 0.7))
    ax.set_ylim(nodes["y"].min() - 0.5, 0.5)
    ax.axis("off")
    return Plot(ax, nodes)
