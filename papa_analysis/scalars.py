"""Predicates for scalar arguments, shared by the input checks of every module.

To Python a boolean is an integer (``True + True == 2``); both predicates refuse it, because
a flag passed where a count or a length belongs is a caller's mistake, not a number.
"""

from __future__ import annotations

import math
import numbers
from typing import Any


def is_integer(value: Any) -> bool:
    """Whether ``value`` is an integer (Python or numpy), not a boolean.

    Examples
    --------
    >>> is_integer(3), is_integer(3.0), is_integer(True)
    (True, False, False)
    """
    return isinstance(value, numbers.Integral) and not isinstance(value, bool)


def is_finite_number(value: Any) -> bool:
    """Whether ``value`` is a finite real number (Python or numpy), not a boolean.

    Examples
    --------
    >>> is_finite_number(0.5), is_finite_number(float("nan")), is_finite_number("1")
    (True, False, False)
    """
    return isinstance(value, numbers.Real) and not isinstance(value, bool) and math.isfinite(value)
