"""PAPA and the simulated-human population."""

from __future__ import annotations

from dataclasses import replace

import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.simulate import ActorParams, HumanPopulation, NoiseParams, papa_actor
from papa_analysis.simulate.actors import SOURCES


def test_papa_is_fixed_and_noiseless():
    papa = papa_actor()
    assert papa.kind == "agent" and papa.sex is None and papa.age is None
    assert papa.noise == NoiseParams()
    assert papa.arm_length_m == pytest.approx(0.332 * 1.70, abs=1e-4)  # Winter (2009)
    assert papa_actor() == papa


def test_humans_vary_around_papa_as_documented():
    papa = papa_actor()
    pop = HumanPopulation()
    rng = np.random.default_rng(42)
    people = [pop.draw(rng, papa) for _ in range(600)]
    height = np.array([p.height_m for p in people])
    female = np.array([p.sex == "F" for p in people])
    assert female.mean() == pytest.approx(0.625, abs=0.05)
    assert height[female].mean() == pytest.approx(1.63, abs=0.01)
    assert height[~female].mean() == pytest.approx(1.76, abs=0.015)
    ratio = np.array([p.arm_length_m / p.height_m for p in people])
    assert ratio.mean() == pytest.approx(0.332, abs=0.003)
    assert all(18 <= p.age <= 28 for p in people)
    vmax = np.array([p.movement.v_max_mps for p in people])
    assert vmax.mean() == pytest.approx(papa.movement.v_max_mps, rel=0.02)
    assert vmax.std() / vmax.mean() == pytest.approx(HumanPopulation().v_max_cv, abs=0.01)
    sigma = np.array([p.decision.sigma_s for p in people])
    assert sigma.mean() == pytest.approx(papa.decision.sigma_s + 0.06, abs=0.01)
    assert all(p.kind == "human" and p.noise.drive_noise_sd > 0 for p in people)
    # humans judge a disc's distance in arm lengths; PAPA keeps the model's delta ~ height
    assert {p.decision.pickup_height_exponent for p in people} == {0.0}
    assert papa.decision.pickup_height_exponent == 1.0
    assert {p.pickup_delta for p in people} == {1.0}


def test_condition_shift_moves_the_pass_threshold():
    papa = papa_actor()
    a = HumanPopulation().draw(np.random.default_rng(5), papa)
    b = HumanPopulation().draw(np.random.default_rng(5), papa, sigma_s_shift=-0.05)
    assert b.decision.sigma_s == pytest.approx(a.decision.sigma_s - 0.05)
    assert replace(b, decision=a.decision) == a


def test_sources_cover_the_population():
    for name in HumanPopulation().to_dict():
        if name != "noise":
            assert name in SOURCES, name
    for name in NoiseParams().__dataclass_fields__:
        assert name in SOURCES, name


@pytest.mark.parametrize(
    ("build", "match"),
    [
        (lambda: replace(papa_actor(), kind="robot"), "kind must be 'human' or 'agent'"),
        (lambda: replace(papa_actor(), height_m=3.0), r"height_m must be in \[0.5, 2.5\] m"),
        (lambda: replace(papa_actor(), arm_length_m=0.1), r"arm_length_m must be in \[0.3, 1.2\]"),
        (lambda: replace(papa_actor(), sex="X"), "sex must be None, 'F' or 'M'"),
        (lambda: replace(papa_actor(), reaction_delay_s=-0.1), "reaction_delay_s must be"),
        (
            lambda: NoiseParams(heading_diffusion=-1),
            "heading_diffusion must be a finite number >= 0",
        ),
        (lambda: NoiseParams(drive_noise_tau_s=0), "drive_noise_tau_s must be a finite number > 0"),
        (lambda: HumanPopulation(p_female=1.5), r"p_female must be a probability in \[0, 1\]"),
        (lambda: HumanPopulation(height_male_m=(-1.0, 0.1)), "height_male_m must be"),
        (lambda: HumanPopulation(age_years=(30, 20)), "age_years must be"),
        (
            lambda: HumanPopulation(pickup_height_exponent=float("nan")),
            "pickup_height_exponent must be a finite number",
        ),
    ],
)
def test_bad_actor_parameters(build, match):
    with pytest.raises(InputError, match=match):
        build()


def test_actor_params_are_plain_data():
    d = papa_actor().to_dict()
    assert d["movement"]["k_v"] == papa_actor().movement.k_v
    assert isinstance(papa_actor(), ActorParams)
