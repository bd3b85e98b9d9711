"""JZS Bayesian one-way ANOVA against R's BayesFactor and the paper's Table 1."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from papa_analysis.errors import InputError
from papa_analysis.stats import (
    anova,
    anova_from_summary,
    bayes_anova,
    bayes_anova_from_summary,
    describe_groups,
)
from tests.stats.conftest import read_groups, read_oracle

COLUMNS = ["model", "prior_prob", "posterior_prob", "bf_m", "bf10", "error_pct", "log_bf10"]


@pytest.mark.parametrize("name", ["plantgrowth", "unbalanced3", "unbalanced4", "groupofone"])
def test_bf_and_error_match_bayesfactor(name):
    # R 4.2.2, BayesFactor 0.9.12-4.4: anovaBF(value ~ group, rscaleFixed = "medium");
    # its error is the relative error of stats::integrate (oracle/*.out.txt, bf_error)
    r = read_oracle(name)
    out = bayes_anova(read_groups(name), "value", "group")
    assert out["bf10"].iloc[1] == pytest.approx(r["BF10"], rel=1e-10)
    assert out["error_pct"].iloc[1] / 100 == pytest.approx(r["bf_error"], rel=1e-4)


def test_plantgrowth_printed():
    # R print(anovaBF(weight ~ group, PlantGrowth)): "group : 3.896995 ±0.01%"
    out = bayes_anova(read_groups("plantgrowth"), "value", "group")
    assert round(out["bf10"].iloc[1], 6) == 3.896995
    assert round(out["error_pct"].iloc[1], 2) == 0.01


def test_two_groups_bf_matches_the_t_test_route():
    # BayesFactor takes ttest.tstat(r = 0.5 sqrt 2) for two groups: same BF, another integral,
    # so its error estimate (4.8e-6) is not comparable with ours
    r = read_oracle("twogroups")
    out = bayes_anova(read_groups("twogroups"), "value", "group")
    assert out["bf10"].iloc[1] == pytest.approx(r["BF10"], rel=1e-9)
    assert 0 < out["error_pct"].iloc[1] < 1e-2


def test_table1_from_f_matches_bayesfactor_fstat():
    # R: BayesFactor::oneWayAOV.Fstat(0.43, 10, 3) (oracle/table1_fstat.out.txt)
    r = read_oracle("table1_fstat")
    out = bayes_anova_from_summary(f=0.43, df_between=2, df_within=27)
    assert out["bf10"].iloc[1] == pytest.approx(r["BF10"], rel=1e-10)
    assert out["error_pct"].iloc[1] / 100 == pytest.approx(r["bf_error"], rel=1e-4)


def test_table1_layout_and_printed_values():
    # Paper, Table 1: Null P(M) 0.500, P(M|data) 0.781, BF_M 3.565, BF10 1.000;
    # HHI/HAI model 0.500, 0.219, 0.281, 0.281, error % 0.010 (from F(2, 27) = 0.43, n = 10).
    out = bayes_anova_from_summary(f=0.43, df_between=2, df_within=27)
    assert list(out.columns) == COLUMNS
    assert out["model"].tolist() == ["Null model", "effect"]
    assert out["prior_prob"].tolist() == [0.5, 0.5]
    assert out["posterior_prob"].round(3).tolist() == [0.781, 0.219]
    assert round(out["error_pct"].iloc[1], 3) == 0.010
    assert out["bf10"].iloc[0] == 1.0 and math.isnan(out["error_pct"].iloc[0])
    # At F = 0.43 exactly BF10 = 0.2802 and BF_M(null) = 3.569; the printed 0.281 and 3.565
    # need F in [0.4325, 0.435], inside the printed F's rounding interval [0.425, 0.435].
    assert round(out["bf10"].iloc[1], 4) == 0.2802
    at_edge = bayes_anova_from_summary(f=0.4349, df_between=2, df_within=27)
    assert round(at_edge["bf10"].iloc[1], 3) == 0.281
    assert round(at_edge["bf_m"].iloc[0], 3) == pytest.approx(3.559, abs=0.006)
    low = bayes_anova_from_summary(f=0.425, df_between=2, df_within=27)
    assert low["bf10"].iloc[1] < 0.2805 < 0.2815 < at_edge["bf10"].iloc[1] + 1e-3


def test_jasp_columns_are_consistent():
    out = bayes_anova(read_groups("plantgrowth"), "value", "group")
    bf = out["bf10"].iloc[1]
    assert out["bf_m"].tolist() == pytest.approx([1 / bf, bf])
    assert out["posterior_prob"].tolist() == pytest.approx([1 / (1 + bf), bf / (1 + bf)])
    assert out["log_bf10"].iloc[1] == pytest.approx(math.log(bf))
    assert out["model"].tolist() == ["Null model", "group"]


@pytest.mark.parametrize("name", ["plantgrowth", "unbalanced3", "groupofone"])
def test_from_summary_equals_raw(name):
    d = read_groups(name)
    raw = bayes_anova(d, "value", "group")
    summ = bayes_anova_from_summary(describe_groups(d, "value", "group"), group="group")
    pd.testing.assert_frame_equal(raw, summ, rtol=1e-9)


def test_balanced_bf_depends_on_f_only(plantgrowth):
    aov = anova(plantgrowth, "value", "group").iloc[0]
    from_f = bayes_anova_from_summary(f=aov["F"], df_between=2, df_within=27)
    raw = bayes_anova(plantgrowth, "value", "group")
    assert from_f["bf10"].iloc[1] == pytest.approx(raw["bf10"].iloc[1], rel=1e-12)
    # another data set with the same F, n and k: same Bayes factor
    rng = np.random.default_rng(0)
    e = rng.normal(size=(10, 3))
    e -= e.mean(axis=0)
    m = np.array([-1.0, 0.3, 0.7])
    scale = math.sqrt(aov["F"] * 2 / 27 * (e**2).sum() / (10 * (m**2).sum()))
    other = pd.DataFrame({"g": np.repeat(list("xyz"), 10), "y": (e + scale * m).T.ravel()})
    assert bayes_anova(other, "y", "g")["bf10"].iloc[1] == pytest.approx(
        raw["bf10"].iloc[1], rel=1e-9
    )


def test_unbalanced_bf_depends_on_more_than_f():
    # same sizes, same F, different configuration of means: different Bayes factors
    n = np.array([3, 3, 12])
    sd = np.ones(3)

    def table(means):
        return pd.DataFrame({"group": list("abc"), "n": n, "mean": means, "sd": sd})

    f1 = anova_f(table([0.0, 1.0, 0.5]))
    means2 = np.array([0.5, 0.5, 0.0])
    means2 *= math.sqrt(f1 / anova_f(table(means2)))
    assert anova_f(table(means2)) == pytest.approx(f1)
    bf1 = bayes_anova_from_summary(table([0.0, 1.0, 0.5]))["bf10"].iloc[1]
    bf2 = bayes_anova_from_summary(table(means2))["bf10"].iloc[1]
    assert abs(bf1 / bf2 - 1) > 0.01


def anova_f(summary):
    return float(anova_from_summary(summary)["F"].iloc[0])


def test_prior_scale_names_and_values(plantgrowth):
    medium = bayes_anova(plantgrowth, "value", "group", r="medium")
    assert medium.equals(bayes_anova(plantgrowth, "value", "group", r=0.5))
    wide = bayes_anova(plantgrowth, "value", "group", r="wide")
    assert wide["bf10"].iloc[1] != medium["bf10"].iloc[1]


def _dense_log_bf(f, n, k, r=0.5):
    """log BF10 by a dense trapezoid over log g of the balanced closed form (independent)."""
    big_n = n * k
    r2 = f * (k - 1) / (f * (k - 1) + big_n - k)
    q = np.linspace(-30, 200, 400_001)
    g = np.exp(q)
    log_int = (
        (big_n - k) / 2 * np.log1p(g * n)
        - (big_n - 1) / 2 * np.log1p(g * n * (1 - r2))
        + np.log(r)
        - 0.5 * np.log(2 * np.pi)
        - 1.5 * q
        - r**2 / (2 * g)
        + q
    )
    top = log_int.max()
    return top + np.log(np.trapezoid(np.exp(log_int - top), q))


def test_extreme_effect_falls_back_to_log_g():
    # R's integrate fails here (anovaBF returns NA: "roundoff error is detected in the
    # extrapolation table"); the fallback over log g must agree with a dense trapezoid
    d = pd.DataFrame(
        {
            "g": np.repeat(list("abc"), 10),
            "y": np.r_[np.linspace(0, 1, 10), np.linspace(50, 51, 10), np.linspace(100, 101, 10)],
        }
    )
    out = bayes_anova(d, "y", "g")
    f = anova(d, "y", "g")["F"].iloc[0]
    assert out["log_bf10"].iloc[1] == pytest.approx(_dense_log_bf(f, 10, 3), rel=1e-8)
    assert out["posterior_prob"].iloc[1] == 1.0
    assert 0 < out["posterior_prob"].iloc[0] < 1e-50
    assert out["error_pct"].iloc[1] < 0.1


def test_dense_reference_agrees_on_plantgrowth(plantgrowth):
    # the trapezoid reference reproduces R's BF10 = 3.89699468857469 (oracle) within R's
    # own quadrature error (its estimate: 5.3e-5 relative; the actual gap is 3e-8)
    assert math.exp(_dense_log_bf(4.8460878623801351, 10, 3)) == pytest.approx(
        read_oracle("plantgrowth")["BF10"], rel=1e-6
    )


def test_bad_inputs():
    with pytest.raises(InputError, match="every group of 'g' is constant"):
        bayes_anova(pd.DataFrame({"g": list("aabb"), "y": [1.0, 1.0, 2.0, 2.0]}), "y", "g")
    with pytest.raises(InputError, match="needs at least 2 groups"):
        bayes_anova(pd.DataFrame({"g": list("aa"), "y": [1.0, 2.0]}), "y", "g")
    with pytest.raises(InputError, match="missing or infinite"):
        bayes_anova(pd.DataFrame({"g": list("aabb"), "y": [1.0, np.inf, 2.0, 3.0]}), "y", "g")
    with pytest.raises(InputError, match="r: unknown prior scale 'huge'"):
        bayes_anova(read_groups("plantgrowth"), "value", "group", r="huge")
    with pytest.raises(InputError, match="r: the prior scale must be a positive number"):
        bayes_anova(read_groups("plantgrowth"), "value", "group", r=-1)
    with pytest.raises(InputError, match="either a summary table or f"):
        bayes_anova_from_summary()
    with pytest.raises(InputError, match="f: expected a finite F statistic"):
        bayes_anova_from_summary(f=-1.0, df_between=2, df_within=27)
    with pytest.raises(InputError, match="df_within: expected a whole number"):
        bayes_anova_from_summary(f=1.0, df_between=2, df_within=0)
    with pytest.raises(InputError, match="not a multiple of k = 3"):
        bayes_anova_from_summary(f=1.0, df_between=2, df_within=28)
