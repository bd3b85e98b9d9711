"""Lazy subpackage exports: a name imports its module on first use, and only that."""

from __future__ import annotations

import subprocess
import sys

import pytest

from papa_analysis.lazy import lazy_exports


def test_a_decision_table_does_not_import_the_tree_nor_scikit_learn():
    code = (
        "import sys\n"
        "from papa_analysis.decisions import pickup_decisions\n"
        "import papa_analysis.fit\n"
        "print(sorted(m for m in ('sklearn', 'papa_analysis.decisions.c45') if m in sys.modules))"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "[]"


def test_every_export_is_the_object_its_module_defines():
    import importlib

    import papa_analysis.decisions as decisions
    from papa_analysis.lazy import _exports

    where = _exports(decisions.__file__)
    assert sorted(where) == decisions.__all__
    for name, module in where.items():
        assert getattr(decisions, name) is getattr(importlib.import_module(module), name)
    assert set(decisions.__all__) <= set(dir(decisions))
    # a function named as its module stays the function once the module is imported
    importlib.import_module("papa_analysis.decisions.model_prediction")
    assert callable(decisions.model_prediction)
    with pytest.raises(AttributeError, match="has no attribute 'nothing'"):
        decisions.nothing  # noqa: B018


@pytest.mark.parametrize(
    ("source", "problem"),
    [
        ("x = 1\n", "no 'if TYPE_CHECKING:' block"),
        ("if TYPE_CHECKING:\n    from .a import b\n", "only absolute"),
        ("if TYPE_CHECKING:\n    import os\n", "only absolute"),
    ],
)
def test_an_init_without_a_readable_export_block_is_an_error(tmp_path, source, problem):
    init = tmp_path / "__init__.py"
    init.write_text(source)
    with pytest.raises(SyntaxError, match=problem):
        lazy_exports("papa_analysis", str(init))
