"""segment_profiles, participant_profiles, group_profiles on analytic movements."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest
from scipy import stats

from papa_analysis.errors import InputError, LeftOutWarning
from papa_analysis.kinematics import (
    SegmentProfiles,
    group_profiles,
    participant_profiles,
    segment_profiles,
    speed,
)

from .synthetic import PEAK_FACTOR, min_jerk_speed, reach_frames, uneven_times

# (session, block, side, participant, subtask, t0, duration, start, end)
REACHES = [
    ("S1", 1, "A", "P1", "pickup-to-target", 1.0, 0.80, (0.2, 0.4, 0.0), (1.5, 0.6, 0.0)),
    ("S1", 1, "A", "P1", "rest-to-pickup", 3.0, 0.50, (0.8, 0.15, 0.0), (0.1, 0.45, 0.05)),
    ("S1", 1, "B", "P2", "pickup-to-target", 1.5, 0.90, (0.1, 0.5, 0.0), (1.5, 0.3, 0.0)),
    ("S1", 2, "A", "P2", "pickup-to-target", 0.5, 0.70, (0.1, 0.4, 0.0), (1.5, 0.7, 0.0)),
    ("S2", 1, "B", "P3", "pass-to-rest", 2.0, 0.40, (0.3, 0.2, 0.05), (0.8, 0.74, 0.0)),
]


def _study(rate_hz: float = 70.0, seed: int = 0) -> tuple[pd.DataFrame, pd.DataFrame]:
    rng = np.random.default_rng(seed)
    frames, segments = [], []
    for sid, block, side, pid, subtask, t0, dur, a, b in REACHES:
        t = uneven_times(t0, dur, rate_hz, rng)
        frames.append(reach_frames(sid, block, side, t, a, b))
        segments.append(
            {
                "session_id": sid,
                "block": block,
                "trial": 1,
                "side": side,
                "participant_id": pid,
                "subtask": subtask,
                "t_start": t0,
                "t_end": t0 + dur,
            }
        )
    # the disc and a resting hand_B elsewhere in S1 block 1: must not be picked up
    t = np.linspace(0, 5, 200)
    frames.append(reach_frames("S1", 1, "B", t[:40], (0.8, 0.74, 0), (0.8, 0.74, 0)))
    frames.append(reach_frames("S1", 1, "A", t, (0, 0, 0), (0, 0, 0)).assign(point="disc"))
    return pd.concat(frames, ignore_index=True), pd.DataFrame(segments)


@pytest.fixture(scope="module")
def result():
    frames, segments = _study(rate_hz=400)
    return segment_profiles(frames, segments)


def test_minimum_jerk_numbers(result):
    table = result.segments
    assert (table["note"] == "").all()
    for row, (*_, dur, a, b) in zip(table.itertuples(), REACHES, strict=True):
        length = np.linalg.norm(np.subtract(b, a))
        assert row.distance_m == pytest.approx(length, rel=1e-12)
        assert row.duration_s == pytest.approx(dur, rel=1e-9)
        assert row.peak_speed_m_s == pytest.approx(PEAK_FACTOR * length / dur, rel=1e-3)
        assert row.peak_time_rel == pytest.approx(0.5, abs=0.01)
        assert row.n_frames == round(dur * 400) + 1


def test_profile_follows_the_analytic_speed(result):
    assert result.profiles.shape == (len(REACHES), 512)
    assert result.rel_time[0] == 0 and result.rel_time[-1] == 1 and len(result.rel_time) == 512
    for row, (*_, dur, a, b) in zip(result.profiles, REACHES, strict=True):
        truth = min_jerk_speed(result.rel_time, np.linalg.norm(np.subtract(b, a)), dur)
        assert np.abs(row - truth).max() < 0.01 * truth.max()


def test_equals_a_per_segment_gradient_and_interp_loop():
    frames, segments = _study(rate_hz=70, seed=5)
    res = segment_profiles(frames, segments, n_samples=64)
    for seg, profile in zip(segments.itertuples(), res.profiles, strict=True):
        mask = (
            (frames["session_id"] == seg.session_id)
            & (frames["block"] == seg.block)
            & (frames["point"] == f"hand_{seg.side}")
            & frames["time"].between(seg.t_start - 1e-9, seg.t_end + 1e-9)  # TIME_TOLERANCE_S
        )
        f = frames[mask].sort_values("time")
        t = f["time"].to_numpy()
        v = np.linalg.norm(
            np.gradient(f[["x", "y", "z"]].to_numpy(), t, axis=0, edge_order=2), axis=1
        )
        expected = np.interp(np.linspace(0, 1, 64), (t - t[0]) / (t[-1] - t[0]), v)
        assert np.allclose(profile, expected, rtol=1e-10, atol=1e-12)


def test_samples_are_found_by_time_across_trials_and_unsorted_frames():
    frames, segments = _study(rate_hz=70, seed=1)
    first = frames.index[(frames["session_id"] == "S1") & (frames["block"] == 2)]
    frames.loc[first[len(first) // 2 :], "trial"] = 2  # the movement runs into the next trial
    shuffled = frames.sample(frac=1, random_state=0)
    a = segment_profiles(frames, segments)
    b = segment_profiles(shuffled, segments)
    assert np.array_equal(a.profiles, b.profiles)
    pd.testing.assert_frame_equal(a.segments, b.segments)


def test_planar_dims_ignore_height():
    frames, segments = _study(rate_hz=200)
    row = 1  # rest-to-pickup rises 5 cm
    full = segment_profiles(frames, segments).segments["distance_m"].iloc[row]
    plane = segment_profiles(frames, segments, dims=("x", "y")).segments["distance_m"].iloc[row]
    a, b = np.array(REACHES[row][7]), np.array(REACHES[row][8])
    assert plane == pytest.approx(np.linalg.norm((b - a)[:2]))
    assert full == pytest.approx(np.linalg.norm(b - a))


def test_smoothing_in_batch_equals_speed_per_segment():
    frames, segments = _study(rate_hz=70, seed=2)
    smooth = ("savgol", 0.15, 2)
    res = segment_profiles(frames, segments, smooth=smooth, n_samples=32)
    seg = segments.iloc[0]
    f = frames[
        (frames["session_id"] == "S1") & (frames["block"] == 1) & (frames["point"] == "hand_A")
    ]
    f = f[f["time"].between(seg.t_start - 1e-9, seg.t_end + 1e-9)]
    v = speed(f["time"], f[["x", "y", "z"]], smooth=smooth)
    assert res.segments["peak_speed_m_s"].iloc[0] == pytest.approx(v.max(), rel=1e-12)
    # a window longer than a movement marks it instead of failing the whole table
    with pytest.warns(LeftOutWarning, match="shorter than the smoothing window"):
        res = segment_profiles(frames, segments, smooth=("savgol", 0.6, 2), n_samples=32)
    notes = res.segments["note"]
    # durations 0.8, 0.5, 0.9, 0.7, 0.4 s
    assert notes.str.contains("shorter than the smoothing window").tolist() == [
        False, True, False, False, True,
    ]  # fmt: skip
    assert np.isnan(res.profiles[notes != ""]).all()
    assert res.segments.loc[notes != "", "peak_speed_m_s"].isna().all()


def test_unusable_segments_are_marked_not_dropped():
    frames, segments = _study(rate_hz=70)
    extra = pd.DataFrame(
        [
            # two samples only
            {"session_id": "S1", "block": 1, "side": "A", "t_start": 1.0, "t_end": 1.02},
            # no frames of hand_A in S2 block 1
            {"session_id": "S2", "block": 1, "side": "A", "t_start": 2.0, "t_end": 2.4},
            # nothing inside the window
            {"session_id": "S1", "block": 2, "side": "A", "t_start": 10.0, "t_end": 11.0},
        ]
    )
    hole = frames.index[(frames["session_id"] == "S2") & (frames["point"] == "hand_B")][10]
    frames.loc[hole, "x"] = np.nan
    with pytest.warns(LeftOutWarning, match=r"2 side\(s\) left out .*: S2/A, S2/B$"):
        res = segment_profiles(frames, pd.concat([segments, extra], ignore_index=True))
    notes = res.segments["note"].tolist()
    assert notes[:4] == [""] * 4
    assert notes[4].startswith("tracking drop-out: 1 of")
    assert notes[5] == "2 sample(s): at least 3 are needed"
    assert notes[6] == "no frames of this hand in this session and block"
    assert notes[7] == "0 sample(s): at least 3 are needed"
    assert np.isnan(res.profiles[4:]).all() and np.isfinite(res.profiles[:4]).all()
    assert res.segments["segment"].tolist() == list(range(8))
    long = res.long()
    assert len(long) == 4 * 512
    assert list(long.columns) == [
        "segment",
        "subtask",
        "side",
        "participant_id",
        "rel_time",
        "speed_m_s",
    ]


@pytest.mark.parametrize(
    ("change_frames", "change_segments", "kwargs", "match"),
    [
        (lambda f: f.drop(columns="z"), lambda s: s, {}, r"frames lacks column\(s\) \['z'\]"),
        (
            lambda f: f,
            lambda s: s.drop(columns="t_end"),
            {},
            r"segments lacks column\(s\) \['t_end'\]",
        ),
        (lambda f: f, lambda s: s.assign(side="C"), {}, "'side' must be A or B"),
        (lambda f: f, lambda s: s.assign(t_end=s["t_start"]), {}, r"t_start < t_end; rows \[0, 1"),
        (lambda f: f, lambda s: s, {"n_samples": 1}, "n_samples must be an integer >= 2"),
        (lambda f: f, lambda s: s, {"dims": ("x", "w")}, "dims: expected distinct names"),
        (lambda f: f, lambda s: s, {"smooth": ("savgol", 0.1)}, "smooth must be None"),
        (
            lambda f: pd.concat([f, f.iloc[[5]]]),
            lambda s: s,
            {},
            r"\('S1', 1, 'hand_A'\) repeat at time",
        ),
        (lambda f: f.assign(time=np.nan), lambda s: s, {}, "missing time"),
        (lambda f: f.to_numpy(), lambda s: s, {}, "frames: expected a pandas DataFrame"),
    ],
)
def test_bad_input(change_frames, change_segments, kwargs, match):
    frames, segments = _study()
    with pytest.raises(InputError, match=match):
        segment_profiles(change_frames(frames), change_segments(segments), **kwargs)


def _manual(
    values: list[list[float]], participants: list[str], subtasks: list[str]
) -> SegmentProfiles:
    seg = pd.DataFrame({"participant_id": participants, "subtask": subtasks, "note": ""})
    values_arr = np.array(values, dtype=float)
    return SegmentProfiles(seg, values_arr, np.linspace(0, 1, values_arr.shape[1]))


def test_participant_means_come_first():
    # P1 has three segments, P2 one: the group mean weighs participants, not segments
    sp = _manual([[1, 1], [2, 2], [3, 3], [10, 20]], ["P1", "P1", "P1", "P2"], ["a"] * 4)
    per = participant_profiles(sp)
    assert per.query("participant_id == 'P1'")["mean_speed_m_s"].tolist() == [2, 2]
    assert per.query("participant_id == 'P1'")["n_segments"].tolist() == [3, 3]
    g = group_profiles(sp)
    assert g["mean_speed_m_s"].tolist() == [6, 11]
    assert g["n_participants"].tolist() == [2, 2] and g["n_segments"].tolist() == [4, 4]


def test_band_is_the_t_interval_across_participants():
    rng = np.random.default_rng(3)
    values = rng.normal(1.0, 0.2, (5, 7))
    sp = _manual(values.tolist(), [f"P{i}" for i in range(5)], ["a"] * 5)
    g = group_profiles(sp, confidence=0.9)
    low, high = stats.t.interval(
        0.9, df=4, loc=values.mean(axis=0), scale=stats.sem(values, axis=0)
    )
    assert np.allclose(g["ci_low"], low, rtol=1e-12)
    assert np.allclose(g["ci_high"], high, rtol=1e-12)
    assert np.allclose(g["sd_speed_m_s"], values.std(axis=0, ddof=1))


def test_groups_and_single_participant():
    sp = _manual([[1, 2], [3, 4], [5, 6]], ["P1", "P2", "P1"], ["a", "a", "b"])
    g = group_profiles(sp, by=["subtask"])
    b = g[g["subtask"] == "b"]
    assert b["n_participants"].tolist() == [1, 1]
    assert b[["ci_low", "ci_high", "sd_speed_m_s"]].isna().all().all()
    assert list(g.columns) == [
        "subtask", "rel_time", "n_participants", "n_segments", "mean_speed_m_s",
        "sd_speed_m_s", "ci_low", "ci_high",
    ]  # fmt: skip


def test_group_profiles_of_real_segments_skip_marked_ones(result):
    seg = result.segments.copy()
    seg.loc[0, "note"] = "excluded"
    sp = SegmentProfiles(seg, result.profiles, result.rel_time)
    g = group_profiles(sp, by=("subtask", "side"))
    ptt = g[(g["subtask"] == "pickup-to-target") & (g["side"] == "A")]
    assert ptt["n_participants"].iloc[0] == 1  # only P2 left on side A
    assert np.allclose(ptt["mean_speed_m_s"], result.profiles[3])


def test_group_bad_input(result):
    with pytest.raises(InputError, match=r"confidence must be in \(0, 1\)"):
        group_profiles(result, confidence=95)
    with pytest.raises(InputError, match=r"lacks column\(s\) \['condition'\]"):
        group_profiles(result, by=("condition",))
    with pytest.raises(InputError, match="must be the SegmentProfiles"):
        participant_profiles(result.segments)


def test_back_to_back_segments_share_their_boundary_sample():
    t = np.linspace(0, 2, 141)
    first = reach_frames("S1", 1, "A", t[:71], (0, 0, 0), (0.6, 0, 0))
    second = reach_frames("S1", 1, "A", t[70:], (0.6, 0, 0), (0.6, 0.5, 0)).iloc[1:]
    frames = pd.concat([first, second], ignore_index=True)
    segments = pd.DataFrame(
        {"session_id": "S1", "block": 1, "side": "A", "t_start": [0.0, 1.0], "t_end": [1.0, 2.0]}
    )
    res = segment_profiles(frames, segments).segments
    assert res["n_frames"].tolist() == [71, 71]
    assert res["distance_m"].tolist() == pytest.approx([0.6, 0.5])
    assert res["peak_time_rel"].tolist() == pytest.approx([0.5, 0.5], abs=0.02)
