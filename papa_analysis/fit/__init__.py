"""Fit the decision model's parameters (equations 4 and 6) to observed decisions.

- :func:`fit_pickup`, :func:`fit_pass`: maximum-likelihood fits (pooled, per pair or per
  participant) with Wald or block/session bootstrap intervals, accuracy and
  cross-validated accuracy on held-out blocks (``fit``; the likelihood is in
  ``likelihood``, the optimiser in ``_optimise``, the bootstrap in ``bootstrap``).
- :func:`calibrate_agent_scale`, :func:`fit_agent_scale`, :func:`auxiliary_statistics`:
  the same parameters on the agent's own scale (the continuous decision process), by
  indirect inference on simulated studies (``agent_scale``).
- :func:`fit_movement`: each participant's movement gains (equations 1-2), reaction delay
  and movement noise from their frames, with bootstrap intervals (``movement``; the
  movements and goals in ``movement_paths``, the speed fit in ``movement_speed``, the
  heading fit in ``movement_heading``).
- :func:`parameter_recovery`, :func:`plot_recovery`, :class:`ModelSimulator`,
  :func:`synthetic_decisions`, :func:`simulate_choices`: simulate with known parameters,
  refit, report bias and coverage (``recovery``).

``docs/fitting.md`` documents the likelihood.
"""

from papa_analysis.fit.agent_scale import (
    AgentCalibration,
    auxiliary_statistics,
    calibrate_agent_scale,
    fit_agent_scale,
)
from papa_analysis.fit.bootstrap import bootstrap_estimates, percentile_intervals, resample_units
from papa_analysis.fit.fit import FITS, FitResult, FitWarning, fit_pass, fit_pickup
from papa_analysis.fit.likelihood import (
    DRIVES,
    Design,
    DriveModel,
    Parameterisation,
    check_identifiable,
    decision_design,
    drive_of,
    log_likelihood,
    log_likelihood_and_gradient,
    parameterisation,
    pass_design,
    pickup_design,
)
from papa_analysis.fit.movement import fit_movement
from papa_analysis.fit.recovery import (
    ModelSimulator,
    RecoveryResult,
    parameter_recovery,
    plot_recovery,
    recovery_summary,
    simulate_choices,
    synthetic_decisions,
)

__all__ = [
    "DRIVES",
    "FITS",
    "AgentCalibration",
    "Design",
    "DriveModel",
    "FitResult",
    "FitWarning",
    "ModelSimulator",
    "Parameterisation",
    "RecoveryResult",
    "auxiliary_statistics",
    "bootstrap_estimates",
    "calibrate_agent_scale",
    "check_identifiable",
    "decision_design",
    "drive_of",
    "fit_agent_scale",
    "fit_movement",
    "fit_pass",
    "fit_pickup",
    "log_likelihood",
    "log_likelihood_and_gradient",
    "parameter_recovery",
    "parameterisation",
    "pass_design",
    "percentile_intervals",
    "pickup_design",
    "plot_recovery",
    "recovery_summary",
    "resample_units",
    "simulate_choices",
    "synthetic_decisions",
]
