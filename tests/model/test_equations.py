"""Equations (1)-(6) against values computed by hand (the arithmetic is written out)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from papa_analysis.model.equations import (
    decision_rate,
    heading_acceleration,
    pass_drive,
    pickup_drive,
    speed_acceleration,
    wrap_angle,
)
from papa_analysis.model.movement import movement_step


def test_wrap_angle_keeps_the_short_way_round():
    assert wrap_angle(0.25) == pytest.approx(0.25)
    assert wrap_angle(3 * math.pi / 2) == pytest.approx(-math.pi / 2)
    assert wrap_angle(-3 * math.pi / 2) == pytest.approx(math.pi / 2)
    np.testing.assert_allclose(wrap_angle(np.array([2 * math.pi, -0.1])), [0.0, -0.1], atol=1e-12)


def test_heading_acceleration_equation_1():
    # hand: -3.25*0.2 - 7.5*0.5*(exp(-0.4*1) + 0.4) = -0.65 - 3.75*1.0703200460 = -4.6637001725
    value = heading_acceleration(0.5, 0.2, 0.0, 1.0, 3.25, 7.5, 0.4, 0.4)
    assert value == pytest.approx(-4.6637001725, abs=1e-9)


def test_heading_error_is_wrapped():
    # phi - theta = 3 pi / 2 is a quarter turn the other way: -1 * (-pi/2) * (exp(0) + 0)
    assert heading_acceleration(3 * math.pi / 2, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0) == (
        pytest.approx(math.pi / 2)
    )


def test_speed_acceleration_equation_2():
    # hand: -10*1 - 40*(0.5 - 3*(1 - exp(-0.3))) = -10 - 40*(0.5 - 0.7775453380) = 1.1018135
    assert speed_acceleration(0.5, 1.0, 0.3, 3.0, 10.0, 40.0) == pytest.approx(1.1018135, abs=1e-7)
    # at the goal the target speed is 0: a hand at rest there stays at rest
    assert speed_acceleration(0.0, 0.0, 0.0, 3.0, 10.0, 40.0) == 0.0


def test_decision_rate_equations_3_and_5():
    # hand: -0.1 + 0.5 - 0.125 = 0.275
    assert decision_rate(0.5, 0.1) == pytest.approx(0.275)
    np.testing.assert_allclose(decision_rate(np.array([-1.0, 0.0, 1.0]), 0.0), [0.0, 0.0, 0.0])
    # a negative drive pushes an undecided state towards acting (x > 0)
    assert decision_rate(0.0, -0.2) > 0


def test_pass_drive_equation_4_sign_convention():
    # hand: (1.4 - 0.9 / 0.6) * 4 = (1.4 - 1.5) * 4 = -0.4: a far target -> alpha < 0 -> pass
    assert pass_drive(0.9, 0.6, 1.4, 4.0) == pytest.approx(-0.4)
    assert pass_drive(0.6, 0.6, 1.4, 4.0) == pytest.approx(1.6)  # (1.4 - 1.0) * 4


def test_pickup_drive_equation_6():
    # hand: 2.8 * ((0.3 / 0.6) * 1.0 - (0.6 / 0.6) * 1.0) = 2.8 * (0.5 - 1.0) = -1.4
    assert pickup_drive(0.3, 0.6, 1.0, 0.6, 0.6, 1.0, 2.8) == pytest.approx(-1.4)
    # reach normalisation: equal metres, but a longer reach makes i relatively nearer
    # 2.8 * (0.5 / 0.75 - 0.5 / 0.5) = 2.8 * (0.6667 - 1) = -0.9333
    assert pickup_drive(0.5, 0.75, 1.0, 0.5, 0.5, 1.0, 2.8) == pytest.approx(-0.93333333)
    # the coactor's drive is the mirror image
    a = pickup_drive(0.3, 0.55, 1.1, 0.7, 0.6, 0.9, 2.8)
    assert pickup_drive(0.7, 0.6, 0.9, 0.3, 0.55, 1.1, 2.8) == pytest.approx(-a)


def test_equations_are_vectorised():
    d = np.array([0.2, 0.9, 1.4])
    out = pass_drive(d, 0.6, 1.4, 4.0)
    np.testing.assert_allclose(out, [(1.4 - d_ / 0.6) * 4 for d_ in d])
    grid = pickup_drive(d[:, None], 0.6, 1.0, d[None, :], 0.6, 1.0, 2.8)
    assert grid.shape == (3, 3)
    np.testing.assert_allclose(np.diag(grid), 0.0)


def test_movement_step_first_update_from_rest():
    # from rest at the origin towards (1, 0), dt = 0.0125, V_max 3, k_v 40, b_v 10:
    # v'' = 40 * 3 * (1 - e^-1) = 75.8544671; dv = 0.9481808; v = 0.0118523; x = 0.000148153
    px, py, phi, dphi, v, dv = movement_step(
        0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 0.0, 0.0125, 3.0, 40.0, 10.0, 7.5, 3.25, 0.4, 0.4
    )
    assert dv == pytest.approx(0.9481808, abs=1e-7)
    assert v == pytest.approx(0.0118523, abs=1e-7)
    assert px == pytest.approx(0.000148153, abs=1e-9)
    assert (py, phi, dphi) == (0.0, 0.0, 0.0)


def test_movement_step_keeps_speed_non_negative():
    # braking hard at the goal would make v negative; the speed is a magnitude
    out = movement_step(
        0.0, 0.0, 0.0, 0.0, 0.01, -5.0, 0.0, 0.0, 0.0125, 3, 40, 10, 7.5, 3.25, 0.4, 0.4
    )
    assert out[4] == 0.0 and out[5] == 0.0
