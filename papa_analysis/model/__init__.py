"""The PAPA model: movement (equations 1-2) and action selection (equations 3-6).

``equations`` holds the six equations as pure vectorised functions, ``movement`` one Euler
update of the hand and a single reach, ``decision`` the bistable decision system (Euler
update, potential, fixed points, critical drive, hysteresis sweep) and ``params`` the gains.
"""

from papa_analysis.model.decision import (
    CRITICAL_ALPHA,
    critical_alpha,
    fixed_points,
    hysteresis_sweep,
    integrate_decision,
    potential,
    switch_points,
)
from papa_analysis.model.equations import (
    decision_rate,
    heading_acceleration,
    pass_drive,
    pickup_drive,
    speed_acceleration,
    wrap_angle,
)
from papa_analysis.model.movement import movement_step, simulate_reach
from papa_analysis.model.params import DecisionParams, MovementParams

__all__ = [
    "CRITICAL_ALPHA",
    "DecisionParams",
    "MovementParams",
    "critical_alpha",
    "decision_rate",
    "fixed_points",
    "heading_acceleration",
    "hysteresis_sweep",
    "integrate_decision",
    "movement_step",
    "pass_drive",
    "pickup_drive",
    "potential",
    "simulate_reach",
    "speed_acceleration",
    "switch_points",
    "wrap_angle",
]
