"""plot_speed_profile draws the mean and band of every group and returns what it drew."""

from __future__ import annotations

import matplotlib

matplotlib.use("Agg")

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.kinematics import SegmentProfiles, group_profiles, plot_speed_profile


def _group() -> pd.DataFrame:
    rel = np.linspace(0, 1, 16)
    bell = 30 * rel**2 * (1 - rel) ** 2
    seg = pd.DataFrame(
        {"participant_id": ["P1", "P2", "P3", "P1"], "subtask": ["a", "a", "a", "b"], "note": ""}
    )
    values = np.vstack([bell, 1.1 * bell, 0.9 * bell, 0.5 * bell])
    return group_profiles(SegmentProfiles(seg, values, rel))


def test_draws_one_line_and_band_per_group():
    fig, ax = plt.subplots()
    group = _group()
    drawn = plot_speed_profile(group, ax=ax)
    assert drawn.ax is ax
    drawn = drawn.data
    assert len(ax.lines) == 2 and len(ax.collections) == 2
    assert [t.get_text() for t in ax.get_legend().get_texts()] == ["a", "b"]
    assert list(drawn.columns) == ["subtask", "rel_time", "mean_speed_m_s", "ci_low", "ci_high"]
    a = group[group["subtask"] == "a"]
    assert np.allclose(ax.lines[0].get_ydata(), a["mean_speed_m_s"])
    assert np.allclose(ax.lines[0].get_xdata(), 100 * a["rel_time"])
    plt.close(fig)


def test_new_figure_when_no_axes():
    drawn = plot_speed_profile(_group()[lambda g: g["subtask"] == "a"].drop(columns="subtask")).data
    assert len(drawn) == 16
    assert plt.gca().get_xlabel() == "time (% of movement)"
    plt.close("all")


def test_bad_input():
    with pytest.raises(InputError, match=r"lacks column\(s\) \['ci_low', 'ci_high'\]"):
        plot_speed_profile(_group().drop(columns=["ci_low", "ci_high"]))
    with pytest.raises(InputError, match="has no rows"):
        plot_speed_profile(_group().iloc[:0])
    with pytest.raises(InputError, match="expected a pandas DataFrame"):
        plot_speed_profile({"rel_time": [0]})
