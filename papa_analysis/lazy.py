"""Subpackages whose names import their module on first use (PEP 562).

A subpackage lists its public names as imports under ``if TYPE_CHECKING:`` — what static
tools, IDEs and readers see — and hands its own file to :func:`lazy_exports`, which reads
that block and imports a name's module only when the name is first used. So
``from papa_analysis.decisions import pickup_decisions`` imports the decision tables and
not the C4.5 tree, which imports scikit-learn (a second of start-up).
"""

from __future__ import annotations

import ast
import importlib
import sys
from collections.abc import Callable
from pathlib import Path
from typing import Any


def lazy_exports(
    package: str, init_file: str
) -> tuple[Callable[[str], Any], Callable[[], list[str]], list[str]]:
    """``__getattr__``, ``__dir__`` and ``__all__`` for the package in ``init_file``.

    Parameters
    ----------
    package : str
        The package's ``__name__``.
    init_file : str
        The package's ``__file__``: its ``from <module> import <names>`` statements under
        ``if TYPE_CHECKING:`` are the exports.

    Returns
    -------
    tuple
        ``__getattr__`` (imports the module of a name, keeps the value in the package),
        ``__dir__`` and ``__all__`` (the exports, sorted).

    Examples
    --------
    >>> import papa_analysis.decisions as decisions
    >>> "C45Classifier" in decisions.__all__ and "pickup_decisions" in dir(decisions)
    True
    >>> decisions.pickup_decisions.__module__
    'papa_analysis.decisions.datasets'
    """
    where = _exports(init_file)
    names = sorted(where)
    package_module = sys.modules[package]  # being initialised: its __init__ calls this
    for name, module in where.items():
        if module == f"{package}.{name}":
            # A name that is also its module's name is bound now: importing the module would
            # bind the module to that name in the package, hiding the function.
            setattr(package_module, name, getattr(importlib.import_module(module), name))

    def __getattr__(name: str) -> Any:
        if name not in where:
            raise AttributeError(f"module {package!r} has no attribute {name!r}")
        value = getattr(importlib.import_module(where[name]), name)
        setattr(package_module, name, value)  # later lookups no longer come here
        return value

    def __dir__() -> list[str]:
        return sorted(set(vars(package_module)) | set(names))

    return __getattr__, __dir__, names


def _exports(init_file: str | Path) -> dict[str, str]:
    """``{name: module}`` of the ``from ... import`` statements under ``if TYPE_CHECKING:``."""
    where: dict[str, str] = {}
    for node in ast.parse(Path(init_file).read_text(encoding="utf-8")).body:
        if isinstance(node, ast.If) and ast.unparse(node.test) == "TYPE_CHECKING":
            for statement in node.body:
                if not isinstance(statement, ast.ImportFrom) or statement.level:
                    raise SyntaxError(
                        f"{init_file}: only absolute 'from module import name' statements may "
                        "stand under 'if TYPE_CHECKING:'"
                    )
                for alias in statement.names:
                    where[alias.asname or alias.name] = str(statement.module)
    if not where:
        raise SyntaxError(f"{init_file}: no 'if TYPE_CHECKING:' block of imports to export")
    return where
