"""The simulated actors: PAPA (fixed, noiseless) and simulated humans (individual, noisy).

PAPA is the model with fixed human-typical parameters and no noise, as in the paper
(section 3.2). A simulated human is the same model with individual body dimensions, gains
and decision thresholds drawn from :class:`HumanPopulation`, plus movement noise, decision
noise and a reaction delay (:class:`NoiseParams`). Every default and its source is in
:data:`SOURCES` and ``docs/simulation.md``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass, field, replace
from typing import Any

import numpy as np

from papa_analysis.errors import InputError
from papa_analysis.inputs import is_finite_number, is_integer
from papa_analysis.model.params import DecisionParams, MovementParams

SOURCES: dict[str, str] = {
    "papa height_m": "assumption: the mean height of the simulated population (1.70 m)",
    "papa arm_length_m": "Winter (2009) segment proportions: shoulder-wrist = 0.332 x height",
    "papa reaction_delay_s, contact_pause_s": (
        "assumption: the human population's means; without them PAPA, reacting at its next "
        "update, wins every close call and the HAI division of labour becomes lopsided, "
        "unlike the paper's (section 4.2.1: 6.7 % and 9.1 % mean differences)"
    ),
    "p_female": "paper, sections 2.1.1 and 4.1.1: 25 of the 40 participants were female",
    "height_female_m": "assumption near US adults aged 20-39 (NHANES 2015-2018): 1.63 +- 0.07 m",
    "height_male_m": "assumption near US adults aged 20-39 (NHANES 2015-2018): 1.76 +- 0.075 m",
    "arm_to_height": "Winter (2009): upper arm 0.186 H + forearm 0.146 H",
    "arm_cv": "assumption: individual proportions vary by about 3 %",
    "waist_to_height": "Winter (2009): hip (greater trochanter) height 0.530 H",
    "waist_cv": "assumption: individual proportions vary by about 2 %",
    "age_years": "paper, sections 2.1.1 and 4.1.1: aged 18 to 28",
    "gain_cv": (
        "calibrated: between-person spread of the movement gains; 10 % made the faster partner "
        "take most discs (HHI pick-up share differences near 21 %, paper 10.9 %)"
    ),
    "v_max_cv": "calibrated with gain_cv: between-person spread of V_max",
    "sigma_s_offset": (
        "calibrated: humans' reaches are on average a little shorter than PAPA's and the pass "
        "rate is convex in sigma_s; +0.07 brings the HHI mean near the paper's 24.4 %"
    ),
    "sigma_s_sd": "assumption: per-participant pass rates spread like the paper's (SD 18 %)",
    "delta_s_cv": "assumption: between-person spread of the pass-decision gain, 20 %",
    "pickup_height_exponent": (
        "calibrated: simulated humans judge a disc's distance in arm lengths only (gamma = 0 "
        "in delta_p = (h / h_ref) ** gamma). With the model's gamma = 1 and arms proportional "
        "to height, body size cancels from equation (6) and the pick-up tree of a simulated "
        "study never uses it, whereas the paper's tree (section 2.2.1) keeps height and arm "
        "length; gamma = 0 keeps the HHI division of labour near its gamma = 1 value"
    ),
    "reaction_delay_s": "assumption: choice-reaction times of young adults, about 0.35 s",
    "contact_pause_s": (
        "assumption: the hand pauses on placing a disc (aiming a hand-held sensor at a "
        "virtual target); calibrated with the inter-trial delay to the paper's 10-15 minute "
        "blocks"
    ),
    "drive_noise_sd": (
        "assumption: large enough that two actors who both hold back on a disc equidistant "
        "from them break the tie within about a second, small enough that clear decisions "
        "(|alpha| > 1) never flip"
    ),
    "drive_noise_tau_s": "assumption: perception drifts on the time scale of a movement",
    "urgency_per_s": (
        "assumption: an urgency signal (Cisek, Puskas & El-Murr 2009) so a human whose "
        "partner also holds back picks the disc up within a few seconds; PAPA has none"
    ),
    "heading_diffusion": "assumption: gives curved, individually variable paths",
    "heading_start_sd_rad": "assumption: initial aiming error of a movement",
    "vmax_cv": "assumption: movement-to-movement variability of peak speed, 8 %",
    "reaction_delay_sd_s": "assumption: trial-to-trial spread of reaction times",
    "rest_aim_sd_m": "assumption: the hand returns near, not exactly to, its rest position",
    "pass_scatter_m": (
        "assumption: most participants released passes in a single location (paper, section "
        "3.2; k = 1 for most pairs, section 2.2.1), scattered by about 2 cm"
    ),
    "grasp_pause_s": "assumption: the disc attaches on contact (paper, 2.1.3); a brief stop",
    "pass_offset_sd_m": (
        "assumption: both members of a pair released near the same point when passing from "
        "the same side (one cluster per pair and side, paper 2.2.1)"
    ),
}


def _check(owner: str, checks: dict[str, tuple[Any, bool, str]]) -> None:
    """Raise one InputError listing every ``name: (value, ok, expected)`` that is not ok."""
    problems = [
        f"{name} must be {expected}, got {value!r}"
        for name, (value, ok, expected) in checks.items()
        if not ok
    ]
    if problems:
        raise InputError(f"{owner}: " + "; ".join(problems))


@dataclass(frozen=True)
class NoiseParams:
    """Noise of a simulated human (all zero for PAPA).

    Attributes
    ----------
    drive_noise_sd : float
        Stationary SD of the noise added to the drive ``alpha`` of the active decision (a
        noisy perception of the reach-normalised distances).
    drive_noise_tau_s : float
        Correlation time of that noise (an Ornstein-Uhlenbeck process), s.
    heading_diffusion : float
        Diffusion of the heading rate, rad/s per sqrt(s).
    heading_start_sd_rad : float
        SD of the aiming error of the heading when a movement starts from standstill, rad.
    vmax_cv : float
        Coefficient of variation of ``V_max`` from one movement to the next (log-normal).
    rest_aim_sd_m : float
        SD of each coordinate of where the hand returns to around its rest position, m.
    reaction_delay_sd_s : float
        SD of the reaction delay from one event to the next, s.
    urgency_per_s : float
        Growth rate of the urgency subtracted from the pick-up drive while a disc lies
        untouched, 1/s.
    pass_scatter_m : float
        SD of each coordinate of a human's release point around that human's preferred pass
        point, m. Zero (PAPA) means every pass draws a point uniformly from the pass set.

    Examples
    --------
    >>> NoiseParams().drive_noise_sd
    0.0
    """

    drive_noise_sd: float = 0.0
    drive_noise_tau_s: float = 0.5
    heading_diffusion: float = 0.0
    heading_start_sd_rad: float = 0.0
    vmax_cv: float = 0.0
    rest_aim_sd_m: float = 0.0
    reaction_delay_sd_s: float = 0.0
    urgency_per_s: float = 0.0
    pass_scatter_m: float = 0.0

    def __post_init__(self) -> None:
        checks = {
            k: (v, is_finite_number(v) and v >= 0, "a finite number >= 0")
            for k, v in asdict(self).items()
        }
        tau = self.drive_noise_tau_s
        checks["drive_noise_tau_s"] = (
            tau,
            is_finite_number(tau) and tau > 0,
            "a finite number > 0",
        )
        _check("NoiseParams", checks)


@dataclass(frozen=True)
class ActorParams:
    """Everything that defines one simulated actor.

    Attributes
    ----------
    kind : {"human", "agent"}
        As in the participants table.
    height_m, arm_length_m, waist_height_m : float
        Body dimensions (m); the arm length is the reach ``R`` of equations (4) and (6).
    movement : MovementParams
        Gains of equations (1) and (2).
    decision : DecisionParams
        Parameters of equations (3)-(6).
    noise : NoiseParams
        Movement and decision noise.
    reaction_delay_s : float
        Mean delay between a task event (disc appears, is picked up or released by the
        coactor) and the actor's response, s.
    contact_pause_s : float
        Pause of the hand after it places a disc at its target, s.
    grasp_pause_s : float
        Pause of the hand when it picks a disc up (the disc attaches on contact), s.
    pass_offset_m : tuple of float
        This actor's preferred pass point relative to the centre of the pass set, m; used
        when ``noise.pass_scatter_m > 0``.
    sex : {"F", "M"} or None
    age : int or None

    Examples
    --------
    >>> papa_actor().reach_m
    0.5644
    """

    kind: str
    height_m: float
    arm_length_m: float
    waist_height_m: float
    movement: MovementParams = field(default_factory=MovementParams)
    decision: DecisionParams = field(default_factory=DecisionParams)
    noise: NoiseParams = field(default_factory=NoiseParams)
    reaction_delay_s: float = 0.0
    contact_pause_s: float = 0.0
    grasp_pause_s: float = 0.0
    pass_offset_m: tuple[float, float] = (0.0, 0.0)
    sex: str | None = None
    age: int | None = None

    def __post_init__(self) -> None:
        _check(
            "ActorParams",
            {
                "kind": (self.kind, self.kind in ("human", "agent"), "'human' or 'agent'"),
                "height_m": (
                    self.height_m,
                    is_finite_number(self.height_m) and 0.5 <= self.height_m <= 2.5,
                    "in [0.5, 2.5] m",
                ),
                "arm_length_m": (
                    self.arm_length_m,
                    is_finite_number(self.arm_length_m) and 0.3 <= self.arm_length_m <= 1.2,
                    "in [0.3, 1.2] m",
                ),
                "waist_height_m": (
                    self.waist_height_m,
                    is_finite_number(self.waist_height_m) and 0.3 <= self.waist_height_m <= 1.5,
                    "in [0.3, 1.5] m",
                ),
                "reaction_delay_s": (
                    self.reaction_delay_s,
                    is_finite_number(self.reaction_delay_s) and self.reaction_delay_s >= 0,
                    "a finite number >= 0",
                ),
                "contact_pause_s": (
                    self.contact_pause_s,
                    is_finite_number(self.contact_pause_s) and self.contact_pause_s >= 0,
                    "a finite number >= 0",
                ),
                "grasp_pause_s": (
                    self.grasp_pause_s,
                    is_finite_number(self.grasp_pause_s) and self.grasp_pause_s >= 0,
                    "a finite number >= 0",
                ),
                "pass_offset_m": (
                    self.pass_offset_m,
                    len(self.pass_offset_m) == 2
                    and all(is_finite_number(v) for v in self.pass_offset_m),
                    "two finite numbers (dx, dy)",
                ),
                "sex": (self.sex, self.sex in (None, "F", "M"), "None, 'F' or 'M'"),
            },
        )

    @property
    def reach_m(self) -> float:
        """The reach ``R`` of equations (4) and (6): the arm length (m)."""
        return self.arm_length_m

    @property
    def pickup_delta(self) -> float:
        """The height scaling ``delta_p`` of equation (6)."""
        return self.decision.pickup_delta(self.height_m)

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (for a dataset's provenance)."""
        return asdict(self)


def papa_actor(
    movement: MovementParams | None = None, decision: DecisionParams | None = None
) -> ActorParams:
    """PAPA: the model with fixed human-typical parameters and no noise.

    Parameters
    ----------
    movement, decision : optional
        Gains; defaults :class:`MovementParams` and :class:`DecisionParams`.

    Returns
    -------
    ActorParams
        Height 1.70 m, arm length 0.332 x 1.70 m, waist 0.530 x 1.70 m, no noise, and the
        simulated humans' mean reaction delay (0.35 s), placement pause (0.55 s) and grasp
        pause (0.05 s), so that neither partner has a systematic head start.

    Examples
    --------
    >>> papa_actor().kind
    'agent'
    """
    height = 1.70
    return ActorParams(
        kind="agent",
        height_m=height,
        arm_length_m=round(0.332 * height, 4),
        waist_height_m=round(0.530 * height, 4),
        movement=MovementParams() if movement is None else movement,
        decision=DecisionParams() if decision is None else decision,
        reaction_delay_s=0.35,
        contact_pause_s=0.55,
        grasp_pause_s=0.05,
    )


@dataclass(frozen=True)
class HumanPopulation:
    """Distributions from which simulated humans are drawn (see :data:`SOURCES`).

    Each human is PAPA's model with individual body dimensions and gains scattered around
    PAPA's values: multiplicative parameters are log-normal with the given coefficient of
    variation (mean preserved), additive ones normal.

    Attributes
    ----------
    p_female : float
        Probability that a participant is female.
    height_female_m, height_male_m : tuple of float
        Mean and SD of standing height (m).
    arm_to_height, arm_cv : float
        Arm length = ``arm_to_height`` x height x log-normal(CV ``arm_cv``).
    waist_to_height, waist_cv : float
        Waist height likewise.
    age_years : tuple of int
        Inclusive range of ages (uniform).
    v_max_cv, gain_cv : float
        Between-person CV of ``V_max`` and of ``k_v, b_v, k_g, b_g``.
    sigma_s_offset, sigma_s_sd : float
        Mean offset and between-person SD of a human's ``sigma_s`` relative to PAPA's.
    delta_s_cv : float
        Between-person CV of ``delta_s``.
    pickup_height_exponent : float
        Every human's ``gamma`` of the pick-up scaling ``delta_p = (h / h_ref) ** gamma``
        (PAPA keeps its own, 1 by default: the model's reading of equation 6).
    reaction_delay_s : tuple of float
        Mean and between-person SD of the individual mean reaction delay (s).
    contact_pause_s, grasp_pause_s : float
        Pause after a placement and at a pick-up (s).
    pass_offset_sd_m : float
        Between-person SD of each coordinate of the preferred pass point around the centre
        of the pass set (m).
    noise : NoiseParams
        Within-person noise.

    Examples
    --------
    >>> human = HumanPopulation().draw(np.random.default_rng(0), papa_actor())
    >>> human.kind
    'human'
    """

    p_female: float = 0.625
    height_female_m: tuple[float, float] = (1.63, 0.07)
    height_male_m: tuple[float, float] = (1.76, 0.075)
    arm_to_height: float = 0.332
    arm_cv: float = 0.03
    waist_to_height: float = 0.530
    waist_cv: float = 0.02
    age_years: tuple[int, int] = (18, 28)
    v_max_cv: float = 0.05
    gain_cv: float = 0.05
    sigma_s_offset: float = 0.07
    sigma_s_sd: float = 0.04
    delta_s_cv: float = 0.20
    pickup_height_exponent: float = 0.0
    reaction_delay_s: tuple[float, float] = (0.35, 0.05)
    contact_pause_s: float = 0.55
    grasp_pause_s: float = 0.05
    pass_offset_sd_m: float = 0.015
    noise: NoiseParams = field(
        default_factory=lambda: NoiseParams(
            drive_noise_sd=0.25,
            drive_noise_tau_s=0.5,
            heading_diffusion=3.0,
            heading_start_sd_rad=0.10,
            vmax_cv=0.08,
            rest_aim_sd_m=0.015,
            reaction_delay_sd_s=0.05,
            urgency_per_s=0.3,
            pass_scatter_m=0.02,
        )
    )

    def __post_init__(self) -> None:
        nonneg = {
            name: getattr(self, name)
            for name in ("arm_cv", "waist_cv", "v_max_cv", "gain_cv", "sigma_s_sd", "delta_s_cv")
        }
        checks: dict[str, tuple[Any, bool, str]] = {
            name: (v, is_finite_number(v) and v >= 0, "a finite number >= 0")
            for name, v in nonneg.items()
        }
        checks["p_female"] = (
            self.p_female,
            is_finite_number(self.p_female) and 0 <= self.p_female <= 1,
            "a probability in [0, 1]",
        )
        for name in (
            "arm_to_height",
            "waist_to_height",
            "contact_pause_s",
            "grasp_pause_s",
            "pass_offset_sd_m",
        ):
            value = getattr(self, name)
            checks[name] = (value, is_finite_number(value) and value >= 0, "a finite number >= 0")
        for name in ("height_female_m", "height_male_m", "reaction_delay_s"):
            mean, sd = getattr(self, name)
            ok = is_finite_number(mean) and mean > 0 and is_finite_number(sd) and sd >= 0
            checks[name] = ((mean, sd), ok, "(mean > 0, sd >= 0)")
        gamma = self.pickup_height_exponent
        checks["pickup_height_exponent"] = (gamma, is_finite_number(gamma), "a finite number")
        low, high = self.age_years
        ok = is_integer(low) and is_integer(high) and 0 <= low <= high
        checks["age_years"] = ((low, high), ok, "(low, high) integers with 0 <= low <= high")
        _check("HumanPopulation", checks)

    def draw(
        self, rng: np.random.Generator, papa: ActorParams, *, sigma_s_shift: float = 0.0
    ) -> ActorParams:
        """Draw one simulated human around PAPA's parameters.

        Parameters
        ----------
        rng : numpy.random.Generator
            Random stream.
        papa : ActorParams
            The central parameter values (PAPA's).
        sigma_s_shift : float
            Added to the human's ``sigma_s`` (a condition effect: negative = passes more).

        Returns
        -------
        ActorParams
            A human with individual dimensions, gains, thresholds and noise.
        """
        female = bool(rng.random() < self.p_female)
        mean, sd = self.height_female_m if female else self.height_male_m
        height = float(np.clip(rng.normal(mean, sd), 1.40, 2.10))
        m, d = papa.movement, papa.decision
        movement = replace(
            m,
            v_max_mps=m.v_max_mps * _lognormal(rng, self.v_max_cv),
            k_v=m.k_v * _lognormal(rng, self.gain_cv),
            b_v=m.b_v * _lognormal(rng, self.gain_cv),
            k_g=m.k_g * _lognormal(rng, self.gain_cv),
            b_g=m.b_g * _lognormal(rng, self.gain_cv),
        )
        decision = replace(
            d,
            sigma_s=max(
                0.05,
                d.sigma_s + self.sigma_s_offset + sigma_s_shift + rng.normal(0.0, self.sigma_s_sd),
            ),
            delta_s=d.delta_s * _lognormal(rng, self.delta_s_cv),
            pickup_height_exponent=self.pickup_height_exponent,
        )
        rt_mean, rt_sd = self.reaction_delay_s
        return ActorParams(
            kind="human",
            height_m=round(height, 4),
            arm_length_m=round(self.arm_to_height * height * _lognormal(rng, self.arm_cv), 4),
            waist_height_m=round(self.waist_to_height * height * _lognormal(rng, self.waist_cv), 4),
            movement=movement,
            decision=decision,
            noise=self.noise,
            reaction_delay_s=max(0.1, float(rng.normal(rt_mean, rt_sd))),
            contact_pause_s=self.contact_pause_s,
            grasp_pause_s=self.grasp_pause_s,
            pass_offset_m=(
                float(rng.normal(0.0, self.pass_offset_sd_m)),
                float(rng.normal(0.0, self.pass_offset_sd_m)),
            ),
            sex="F" if female else "M",
            age=int(rng.integers(self.age_years[0], self.age_years[1] + 1)),
        )

    def to_dict(self) -> dict[str, Any]:
        """JSON-ready dictionary (for a dataset's provenance)."""
        return asdict(self)


def _lognormal(rng: np.random.Generator, cv: float) -> float:
    """A mean-one log-normal factor with coefficient of variation ``cv``."""
    if cv == 0:
        return 1.0
    s2 = math.log1p(cv * cv)
    return float(math.exp(rng.normal(-s2 / 2.0, math.sqrt(s2))))
