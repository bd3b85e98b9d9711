"""Every Examples section of the public API runs and shows what it claims."""

from __future__ import annotations

import doctest
import importlib
import pkgutil
from pathlib import Path

import matplotlib
import pytest

import papa_analysis

ROOT = Path(__file__).resolve().parent.parent
# __main__ runs the command line on import
MODULES = sorted(
    m.name
    for m in pkgutil.walk_packages(papa_analysis.__path__, prefix="papa_analysis.")
    if not m.name.endswith("__main__")
)


@pytest.mark.parametrize("name", MODULES)
def test_examples(name, monkeypatch):
    matplotlib.use("Agg")
    monkeypatch.chdir(ROOT)  # examples name files relative to the repository
    module = importlib.import_module(name)
    finder = doctest.DocTestFinder(exclude_empty=True)
    runner = doctest.DocTestRunner(optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    failures: list[str] = []
    for test in finder.find(module, name):
        if test.examples:
            result = runner.run(test, out=failures.append)
            del result
    assert not failures, "".join(failures)
