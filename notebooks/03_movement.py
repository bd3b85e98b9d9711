# ---
# jupyter:
#   jupytext:
#     formats: ipynb,py:percent
#     text_representation:
#       extension: .py
#       format_name: percent
#   kernelspec:
#     display_name: Python 3 (ipykernel)
#     language: python
#     name: python3
# ---

# %% [markdown]
# # 3. Movement: subtask segments, speed profiles and where passes happen
#
# The paper describes the hand movements of the two-person (HHI) pairs in two ways.
#
# 1. **Velocity profiles.** Each hand's movement is cut into subtasks: rest-to-pickup,
#    pickup-to-target, pickup-to-pass, pass-to-rest, rest-to-receive, receive-to-target and
#    target-to-pickup. There are seven per side, so fourteen types. Each segment's speed is
#    resampled onto 512 points of normalised time. The profiles are averaged per participant
#    and then across participants, with a 95 % confidence band.
# 2. **Pass locations.** Where a passer releases the disc, per pair and side, clustered by
#    k-means. The number of clusters is chosen by the gap statistic.
#
# **Settings.** Four simulated HHI pairs with two blocks of 60 trials each. The paper had
# 10 pairs with two blocks of 150 trials: use `simulate_study(n_hhi=10, n_deception=0,
# n_informed=0, random_state=SEED, jobs=None)` or `load_dataset(...)` on your own data. Then set
# `N_REFS = 100`, the paper's number of reference sets for the gap statistic.

# %%
import matplotlib.pyplot as plt

from papa_analysis.clustering import figure4_data, pass_location_clusters
from papa_analysis.events import subtask_segments
from papa_analysis.heatmaps import draw_layout
from papa_analysis.kinematics import (
    distance_speed_correlation,
    group_profiles,
    peak_summary,
    plot_speed_profile,
    segment_profiles,
    subtask_table,
)
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

SEED = 7
N_PAIRS = 4
TRIALS_PER_BLOCK = 60
N_REFS = 50

ds = simulate_study(
    n_hhi=N_PAIRS,
    n_deception=0,
    n_informed=0,
    random_state=SEED,
    config=StudyConfig(protocol=Protocol(n_blocks=2, n_trials=TRIALS_PER_BLOCK)),
    jobs=1,
)
print(f"{ds.trials['passed'].mean():.0%} of the discs were passed")

# %% [markdown]
# ## Subtask segments
#
# `subtask_segments` uses the trials' events (pick-up, release, receive and placement
# times). It takes the logged ones when the trials have them, and otherwise derives them
# from the frames with `papa_analysis.events.derive_events`. A segment that starts or ends
# at rest begins or ends where the hand's speed crosses 5 % of that movement's peak. Each
# row is one movement of one hand. Subtasks that happened but could not be delimited are
# listed in `skipped`, with the reason.

# %%
seg = subtask_segments(ds)
print("events:", seg.events_source, "| skipped:", len(seg.skipped))
seg.segments.groupby(["side", "subtask"]).size().unstack("side")

# %% [markdown]
# Here are the segments of one pass: the passer's hand goes from rest to the disc, carries
# it towards the partner and returns to rest. Meanwhile the receiver's hand leaves rest to
# take the disc and carries it to the target.

# %%
one = seg.segments.query("session_id == 'hhi01' and block == 1")
trial = one.loc[one["subtask"] == "pickup-to-pass", "trial"].iloc[0]
one = one[one["trial"] == trial]
frames = ds.frames.query("session_id == 'hhi01' and block == 1 and trial == @trial")

fig, ax = plt.subplots(figsize=(8, 4.5))
draw_layout(ds.geometry, ax=ax)
for row in one.itertuples():
    hand = frames[
        (frames["point"] == f"hand_{row.side}") & frames["time"].between(row.t_start, row.t_end)
    ]
    ax.plot(hand["x"], hand["y"], lw=2, label=f"{row.side}: {row.subtask}")
ax.legend(loc="upper left", fontsize=8)
ax.set_title(f"hhi01, block 1, trial {trial}")
plt.show()

# %% [markdown]
# ## Speed profiles with a 95 % band
#
# `segment_profiles` computes each segment's speed from the recorded times, which are not
# evenly spaced. It returns a table with peak speed, peak timing (as a fraction of the
# movement), straight-line distance and duration, plus an aligned array of time-normalised
# profiles. `group_profiles` averages the profiles, giving each participant the same
# weight, and adds the pointwise t-based band.

# %%
profiles = segment_profiles(ds.frames, seg.segments)
bands = group_profiles(profiles, by=["subtask"], confidence=0.95)

fig, ax = plt.subplots(figsize=(8, 4.5))
plot_speed_profile(bands, ax=ax)
ax.legend(fontsize=8)
ax.set_title(
    f"mean speed of {profiles.segments['participant_id'].nunique()} participants, 95 % band"
)
plt.show()

# %% [markdown]
# The paper summarised all segments by their peak speed and when it occurs. `peak_summary`
# puts our values beside the paper's. `subtask_table` gives the mean distance and mean peak
# speed of each of the 14 subtask types. Longer movements are faster.

# %%
peak_summary(profiles)

# %%
table = subtask_table(profiles)
table.round(3)

# %% [markdown]
# `distance_speed_correlation` correlates the two across the subtask types (the paper:
# r = 0.89).

# %%
distance_speed_correlation(table).round(3)

# %%
fig, ax = plt.subplots(figsize=(5, 4))
for side, rows in table.groupby("side"):
    ax.scatter(rows["mean_distance_m"], rows["mean_peak_speed_m_s"], label=f"side {side}")
ax.set_xlabel("mean straight-line distance (m)")
ax.set_ylabel("mean peak speed (m/s)")
ax.legend()
plt.show()

# %% [markdown]
# ## The gap statistic on pass locations
#
# For each pair and passing side, `pass_location_clusters` takes the release points of the
# passes and fits k-means for k = 1, 2 and 3. For each k it compares the within-cluster
# dispersion with its expectation under uniform reference data (Tibshirani et al., 2001).
# The k with the largest gap is chosen. The reference sets are drawn over the data's
# principal components, as in R's `cluster::clusGap`, which this implementation reproduces.
# `figure4_data` averages the gaps across pairs, which is the paper's Figure 4.

# %%
clusters = pass_location_clusters(
    ds.trials, blocks=ds.blocks, n_refs=N_REFS, random_state=SEED, jobs=1, progress=False
)
clusters.choice[["session_id", "side", "n_passes", "k_globalmax", "k_firstSEmax"]]

# %%
fig4 = figure4_data(clusters.gaps)
fig, ax = plt.subplots(figsize=(5, 3.5))
for side, rows in fig4.groupby("side"):
    ax.errorbar(
        rows["k"],
        rows["mean_gap"],
        yerr=rows["sd_gap"],
        marker="o",
        capsize=3,
        label=f"passer on side {side}",
    )
ax.set_xticks([1, 2, 3])
ax.set_xlabel("number of clusters k")
ax.set_ylabel("gap (mean ± SD over pairs)")
ax.legend()
plt.show()

# %% [markdown]
# Finally, the pass locations and the chosen cluster centres over the table. Side A's
# passes end up near side B's resting hand, and the reverse.

# %%
passes = ds.trials[ds.trials["passed"].fillna(False)]
fig, ax = plt.subplots(figsize=(8, 4.5))
draw_layout(ds.geometry, ax=ax)
for side, rows in passes.groupby("pickup_side"):
    ax.scatter(rows["release_x"], rows["release_y"], s=8, alpha=0.5, label=f"passed by {side}")
centres = clusters.centres
ax.scatter(centres["x"], centres["y"], marker="x", s=60, c="k", label="cluster centres")
ax.legend(loc="upper left", fontsize=8)
plt.show()
