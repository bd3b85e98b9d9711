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
# # 2. Decisions: who picks the disc up, and is it passed?
#
# The study analysed two decisions of the human pairs (HHI):
#
# - **pick-up**: which of the two picks up a disc that has just appeared;
# - **pass**: whether the one who picked it up passes it or carries it to the target.
#
# It used two approaches, and this notebook follows both.
#
# 1. **C4.5 decision trees** (Weka's J48) with 10-fold cross-validation. An attribute is
#    eliminated when the tree does not use it, or when leaving it out changes the
#    cross-validated accuracy by less than 3 points. The attributes left say what the
#    decision depends on.
# 2. **The model's predictions**. The decision dynamics of equations (3)-(6) (notebook 5)
#    predict each decision from the same measurements, and are scored pair by pair.
#
# **Settings.** Four simulated HHI pairs with two blocks of 60 trials, so 480 decisions of
# each kind. The trees use a minimum node size of `MIN_NODE = 20`. The paper used 50 on
# about 3000 decisions. For the full setting, simulate `n_hhi=10` pairs with the default
# 150 trials (`jobs=None` uses every core), or load your own dataset, and set
# `MIN_NODE = 50`.

# %%
import matplotlib.pyplot as plt
import numpy as np
import pandas as pd

from papa_analysis.decisions import (
    C45Classifier,
    candidate_attributes,
    cross_validate_weka,
    decision_tree_analysis,
    eliminate_attributes,
    format_analysis,
    model_prediction,
    pass_decisions,
    pickup_decisions,
    tree_figure,
)
from papa_analysis.model import DecisionParams
from papa_analysis.simulate import HumanPopulation, Protocol, StudyConfig, simulate_study

SEED = 11
N_PAIRS = 4
TRIALS_PER_BLOCK = 60
MIN_NODE = 20

ds = simulate_study(
    n_hhi=N_PAIRS,
    n_deception=0,
    n_informed=0,
    random_state=SEED,
    config=StudyConfig(protocol=Protocol(n_blocks=2, n_trials=TRIALS_PER_BLOCK)),
    jobs=1,
)

# %% [markdown]
# ## The decision datasets
#
# `pickup_decisions` builds one row per trial, and `pass_decisions` one row per trial in
# which the disc was picked up. Each row has every candidate attribute the study
# considered, measured when the disc appeared: each hand's distance to the disc and to the
# target, hand and resting-hand positions, each actor's height, waist height and arm
# length, and the disc and target positions. Columns ending in `_A` or `_B` belong to the
# actor standing on that side in the trial's block. The hand positions come from the
# frames. The events come from the trials' logged ones, or are derived from the frames
# when the trials have none.

# %%
pickups = pickup_decisions(ds)
pickups[
    [
        "session_id",
        "block",
        "trial",
        "pickup_side",
        "hand_disc_distance_A",
        "hand_disc_distance_B",
        "height_A",
        "height_B",
    ]
].head()

# %%
candidate_attributes("pickup")

# %% [markdown]
# ## One C4.5 tree, step by step
#
# `C45Classifier` reproduces Weka's J48 (C4.5 release 8). On the project's reference cases,
# run through Weka itself, the trees, their sizes and the cross-validated accuracies are
# identical. It takes pandas tables and follows the scikit-learn interface (`fit`,
# `predict`). Here is a tree for the pick-up from the two hand-to-disc distances alone.
# `cross_validate_weka` is Weka's stratified 10-fold cross-validation: with the same seed,
# the folds match a Weka run.

# %%
labelled = pickups.dropna(subset=["pickup_side"])
y = labelled["pickup_side"]
two = labelled[["hand_disc_distance_A", "hand_disc_distance_B"]]

tree = C45Classifier(min_num_obj=MIN_NODE).fit(two, y)
print(tree.export_text())
cv = cross_validate_weka(C45Classifier(min_num_obj=MIN_NODE), two, y, n_folds=10, random_state=1)
print(f"10-fold CV accuracy: {cv.accuracy:.1%} ({cv.n_correct} of {cv.n_total})")

# %% [markdown]
# In the plane of the two distances, the disc mostly goes to the nearer hand: the tree's
# thresholds cut this plane into rectangles.

# %%
fig, ax = plt.subplots(figsize=(5, 4.5))
for side, rows in two.groupby(y):
    ax.scatter(
        rows["hand_disc_distance_A"],
        rows["hand_disc_distance_B"],
        s=8,
        alpha=0.6,
        label=f"side {side} picked up",
    )
limit = float(np.nanmax(two.to_numpy()))
ax.plot([0, limit], [0, limit], "k:", lw=1, label="equal distance")
ax.set(xlabel="hand A to disc (m)", ylabel="hand B to disc (m)", aspect="equal")
ax.legend(fontsize=8)
plt.show()

# %% [markdown]
# ## The attribute elimination
#
# `eliminate_attributes` starts from every candidate attribute and repeats two steps:
#
# 1. drop the attributes the tree does not use;
# 2. try leaving out each remaining attribute, and drop one whose removal changes the
#    cross-validated accuracy by less than the threshold (3 points).
#
# `steps` records every drop with its reason and the accuracies before and after.

# %%
elimination = eliminate_attributes(
    labelled[candidate_attributes("pickup")], y, min_num_obj=MIN_NODE, threshold=0.03
)
print("kept:", elimination.features, f"| CV accuracy {elimination.accuracy:.1%}")
elimination.steps[["step", "attribute", "reason", "change"]].round(3)

# %% [markdown]
# `decision_tree_analysis` runs this whole procedure on a dataset: the decision table, the
# elimination and the final cross-validated tree. It puts the result beside the paper's
# numbers. Here it is for both decisions. The pass decision's label is `pass` / `no_pass`.
# The pass table adds the holder's side, the holder's resting-hand distance to the target
# and whether the previous disc was passed.

# %%
pickup_trees = decision_tree_analysis(ds, "pickup", min_num_obj=MIN_NODE)
print(format_analysis(pickup_trees))

# %%
passes = pass_decisions(ds)
passes[
    [
        "session_id",
        "trial",
        "holder_side",
        "color",
        "holder_rest_target_distance",
        "previous_pass",
        "passed",
    ]
].head()

# %%
pass_trees = decision_tree_analysis(ds, "pass", min_num_obj=MIN_NODE)
print(format_analysis(pass_trees))

# %% [markdown]
# `tree_figure` draws a fitted tree as an outline, one node per row, in a figure that grows
# with the tree (`plot_tree` draws into axes of your own). Each leaf shows its class and, as
# Weka prints it, the weight of the rows reaching it and how many of them it gets wrong.

# %%
drawn = tree_figure(pass_trees.tree)  # drawn.ax.figure, drawn.data: the nodes
plt.show()

# %% [markdown]
# ## The pick-up model's predictions
#
# The model does not learn from the data. Its drive for the actor on side A is equation
# (6), `alpha = sigma ((d_A / R_A) delta_A - (d_B / R_B) delta_B)`, computed from the hands'
# distances to the disc `d`, the arm lengths `R` and the height scalings `delta`. The
# decision state is integrated for 100 Euler steps *from the state the previous trial
# left* (this is the hysteresis of notebook 5). Side A is predicted to pick up when the
# state ends positive. The paper scored these predictions pair by pair and reported a mean
# of 78 %. Passes are predicted the same way from equation (4).

# %%
pickup_model = model_prediction(ds, "pickup", sigma=2.8)
pass_model = model_prediction(ds, "pass")
pickup_model.summary.round(3)

# %%
pickup_model.predictions.head()

# %%
pairs = pickup_model.pairs.merge(pass_model.pairs, on="session_id", suffixes=("_pickup", "_pass"))
fig, ax = plt.subplots(figsize=(6, 3.5))
x = np.arange(len(pairs))
ax.bar(x - 0.2, pairs["accuracy_pickup"], width=0.4, label="pick-up")
ax.bar(x + 0.2, pairs["accuracy_pass"], width=0.4, label="pass")
ax.axhline(0.78, color="k", ls=":", lw=1, label="paper: pick-up mean")
ax.set_xticks(x, pairs["session_id"])
ax.set(ylabel="decisions predicted", ylim=(0, 1))
ax.legend(fontsize=8, loc="lower right")
plt.show()

# %% [markdown]
# The height scaling is `delta = (height / 1.70) ** gamma`. The model reads "scaled by each
# actor's height" as `gamma = 1`; but arms are close to proportional to height, so with
# `gamma = 1` body size all but cancels from equation (6). The simulated humans judge
# distance in arm lengths instead (`gamma = 0`, `HumanPopulation().pickup_height_exponent`),
# which is why their pick-up trees keep height or arm length, as the paper's did. Scoring
# the same trials with the humans' own rule shows what the model's reading costs here:

# %%
own_rule = DecisionParams(pickup_height_exponent=HumanPopulation().pickup_height_exponent)
pd.DataFrame(
    {
        "gamma = 1 (the model)": pickup_model.summary.set_index("statistic")["ours"],
        "gamma = 0 (the simulated humans)": model_prediction(
            ds, "pickup", params=own_rule
        ).summary.set_index("statistic")["ours"],
    }
).round(3)

# %% [markdown]
# The model's `sigma` (2.8 here, as in the paper) can also be *estimated* from the data.
# Notebook 4 fits `sigma` and `delta` by maximum likelihood, with intervals, and checks
# that the fit recovers known values.
