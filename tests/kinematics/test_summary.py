"""peak_summary, subtask_table, distance_speed_correlation and the paper's constants."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.events import SUBTASKS
from papa_analysis.kinematics import (
    PAPER,
    SegmentProfiles,
    distance_speed_correlation,
    peak_summary,
    subtask_table,
)


def _segments(seed: int = 0) -> pd.DataFrame:
    rng = np.random.default_rng(seed)
    rows = []
    for side in ("A", "B"):
        for i, subtask in enumerate(SUBTASKS):
            distance = 0.3 + 0.15 * i + (0.05 if side == "B" else 0)
            for _ in range(4):
                rows.append(
                    {
                        "side": side,
                        "subtask": subtask,
                        "distance_m": distance + rng.normal(0, 0.01),
                        "peak_speed_m_s": 0.5 + 1.0 * distance + rng.normal(0, 0.05),
                        "peak_time_rel": rng.uniform(0.4, 0.7),
                        "note": "",
                    }
                )
    rows.append({**rows[0], "peak_speed_m_s": np.nan, "peak_time_rel": np.nan, "note": "drop-out"})
    return pd.DataFrame(rows)


def test_paper_constants():
    # paper, section 2.2.2
    assert PAPER["peak_speed_mean"] == 1.231 and PAPER["peak_speed_median"] == 1.252
    assert PAPER["peak_speed_q1"] == 0.924 and PAPER["peak_speed_q3"] == 1.373
    assert PAPER["peak_time_mean"] == 0.57 and PAPER["peak_time_sd"] == 0.15
    assert PAPER["r_distance_peak_speed"] == 0.89 and PAPER["p_upper_bound"] == 0.001
    assert len(SUBTASKS) == 7


def test_peak_summary_values_and_paper_column():
    seg = _segments()
    out = peak_summary(seg).set_index("statistic")
    ok = seg[seg["note"] == ""]
    peak, timing = ok["peak_speed_m_s"], ok["peak_time_rel"]
    assert out.loc["n_segments", "value"] == 56
    assert out.loc["peak_speed_mean", "value"] == pytest.approx(peak.mean())
    assert out.loc["peak_speed_median", "value"] == pytest.approx(peak.median())
    assert out.loc["peak_speed_q1", "value"] == pytest.approx(peak.quantile(0.25))
    assert out.loc["peak_speed_q3", "value"] == pytest.approx(peak.quantile(0.75))
    assert out.loc["peak_time_mean", "value"] == pytest.approx(timing.mean())
    assert out.loc["peak_time_sd", "value"] == pytest.approx(timing.std(ddof=1))
    assert out.loc["peak_speed_median", "paper"] == 1.252
    assert np.isnan(out.loc["n_segments", "paper"])
    assert out.loc["peak_speed_q3", "unit"] == "m/s"


def test_peak_summary_accepts_segment_profiles():
    seg = _segments()
    sp = SegmentProfiles(seg, np.zeros((len(seg), 2)), np.array([0.0, 1.0]))
    pd.testing.assert_frame_equal(peak_summary(sp), peak_summary(seg))


def test_subtask_table_has_14_rows_in_order():
    seg = _segments()
    table = subtask_table(seg)
    assert len(table) == 14
    assert table["side"].tolist() == ["A"] * 7 + ["B"] * 7
    assert table["subtask"].tolist() == list(SUBTASKS) * 2
    assert table["n_segments"].tolist() == [4] * 14  # the drop-out row left out
    ok = seg[(seg["note"] == "") & (seg["side"] == "B") & (seg["subtask"] == "pass-to-rest")]
    row = table[(table["side"] == "B") & (table["subtask"] == "pass-to-rest")].iloc[0]
    assert row["mean_distance_m"] == pytest.approx(ok["distance_m"].mean())
    assert row["mean_peak_speed_m_s"] == pytest.approx(ok["peak_speed_m_s"].mean())


def test_subtask_table_keeps_empty_types():
    seg = _segments()
    seg = seg[seg["subtask"] != "pickup-to-pass"]
    table = subtask_table(seg)
    empty = table[table["subtask"] == "pickup-to-pass"]
    assert empty["n_segments"].tolist() == [0, 0]
    assert empty["mean_distance_m"].isna().all()
    corr = distance_speed_correlation(table)
    assert corr["n_types"].iloc[0] == 12 and corr["df"].iloc[0] == 10


def test_correlation_equals_scipy_pearsonr():
    table = subtask_table(_segments())
    corr = distance_speed_correlation(table).iloc[0]
    expected = stats.pearsonr(table["mean_distance_m"], table["mean_peak_speed_m_s"])
    assert corr["r"] == pytest.approx(expected.statistic, rel=1e-12)
    assert corr["p"] == pytest.approx(expected.pvalue, rel=1e-9)
    assert corr["n_types"] == 14 and corr["df"] == 12
    assert corr["paper_r"] == 0.89 and corr["paper_df_printed"] == 14
    assert corr["r"] > 0.9


def test_correlation_not_identifiable():
    two = pd.DataFrame({"mean_distance_m": [0.1, 0.2], "mean_peak_speed_m_s": [1, 2]})
    with pytest.raises(NotIdentifiableError, match="at least 3"):
        distance_speed_correlation(two)
    flat = pd.DataFrame({"mean_distance_m": [0.1, 0.2, 0.3], "mean_peak_speed_m_s": [1, 1, 1]})
    with pytest.raises(NotIdentifiableError, match="the same for every type"):
        distance_speed_correlation(flat)


def test_bad_input():
    seg = _segments()
    with pytest.raises(InputError, match=r"lacks column\(s\) \['peak_time_rel'\]"):
        peak_summary(seg.drop(columns="peak_time_rel"))
    with pytest.raises(NotIdentifiableError, match="no segment has a speed profile"):
        peak_summary(seg.assign(note="x"))
    with pytest.raises(InputError, match=r"unknown subtask values \['reach'\]"):
        subtask_table(seg.assign(subtask="reach"))
    with pytest.raises(InputError, match=r"unknown side values \['C'\]"):
        subtask_table(seg.assign(side="C"))
    with pytest.raises(InputError, match="expected SegmentProfiles"):
        subtask_table([1, 2])
    with pytest.raises(InputError, match="lacks column"):
        distance_speed_correlation(pd.DataFrame({"mean_distance_m": [1.0]}))
    with pytest.raises(InputError, match="expected a pandas DataFrame"):
        distance_speed_correlation(None)
