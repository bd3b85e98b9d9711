"""The shared scalar predicates: numpy scalars count, booleans and strings never do."""

from __future__ import annotations

import numpy as np
import pytest

from papa_analysis.scalars import is_finite_number, is_integer


@pytest.mark.parametrize(
    ("value", "integer", "number"),
    [
        (3, True, True),
        (np.int64(3), True, True),
        (3.0, False, True),
        (np.float32(0.5), False, True),
        (True, False, False),
        (np.bool_(True), False, False),
        (float("nan"), False, False),
        (float("-inf"), False, False),
        ("2", False, False),
        (None, False, False),
        (1 + 0j, False, False),
    ],
)
def test_predicates(value, integer, number):
    assert is_integer(value) is integer
    assert is_finite_number(value) is number
