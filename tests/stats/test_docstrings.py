"""The Examples sections of papa_analysis.stats run and print what they show."""

from __future__ import annotations

import doctest
import importlib

import pytest

MODULES = [
    "anova",
    "bayes",
    "describe",
    "intervals",
    "measures",
    "published",
    "rounding",
    "summary",
]


@pytest.mark.parametrize("name", MODULES)
def test_examples(name):
    module = importlib.import_module(f"papa_analysis.stats.{name}")
    result = doctest.testmod(module, optionflags=doctest.NORMALIZE_WHITESPACE)
    assert result.attempted > 0 and result.failed == 0
