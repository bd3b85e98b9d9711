"""Parameters of the PAPA model (movement, equations 1-2; action selection, equations 3-6).

Every parameter has a unit and a source in :data:`SOURCES`. The movement defaults start
from the design notes' calibration point (Fajen & Warren's heading gains, a speed controller
that gives a bell-shaped profile) and are tuned on simulated tables as described in
``docs/simulation.md``; the decision defaults are the paper's where it gives a value
(sigma = 2.8, 100 Euler steps of 0.01) and calibrated assumptions otherwise.
"""

from __future__ import annotations

from dataclasses import asdict, dataclass
from typing import Any

from papa_analysis.errors import InputError
from papa_analysis.inputs import is_finite_number, is_integer

SOURCES: dict[str, str] = {
    "v_max_mps": (
        "calibrated on simulated tables (docs/simulation.md) from the design notes' starting "
        "point of about 3 m/s"
    ),
    "k_v": (
        "calibrated from the design notes' 40 1/s^2 so that speed peaks at about 57 % of a "
        "movement, as the paper reports (section 2.2.2)"
    ),
    "b_v": "calibrated from the design notes' 10 1/s (see k_v)",
    "k_g": (
        "calibrated: Fajen & Warren's (2003) 7.5 1/s^2 is a walker's heading; a hand moving "
        "at 1 m/s turns so slowly with it that a goal switch sends it off the table"
    ),
    "b_g": "calibrated with k_g (Fajen & Warren: 3.25 1/s); damping ratio about 0.7",
    "c1": "Fajen & Warren (2003) distance decay of the heading stiffness, via the design notes",
    "c2": "Fajen & Warren (2003) constant offset of the heading stiffness, via the design notes",
    "arrival_tolerance_m": "design notes section 5 (2 cm arrival tolerance)",
    "n_steps": "paper, section 3.2 (100 Euler iterations per update)",
    "step": "paper, section 3.2 (time step 0.01)",
    "sigma_pickup": "paper, section 3.1 (sigma = 2.8 in equation 6)",
    "sigma_s": (
        "calibrated: from a rest position the farthest target (d/R = 1.59 for PAPA) is always "
        "passed, the next (1.42) is bistable and the others (<= 1.30) are carried; PAPA then "
        "passes about 25 % (paper, section 4.2.1: 28.0 % and 35.7 %)"
    ),
    "delta_s": (
        "assumption: makes |alpha_s| exceed the critical value for clearly near or far "
        "targets while the middle ones stay bistable (hysteresis)"
    ),
    "choice_slope": "assumption: a choice probability of 0.99 at |x| = 0.92 (per-trial mode only)",
    "height_ref_m": (
        "assumption: 1.70 m, the mean height of the simulated population and PAPA's height, "
        "so PAPA's delta_p is 1"
    ),
    "pickup_height_exponent": (
        "our reading of 'scaled by each actor's height' (paper, section 3.1): delta_p = "
        "(height / height_ref_m) ** gamma with gamma = 1, delta proportional to height"
    ),
}


def _check_positive(
    owner: str, values: dict[str, float], *, allow_zero: tuple[str, ...] = ()
) -> None:
    problems = []
    for name, value in values.items():
        ok = is_finite_number(value)
        if ok and (value > 0 or (name in allow_zero and value == 0)):
            continue
        expected = "a finite number >= 0" if name in allow_zero else "a finite number > 0"
        problems.append(f"{name} must be {expected}, got {value!r}")
    if problems:
        raise InputError(f"{owner}: " + "; ".join(problems))


@dataclass(frozen=True)
class MovementParams:
    """Gains of the hand-movement dynamics, equations (1) and (2).

    Attributes
    ----------
    v_max_mps : float
        ``V_max`` of equation (2), m/s: the speed approached far from the goal.
    k_v : float
        Stiffness of the speed dynamics, 1/s^2.
    b_v : float
        Damping of the speed dynamics, 1/s.
    k_g : float
        Heading stiffness of equation (1), 1/s^2.
    b_g : float
        Heading damping of equation (1), 1/s.
    c1 : float
        Distance decay of the heading stiffness, 1/m.
    c2 : float
        Constant offset of the heading stiffness (dimensionless).
    arrival_tolerance_m : float
        A goal counts as reached when the hand is closer than this, m.

    Examples
    --------
    >>> MovementParams().c1
    0.4
    >>> MovementParams(v_max_mps=-1)
    Traceback (most recent call last):
    ...
    papa_analysis.errors.InputError: MovementParams: v_max_mps must be a finite number > 0, got -1
    """

    v_max_mps: float = 2.8
    k_v: float = 35.0
    b_v: float = 12.0
    k_g: float = 60.0
    b_g: float = 12.0
    c1: float = 0.4
    c2: float = 0.4
    arrival_tolerance_m: float = 0.02

    def __post_init__(self) -> None:
        _check_positive("MovementParams", asdict(self), allow_zero=("c1", "c2"))

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary of the parameters."""
        return asdict(self)


@dataclass(frozen=True)
class DecisionParams:
    """Parameters of the action-selection dynamics, equations (3)-(6).

    Attributes
    ----------
    n_steps : int
        Euler steps of ``x' = -alpha + x - x^3`` per model update.
    step : float
        Euler step size (dimensionless decision time).
    sigma_pickup : float
        ``sigma`` of equation (6).
    sigma_s : float
        ``sigma_s`` of equation (4): the reach-normalised rest-to-target distance beyond
        which the holder passes.
    delta_s : float
        ``delta_s`` of equation (4): gain of the pass drive.
    height_ref_m : float
        Reference height of the pick-up scaling ``delta_p`` (m).
    pickup_height_exponent : float
        ``gamma`` of the pick-up scaling ``delta_p = (height / height_ref_m) ** gamma``: 1
        (the paper's reading) makes ``delta_p`` proportional to height; 0 removes the
        height scaling, leaving distance in units of reach. Any finite number.
    choice_slope : float
        ``kappa``: in the simulator's per-trial decision mode a choice is drawn with
        probability ``1 / (1 + exp(-kappa x))`` of the integrated state ``x`` (the likelihood
        of :mod:`papa_analysis.fit`); unused by the continuous agent.

    Examples
    --------
    >>> DecisionParams().sigma_pickup
    2.8
    """

    n_steps: int = 100
    step: float = 0.01
    sigma_pickup: float = 2.8
    sigma_s: float = 1.42
    delta_s: float = 4.0
    height_ref_m: float = 1.70
    pickup_height_exponent: float = 1.0
    choice_slope: float = 5.0

    def __post_init__(self) -> None:
        if not is_integer(self.n_steps):
            raise InputError(f"DecisionParams: n_steps must be an integer, got {self.n_steps!r}")
        gamma = self.pickup_height_exponent
        if not is_finite_number(gamma):
            raise InputError(
                f"DecisionParams: pickup_height_exponent must be a finite number, got {gamma!r}"
            )
        scales = asdict(self)
        del scales["pickup_height_exponent"]
        _check_positive("DecisionParams", scales)

    def pickup_delta(self, height_m: Any) -> Any:
        """The height scaling ``delta_p`` of equation (6) for actors of ``height_m``.

        Examples
        --------
        >>> DecisionParams().pickup_delta(1.87)
        1.1
        >>> DecisionParams(pickup_height_exponent=0).pickup_delta(1.87)
        1.0
        """
        return (height_m / self.height_ref_m) ** self.pickup_height_exponent

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary of the parameters."""
        return asdict(self)
