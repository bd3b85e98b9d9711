"""Power analysis by simulation: how many pairs a replication of the study needs.

``engine`` runs any test on many simulated data sets per sample size (on the local pool or
a Dask cluster) and reports power with its Monte-Carlo standard error; ``headline`` holds
the paper's headline tests on simulated studies; ``plot`` draws the power curve. See
``docs/power.md``.
"""

from papa_analysis.power.engine import (
    Outcome,
    PowerResult,
    normal_anova_replicate,
    simulated_power,
    summarise,
)
from papa_analysis.power.headline import TESTS, StudyTest, study_power, study_replicate
from papa_analysis.power.plot import plot_power_curve

__all__ = [
    "TESTS",
    "Outcome",
    "PowerResult",
    "StudyTest",
    "normal_anova_replicate",
    "plot_power_curve",
    "simulated_power",
    "study_power",
    "study_replicate",
    "summarise",
]
