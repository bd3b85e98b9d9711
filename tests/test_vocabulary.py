"""One vocabulary across the public API, checked on every function the package defines.

Random steps take ``random_state`` (never ``seed``); ``jobs``, ``executor`` and ``progress``
have one default each; plot functions take ``ax`` keyword-only and last and return a Plot.
"""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import matplotlib
import pytest

import papa_analysis
from papa_analysis.plotting import Plot

matplotlib.use("Agg")


def _public_functions():
    found = {}
    for info in pkgutil.walk_packages(papa_analysis.__path__, "papa_analysis."):
        if info.name.startswith("papa_analysis.cli") or info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            public = not name.startswith("_") and inspect.isfunction(obj)
            if public and obj.__module__ == module.__name__:
                found[f"{module.__name__}.{name}"] = obj
    return found


PUBLIC = _public_functions()
PLOTS = {k: f for k, f in PUBLIC.items() if k.rsplit(".", 1)[1].startswith(("plot_", "draw_"))}
#: The one default of each shared argument.
SHARED_DEFAULTS = {"jobs": 1, "executor": None, "progress": False}


def test_no_public_function_calls_its_random_state_seed():
    named_seed = [k for k, f in PUBLIC.items() if "seed" in inspect.signature(f).parameters]
    assert named_seed == []


LABELLED_PROGRESS = ("papa_analysis.parallel.parallel_map", "papa_analysis.parallel.parallel_iter")


@pytest.mark.parametrize("argument", sorted(SHARED_DEFAULTS))
def test_jobs_executor_and_progress_have_one_default(argument):
    # the engine's progress is the label its callers choose, not the public switch
    found = {
        k: inspect.signature(f).parameters[argument].default
        for k, f in PUBLIC.items()
        if argument in inspect.signature(f).parameters
        and not (k in LABELLED_PROGRESS and argument == "progress")
    }
    assert found, argument
    assert {k: v for k, v in found.items() if v != SHARED_DEFAULTS[argument]} == {}


def test_the_walk_finds_the_plot_functions():
    names = {name.rsplit(".", 1)[1] for name in PLOTS}
    assert {"plot_tree", "plot_heatmap", "draw_layout", "plot_speed_profile"} <= names
    assert {"plot_recovery", "plot_potentials", "plot_hysteresis"} <= names


@pytest.mark.parametrize("name", sorted(PLOTS))
def test_ax_is_keyword_only_last_and_optional(name):
    signature = inspect.signature(PLOTS[name])
    last = list(signature.parameters.values())[-1]
    assert last.name == "ax", f"{name}: last parameter is {last.name!r}"
    assert last.kind is inspect.Parameter.KEYWORD_ONLY
    assert last.default is None


@pytest.mark.parametrize("name", sorted(PLOTS))
def test_returns_a_plot(name):
    hints = inspect.signature(PLOTS[name]).return_annotation
    module = inspect.getmodule(PLOTS[name])
    returned = getattr(module, hints) if isinstance(hints, str) else hints
    assert issubclass(returned, Plot), f"{name} returns {returned}"
