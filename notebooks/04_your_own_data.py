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
# # 4. Your own data: import logs, derive events, fit the decision model
#
# Your logger probably writes one CSV per session, with one row per frame and one column
# per coordinate. A **mapping file** (TOML) tells `papa_analysis.importers.import_wide`
# where to find each piece in such a file:
#
# - the time column and its unit;
# - how to read the session, block, trial, the two actors and the condition;
# - which columns hold each tracked point;
# - how to turn the logger's world frame into the table frame;
# - which columns hold the trial events, if there are any.
#
# `docs/importing.md` describes every key. This notebook does three things.
#
# 1. It imports the example Unity logs with `examples/mappings/unity.toml`.
# 2. It writes a mapping for a logger *without* event columns, derives the events from the
#    frames and checks them.
# 3. It fits the parameters of the two decision drives, `sigma` (pick-up) and `sigma_s`,
#    `delta_s` (pass), with intervals, and checks that the fit recovers known values.
#
# **Settings.** A fit needs a few hundred decisions, far more than the two example logs
# hold. Step 2 therefore makes a stand-in for your lab's logs: four simulated pairs with two
# blocks of 60 trials, written in the logger's format. With your own logs, skip that cell
# and point `MY_LOGS` at your files. The bootstrap and the recovery check use few
# replicates (`N_BOOT = 50`, `N_REPLICATES = 5`). Use about 1000 and 100 for publication,
# with `jobs=None` to use every core.

# %%
import tempfile
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from papa_analysis.decisions import pickup_decisions
from papa_analysis.events import compare_events, derive_events, with_derived_events
from papa_analysis.fit import (
    ModelSimulator,
    fit_pass,
    fit_pickup,
    parameter_recovery,
    plot_recovery,
)
from papa_analysis.heatmaps import draw_layout
from papa_analysis.importers import import_wide
from papa_analysis.io import validate_tables
from papa_analysis.simulate import Protocol, StudyConfig, simulate_study

# Works when run from the repository root or from notebooks/ (as `make notebooks` does).
REPO = Path.cwd() if (Path.cwd() / "examples").is_dir() else Path.cwd().parent
SEED = 5
N_BOOT = 50
N_REPLICATES = 5

# %% [markdown]
# ## 1. Import Unity logs with a mapping
#
# The example logger writes Unity world coordinates: y points up and the table is centred
# on the origin. Each row also flags an event (`Appear`, `PickUp`, `Release`, ...) and says
# who holds the disc. The mapping's `[transform]` section swaps Unity's y and z and moves
# the origin to the table's corner. Everything else is a column name.

# %%
mapping = REPO / "examples/mappings/unity.toml"
logs = sorted((REPO / "tests/importers/data/unity").glob("pickplace_*.csv"))
print([log.name for log in logs])
pd.read_csv(logs[0]).head(3)

# %%
unity = import_wide(logs, mapping)
print("problems:", validate_tables(unity))
unity.trials.head(10)

# %% [markdown]
# These logs have events, so we can check the event detection in `papa_analysis.events`
# against them. `derive_events` finds pick-up, release, pass, receive and placement from
# the frames alone. `compare_events` compares them field by field with the logged events,
# within two frames for times and 2 cm for positions.

# %%
derived = derive_events(unity)
check = compare_events(unity.trials, derived, 1 / unity.meta.nominal_rate_hz)
print(f"trials on which every event agrees: {check.agreement_rate:.0%}")
check.by_field[["field", "kind", "n_trials", "agreement"]]

# %%
first = unity.frames.query("session_id == 'S01' and block == 1 and trial == 1")
fig, ax = plt.subplots(figsize=(8, 4.5))
draw_layout(unity.geometry, ax=ax)
for point, track in first.groupby("point"):
    ax.plot(track["x"], track["y"], label=point)
ax.legend(loc="upper left")
ax.set_title("imported: S01, block 1, trial 1")
plt.show()

# %% [markdown]
# ## 2. A logger without events: write a mapping, derive the events
#
# Many loggers record only positions. The next cell makes such logs as a stand-in for
# yours: a small simulated study, written in Unity coordinates with no event, holder or
# condition columns, plus a participants file with body sizes in centimetres. **With your
# own logs, skip this cell** and set `MY_LOGS` to your folder.

# %%
study = simulate_study(
    n_hhi=4,
    n_deception=0,
    n_informed=0,
    random_state=SEED,
    config=StudyConfig(protocol=Protocol(n_blocks=2, n_trials=60)),
    jobs=1,
)
MY_LOGS = Path(tempfile.mkdtemp())

key = ["session_id", "block", "trial", "time"]
wide = study.frames.pivot(index=key, columns="point", values=["x", "y", "z"])
wide.columns = [f"{point}_{axis}" for axis, point in wide.columns]
wide = wide.reset_index().merge(study.blocks).merge(study.trials[[*key[:3], "color"]])
origin = {"x": -0.825, "y": 0.995, "z": -0.445}  # Unity position of the table's corner
log = pd.DataFrame(
    {
        "Time": wide["time"],
        "Block": wide["block"],
        "Trial": wide["trial"],
        "PlayerA": wide["actor_A"],
        "PlayerB": wide["actor_B"],
        "Color": wide["color"],
    }
)
for point, name in {"hand_A": "HandA", "hand_B": "HandB", "disc": "Disc"}.items():
    log[f"{name}_x"] = (wide[f"{point}_x"] + origin["x"]).round(5)
    log[f"{name}_y"] = (wide[f"{point}_z"] + origin["y"]).round(5)  # Unity's y is up
    log[f"{name}_z"] = (wide[f"{point}_y"] + origin["z"]).round(5)
for session, rows in log.groupby(wide["session_id"]):
    rows.to_csv(MY_LOGS / f"mylab_{session}.csv", index=False)
people = study.participants
pd.DataFrame(
    {
        "ID": people["participant_id"],
        "Height": 100 * people["height_m"],
        "Arm": 100 * people["arm_length_m"],
    }
).to_csv(MY_LOGS / "participants.csv", index=False)
sorted(p.name for p in MY_LOGS.iterdir())

# %% [markdown]
# The mapping for these logs is short. Without event columns, only the disc's colour is
# read into the trials table. The participants file path is relative to the mapping file.

# %%
(MY_LOGS / "mylab.toml").write_text(
    """
[dataset]
name = "my-lab"
nominal_rate_hz = 70

[time]
column = "Time"

[ids]
session = { filename = '^mylab_([A-Za-z0-9]+)\\.csv$' }
block = { column = "Block" }
trial = { column = "Trial" }
actor_A = { column = "PlayerA" }
actor_B = { column = "PlayerB" }
condition = { value = "HHI" }

[points.hand_A]
x = "HandA_x"
y = "HandA_y"
z = "HandA_z"

[points.hand_B]
x = "HandB_x"
y = "HandB_y"
z = "HandB_z"

[points.disc]
x = "Disc_x"
y = "Disc_y"
z = "Disc_z"

[transform]
x = "+x"
y = "+z"
z = "+y"
origin = [-0.825, 0.995, -0.445]

[trials.color]
column = "Color"

[participants]
file = "participants.csv"
columns = { participant_id = "ID", height_m = "Height", arm_length_m = "Arm" }
values = { kind = "human" }
length_unit = "cm"
"""
)
mine = import_wide(sorted(MY_LOGS.glob("mylab_*.csv")), MY_LOGS / "mylab.toml")
print("problems:", validate_tables(mine))
mine.trials.head(3)

# %% [markdown]
# `with_derived_events` fills the empty event columns from the frames. Because this
# stand-in was simulated, the true events are known, and we can compare against them.

# %%
mine = with_derived_events(mine)
truth_check = compare_events(study.trials, mine.trials, 1 / mine.meta.nominal_rate_hz)
print(
    f"trials on which every derived event matches the simulator: {truth_check.agreement_rate:.1%}"
)
mine.trials[["session_id", "block", "trial", "pickup_side", "passed", "outcome"]].head()

# %% [markdown]
# ## 3. Fit sigma and delta
#
# `fit_pickup` estimates the pick-up drive of equation (6) by maximum likelihood:
# `alpha = sigma ((d_A / R_A) delta_A - (d_B / R_B) delta_B)`. With `delta="height"`,
# `delta` is each actor's height over 1.70 m, as in the agent. `delta="exponent"` and
# `delta="per-actor"` free it. The decision state is integrated trial after trial with its
# hysteresis, as in notebook 2. A choice's probability is a logistic function of the state
# with slope `kappa`. `docs/fitting.md` gives the likelihood.
#
# Intervals are Wald intervals by default. With `bootstrap=N`, they are percentile
# intervals from resampling whole blocks, since trials within a block are not independent.
# `summary` adds the accuracy of the sign rule and its cross-validated value on held-out
# blocks. `by="pair"` or `by="participant"` fits one parameter set per group. A group whose
# data cannot determine a parameter is reported with a `FitWarning`; with 120 trials a pair,
# some pairs of this stand-in cannot.

# %%
pickup = fit_pickup(mine, delta="height", bootstrap=N_BOOT, resample="block", random_state=SEED)
pickup.estimates[["parameter", "estimate", "ci_low", "ci_high", "ci_method"]]

# %%
pickup.summary[["n_decisions", "n_blocks", "accuracy", "cv_accuracy", "aic"]]

# %% [markdown]
# The pass drive, equation (4), is `alpha_s = (sigma_s - d_gs / R_s) delta_s`. Here
# `sigma_s` is the reach-normalised distance from rest to target at which the holder
# starts to pass.

# %%
passing = fit_pass(mine, random_state=SEED)
passing.estimates[["parameter", "estimate", "ci_low", "ci_high"]]

# %% [markdown]
# How well does the fitted model describe the choices? Bin the trials by the fitted drive
# and compare the observed share of side-A pick-ups with the model's probability. The
# bootstrap replicates of `sigma` show its uncertainty.

# %%
pred = pickup.predictions.assign(bin=lambda d: pd.qcut(d["alpha"], 10))
binned = pred.groupby("bin", observed=True).agg(
    alpha=("alpha", "mean"),
    observed=("observed", lambda s: (s == "A").mean()),
    model=("p_act", "mean"),
)
replicates = pickup.bootstrap.query("parameter == 'sigma'")["estimate"]

fig, (ax_fit, ax_boot) = plt.subplots(1, 2, figsize=(11, 3.8), constrained_layout=True)
ax_fit.plot(binned["alpha"], binned["observed"], "o", label="observed")
ax_fit.plot(binned["alpha"], binned["model"], "-", label="fitted model")
ax_fit.set(xlabel="fitted pick-up drive of side A", ylabel="P(side A picks up)")
ax_fit.legend()
ax_boot.hist(replicates, bins=15)
ax_boot.axvline(pickup.estimates.set_index("parameter").loc["sigma", "estimate"], color="k")
ax_boot.set(xlabel="sigma (bootstrap replicates)", ylabel="count")
plt.show()

# %% [markdown]
# Note that the fitted `sigma` of simulated actors is not the simulator's 2.8. The
# simulated actors re-decide at every update while their hands move, whereas the fit (like
# the paper's validation) integrates once per trial, from the hand positions when the disc
# appeared. Read it as the value that best describes the data at the trial level.
#
# ## A recovery check
#
# Can these data determine `sigma` at all? `parameter_recovery` draws new choices from the
# model with known parameters, refits, and reports bias and interval coverage.
# `ModelSimulator` keeps the covariates of your decision table (hand positions, body
# sizes, trial order). Only the choices are redrawn, so the check is for your design. Here
# the true `sigma` is set to half, one and two times the estimate.

# %%
estimate = pickup.estimates.set_index("parameter")["estimate"]
truths = [{"sigma": f * estimate["sigma"], "kappa": estimate["kappa"]} for f in (0.5, 1, 2)]
recovery = parameter_recovery(
    ModelSimulator("pickup", table=pickup_decisions(mine)),
    truths,
    decision="pickup",
    n_replicates=N_REPLICATES,
    fit_options={"cv_folds": 0},
    random_state=SEED,
)
recovery.summary.query("parameter == 'sigma'")[["true", "median", "relative_bias", "coverage"]]

# %%
fig, ax = plt.subplots(figsize=(5, 4))
plot_recovery(recovery, "sigma", ax=ax)
plt.show()
