"""Printed numbers and the agreement rule."""

from __future__ import annotations

import math

import pytest

from papa_analysis.errors import InputError
from papa_analysis.stats.rounding import agrees, parse_printed


@pytest.mark.parametrize(
    ("text", "value", "half", "relation"),
    [
        ("0.43", 0.43, 0.005, "="),
        (".65", 0.65, 0.005, "="),
        ("10.9", 10.9, 0.05, "="),
        ("0.010", 0.010, 0.0005, "="),
        ("< .001", 0.001, 0.0005, "<"),
        ("<0.05", 0.05, 0.005, "<"),
        ("> 3", 3.0, 0.5, ">"),
        ("316.11", 316.11, 0.005, "="),
    ],
)
def test_parse(text, value, half, relation):
    p = parse_printed(text)
    assert (p.value, p.relation) == (value, relation)
    assert p.half_unit == pytest.approx(half)


def test_integers_and_counts():
    assert parse_printed(10).half_unit == 0.0
    assert parse_printed("10").half_unit == 0.5


def test_bounds():
    assert parse_printed("< .001").low == -math.inf
    assert parse_printed("> .5").high == math.inf
    assert parse_printed("1.5").low == pytest.approx(1.45)


@pytest.mark.parametrize("bad", ["p = .05", "abc", "", "1.2.3", True])
def test_unreadable(bad):
    with pytest.raises(InputError, match="printed number"):
        parse_printed(bad)


def test_agreement_rule():
    p = parse_printed("0.281")
    assert agrees(p, 0.2805, 0.2805)  # exactly half a unit away
    assert not agrees(p, 0.2802, 0.2802)
    assert agrees(p, 0.2793, 0.2811)  # a range reaching the printed interval
    assert not agrees(p, math.nan, math.nan)
    assert agrees(parse_printed("< .001"), 0.0002, 0.0004)
    assert not agrees(parse_printed("< .001"), 0.001, 0.002)
    assert agrees(parse_printed("> 2"), 1.0, 2.1)
    assert agrees(parse_printed(10), 10.0, 10.0) and not agrees(parse_printed(10), 9.9, 9.9)
