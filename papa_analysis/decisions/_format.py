"""Number formats of Weka's text output, so that a tree prints character for character alike.

Weka writes a numeric split point with ``Utils.doubleToString(x, 6)`` (round half up to six
decimals, trailing zeros and a bare dot dropped: ``0.6``, ``127``) and the counts at a leaf
with ``Utils.roundDouble(x, 2)`` followed by Java's ``Double.toString`` (``50.0``, ``0.67``,
``1.0E7``).
"""

from __future__ import annotations

import math
from decimal import Decimal

import numpy as np

from papa_analysis.decisions._data import Feature
from papa_analysis.decisions._split import SMALL, max_index
from papa_analysis.decisions._tree import Node

_LONG_MAX = 2.0**63


def java_double_str(value: float) -> str:
    """Format a float as Java's ``Double.toString`` does (shortest round-trip digits).

    Parameters
    ----------
    value : float
        The number.

    Returns
    -------
    str
        Plain decimal with at least one fractional digit for 1e-3 <= |value| < 1e7,
        otherwise computerized scientific notation (``1.0E7``, ``-2.5E-4``).

    Examples
    --------
    >>> java_double_str(46.0), java_double_str(1e7), java_double_str(0.00025)
    ('46.0', '1.0E7', '2.5E-4')
    """
    if math.isnan(value):
        return "NaN"
    if math.isinf(value):
        return "Infinity" if value > 0 else "-Infinity"
    if value == 0:
        return "-0.0" if math.copysign(1.0, value) < 0 else "0.0"
    if 1e-3 <= abs(value) < 1e7:
        return repr(float(value))
    sign, digits, exponent = Decimal(repr(float(value))).normalize().as_tuple()
    text = "".join(map(str, digits))
    decimal_exponent = exponent + len(text) - 1
    mantissa = text[0] + "." + (text[1:] or "0")
    return ("-" if sign else "") + mantissa + "E" + str(decimal_exponent)


def weka_round2(value: float) -> str:
    """Format a count as Weka's leaf labels do: round half up to 2 decimals, Java toString.

    Parameters
    ----------
    value : float
        A (possibly fractional) instance count.

    Returns
    -------
    str
        For example ``"48.0"`` or ``"3.33"``.

    Examples
    --------
    >>> weka_round2(48.0), weka_round2(10 / 3), weka_round2(0.125)
    ('48.0', '3.33', '0.13')
    """
    scaled = value * 100.0
    whole = math.floor(scaled)
    # Java's Math.round: nearest integer, ties towards +infinity, without the rounding
    # error of floor(x + 0.5).
    rounded = whole + (1 if scaled - whole >= 0.5 else 0)
    return java_double_str(rounded / 100.0 + 0.0)


def weka_threshold(value: float, digits: int = 6) -> str:
    """Format a split point as Weka's ``Utils.doubleToString(value, digits)``.

    Parameters
    ----------
    value : float
        The split point.
    digits : int, default 6
        Decimal places kept before trailing zeros are dropped.

    Returns
    -------
    str
        For example ``"0.6"``, ``"1.75"``, ``"127"``, ``"-0.000005"``.

    Examples
    --------
    >>> weka_threshold(0.6), weka_threshold(127.0), weka_threshold(2.4500004)
    ('0.6', '127', '2.45')
    """
    scaled = value * 10.0**digits
    if not abs(scaled) < _LONG_MAX:
        return java_double_str(value)
    # Java's (long) cast truncates toward zero after adding 0.5 to the magnitude.
    units = int(scaled + 0.5) if scaled > 0 else -int(abs(scaled) + 0.5)
    whole, fraction = divmod(abs(units), 10**digits)
    fraction_text = f"{fraction:0{digits}d}".rstrip("0")
    sign = "-" if units < 0 else ""
    return f"{sign}{whole}" + (f".{fraction_text}" if fraction_text else "")


def tree_text(root: Node, features: list[Feature], classes: list[str]) -> str:
    """Lay a tree out as Weka's J48 prints it (the part between the header and the counts).

    Parameters
    ----------
    root : Node
        The pruned tree.
    features : list of Feature
        Attribute names and nominal values.
    classes : list of str
        Class labels as text.

    Returns
    -------
    str
        One line per branch: ``attr <= cut``, ``attr > cut`` or ``attr = value``, a level of
        nesting per ``|   ``, and at a leaf ``: class (n)`` or ``: class (n/errors)`` with
        the weight and misclassified weight that reach it. A tree that is a single leaf
        prints as ``: class (n/errors)``.
    """
    if root.is_leaf:
        return ": " + _leaf_label(root.dist, 0, classes)
    lines: list[str] = []
    _dump(root, 0, lines, features, classes)
    return "\n".join(lines)


def _leaf_label(dist: np.ndarray, branch: int, classes: list[str]) -> str:
    weights = dist[branch]
    total = float(weights.sum())
    label = max_index(weights) if total > SMALL else max_index(dist.sum(axis=0))
    errors = total - float(weights[label])
    text = f"{classes[label]} ({weka_round2(total)}"
    if errors > SMALL:
        text += "/" + weka_round2(errors)
    return text + ")"


def _dump(
    node: Node, depth: int, lines: list[str], features: list[Feature], classes: list[str]
) -> None:
    feature = features[node.feature]
    for i, child in enumerate(node.children or []):
        if feature.values is not None:
            test = f"{feature.name} = {feature.values[i]}"
        else:
            test = f"{feature.name} {'<=' if i == 0 else '>'} {weka_threshold(node.threshold)}"
        line = "|   " * depth + test
        if child.is_leaf:
            lines.append(line + ": " + _leaf_label(node.dist, i, classes))
        else:
            lines.append(line)
            _dump(child, depth + 1, lines, features, classes)
