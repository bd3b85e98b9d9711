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
# # 6. Calibration: digital twins and the predictive check of the whole model
#
# The loop of `docs/fitting.md` (Calibration), end to end:
#
# 1. **calibrate**: fit every participant's movement gains, reaction delay and movement
#    noise from their frames, and the decision parameters on the agent's own scale;
# 2. write them as an **actors file** (TOML, data) and read it back;
# 3. simulate the study's own design with every person replaced by their **twin**;
# 4. **check** every statistic of the report, observed against the twins' 95 % interval.
#
# A study simulated here stands in for recorded data, so we also know the truth. It is
# tiny (four sessions of 2 x 12 trials) so that the notebook runs in seconds; on a real
# study use the defaults (more calibration studies and 20 replicates) and `--jobs`.

# %%
import tempfile
import warnings
from pathlib import Path

import matplotlib.pyplot as plt
import pandas as pd

from papa_analysis.calibrate import calibrate, check_model, plot_check
from papa_analysis.fit import FitWarning
from papa_analysis.simulate import (
    Actors,
    Protocol,
    StudyConfig,
    read_actors,
    simulate_study,
    simulate_twins,
    study_design,
    write_actors,
)

config = StudyConfig(protocol=Protocol(n_blocks=2, n_trials=12))
study = simulate_study(n_hhi=2, n_deception=1, n_informed=1, random_state=12, config=config)
study.participants

# %% [markdown]
# ## 1. Calibrate
#
# `calibrate` warns (`FitWarning`) whenever it uses a fallback, e.g. an agent-scale
# estimate outside its calibration grid (a study this small pins the pick-up's sigma down
# poorly). We collect the warnings and print them.

# %%
with warnings.catch_warnings(record=True) as caught:
    warnings.simplefilter("always", FitWarning)
    actors = calibrate(study, config=config, calibration_studies=2, random_state=0)
for w in caught:
    print(w.message)

# %% [markdown]
# The fitted movement parameters beside the true ones (the simulated study records them in
# its provenance: `Actors.from_simulated`). A value this small a study cannot fit (for
# instance the reaction delay, which needs ten clear-cut reaches) is the fallback that the
# warning above names.

# %%
truth = Actors.from_simulated(study)
rows = []
for pid, twin in actors.participants.items():
    if twin.kind != "human":
        continue
    true = truth.participants[pid]
    for name in ("v_max_mps", "k_v", "b_v"):
        rows.append(
            {
                "participant": pid,
                "parameter": name,
                "true": getattr(true.movement, name),
                "fitted": getattr(twin.movement, name),
            }
        )
    rows.append(
        {
            "participant": pid,
            "parameter": "reaction_delay_s",
            "true": true.reaction_delay_s,
            "fitted": twin.reaction_delay_s,
        }
    )
movement = pd.DataFrame(rows)
movement.assign(error_pct=100 * (movement["fitted"] / movement["true"] - 1)).round(3)

# %%
fig, axes = plt.subplots(1, 4, figsize=(11, 2.8))
for ax, (name, part) in zip(axes, movement.groupby("parameter", sort=False), strict=True):
    ax.scatter(part["true"], part["fitted"])
    low = min(part["true"].min(), part["fitted"].min())
    high = max(part["true"].max(), part["fitted"].max())
    ax.plot([low, high], [low, high], color="0.6", lw=0.8)
    ax.set_title(name, fontsize=9)
    ax.set_xlabel("true")
axes[0].set_ylabel("fitted")
fig.tight_layout()
plt.show()

# %% [markdown]
# ## 2. The actors file
#
# Written whole or not at all, and checked key by key when read back.

# %%
folder = Path(tempfile.mkdtemp())
path = write_actors(actors, folder / "actors.toml")
print("\n".join(path.read_text().splitlines()[:24]))
back = read_actors(path)
print("read back equal:", back.participants == actors.participants)

# %% [markdown]
# ## 3. Twins
#
# `study_design` reads who stood where, for how many trials; the twins repeat it with fresh
# discs and noise.

# %%
design = study_design(study)
twins = simulate_twins(design, back, replicates=2, random_state=1, config=config)
pd.DataFrame(
    {
        "study": [study.meta.name] + [t.meta.name for t in twins],
        "trials": [len(study.trials)] + [len(t.trials) for t in twins],
        "passes": [int(study.trials["passed"].sum())]
        + [int(t.trials["passed"].sum()) for t in twins],
    }
)

# %% [markdown]
# ## 4. The predictive check
#
# Every statistic of the report on the study against its twins: division of labour, pass
# percentages, the trees' accuracy, peak speed and its timing, pass-location clusters and
# the EMD variability at pair and individual level. The interval is the 95 % prediction
# interval for one more study over the replicates.

# %%
check = check_model(study, back, replicates=4, random_state=2, config=config)
shown = ["statistic", "group", "observed", "interval_low", "interval_high", "verdict"]
check.table[shown].round(3)

# %%
print(f"share of computed rows inside: {check.share_inside:.2f}")
plot_check(check)
plt.tight_layout()
plt.show()
