"""Compiled functions whose on-disk cache follows every source file their code comes from.

numba's own cache (``cache=True``) is checked against the file of the function it compiles
only, yet the machine code it stores also holds every jitted function that function calls —
the simulator's kernel inlines the model's equations from :mod:`papa_analysis.model` — so
after an edit of a callee's module numba would keep loading the old code. :func:`njit_cached`
keys the cache on a hash of the function's module and of every ``papa_analysis`` module it
imports at module level, directly or indirectly (found by reading the import statements, so
no list is kept by hand), and empties numba's cache of the function when that hash changes.
"""

from __future__ import annotations

import ast
import hashlib
import inspect
import os
from collections.abc import Callable
from functools import cache
from pathlib import Path
from typing import Any, TypeVar

from numba import njit
from numba.extending import is_jitted, overload

F = TypeVar("F", bound=Callable[..., Any])

PACKAGE = __name__.split(".")[0]
ROOT = Path(__file__).resolve().parent
_PYTHON_ONLY: set[Callable[..., Any]] = set()
_DISPATCHERS: list[Any] = []


def njit_cached(func: F | None = None, **options: Any) -> Any:
    """``numba.njit(cache=True)``, with the cache keyed on every source file it depends on.

    Parameters
    ----------
    func : callable, optional
        The function to compile (when used as ``@njit_cached`` without parentheses).
    **options
        Further ``numba.njit`` options, e.g. ``inline="always"``.

    Returns
    -------
    numba dispatcher, or a decorator when ``func`` is None
        Compiled lazily on first call, from numba's cache when its sources are unchanged.

    Examples
    --------
    In a module of this package (numba caches functions that live in a source file)::

        @njit_cached
        def logistic(z):
            return 1.0 / (1.0 + math.exp(-z))

    >>> from papa_analysis.simulate import kernel
    >>> kernel._logistic(0.0)
    0.5
    """
    if func is None:
        return lambda f: njit_cached(f, **options)
    dispatcher = njit(cache=True, **options)(func)
    if is_jitted(dispatcher):  # not under NUMBA_DISABLE_JIT=1
        _flush_if_stale(dispatcher, func)
        _DISPATCHERS.append(dispatcher)
    return dispatcher


def compiled_functions() -> tuple[Any, ...]:
    """Every :func:`njit_cached` function of the modules imported so far, in import order.

    Examples
    --------
    >>> from papa_analysis.simulate import kernel
    >>> kernel.run_block in compiled_functions()
    True
    """
    return tuple(_DISPATCHERS)


def python_only(check: F) -> F:
    """Let compiled code call the input check ``check`` at no cost: there it returns its value.

    For functions both called from Python (a public entry point, whose arguments need
    checking) and compiled into hot loops (``register_jitable``, e.g. the model's
    equations in the simulator's kernel, whose arguments are the kernel's own floats).
    ``check(value, name)`` (and ``finite=`` after them, if it takes it) runs as written
    when called from Python; numba
    compiles a call of it as ``value`` itself, inlined, so no work is left in the loop.
    The same applies to every compiled caller of ``check``; a second call for the same
    ``check`` changes nothing.

    Parameters
    ----------
    check : callable
        ``check(value, name)`` returning the checked value, such as
        :func:`papa_analysis.inputs.check_numbers` or :func:`~papa_analysis.inputs.check_number`.

    Returns
    -------
    callable
        ``check`` itself.

    Examples
    --------
    >>> from numba import njit
    >>> from papa_analysis.inputs import check_numbers
    >>> from papa_analysis.model.equations import decision_rate
    >>> python_only(check_numbers) is check_numbers  # already done by the model's equations
    True
    >>> njit(lambda x: decision_rate(x, 0.1))(0.5)  # compiled: no check, no error object
    0.275
    """

    if check not in _PYTHON_ONLY:
        _PYTHON_ONLY.add(check)

        # numba compares this signature with the implementation's, annotations included
        @overload(check, inline="always")
        def _compiled(value, name, finite=False):  # noqa: ANN001
            return lambda value, name, finite=False: value

    return check


def source_files(module_file: str | Path) -> list[Path]:
    """The package's source files the module in ``module_file`` imports, with itself, sorted.

    Follows module-level ``import`` statements transitively (the only ones whose names
    compiled code can see), within this package.

    Examples
    --------
    >>> names = [p.name for p in source_files(ROOT / "model" / "movement.py")]
    >>> "equations.py" in names and "movement.py" in names
    True
    """
    seen: set[Path] = set()
    todo = [Path(module_file).resolve()]
    while todo:
        path = todo.pop()
        if path not in seen:
            seen.add(path)
            todo.extend(_imported_files(path))
    return sorted(seen)


@cache
def source_key(module_file: str | Path) -> str:
    """SHA-256 of :func:`source_files` (their paths below the package and their bytes)."""
    digest = hashlib.sha256()
    for path in source_files(module_file):
        name = path.relative_to(ROOT) if path.is_relative_to(ROOT) else path
        digest.update(name.as_posix().encode() + b"\0")
        digest.update(path.read_bytes() + b"\0")
    return digest.hexdigest()


def _flush_if_stale(dispatcher: Any, func: Callable[..., Any]) -> None:
    key = source_key(inspect.getfile(func))
    stamp = Path(dispatcher.stats.cache_path) / (
        f"{func.__module__}.{func.__qualname__}-{func.__code__.co_firstlineno}.sources"
    )
    try:
        if stamp.read_text() == key:
            return
    except OSError:
        pass  # no stamp yet: treat the cache as stale
    dispatcher.recompile()  # nothing is compiled yet, so this only empties numba's cache index
    try:
        partial = stamp.with_name(f"{stamp.name}.{os.getpid()}")
        partial.write_text(key)
        os.replace(partial, stamp)  # atomic: a concurrent process reads the old or new key
    except OSError:
        pass  # an unwritable cache only means compiling again next time


@cache  # each source_key walks its own closure: parse every file once per process
def _imported_files(path: Path) -> tuple[Path, ...]:
    module = _module_name(path)
    files = []
    for node in ast.parse(path.read_bytes(), filename=str(path)).body:
        if isinstance(node, ast.Import):
            names = [alias.name for alias in node.names]
        elif isinstance(node, ast.ImportFrom):
            base = _absolute(node, module, is_package=path.name == "__init__.py")
            names = [base, *(f"{base}.{alias.name}" for alias in node.names)]
        else:
            continue
        files.extend(f for f in map(_file_of, names) if f is not None)
    return tuple(files)


def _module_name(path: Path) -> str:
    if not path.is_relative_to(ROOT):  # a script outside the package: no relative imports
        return path.stem
    parts = path.relative_to(ROOT).with_suffix("").parts
    if parts[-1] == "__init__":
        parts = parts[:-1]
    return ".".join((PACKAGE, *parts))


def _absolute(node: ast.ImportFrom, module: str, *, is_package: bool) -> str:
    if node.level == 0:
        return node.module or ""
    parts = module.split(".")
    anchor = parts if is_package else parts[:-1]
    anchor = anchor[: len(anchor) - (node.level - 1)]
    return ".".join([*anchor, *([node.module] if node.module else [])])


def _file_of(name: str) -> Path | None:
    parts = name.split(".")
    if parts[0] != PACKAGE:
        return None
    base = ROOT.joinpath(*parts[1:])
    for candidate in (base.with_suffix(".py"), base / "__init__.py"):
        if candidate.is_file():
            return candidate.resolve()
    return None
