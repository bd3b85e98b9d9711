"""Calibrate the model to people and check it: digital twins and the predictive check.

- :func:`calibrate`: every participant's parameters fitted to their study (their twin):
  movements per participant, decisions on the agent's scale (``calibrate``).
- :func:`check_model`: every statistic of the report on the study against the same
  statistic on its twins (the study's design simulated with each participant replaced by
  their fitted parameters), with a prediction interval and a verdict per row (``check``);
  :func:`plot_check` draws it.

The twins' parameters live in an actors file (:mod:`papa_analysis.simulate.actors_file`).
This package sits above the analyses, the report and the simulator, and imports all three;
none of them imports it. ``docs/fitting.md`` (Calibration) describes the loop.
"""

from papa_analysis.calibrate.calibrate import calibrate, population_twins
from papa_analysis.calibrate.check import CHECK_COLUMNS, ModelCheck, check_model, compare
from papa_analysis.calibrate.plot import plot_check

__all__ = [
    "CHECK_COLUMNS",
    "ModelCheck",
    "calibrate",
    "check_model",
    "compare",
    "plot_check",
    "population_twins",
]
