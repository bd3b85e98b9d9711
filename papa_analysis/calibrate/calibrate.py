"""Calibrate the model to a study's people: every participant's twin, as an actors file.

:func:`calibrate` combines the two estimators of :mod:`papa_analysis.fit`:

- per participant, :func:`~papa_analysis.fit.fit_movement`: the movement gains of
  equations (1)-(2) (``MovementParams``), the mean reaction delay and the movement noise
  (``heading_diffusion``, ``vmax_cv``, ``heading_start_sd_rad``, ``reaction_delay_sd_s``,
  ``rest_aim_sd_m``) from the participant's frames;
- pooled over the HHI pairs, the agent-scale decision fits
  (:func:`~papa_analysis.fit.fit_agent_scale`, indirect inference on simulated studies of
  the data's design): ``sigma`` of the pick-up (equation 6), ``sigma_s`` and ``delta_s``
  of the pass (equation 4), every human's values;
- per condition, a shift of ``sigma_s`` (HAI-informed humans pass more): the difference
  between the trial-level pooled ``sigma_s`` of the condition's human holders and that of
  the HHI holders (the trial-level ``sigma_s`` is nearly unbiased, ``docs/fitting.md``),
  added to the agent-scale ``sigma_s`` of that condition's humans.

- per participant who passed at least :data:`MIN_PASSES` times, the preferred pass point
  (``pass_offset_m``): their mean release position minus the mean release position, from
  the same side, of one twin study with every offset 0 (which removes where the hand
  stops short of its goal).

What the data do not determine is the simulator's population centre
(:class:`~papa_analysis.simulate.HumanPopulation`): the drive noise, urgency, pass
scatter, pauses and ``pickup_height_exponent`` (0, the simulated humans' reading of the
distances, which the pick-up calibration assumes). Agents are PAPA
(:attr:`StudyConfig.papa`) with their recorded body. Bodies (height, arm length, waist
height), sex and age are the participants table's.
"""

from __future__ import annotations

import warnings
from dataclasses import fields, replace
from typing import Any

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.fit import FitWarning, fit_movement
from papa_analysis.inputs import RandomState, check_integer, require_dataset
from papa_analysis.parallel import spawn_seeds
from papa_analysis.simulate import Actors, StudyConfig, study_design
from papa_analysis.simulate.actors import ActorParams, NoiseParams

#: fit_movement's parameters that are fields of MovementParams, and of NoiseParams.
_MOVEMENT = ("v_max_mps", "k_v", "b_v", "k_g", "b_g", "c1", "c2")
_NOISE = ("heading_diffusion", "vmax_cv", "heading_start_sd_rad", "reaction_delay_sd_s")
_NOISE += ("rest_aim_sd_m",)
#: The agent-scale parameters, and the DecisionParams field each sets.
_DECISION_FIELDS = {"sigma": "sigma_pickup", "sigma_s": "sigma_s", "delta_s": "delta_s"}


def calibrate(
    dataset: Any,
    *,
    config: StudyConfig | None = None,
    calibration_studies: int = 3,
    decisions: bool = True,
    random_state: RandomState = 0,
    jobs: int | None = 1,
    executor: Any = None,
    progress: bool = False,
) -> Actors:
    """Every participant's fitted parameters (their digital twin) and their population.

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study, with its frames.
    config : StudyConfig, optional
        The simulator: PAPA (the agents' parameters and the decision parameters' centre),
        the population (what the data do not determine) and the protocol of the decision
        calibration's simulated studies (default :class:`StudyConfig`).
    calibration_studies : int
        Simulated studies per grid point of each agent-scale calibration (>= 2).
    decisions : bool
        Fit the decision parameters (default); False keeps the population centre's (PAPA's
        ``sigma``, ``sigma_s`` plus the population's offset, ``delta_s``), e.g. to
        calibrate the movements alone quickly.
    random_state : int, numpy.random.Generator, SeedSequence or None, default 0
        Seed of the decision calibrations' simulated studies and of the twin study the
        pass offsets are measured against.
    jobs, executor, progress : optional
        As :func:`papa_analysis.parallel.parallel_map`, over participants (movements) and
        simulated studies (decisions).

    Returns
    -------
    Actors
        Every participant of ``dataset`` by id, ``source`` the dataset's name; write it with
        :func:`~papa_analysis.simulate.write_actors`.

    Warns
    -----
    FitWarning
        When a value could not be fitted and a fallback is used: a movement parameter with
        too few movements (the mean of the participants fitted), a decision fit that is not
        identifiable (the population centre) or lands outside its calibration grid (the
        nearest grid bound), a condition without enough passes (no shift).

    Raises
    ------
    InputError
        For invalid arguments.

    Examples
    --------
    >>> from papa_analysis.simulate import Protocol, simulate_study
    >>> cfg = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=60))
    >>> study = simulate_study(n_hhi=1, n_deception=0, n_informed=0, random_state=1, config=cfg)
    >>> actors = calibrate(study, config=cfg, decisions=False)
    >>> sorted(actors.participants), actors.source
    (['hhi01-p1', 'hhi01-p2'], 'simulated-study')
    """
    require_dataset(dataset, "calibrate: dataset")
    config = StudyConfig() if config is None else config
    if not isinstance(config, StudyConfig):
        raise InputError(f"calibrate: config must be a StudyConfig, got {type(config).__name__}")
    calibration_studies = check_integer(
        calibration_studies, "calibrate: calibration_studies", minimum=2
    )
    if not isinstance(decisions, bool):
        raise InputError(f"calibrate: decisions must be True or False, got {decisions!r}")
    people = dataset.participants.astype({"participant_id": str, "kind": str})
    humans = people.loc[people["kind"] == "human", "participant_id"].tolist()
    pickup_seed, pass_seed, offset_seed = spawn_seeds(random_state, 3)
    with warnings.catch_warnings():
        # fit_movement names who it left out; calibrate says what it used instead
        warnings.simplefilter("ignore")
        movement = (
            fit_movement(
                dataset,
                participants=humans,
                n_boot=0,
                jobs=jobs,
                executor=executor,
                progress=progress,
            )
            if humans
            else pd.DataFrame(columns=["participant_id", "parameter", "estimate"])
        )
    values = movement.pivot(index="participant_id", columns="parameter", values="estimate")
    values = _fill_missing(values, humans, config)
    centre = _decision_centre(config)
    shifts: dict[str, float] = {}
    if decisions and humans:
        centre.update(
            _agent_scale(dataset, config, calibration_studies, pickup_seed, pass_seed, jobs,
                         executor, progress)
        )  # fmt: skip
        shifts = _condition_shifts(dataset)
    condition = _conditions(dataset)
    twins: dict[str, ActorParams] = {}
    for row in people.itertuples(index=False):
        pid = row.participant_id
        body = _body(row, config)
        if row.kind != "human":
            twins[pid] = replace(config.papa, kind=str(row.kind), **body)
            continue
        decision = {**centre, "sigma_s": centre["sigma_s"] + shifts.get(condition.get(pid), 0.0)}
        twins[pid] = _human(values.loc[pid], decision, body, config)
    offsets = _pass_offsets(dataset, Actors.of(twins), config, offset_seed, jobs, executor)
    twins = {
        pid: replace(a, pass_offset_m=offsets.get(pid, (0.0, 0.0))) for pid, a in twins.items()
    }
    return Actors.of(twins, source=dataset.meta.name)


def population_twins(dataset: Any, *, config: StudyConfig | None = None) -> Actors:
    """The uncalibrated baseline: every human the population centre, with their own body.

    What the simulator assumes of a person before calibration: PAPA's movement gains, the
    population's noise, mean reaction delay and decision parameters (PAPA's plus the
    population's ``sigma_s`` offset, no condition shift), no pass offset; agents are PAPA.
    Set against :func:`calibrate` in the report's model check (before and after).

    Parameters
    ----------
    dataset : papa_analysis.io.Dataset
        The study (its participants table).
    config : StudyConfig, optional
        PAPA and the population (default :class:`StudyConfig`).

    Returns
    -------
    Actors

    Examples
    --------
    >>> from papa_analysis.io import load_dataset
    >>> base = population_twins(load_dataset("tests/data/example-dataset", frames=False))
    >>> base.participants["P01"].movement == StudyConfig().papa.movement
    True
    """
    require_dataset(dataset, "population_twins: dataset")
    config = StudyConfig() if config is None else config
    if not isinstance(config, StudyConfig):
        raise InputError(
            f"population_twins: config must be a StudyConfig, got {type(config).__name__}"
        )
    people = dataset.participants.astype({"participant_id": str, "kind": str})
    centre = pd.Series(_defaults(config))
    twins: dict[str, ActorParams] = {}
    for row in people.itertuples(index=False):
        body = _body(row, config)
        if row.kind != "human":
            twins[row.participant_id] = replace(config.papa, kind=str(row.kind), **body)
        else:
            twins[row.participant_id] = _human(centre, _decision_centre(config), body, config)
    return Actors.of(twins, source=f"{dataset.meta.name} (population centre)")


def _defaults(config: StudyConfig) -> dict[str, float]:
    return {
        **{k: getattr(config.papa.movement, k) for k in _MOVEMENT},
        **{k: getattr(config.population.noise, k) for k in _NOISE},
        "reaction_delay_s": config.population.reaction_delay_s[0],
    }


def _fill_missing(values: pd.DataFrame, humans: list[str], config: StudyConfig) -> pd.DataFrame:
    """Every human and movement parameter: a gap gets the mean of those fitted."""
    default = _defaults(config)
    values = values.reindex(index=humans, columns=list(default))
    gaps: list[str] = []
    for name, fallback in default.items():
        column = values[name]
        missing = column.isna()
        if missing.any():
            fitted = column.notna().any()
            values.loc[missing, name] = float(column.mean()) if fitted else float(fallback)
            who = column.index[missing].tolist()
            names = ", ".join(who[:10]) + (f" and {len(who) - 10} more" if len(who) > 10 else "")
            source = "the mean of the participants fitted" if fitted else "the population centre"
            gaps.append(f"{name} of {names} is {source}")
    if gaps:
        warnings.warn(
            "calibrate: too few usable movements to fit every value: " + "; ".join(gaps),
            FitWarning,
            stacklevel=3,
        )
    return values


def _decision_centre(config: StudyConfig) -> dict[str, float]:
    d, pop = config.papa.decision, config.population
    return {
        "sigma": d.sigma_pickup,
        "sigma_s": d.sigma_s + pop.sigma_s_offset,
        "delta_s": d.delta_s,
    }


def _agent_scale(
    dataset: Any,
    config: StudyConfig,
    studies: int,
    pickup_seed: Any,
    pass_seed: Any,
    jobs: int | None,
    executor: Any,
    progress: bool,
) -> dict[str, float]:
    """The agent-scale estimates that could be made, clipped to their grids."""
    from papa_analysis.fit import calibrate_agent_scale, fit_agent_scale
    from papa_analysis.simulate.decision_studies import DecisionStudy

    try:
        simulator = DecisionStudy.like(dataset, config)
    except InputError as exc:
        _fallback(f"no decision fit ({exc}); the decision parameters are the population centre")
        return {}
    out: dict[str, float] = {}
    for decision, seed in (("pickup", pickup_seed), ("pass", pass_seed)):
        calibration = calibrate_agent_scale(
            simulator,
            decision=decision,
            n_replicates=studies,
            random_state=seed,
            jobs=jobs,
            executor=executor,
            progress=progress,
        )
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                fit = fit_agent_scale(dataset, calibration)
        except NotIdentifiableError as exc:
            _fallback(f"the {decision} decision is not identifiable ({exc}); population centre")
            continue
        for r in fit.estimates.itertuples():
            value = float(np.clip(r.estimate, r.lower_bound, r.upper_bound))
            if not np.isfinite(r.estimate):
                _fallback(f"the {decision} fit gave no {r.parameter}; population centre")
                continue
            if value != r.estimate:
                _fallback(
                    f"the agent-scale {r.parameter} = {r.estimate:.4g} lies outside its "
                    f"calibration grid [{r.lower_bound:.4g}, {r.upper_bound:.4g}]; the "
                    f"twins use the nearest bound {value:.4g}"
                )
            out[r.parameter] = value
    return out


def _condition_shifts(dataset: Any) -> dict[str, float]:
    """Each condition's trial-level sigma_s of human holders minus that of the HHI ones."""
    from papa_analysis.decisions.datasets import decision_table
    from papa_analysis.fit import fit_pass

    try:
        table = decision_table(dataset, "pass")
    except (InputError, NotIdentifiableError):
        return {}
    holder = np.where(table["holder_side"] == "A", table["kind_A"], table["kind_B"])
    table = table[holder == "human"]
    sigma: dict[str, float] = {}
    for cond in pd.unique(table["condition"].astype(str)):
        rows = table[table["condition"].astype(str) == cond]
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore", FitWarning)
                fit = fit_pass(rows, cv_folds=0)
        except (InputError, NotIdentifiableError):
            continue
        est = fit.estimates.set_index("parameter").loc["sigma_s"]
        if bool(est["identifiable"]) and not bool(est["at_bound"]):
            sigma[cond] = float(est["estimate"])
    if "HHI" not in sigma:
        return {}
    others = sorted(set(pd.unique(table["condition"].astype(str))) - {"HHI"})
    for cond in others:
        if cond not in sigma:
            _fallback(f"no pass fit of {cond}'s humans; their sigma_s is the HHI humans'")
    return {c: s - sigma["HHI"] for c, s in sigma.items() if c != "HHI"}


#: Fewest passes a participant's pass offset is estimated from (else 0, the centre's).
MIN_PASSES: int = 3


def _releases(dataset: Any) -> pd.DataFrame:
    """Every pass's release position, the passer's id and side."""
    trials = dataset.trials
    passed = trials["passed"].astype("boolean").fillna(False).to_numpy(bool)
    rows = trials[passed].astype({"session_id": str})
    rows = rows[np.isfinite(rows["release_x"].astype(float)) & rows["pickup_side"].notna()]
    blocks = dataset.blocks.astype({"session_id": str, "actor_A": str, "actor_B": str})
    rows = rows.merge(blocks[["session_id", "block", "actor_A", "actor_B"]], how="left")
    side = rows["pickup_side"].astype(str).to_numpy()
    return pd.DataFrame(
        {
            "participant_id": np.where(side == "A", rows["actor_A"], rows["actor_B"]),
            "side": side,
            "x": rows["release_x"].to_numpy(float),
            "y": rows["release_y"].to_numpy(float),
        }
    )


def _pass_offsets(
    dataset: Any, actors: Actors, config: StudyConfig, seed: Any, jobs: int | None, executor: Any
) -> dict[str, tuple[float, float]]:
    """Each human's preferred pass point relative to what a twin without one releases at.

    A human's pass goal is the centre of the pass set plus their offset plus scatter; the
    hand releases near, not at, the goal (it stops within the arrival tolerance, along its
    approach). That approach bias is read off one twin study with every offset 0: the
    offset is the participant's mean release position minus the twins' mean release
    position from the same side, averaged over the sides they passed from.
    """
    observed = _releases(dataset)
    humans = [p for p, a in actors.participants.items() if a.kind == "human"]
    observed = observed[observed["participant_id"].isin(humans)]
    counts = observed.groupby("participant_id").size()
    fit = counts.index[counts >= MIN_PASSES].tolist()
    if not fit:
        return {}
    from papa_analysis.simulate import twin_study

    twin = twin_study(
        study_design(dataset), actors, seed, config=config, jobs=jobs, executor=executor
    )
    baseline = _releases(twin).groupby("side")[["x", "y"]].mean()
    out = {}
    for pid in fit:
        mine = observed[(observed["participant_id"] == pid) & observed["side"].isin(baseline.index)]
        if mine.empty:
            continue
        dev = mine[["x", "y"]].to_numpy() - baseline.loc[mine["side"]].to_numpy()
        out[pid] = (float(dev[:, 0].mean()), float(dev[:, 1].mean()))
    return out


def _conditions(dataset: Any) -> dict[str, str]:
    """Each participant's condition (the first session's they appear in)."""
    blocks = study_design(dataset).blocks
    out: dict[str, str] = {}
    for side in ("actor_A", "actor_B"):
        for pid, cond in zip(blocks[side], blocks["condition"], strict=True):
            out.setdefault(str(pid), str(cond))
    return out


def _body(row: Any, config: StudyConfig) -> dict[str, Any]:
    height = float(row.height_m)
    waist = getattr(row, "waist_height_m", np.nan)
    waist = config.population.waist_to_height * height if pd.isna(waist) else float(waist)
    sex = getattr(row, "sex", None)
    age = getattr(row, "age", None)
    return {
        "height_m": height,
        "arm_length_m": float(row.arm_length_m),
        "waist_height_m": waist,
        "sex": None if pd.isna(sex) else str(sex),
        "age": None if pd.isna(age) else int(age),
    }


def _human(
    fitted: pd.Series, decision: dict[str, float], body: dict[str, Any], config: StudyConfig
) -> ActorParams:
    pop, papa = config.population, config.papa
    noise = {f.name for f in fields(NoiseParams)}
    return ActorParams(
        kind="human",
        movement=replace(papa.movement, **{k: float(fitted[k]) for k in _MOVEMENT}),
        decision=replace(
            papa.decision,
            **{_DECISION_FIELDS[k]: float(v) for k, v in decision.items()},
            pickup_height_exponent=pop.pickup_height_exponent,
        ),
        noise=replace(pop.noise, **{k: float(fitted[k]) for k in _NOISE if k in noise}),
        reaction_delay_s=float(fitted["reaction_delay_s"]),
        contact_pause_s=pop.contact_pause_s,
        grasp_pause_s=pop.grasp_pause_s,
        pass_offset_m=(0.0, 0.0),
        **body,
    )


def _fallback(message: str) -> None:
    warnings.warn(f"calibrate: {message}", FitWarning, stacklevel=4)
