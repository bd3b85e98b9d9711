"""Every public function meets wrong types and empty inputs with the project's errors.

The walk calls each function in a module's ``__all__`` with every required argument
(positional or keyword-only) set to one bad value (``None``, an empty DataFrame, an empty
list, a bare object) and expects a :class:`~papa_analysis.errors.PapaError`
(``InputError`` for bad input, ``NotIdentifiableError`` when the data cannot answer),
never a bare ``TypeError``, ``AttributeError``, ``KeyError`` or ``IndexError`` from deep
inside, nor a silent result.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil
import warnings

import pandas as pd
import pytest

import papa_analysis
from papa_analysis.errors import PapaError

BAD_INPUTS = {
    "None": None,
    "empty DataFrame": pd.DataFrame(),
    "empty list": [],
    "object": object(),
}


def public_functions() -> dict[str, object]:
    names = ["papa_analysis"] + [
        m.name
        for m in pkgutil.walk_packages(papa_analysis.__path__, "papa_analysis.")
        if not m.name.rsplit(".", 1)[-1].startswith("_")
    ]
    found = {}
    for name in names:
        module = importlib.import_module(name)
        for attr in getattr(module, "__all__", []):
            obj = getattr(module, attr)
            if inspect.isfunction(obj) and obj not in found.values():
                found[f"{obj.__module__}.{obj.__name__}"] = obj
    return dict(sorted(found.items()))


FUNCTIONS = public_functions()


def required_arguments(func) -> tuple[int, list[str]]:
    """How many positional arguments ``func`` requires, and its required keyword-only ones."""
    required = [p for p in inspect.signature(func).parameters.values() if p.default is p.empty]
    positional = sum(p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD) for p in required)
    return positional, [p.name for p in required if p.kind is p.KEYWORD_ONLY]


def test_the_walk_sees_the_public_api():
    assert len(FUNCTIONS) > 100
    assert "papa_analysis.io.load.load_dataset" in FUNCTIONS


@pytest.mark.parametrize(
    "qualname", [q for q, f in FUNCTIONS.items() if any(required_arguments(f))]
)
def test_bad_inputs_raise_papa_errors(qualname, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing a call might write lands in the source tree
    func = FUNCTIONS[qualname]
    n, keywords = required_arguments(func)
    for label, bad in BAD_INPUTS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                func(*[bad] * n, **dict.fromkeys(keywords, bad))
            except PapaError:
                continue
            except Exception as exc:
                pytest.fail(f"{qualname}({label}) raised {type(exc).__name__}: {exc}")
        pytest.fail(f"{qualname}({label}) returned without an error")


def test_named_cases_of_the_issue():
    import numpy as np

    from papa_analysis.errors import InputError
    from papa_analysis.events import derive_events
    from papa_analysis.events.movements import planar_speed
    from papa_analysis.heatmaps.plot import draw_layout
    from papa_analysis.io import load_dataset
    from tests.conftest import EXAMPLE

    ds = load_dataset(EXAMPLE)
    with pytest.raises(InputError, match="frames is empty"):
        derive_events(ds.with_tables(frames=ds.frames.iloc[:0]))
    with pytest.raises(InputError, match="one length"):
        planar_speed(np.arange(5.0), np.arange(4.0), np.arange(5.0))
    with pytest.raises(InputError, match="dataset folder path"):
        load_dataset(None)
    # no required argument, so the walk cannot reach it: an optional geometry is checked too
    with pytest.raises(InputError, match="draw_layout: geometry: expected a TaskGeometry"):
        draw_layout([])
