"""Printed numbers and the rounding rule used to compare them with recomputed values.

A number printed with d decimals stands for any value within half a unit of its last
printed digit (``10.9`` for [10.85, 10.95]); an integer count stands for itself. A printed
bound such as ``< .001`` stands for every value below it.

The agreement rule: a recomputed quantity, known to lie in ``[low, high]`` (a single point
when its inputs are exact; a range when they are themselves rounded numbers), agrees with a
printed value when the two sets overlap. With exact inputs this is
``|recomputed - reported| <= half a unit of the last printed digit``; for a printed bound it
is the inequality itself.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass

from papa_analysis.errors import InputError

_NUMBER = re.compile(r"^\s*(?P<rel><=|>=|<|>|=)?\s*(?P<num>[-+]?(\d+\.?\d*|\.\d+))\s*$")


@dataclass(frozen=True)
class Printed:
    """A number as a paper prints it.

    Attributes
    ----------
    text : str
        The printed text (e.g. ``"0.43"``, ``".65"``, ``"< .001"``).
    value : float
        Its numeric value (the bound for an inequality).
    half_unit : float
        Half a unit of the last printed digit (0 for an exact count).
    relation : str
        ``"="`` for a rounded value, ``"<"`` or ``">"`` for a printed bound.

    Examples
    --------
    >>> p = parse_printed("10.9")
    >>> round(p.low, 2), round(p.high, 2)
    (10.85, 10.95)
    """

    text: str
    value: float
    half_unit: float
    relation: str

    @property
    def low(self) -> float:
        """Smallest value the printed text stands for."""
        return -math.inf if self.relation == "<" else self.value - self.half_unit

    @property
    def high(self) -> float:
        """Largest value the printed text stands for."""
        return math.inf if self.relation == ">" else self.value + self.half_unit


def parse_printed(text: str | int | float) -> Printed:
    """Read a printed number with its rounding interval.

    Parameters
    ----------
    text : str or int or float
        The number as printed (``"10.9"``, ``".65"``, ``"< .001"``): digits, optionally
        preceded by a relation. A Python int is an exact count.

    Returns
    -------
    Printed
        The value, half a unit of its last printed digit and its relation.

    Raises
    ------
    InputError
        If ``text`` is not a number, optionally preceded by ``<``, ``>``, ``<=``, ``>=``
        or ``=``.

    Examples
    --------
    >>> p = parse_printed(".65")
    >>> p.value, p.half_unit
    (0.65, 0.005)
    >>> parse_printed("< .001").relation
    '<'
    """
    if isinstance(text, bool):
        raise InputError(f"printed number: expected a number or its text, got {text!r}")
    if isinstance(text, int):
        return Printed(str(text), float(text), 0.0, "=")
    if isinstance(text, float):
        text = repr(text)
    m = _NUMBER.match(str(text))
    if m is None:
        raise InputError(
            f"printed number: cannot read {text!r}; expected e.g. '0.43', '.65' or '< .001'"
        )
    num = m["num"]
    rel = (m["rel"] or "=").replace("<=", "<").replace(">=", ">")
    decimals = len(num.split(".")[1]) if "." in num else 0
    return Printed(str(text).strip(), float(num), 0.5 * 10.0**-decimals, rel)


def agrees(printed: Printed, low: float, high: float) -> bool:
    """Whether a recomputed range ``[low, high]`` is consistent with a printed number.

    Parameters
    ----------
    printed : Printed
        The printed number.
    low, high : float
        The range of the recomputed quantity (equal for an exactly recomputed value).

    Returns
    -------
    bool
        True when the range overlaps the values the printed text stands for (for a printed
        bound ``< b``: when some recomputed value is below ``b``). False for a NaN range.

    Examples
    --------
    >>> agrees(parse_printed("0.281"), 0.2802, 0.2802)
    False
    >>> agrees(parse_printed("0.281"), 0.2793, 0.2811)
    True
    >>> agrees(parse_printed("< .001"), 0.0002, 0.0003)
    True
    """
    if math.isnan(low) or math.isnan(high):
        return False
    if printed.relation == "<":
        return low < printed.value
    if printed.relation == ">":
        return high > printed.value
    # a tiny tolerance absorbs binary representation of decimal ties (0.125 - 0.0005)
    tol = 1e-12 * max(1.0, abs(printed.value))
    return low <= printed.high + tol and high >= printed.low - tol
