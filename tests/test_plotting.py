"""Every plot function: ``ax`` keyword-only and last, and a Plot (the Axes and the data) back."""

from __future__ import annotations

import importlib
import inspect
import pkgutil

import matplotlib
import pytest

import papa_analysis
from papa_analysis.plotting import Plot

matplotlib.use("Agg")


def _plot_functions():
    found = {}
    for info in pkgutil.walk_packages(papa_analysis.__path__, "papa_analysis."):
        if info.name.startswith("papa_analysis.cli") or info.name.endswith("__main__"):
            continue
        module = importlib.import_module(info.name)
        for name, obj in vars(module).items():
            if (
                name.startswith(("plot_", "draw_"))
                and inspect.isfunction(obj)
                and obj.__module__ == module.__name__
            ):
                found[f"{module.__name__}.{name}"] = obj
    return found


PLOTS = _plot_functions()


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
