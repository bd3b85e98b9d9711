"""Every public function meets wrong types and empty inputs with the project's errors.

The walk calls each function in a module's ``__all__`` with every required positional
argument set to one bad value (``None``, an empty DataFrame, an empty list, a bare object)
and expects a :class:`~papa_analysis.errors.PapaError` (``InputError`` for bad input,
``NotIdentifiableError`` when the data cannot answer), never a bare ``TypeError``,
``AttributeError``, ``KeyError`` or ``IndexError`` from deep inside, nor a silent result.

``KNOWN_GAPS`` lists the functions that still fail the walk (issue 16's last part); each is
a strict expected failure, so fixing one makes this test insist that it leave the list.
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

KNOWN_GAPS = frozenset(
    {
        "papa_analysis.clustering.gap.max_se",
        "papa_analysis.decisions.analysis.decision_tree_analysis",
        "papa_analysis.decisions.analysis.format_analysis",
        "papa_analysis.decisions.crossval.cross_validate_weka",
        "papa_analysis.decisions.datasets.pass_decisions",
        "papa_analysis.decisions.datasets.pickup_decisions",
        "papa_analysis.decisions.model_prediction.model_prediction",
        "papa_analysis.fit.bootstrap.bootstrap_estimates",
        "papa_analysis.fit.bootstrap.percentile_intervals",
        "papa_analysis.fit.bootstrap.resample_units",
        "papa_analysis.fit.fit.fit_pass",
        "papa_analysis.fit.fit.fit_pickup",
        "papa_analysis.fit.likelihood.check_identifiable",
        "papa_analysis.fit.likelihood.log_likelihood",
        "papa_analysis.fit.likelihood.log_likelihood_and_gradient",
        "papa_analysis.fit.likelihood.parameterisation",
        "papa_analysis.fit.recovery.parameter_recovery",
        "papa_analysis.fit.recovery.plot_recovery",
        "papa_analysis.fit.recovery.recovery_summary",
        "papa_analysis.heatmaps.plot.draw_layout",
        "papa_analysis.heatmaps.signatures.dataset_signatures",
        "papa_analysis.kinematics.speed.speed",
        "papa_analysis.model.decision.fixed_points",
        "papa_analysis.model.decision.hysteresis_sweep",
        "papa_analysis.model.decision.integrate_decision",
        "papa_analysis.model.decision.potential",
        "papa_analysis.model.equations.decision_rate",
        "papa_analysis.model.equations.heading_acceleration",
        "papa_analysis.model.equations.pass_drive",
        "papa_analysis.model.equations.pickup_drive",
        "papa_analysis.model.equations.speed_acceleration",
        "papa_analysis.model.equations.wrap_angle",
        "papa_analysis.model.movement.movement_step",
        "papa_analysis.model.movement.simulate_reach",
        "papa_analysis.report.runner.build_report",
        "papa_analysis.report.runner.dataset_hash",
        "papa_analysis.simulate.protocol.pass_points",
        "papa_analysis.simulate.study.simulate_block",
        "papa_analysis.stats.anova.anova",
        "papa_analysis.stats.anova.tukey",
        "papa_analysis.stats.bayes.bayes_anova",
        "papa_analysis.stats.measures.compare_groups",
        "papa_analysis.stats.published.format_check",
    }
)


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


def required_positional(func) -> int:
    return sum(
        p.default is p.empty and p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD)
        for p in inspect.signature(func).parameters.values()
    )


def test_the_walk_sees_the_public_api():
    assert len(FUNCTIONS) > 100
    assert "papa_analysis.io.load.load_dataset" in FUNCTIONS
    assert set(FUNCTIONS) >= KNOWN_GAPS, sorted(KNOWN_GAPS - set(FUNCTIONS))


@pytest.mark.parametrize(
    "qualname",
    [
        pytest.param(
            q,
            marks=pytest.mark.xfail(q in KNOWN_GAPS, reason="known gap, issue 16", strict=True),
        )
        for q, f in FUNCTIONS.items()
        if required_positional(f)
    ],
)
def test_bad_inputs_raise_papa_errors(qualname, tmp_path, monkeypatch):
    monkeypatch.chdir(tmp_path)  # nothing a call might write lands in the source tree
    func = FUNCTIONS[qualname]
    n = required_positional(func)
    for label, bad in BAD_INPUTS.items():
        with warnings.catch_warnings():
            warnings.simplefilter("ignore")
            try:
                func(*[bad] * n)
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
    from papa_analysis.io import load_dataset
    from tests.conftest import EXAMPLE

    ds = load_dataset(EXAMPLE)
    with pytest.raises(InputError, match="frames is empty"):
        derive_events(ds.with_tables(frames=ds.frames.iloc[:0]))
    with pytest.raises(InputError, match="one length"):
        planar_speed(np.arange(5.0), np.arange(4.0), np.arange(5.0))
    with pytest.raises(InputError, match="dataset folder path"):
        load_dataset(None)
