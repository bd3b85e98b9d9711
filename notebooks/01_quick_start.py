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
# # 1. Quick start: a dataset, its tables, a trajectory and a heat map
#
# In the study, two people stand on either side of a virtual table. Discs appear one at a
# time at the left end. Each disc must be carried to the target of its colour at the right
# end. Either person may pick a disc up and either carry it to its target or pass it to the
# other person. In two of the three conditions one of the pair is PAPA, an artificial agent.
#
# This notebook simulates a small study with the package's model, looks at the tables a
# dataset is made of, checks them against the schema, and draws one trial's trajectory and
# a heat map of where the hands went.
#
# **Settings.** The study here is tiny: one session per condition and two blocks of 20
# trials, so that it runs in seconds. The paper's design is 10 sessions per condition and
# two blocks of 150 trials each. That is `simulate_study(random_state=SEED, jobs=None)`, which uses
# every core, takes about ten seconds on two, and gives 8 million rows of frames.

# %%
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt

from papa_analysis.heatmaps import draw_layout, plot_heatmap, trajectory_histogram
from papa_analysis.io import load_dataset, save_dataset, validate_dataset, validate_tables
from papa_analysis.simulate import CONDITIONS, Protocol, StudyConfig, simulate_study

SEED = 2019
SESSIONS_PER_CONDITION = 1
TRIALS_PER_BLOCK = 20

# %% [markdown]
# ## Simulate a study
#
# `simulate_study` runs simulated humans and PAPA through the study's protocol and returns
# a `Dataset`, in exactly the format a recorded study is stored in. The same seed always
# gives the same tables. To analyse recorded data instead, use
# `ds = load_dataset("path/to/dataset")` (notebook 4 shows how to import your own logs).

# %%
config = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=TRIALS_PER_BLOCK))
ds = simulate_study(
    n_hhi=SESSIONS_PER_CONDITION,
    n_deception=SESSIONS_PER_CONDITION,
    n_informed=SESSIONS_PER_CONDITION,
    random_state=SEED,
    config=config,
    jobs=1,
)
{name: table.shape for name, table in ds.tables().items()}

# %% [markdown]
# ## The tables
#
# A dataset has up to six tidy tables. Their columns, types and units are defined once, in
# `data_schema/`.
#
# - **sessions**: one row per pair, with its condition: `HHI` (two humans),
#   `HAI-deception` (a human with PAPA, told the partner was another person) or
#   `HAI-informed` (a human with PAPA, told it was an agent).
# - **participants**: body sizes; `kind` is `human` or `agent`.
# - **blocks**: who stood on side A and who on side B. The pair swaps sides between blocks.

# %%
ds.sessions.head()

# %%
ds.participants.head(10)

# %% [markdown]
# `Dataset.actors()` joins blocks, sessions and participants into one row per block and
# side. It is the easiest way to ask who was where.

# %%
ds.actors()[["session_id", "block", "side", "participant_id", "condition", "kind"]]

# %% [markdown]
# **trials** holds one row per disc: its colour and where it appeared, plus the logged
# events. These are who picked it up and when, whether it was passed, where it was
# released, and when it was placed.

# %%
ds.trials.head()

# %% [markdown]
# **frames** is long: one row per sample per tracked point (`hand_A`, `hand_B`, `disc`).
# Positions are in metres in the table frame. `x` runs along the table from the
# disc-appearance end to the targets, `y` across it from side A's edge to side B's, and
# `z` is the height above the table. The samples are not evenly spaced: always use the
# recorded `time`.

# %%
ds.frames.head()

# %%
ds.frames.groupby("point").size()

# %% [markdown]
# ## Validate, save, load
#
# `validate_tables` checks a dataset in memory against the schema. `validate_dataset` checks
# a folder on disk. Both return every problem found at once, each naming its table, column
# and rows. An empty list means the dataset is valid. `save_dataset` writes a dataset folder
# (Parquet by default, or CSV) and `load_dataset` reads one back, validating on the way.

# %%
validate_tables(ds)

# %%
folder = save_dataset(ds, Path(tempfile.mkdtemp()) / "quick-start")
print(sorted(p.name for p in folder.iterdir()))
validate_dataset(folder)

# %%
again = load_dataset(folder)
again.trials.equals(ds.trials)

# %% [markdown]
# ## One trial's trajectory
#
# Take the first trial in which the disc was passed, and draw the path of each hand and of
# the disc over the table layout. `draw_layout` draws the table, the five targets and the
# two resting-hand positions. Side A is at the bottom and side B at the top.

# %%
first = ds.trials[ds.trials["passed"].fillna(False)].iloc[0]
print(first[["session_id", "block", "trial", "color", "pickup_side", "receive_side"]])
trial = ds.frames.query(
    "session_id == @first.session_id and block == @first.block and trial == @first.trial"
)

fig, ax = plt.subplots(figsize=(8, 4.5))
draw_layout(ds.geometry, ax=ax)
for point, track in trial.groupby("point"):
    ax.plot(track["x"], track["y"], label=point, lw=2.5 if point == "disc" else 1)
ax.legend(loc="upper left")
ax.set_title(f"{first.session_id}, block {first.block}, trial {first.trial}: a pass")
plt.show()

# %% [markdown]
# ## Heat map of the hands
#
# `trajectory_histogram` counts the recorded hand positions in each cell of a grid over the
# table (the paper's Figures 5 and 8). `plot_heatmap` draws the counts on a log colour scale,
# because the hands spend most of their time at rest. Here we draw one map per condition.

# %%
fig, axes = plt.subplots(1, 3, figsize=(15, 3.6), constrained_layout=True)
for ax, condition in zip(axes, CONDITIONS, strict=True):
    sessions = ds.sessions.loc[ds.sessions["condition"] == condition, "session_id"]
    frames = ds.frames[ds.frames["session_id"].isin(sessions)]
    hist = trajectory_histogram(frames, bins="signature", geometry=ds.geometry)
    plot_heatmap(hist, ax=ax, geometry=ds.geometry, title=condition)
plt.show()

# %% [markdown]
# With so few trials we count on the coarse 50 x 62 `"signature"` grid. For a full study,
# `bins="figure8"` is the paper's 150 x 133 grid.

# %% [markdown]
# Next: notebook 2 asks who picks a disc up and who passes it. Notebook 3 looks at how the
# hands move, and notebook 5 at the model behind the simulated actors.
