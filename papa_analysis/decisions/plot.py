"""Draw a fitted C4.5 tree as an outline: tests at the inner nodes, class and weight at the
leaves, one node per row so that any number of leaves stays legible."""

from __future__ import annotations

import matplotlib.pyplot as plt
import pandas as pd
from matplotlib.axes import Axes
from sklearn.utils.validation import check_is_fitted

from papa_analysis.decisions._format import _leaf_label, weka_threshold
from papa_analysis.decisions._tree import Node
from papa_analysis.decisions.c45 import C45Classifier
from papa_analysis.errors import InputError
from papa_analysis.plotting import Plot

#: Row height of a drawn tree in units of its font size: one node per row, never overlapping.
_ROW_EM = 2.0
#: Indent per level of depth, in units of the font size.
_INDENT_EM = 2.2


def plot_tree(tree: C45Classifier, *, fontsize: float = 9, ax: Axes | None = None) -> Plot:
    """Draw ``tree`` as an outline: one row per node in Weka's order, children indented.

    The root's test is on the first row; each child's row starts with its branch (``<= t``,
    ``> t`` or ``= value``) then its own test, or its class and ``(weight/errors)`` at a
    leaf, so the drawing grows down with the number of nodes and its text keeps
    ``fontsize`` however many leaves the tree has (:func:`tree_figure` sizes the figure).

    Parameters
    ----------
    tree : C45Classifier
        A fitted tree.
    fontsize : float
        Size of the labels in points.
    ax : matplotlib Axes, optional
        Where to draw; default the figure of :func:`tree_figure`.

    Returns
    -------
    Plot
        The axes, and what was drawn, one row per node: ``node`` (pre-order number),
        ``parent`` (-1 at the root), ``depth``, ``x``, ``y`` (the drawing's coordinates, in
        inches from the top left), ``kind`` ("test" or "leaf"), ``label`` (attribute tested,
        or ``class (weight/errors)`` as Weka prints a leaf), ``edge`` (the branch test
        leading to the node as Weka prints it, "" at the root).

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> clf = C45Classifier(min_num_obj=1).fit([[0.0], [1.0]], ["a", "b"])
    >>> plot_tree(clf).data[["kind", "label", "edge"]].values.tolist()
    [['test', 'x0', ''], ['leaf', 'a (1.0)', 'x0 <= 0'], ['leaf', 'b (1.0)', 'x0 > 0']]
    """
    if ax is None:
        return tree_figure(tree, fontsize=fontsize)
    nodes = _layout(tree, fontsize)
    row = _ROW_EM * fontsize / 72
    indent = _INDENT_EM * fontsize / 72
    classes = [str(c) for c in tree.classes_]
    colours = {c: plt.get_cmap("Pastel1")(i % 9) for i, c in enumerate(classes)}
    by_id = nodes.set_index("node")
    for parent, children in nodes[nodes["parent"] >= 0].groupby("parent"):
        px, py = by_id.loc[parent, ["x", "y"]]
        spine = px + 0.4 * indent
        ax.plot([spine, spine], [py - 0.3 * row, children["y"].max()], color="0.55", lw=0.8)
        for child in children.itertuples():
            ax.plot([spine, child.x], [child.y, child.y], color="0.55", lw=0.8)
    for node in nodes.itertuples():
        anchor = ax.text(
            node.x, node.y, node.short_edge, fontsize=fontsize, ha="left", va="center",
            color="0.3",
        )  # fmt: skip
        leaf_class = node.label.split(" (")[0]
        style = (
            {"fc": "#e8f0fe", "ec": "#3a6fd8"}
            if node.kind == "test"
            else {"fc": colours.get(leaf_class, "#f2f2f2"), "ec": "0.45"}
        )
        ax.annotate(
            node.label,
            xy=(1, 0.5),
            xycoords=anchor,
            xytext=(fontsize * 0.5 if node.short_edge else 0, 0),
            textcoords="offset points",
            fontsize=fontsize,
            ha="left",
            va="center",
            bbox={"boxstyle": "round,pad=0.25", "lw": 0.8, **style},
        )
    ax.set_xlim(-0.05, max(_width_in(nodes, fontsize), indent))
    ax.set_ylim(nodes["y"].max() + 0.6 * row, -0.6 * row)
    ax.axis("off")
    return Plot(ax, nodes.drop(columns="short_edge"))


def tree_figure(tree: C45Classifier, *, fontsize: float = 9, min_width: float = 4.0) -> Plot:
    """Draw ``tree`` with :func:`plot_tree` in a new figure just large enough at ``fontsize``.

    Parameters
    ----------
    tree : C45Classifier
        A fitted tree.
    fontsize : float
        Label size in points; the figure's height grows with the number of nodes and its
        width with the depth and the longest label, so the text is never scaled down.
    min_width : float
        Narrowest figure, in inches.

    Returns
    -------
    Plot
        As :func:`plot_tree`; ``.ax.figure`` is the new figure.

    Examples
    --------
    >>> import matplotlib
    >>> matplotlib.use("Agg")
    >>> clf = C45Classifier(min_num_obj=1).fit([[0.0], [1.0]], ["a", "b"])
    >>> drawn = tree_figure(clf)
    >>> len(drawn.data), round(float(drawn.ax.figure.get_size_inches()[0]), 1)
    (3, 4.0)
    """
    nodes = _layout(tree, fontsize)
    row = _ROW_EM * fontsize / 72
    size = (max(min_width, _width_in(nodes, fontsize) + 0.1), (len(nodes) + 0.2) * row)
    fig = plt.figure(figsize=size)
    ax = fig.add_axes((0, 0, 1, 1))
    return plot_tree(tree, ax=ax, fontsize=fontsize)


def _width_in(nodes: pd.DataFrame, fontsize: float) -> float:
    """Width the rows need: indent plus text, at an average glyph width of 0.62 em."""
    chars = nodes["short_edge"].str.len() + nodes["label"].str.len() + 3
    return float((nodes["x"] + chars * 0.62 * fontsize / 72).max())


def _layout(tree: C45Classifier, fontsize: float) -> pd.DataFrame:
    if not isinstance(tree, C45Classifier):
        raise InputError(f"plot_tree: expected a C45Classifier, got {type(tree).__name__}")
    check_is_fitted(tree)
    classes = [str(c) for c in tree.classes_]
    rows: list[dict[str, object]] = []

    def visit(node: Node, parent: int, depth: int, edge: tuple[str, str], leaf: str | None):
        me = len(rows)
        rows.append({"node": me, "parent": parent, "depth": depth, "edge": edge[0],
                     "short_edge": edge[1]})  # fmt: skip
        if node.is_leaf:
            rows[me].update(kind="leaf", label=leaf or _leaf_label(node.dist, 0, classes))
            return
        feature = tree.attributes_[node.feature]
        rows[me].update(kind="test", label=feature.name)
        for i, child in enumerate(node.children or []):
            if feature.values is not None:
                test = (f"{feature.name} = {feature.values[i]}", f"= {feature.values[i]}")
            else:
                value = weka_threshold(node.threshold)
                op = "<=" if i == 0 else ">"
                test = (f"{feature.name} {op} {value}", f"{'≤' if i == 0 else '>'} {value}")
            label = _leaf_label(node.dist, i, classes) if child.is_leaf else None
            visit(child, me, depth + 1, test, label)

    visit(tree.tree_, -1, 0, ("", ""), None)
    nodes = pd.DataFrame(rows)
    nodes["x"] = nodes["depth"] * _INDENT_EM * fontsize / 72
    nodes["y"] = nodes["node"] * _ROW_EM * fontsize / 72
    return nodes[["node", "parent", "depth", "x", "y", "kind", "label", "edge", "short_edge"]]
