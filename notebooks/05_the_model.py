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
# # 5. The model: decision landscapes, hysteresis and one simulated trial
#
# PAPA, the agent of the study, is driven by a hierarchical behavioural-dynamics model
# (`papa_analysis.model`) with two layers.
#
# - **Action selection** (equations 3-6). Each decision (pick the disc up? pass it?) is a
#   state `x` that follows `x' = -alpha + x - x^3`, where `alpha` is a drive computed from
#   the task. A positive `x` means *act*.
# - **Movement** (equations 1-2). The hand's heading and speed are second-order systems
#   attracted to the current goal: the disc, the target, the pass point or the rest
#   position.
#
# Everything here is fast, so there is no reduced setting. Only the simulated session at
# the end is kept short (five trials).

# %%
import matplotlib.pyplot as plt
import numpy as np

from papa_analysis.geometry import TARGET_COLORS, TaskGeometry
from papa_analysis.heatmaps import draw_layout
from papa_analysis.model import (
    critical_alpha,
    fixed_points,
    hysteresis_sweep,
    integrate_decision,
    pass_drive,
    simulate_reach,
    switch_points,
)
from papa_analysis.model.plot import plot_hysteresis, plot_potentials
from papa_analysis.simulate import Protocol, StudyConfig, papa_actor, simulate_session

# %% [markdown]
# ## Potential landscapes
#
# The decision rate is the downhill slope of a potential, `x' = -V'(x)` with
# `V(x) = alpha x - x^2/2 + x^4/4`. With no drive (`alpha = 0`) there are two valleys, at
# `x = -1` (do not act) and `x = +1` (act). A drive tilts the landscape. Beyond the critical
# drive `alpha_c = 2 / (3 sqrt 3)`, about 0.385, one valley disappears and the state must
# move to the other one. This is the paper's Figure 2.

# %%
fig, ax = plt.subplots(figsize=(6, 4))
plot_potentials([-0.6, -0.3, 0.0, 0.3, 0.6], ax=ax)
plt.show()
print(f"alpha_c = {critical_alpha():.4f}")
fixed_points([0.0, 0.3, 0.6]).round(3)

# %% [markdown]
# ## Hysteresis
#
# The agent does not restart its decision from zero at every update: it integrates from the
# state it is in. A slowly changing drive therefore keeps the current decision until its
# valley vanishes, at `+alpha_c` going up and at `-alpha_c` coming down. Between the two,
# the decision depends on where the system came from. `plot_hysteresis` draws the fixed
# points and such a sweep. `hysteresis_sweep` and `switch_points` give the numbers.

# %%
fig, ax = plt.subplots(figsize=(6, 4))
plot_hysteresis(alpha_max=0.6, ax=ax)
plt.show()

up = np.linspace(-0.6, 0.6, 121)
sweep = hysteresis_sweep(np.concatenate([up, up[::-1]]), x0=1.0, updates_per_alpha=20)
switch_points(sweep)

# %% [markdown]
# ## From the task to the drive: when to pass
#
# The pass drive is equation (4), `alpha_s = (sigma_s - d_gs / R_s) delta_s`, where `d_gs`
# is the distance from the holder's resting hand to the disc's target and `R_s` is the
# holder's reach. A target far from the holder's resting hand gives a negative drive, so
# `x_pass` settles positive: pass. Below is PAPA holding the disc on side A, for each target:
# the state after one model update (100 Euler steps) from an undecided `x = 0`.

# %%
geometry = TaskGeometry()
papa = papa_actor()
d_gs = np.array([geometry.rest_distance_to_target("A", c) for c in TARGET_COLORS])
alpha_s = pass_drive(d_gs, papa.arm_length_m, papa.decision.sigma_s, papa.decision.delta_s)
x_pass = integrate_decision(0.0, alpha_s)
for color, d, a, x in zip(TARGET_COLORS, d_gs, alpha_s, x_pass, strict=True):
    print(
        f"target {color}: d_gs = {d:.2f} m, alpha_s = {a:+.2f}, x = {x:+.2f} ->",
        "pass" if x > 0 else "carry",
    )

# %% [markdown]
# ## Movement: one reach
#
# `simulate_reach` integrates equations (1) and (2) for a reach from the resting hand to a
# disc. The speed rises and falls smoothly, a roughly bell-shaped profile. Notebook 3 shows
# the same shape in the recorded (here simulated) subtask profiles.

# %%
reach = simulate_reach(geometry.rest("A"), (0.12, 0.45), papa.movement)
fig, (ax_path, ax_speed) = plt.subplots(1, 2, figsize=(10, 3.5), constrained_layout=True)
ax_path.plot(reach["x"], reach["y"])
ax_path.set(xlabel="x (m)", ylabel="y (m)", title="path", aspect="equal")
ax_speed.plot(reach["time"], reach["speed"])
ax_speed.set(xlabel="time (s)", ylabel="speed (m/s)", title="speed")
plt.show()

# %% [markdown]
# ## One simulated trial, frame by frame
#
# `simulate_session` runs both layers for a simulated human (side A) and PAPA (side B)
# through a block. Below, snapshots of one trial in which the disc was passed, at evenly
# spaced logged frames: the hands are circles, the disc is a square and its path so far is
# a line.

# %%
config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=5))
session = simulate_session("demo", "HAI-informed", random_state=3, config=config)
trials = session.trials
print(trials[["trial", "color", "pickup_side", "passed", "outcome"]].to_string(index=False))
passed = trials[trials["passed"].fillna(False)]
number = int((passed if len(passed) else trials).iloc[0]["trial"])
frames = session.frames[session.frames["trial"] == number]
wide = frames.pivot_table(index="time", columns="point", values=["x", "y"])

# %%
times = wide.index[np.linspace(0, len(wide) - 1, 8).astype(int)]
fig, axes = plt.subplots(2, 4, figsize=(16, 5), constrained_layout=True)
for ax, t in zip(axes.flat, times, strict=True):
    draw_layout(session.geometry, ax=ax)
    now = wide.loc[t]
    path = wide.loc[:t]
    ax.plot(path[("x", "disc")], path[("y", "disc")], "k-", lw=1)
    ax.plot(now[("x", "hand_A")], now[("y", "hand_A")], "o", ms=10, label="human (A)")
    ax.plot(now[("x", "hand_B")], now[("y", "hand_B")], "o", ms=10, label="PAPA (B)")
    ax.plot(now[("x", "disc")], now[("y", "disc")], "ks", ms=6)
    ax.set_title(f"t = {t:.2f} s")
    ax.set(xlabel="", ylabel="")
axes.flat[0].legend(loc="upper left", fontsize=8)
fig.suptitle(f"trial {number}")
plt.show()
