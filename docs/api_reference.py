"""Write docs/api.md: every public function and class, with its signature and summary.

Run ``.venv/bin/python docs/api_reference.py`` after changing the public API;
``tests/test_api_reference.py`` fails while the committed page differs from what this
writes. Public means listed in a subpackage's ``__all__``, or defined (not imported) at the
top level of one of the single modules in :data:`MODULES`.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import re
import sys
from pathlib import Path

import papa_analysis

PAGE = Path(__file__).resolve().parent / "api.md"
#: Single modules whose own top-level names are public (they have no ``__all__``).
MODULES = (
    "papa_analysis.coverage",
    "papa_analysis.errors",
    "papa_analysis.geometry",
    "papa_analysis.inputs",
    "papa_analysis.io.files",
    "papa_analysis.paper_results",
    "papa_analysis.parallel",
    "papa_analysis.plotting",
)
#: A default whose repr names a memory address would change the page on every run.
ADDRESS = re.compile(r" at 0x[0-9a-f]+")


def public_modules() -> list[str]:
    """The documented modules: subpackages with ``__all__``, then :data:`MODULES`."""
    packages = [
        m.name
        for m in pkgutil.walk_packages(papa_analysis.__path__, "papa_analysis.")
        if not any(part.startswith("_") for part in m.name.split("."))
        and hasattr(importlib.import_module(m.name), "__all__")
    ]
    return sorted(packages) + sorted(MODULES)


def public_names(module: object) -> list[str]:
    """A module's ``__all__``, else the functions and classes it defines itself."""
    if hasattr(module, "__all__"):
        return sorted(module.__all__)
    return sorted(
        name
        for name, obj in vars(module).items()
        if not name.startswith("_")
        and (inspect.isfunction(obj) or inspect.isclass(obj))
        and obj.__module__ == module.__name__
    )


class _Annotation(str):
    """An annotation kept as text (``from __future__ import annotations``), shown unquoted."""

    def __repr__(self) -> str:
        return str(self)


def _plain(annotation: object) -> object:
    return _Annotation(annotation) if isinstance(annotation, str) else annotation


def signature(obj: object) -> str:
    """``(parameters) -> returned`` with annotations, stable across runs."""
    try:
        sig = inspect.signature(obj)
    except (TypeError, ValueError):
        return "(...)"
    sig = sig.replace(
        parameters=[p.replace(annotation=_plain(p.annotation)) for p in sig.parameters.values()],
        return_annotation=_plain(sig.return_annotation),
    )
    return ADDRESS.sub("", str(sig))


def summary(obj: object) -> str:
    """The first paragraph of the docstring, on one line."""
    doc = inspect.getdoc(obj) or ""
    return " ".join(doc.split("\n\n", 1)[0].split()) or "(no docstring)"


def methods(cls: type) -> list[tuple[str, object]]:
    """The public methods and properties a class defines itself, in source order."""
    return [
        (name, value)
        for name, value in vars(cls).items()
        if not name.startswith("_")
        and (inspect.isfunction(value) or isinstance(value, property | classmethod))
    ]


def entry(module_name: str, name: str, obj: object) -> list[str]:
    """The Markdown lines of one public name."""
    if inspect.isclass(obj):
        lines = [f"### `{name}`", "", f"class `{name}{signature(obj)}`", "", summary(obj), ""]
        for method_name, method in methods(obj):
            if isinstance(method, property):
                lines.append(f"- `{method_name}` (property): {summary(method)}")
                continue
            function = method.__func__ if isinstance(method, classmethod) else method
            lines.append(f"- `{method_name}{signature(function)}`: {summary(function)}")
        return [*lines, ""] if methods(obj) else lines
    if callable(obj):
        return [f"### `{name}`", "", f"`{name}{signature(obj)}`", "", summary(obj), ""]
    value = ADDRESS.sub("", repr(obj))
    shown = value if len(value) <= 200 else f"{value[:200]} ..."
    return [f"### `{name}`", "", f"constant, `{type(obj).__name__}`: `{shown}`", ""]


def page() -> str:
    """The whole reference page."""
    lines = [
        "# API reference",
        "",
        "Every public function and class of papa-analysis: its signature and the first",
        "paragraph of its docstring; `help(...)` in Python shows the rest (parameters, returned",
        "columns, errors, references, an example). Written by `docs/api_reference.py` from",
        "the docstrings; do not edit by hand.",
        "",
    ]
    modules = public_modules()
    lines += [f"- [`{m}`](#{m.replace('.', '')})" for m in modules] + [""]
    for module_name in modules:
        module = importlib.import_module(module_name)
        lines += [f"## {module_name}", "", summary(module), ""]
        for name in public_names(module):
            lines += entry(module_name, name, getattr(module, name))
    return "\n".join(lines).rstrip() + "\n"


if __name__ == "__main__":
    PAGE.write_text(page())
    print(f"wrote {PAGE} ({len(public_modules())} modules)", file=sys.stderr)
