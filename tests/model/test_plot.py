"""Figures of the decision system return exactly what they drew."""

from __future__ import annotations

import matplotlib.pyplot as plt
import numpy as np
import pytest

from papa_analysis.errors import InputError
from papa_analysis.model.decision import CRITICAL_ALPHA
from papa_analysis.model.plot import plot_hysteresis, plot_potentials


def test_potentials_draw_one_curve_per_alpha():
    fig, ax = plt.subplots()
    drawn = plot_potentials([-0.3, 0.0, 0.3], ax=ax)
    assert drawn.ax is ax
    data = drawn.data
    assert len(ax.lines) == 4  # three curves and the x = 0 guide
    assert sorted(data["alpha"].unique()) == [-0.3, 0.0, 0.3]
    at_zero = data[data["alpha"] == 0.0]
    # V(x) = -x^2/2 + x^4/4 has its minima at x = +-1 with V = -1/4
    assert at_zero["V"].min() == pytest.approx(-0.25, abs=1e-4)
    plt.close(fig)


def test_hysteresis_switches_beyond_the_critical_alpha_each_way():
    data = plot_hysteresis(alpha_max=0.6, n_values=241).data
    up = data[data["curve"] == "sweep up"]
    down = data[data["curve"] == "sweep down"]
    switch_up = up.loc[up["x"] < 0, "alpha"].min()
    switch_down = down.loc[down["x"] > 0, "alpha"].max()
    assert CRITICAL_ALPHA < switch_up < CRITICAL_ALPHA + 0.03
    assert -CRITICAL_ALPHA - 0.03 < switch_down < -CRITICAL_ALPHA
    stable = data[data["curve"] == "stable"]
    assert np.all(np.abs(stable["x"]) > 0.5)  # stable branches stay away from the saddle
    plt.close("all")


def test_bad_arguments():
    with pytest.raises(InputError, match="alphas must be non-empty"):
        plot_potentials([])
    with pytest.raises(InputError, match="must exceed the critical"):
        plot_hysteresis(alpha_max=0.2)
