"""Parameter dataclasses: defaults, sources, validation."""

from __future__ import annotations

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.model.params import SOURCES, DecisionParams, MovementParams


def test_defaults_have_sources():
    for params in (MovementParams(), DecisionParams()):
        for name in params.to_dict():
            assert name in SOURCES, name


def test_paper_values():
    d = DecisionParams()
    assert (d.n_steps, d.step, d.sigma_pickup) == (100, 0.01, 2.8)  # paper, sections 3.1-3.2


def test_pickup_delta_scales_with_height():
    assert DecisionParams().pickup_delta(1.70) == pytest.approx(1.0)
    assert DecisionParams().pickup_delta(1.87) == pytest.approx(1.1)


@pytest.mark.parametrize(
    ("cls", "kwargs", "match"),
    [
        (MovementParams, {"v_max_mps": 0}, "v_max_mps must be a finite number > 0, got 0"),
        (MovementParams, {"k_v": float("nan")}, "k_v must be a finite number > 0"),
        (MovementParams, {"c1": -0.1}, "c1 must be a finite number >= 0"),
        (MovementParams, {"b_g": True}, "b_g must be a finite number > 0"),
        (DecisionParams, {"n_steps": 2.0}, "n_steps must be an integer"),
        (DecisionParams, {"sigma_pickup": -2.8}, "sigma_pickup must be a finite number > 0"),
        (DecisionParams, {"height_ref_m": 0}, "height_ref_m must be a finite number > 0"),
        (DecisionParams, {"pickup_height_exponent": "1"}, "pickup_height_exponent must be a"),
        (DecisionParams, {"pickup_height_exponent": float("inf")}, "must be a finite number"),
    ],
)
def test_bad_parameters(cls, kwargs, match):
    with pytest.raises(InputError, match=match):
        cls(**kwargs)


def test_pickup_delta_is_a_power_of_relative_height():
    heights = np.array([1.53, 1.70, 1.87])
    assert DecisionParams().pickup_delta(heights) == pytest.approx([0.9, 1.0, 1.1])
    flat = DecisionParams(pickup_height_exponent=0).pickup_delta(heights)
    assert flat == pytest.approx([1.0, 1.0, 1.0])
    inverse = DecisionParams(pickup_height_exponent=-1).pickup_delta(heights)
    assert inverse == pytest.approx(1.70 / heights)
    # a negative exponent is a valid model, not a scale
    assert DecisionParams(pickup_height_exponent=-0.5).pickup_height_exponent == -0.5
