"""The likelihood of observed decisions under the decision model (equations 3-6).

For each trial ``t`` of a sequence (a block for the pick-up; one actor's pick-ups within a
block for the pass) the model computes the drive ``alpha_t(theta)`` (equation 6 or 4),
integrates ``x' = -alpha + x - x^3`` for 100 Euler steps of 0.01 from the state the previous
trial left (0 at a sequence's start) exactly as
:func:`papa_analysis.model.sequences.integrate_sequences` does for the prediction,
and gives the observed choice the probability

    P(act_t) = 1 / (1 + exp(-kappa x_t)),

act = "side A picks up" or "the holder passes". The log-likelihood is the sum over scored
trials of ``y_t log P + (1 - y_t) log(1 - P)``; the state is a deterministic function of the
parameters and the covariates, so the trials are independent given it. ``kappa`` (the slope)
is a parameter of its own: it measures how sharply the choice follows the state, while the
drive's parameters set where and how fast the state switches (the cubic's saturation and
hysteresis make the two separable). ``docs/fitting.md`` has the derivation, the gradient and
the parameterisations.

The gradient is exact: the integration returns ``dx_t/dx_{t-1}`` and ``dx_t/dalpha_t``, a
backward (adjoint) pass over each sequence accumulates ``dLL/dalpha_t``, and the chain rule
through ``alpha(theta)`` gives ``dLL/dtheta``. Both the likelihood and the states are
vectorised over parameter candidates (one compiled loop for many ``theta``), which the
multi-start search uses.
"""

from __future__ import annotations

import math
from collections.abc import Callable
from dataclasses import dataclass, replace
from typing import Literal

import numpy as np
import pandas as pd

from papa_analysis.decisions.model_prediction import holder_reach
from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.inputs import check_numbers, require_columns, require_instance
from papa_analysis.jit import njit_cached
from papa_analysis.model.params import DecisionParams
from papa_analysis.model.sequences import (
    PASS,
    PICKUP,
    DecisionKind,
    decision_kind,
    integrate_sequences,
    sequence_order,
)

DeltaMode = Literal["height", "exponent", "per-actor"]
DELTA_MODES: tuple[str, ...] = ("height", "exponent", "per-actor")

#: Bounds of the parameters on the scale the optimiser works on (log for scale parameters).
LOG_SIGMA_BOUNDS: tuple[float, float] = (math.log(0.05), math.log(100.0))
LOG_KAPPA_BOUNDS: tuple[float, float] = (math.log(0.05), math.log(200.0))
GAMMA_BOUNDS: tuple[float, float] = (-10.0, 10.0)
LOG_DELTA_BOUNDS: tuple[float, float] = (math.log(0.1), math.log(10.0))
SIGMA_S_BOUNDS: tuple[float, float] = (0.0, 4.0)
LOG_DELTA_S_BOUNDS: tuple[float, float] = (math.log(0.05), math.log(100.0))
_KAPPA = ("kappa", True, LOG_KAPPA_BOUNDS)

#: Columns of a pick-up decision table that the pick-up likelihood reads.
PICKUP_COLUMNS: tuple[str, ...] = (
    "session_id",
    "block",
    "trial",
    "pickup_side",
    "actor_A",
    "actor_B",
    "hand_disc_distance_A",
    "hand_disc_distance_B",
    "arm_length_A",
    "arm_length_B",
    "height_A",
    "height_B",
)
#: Columns of a pass decision table that the pass likelihood reads.
PASS_COLUMNS: tuple[str, ...] = (
    "session_id",
    "block",
    "trial",
    "holder_id",
    "holder_side",
    "passed",
    "holder_rest_target_distance",
    "arm_length_A",
    "arm_length_B",
)


@dataclass(frozen=True)
class Design:
    """The covariates and choices of one fit, rows in sequence order.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which decision.
    keys : pandas.DataFrame
        ``session_id, block, trial`` of each row (for predictions).
    y : numpy.ndarray
        1 = act (side A picks up / the holder passes), 0 = not, NaN = not scored.
    start : numpy.ndarray of bool
        Sequence starts.
    unit_block, unit_session : numpy.ndarray of int
        Codes of each row's (session, block) and session: the resampling units.
    u_a, u_b : numpy.ndarray
        Pick-up: reach-normalised hand-to-disc distances ``d / R`` of sides A and B.
    h_a, h_b : numpy.ndarray
        Pick-up: heights over the reference height.
    height_exponent : float
        Pick-up: the fixed ``gamma`` of ``delta = (h / h_ref) ** gamma`` where gamma is not
        free (``DecisionParams.pickup_height_exponent``).
    ia, ib : numpy.ndarray of int
        Pick-up: index into ``actors`` of the actors on sides A and B.
    v : numpy.ndarray
        Pass: the holder's rest-to-target distance over its reach, ``d_gs / R_s``.
    actors : tuple of str
        The actors of the rows (pick-up).
    """

    decision: str
    keys: pd.DataFrame
    y: np.ndarray
    start: np.ndarray
    unit_block: np.ndarray
    unit_session: np.ndarray
    u_a: np.ndarray | None = None
    u_b: np.ndarray | None = None
    h_a: np.ndarray | None = None
    h_b: np.ndarray | None = None
    ia: np.ndarray | None = None
    ib: np.ndarray | None = None
    v: np.ndarray | None = None
    actors: tuple[str, ...] = ()
    height_exponent: float = 1.0

    @property
    def n(self) -> int:
        """Number of rows."""
        return len(self.y)

    @property
    def scored(self) -> np.ndarray:
        """Rows with an observed choice and a known drive (the rows the likelihood sums)."""
        known = np.isfinite(self.y)
        for name in drive_of(self.decision).inputs:
            known &= np.isfinite(getattr(self, name))
        return known

    def take(self, rows: np.ndarray, start: np.ndarray | None = None) -> Design:
        """The design restricted to ``rows`` (in that order), with optional new starts."""
        fields = {
            name: getattr(self, name)[rows]
            for name in (
                "y",
                "start",
                "unit_block",
                "unit_session",
                "u_a",
                "u_b",
                "h_a",
                "h_b",
                "ia",
                "ib",
                "v",
            )
            if getattr(self, name) is not None
        }
        if start is not None:
            fields["start"] = start
        return replace(self, keys=self.keys.iloc[rows].reset_index(drop=True), **fields)


def _column(table: pd.DataFrame, name: str, *, positive: bool = False) -> np.ndarray:
    values = pd.to_numeric(table[name], errors="coerce").to_numpy(dtype=float)
    if positive:
        bad = ~(values > 0) | ~np.isfinite(values)
        if bad.any():
            rows = np.flatnonzero(bad)[:5].tolist()
            raise InputError(
                f"table: column {name!r} must be a positive number on every row; rows {rows} "
                f"hold {values[bad][:5].tolist()}"
            )
    return values


def _keyed(t: pd.DataFrame) -> dict[str, object]:
    """The trial keys of a sorted decision table and its block and session unit codes."""
    keys = t[["session_id", "block", "trial"]].copy()
    unit_block, unit_session = _units(keys)
    return {"keys": keys, "unit_block": unit_block, "unit_session": unit_session}


def _units(keys: pd.DataFrame) -> tuple[np.ndarray, np.ndarray]:
    session = pd.factorize(keys["session_id"].astype(str))[0]
    block = pd.factorize(
        pd.MultiIndex.from_arrays([keys["session_id"].astype(str), keys["block"]])
    )[0]
    return block, session


def pickup_design(table: pd.DataFrame, params: DecisionParams | None = None) -> Design:
    """Build the pick-up :class:`Design` from a pick-up decision table.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`papa_analysis.decisions.datasets.pickup_decisions`.
    params : DecisionParams, optional
        Supplies the height scaling ``delta = (height / height_ref) ** gamma``
        (``height_ref_m`` and the fixed ``pickup_height_exponent``).

    Returns
    -------
    Design
        Rows sorted by session, block and trial.

    Raises
    ------
    InputError
        If a column is missing, or a height or arm length is not positive.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"] * 2, "block": [1, 1], "trial": [2, 1],
    ...     "pickup_side": ["A", "B"], "actor_A": ["p", "p"], "actor_B": ["q", "q"],
    ...     "hand_disc_distance_A": [0.3, 0.9], "hand_disc_distance_B": [0.9, 0.3],
    ...     "arm_length_A": [0.6] * 2, "arm_length_B": [0.6] * 2,
    ...     "height_A": [1.7] * 2, "height_B": [1.7] * 2})
    >>> pickup_design(t).y.tolist()
    [0.0, 1.0]
    """
    params = DecisionParams() if params is None else params
    require_columns(table, "table", PICKUP_COLUMNS)
    order, start = sequence_order(table, PICKUP.sequence)
    t = table.iloc[order].reset_index(drop=True)
    y = PICKUP.observed(t[PICKUP.label])
    actors_a = t["actor_A"].astype(str).to_numpy()
    actors_b = t["actor_B"].astype(str).to_numpy()
    actors = tuple(sorted(set(actors_a) | set(actors_b)))
    index = {a: i for i, a in enumerate(actors)}
    return Design(
        decision="pickup",
        y=y,
        start=start,
        **_keyed(t),
        u_a=_column(t, "hand_disc_distance_A") / _column(t, "arm_length_A", positive=True),
        u_b=_column(t, "hand_disc_distance_B") / _column(t, "arm_length_B", positive=True),
        h_a=_column(t, "height_A", positive=True) / params.height_ref_m,
        h_b=_column(t, "height_B", positive=True) / params.height_ref_m,
        ia=np.array([index[a] for a in actors_a], dtype=np.int64),
        ib=np.array([index[a] for a in actors_b], dtype=np.int64),
        actors=actors,
        height_exponent=params.pickup_height_exponent,
    )


def pass_design(table: pd.DataFrame, params: DecisionParams | None = None) -> Design:
    """Build the pass :class:`Design` from a pass decision table.

    Parameters
    ----------
    table : pandas.DataFrame
        From :func:`papa_analysis.decisions.datasets.pass_decisions`.
    params : DecisionParams, optional
        Unused (the pass drive has no height scaling); accepted so that both designs are
        built alike (:func:`decision_design`).

    Returns
    -------
    Design
        Rows sorted by session, block, holder and trial.

    Raises
    ------
    InputError
        If a column is missing or an arm length is not positive.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"] * 2, "block": [1, 1], "trial": [1, 2],
    ...     "holder_id": ["p", "p"], "holder_side": ["A", "A"], "passed": [True, False],
    ...     "holder_rest_target_distance": [0.9, 0.5], "arm_length_A": [0.5, 0.5],
    ...     "arm_length_B": [0.6, 0.6]})
    >>> pass_design(t).v.tolist()
    [1.8, 1.0]
    """
    require_columns(table, "table", PASS_COLUMNS)
    order, start = sequence_order(table, PASS.sequence)
    t = table.iloc[order].reset_index(drop=True)
    _column(t, "arm_length_A", positive=True)
    _column(t, "arm_length_B", positive=True)
    y = PASS.observed(t[PASS.label])
    return Design(
        decision="pass",
        y=y,
        start=start,
        **_keyed(t),
        v=_column(t, "holder_rest_target_distance") / holder_reach(t),
        actors=tuple(sorted(set(t["holder_id"].astype(str)))),
    )


@dataclass(frozen=True)
class Parameterisation:
    """How the free parameters ``theta`` map to the drives of a :class:`Design`.

    ``theta`` is on the optimiser's scale: logarithms of the scale parameters (sigma,
    kappa, delta, delta_s), the height exponent gamma and sigma_s as they are. The last
    entry is always ``log kappa``.

    Attributes
    ----------
    decision : {"pickup", "pass"}
        Which drive (equation 6 or 4).
    delta : {"height", "exponent", "per-actor"} or None
        Pick-up only: ``delta = (h / h_ref) ** gamma`` with the design's fixed gamma
        (1: ``h / h_ref``); the same with gamma free; or one free ``delta`` per actor, the
        reference actor's fixed at its height scaling.
    names : tuple of str
        Natural-scale names of the entries of ``theta``.
    log_scale : tuple of bool
        Whether each entry is a logarithm.
    bounds : tuple of (float, float)
        Bounds of each entry.
    free_actors : tuple of int
        Per-actor mode: the actor index of each ``delta`` entry.
    reference : int
        Per-actor mode: index of the reference actor (-1 otherwise).
    reference_delta : float
        Per-actor mode: the reference actor's fixed delta.
    """

    decision: str
    delta: str | None
    names: tuple[str, ...]
    log_scale: tuple[bool, ...]
    bounds: tuple[tuple[float, float], ...]
    free_actors: tuple[int, ...] = ()
    reference: int = -1
    reference_delta: float = math.nan

    @property
    def n_params(self) -> int:
        """Number of free parameters."""
        return len(self.names)

    def natural(self, theta: np.ndarray) -> np.ndarray:
        """``theta`` on the natural scale (exponentiate the log entries)."""
        theta = np.asarray(theta, dtype=float)
        with np.errstate(over="ignore"):  # an interval end beyond e^709 is reported as inf
            return np.where(np.asarray(self.log_scale), np.exp(theta), theta)

    def alpha(self, theta: np.ndarray, design: Design) -> np.ndarray:
        """Drives of every row for each candidate ``theta`` (shape ``(C, P)`` or ``(P,)``)."""
        th = np.atleast_2d(np.asarray(theta, dtype=float))
        out = drive_of(self.decision).alpha(self, th, design)
        return out if np.ndim(theta) == 2 else out[0]

    def deltas(self, th: np.ndarray, design: Design) -> tuple[np.ndarray, np.ndarray]:
        """Pick-up: the height scalings of sides A and B for each candidate row of ``th``."""
        if self.delta == "height":
            gamma = design.height_exponent
            return design.h_a[None, :] ** gamma, design.h_b[None, :] ** gamma
        if self.delta == "exponent":
            gamma = th[:, 1:2]
            return design.h_a[None, :] ** gamma, design.h_b[None, :] ** gamma
        per_actor = np.full((th.shape[0], len(design.actors)), self.reference_delta)
        per_actor[:, list(self.free_actors)] = np.exp(th[:, 1 : 1 + len(self.free_actors)])
        return per_actor[:, design.ia], per_actor[:, design.ib]

    def alpha_jacobian(self, theta: np.ndarray, design: Design) -> np.ndarray:
        """``d alpha_t / d theta_j`` for one ``theta``: shape ``(P - 1, n)`` (kappa excluded)."""
        return drive_of(self.decision).jacobian(self, np.asarray(theta, dtype=float), design)


def _pickup_alpha(model: Parameterisation, th: np.ndarray, design: Design) -> np.ndarray:
    da, db = model.deltas(th, design)
    return np.exp(th[:, 0:1]) * (da * design.u_a[None, :] - db * design.u_b[None, :])


def _pass_alpha(model: Parameterisation, th: np.ndarray, design: Design) -> np.ndarray:
    sigma_s, delta_s = th[:, 0:1], np.exp(th[:, 1:2])
    return (sigma_s - design.v[None, :]) * delta_s


def _pickup_jacobian(model: Parameterisation, th: np.ndarray, design: Design) -> np.ndarray:
    rows = [model.alpha(th, design)]
    sigma = math.exp(th[0])
    da, db = (d[0] for d in model.deltas(th[None, :], design))
    if model.delta == "exponent":
        rows.append(
            sigma * (da * np.log(design.h_a) * design.u_a - db * np.log(design.h_b) * design.u_b)
        )
    elif model.delta == "per-actor":
        for j in model.free_actors:
            rows.append(
                sigma
                * (
                    np.where(design.ia == j, da * design.u_a, 0.0)
                    - np.where(design.ib == j, db * design.u_b, 0.0)
                )
            )
    return np.vstack(rows)


def _pass_jacobian(model: Parameterisation, th: np.ndarray, design: Design) -> np.ndarray:
    return np.vstack([np.full(design.n, math.exp(th[1])), model.alpha(th, design)])


def parameterisation(
    design: Design, delta: str | None = "height", *, reference_actor: str | None = None
) -> Parameterisation:
    """The :class:`Parameterisation` of a design's decision.

    Parameters
    ----------
    design : Design
        The data (its decision and, for per-actor deltas, its actors).
    delta : {"height", "exponent", "per-actor"}, optional
        Pick-up only (ignored for the pass).
    reference_actor : str, optional
        Per-actor mode: the actor whose delta is fixed at its height scaling (default the
        first actor in sorted order).

    Returns
    -------
    Parameterisation
        Names, scales and bounds of ``theta``.

    Raises
    ------
    InputError
        If ``design`` is not a :class:`Design`, for an unknown ``delta`` or a reference
        actor not in the data.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"], "block": [1], "trial": [1], "passed": [True],
    ...     "holder_id": ["p"], "holder_side": ["A"], "holder_rest_target_distance": [0.9],
    ...     "arm_length_A": [0.5], "arm_length_B": [0.6]})
    >>> parameterisation(pass_design(t)).names
    ('sigma_s', 'delta_s', 'kappa')
    """
    require_design(design, "parameterisation")
    return drive_of(design.decision).parameterise(design, delta, reference_actor)


def _pass_parameters(
    design: Design, delta: str | None, reference_actor: str | None
) -> Parameterisation:
    spec = [("sigma_s", False, SIGMA_S_BOUNDS), ("delta_s", True, LOG_DELTA_S_BOUNDS), _KAPPA]
    return _build(design.decision, None, spec)


def _pickup_parameters(
    design: Design, delta: str | None, reference_actor: str | None
) -> Parameterisation:
    kappa = _KAPPA
    if delta not in DELTA_MODES:
        raise InputError(f"delta: expected one of {list(DELTA_MODES)}, got {delta!r}")
    spec = [("sigma", True, LOG_SIGMA_BOUNDS)]
    if delta == "exponent":
        spec.append(("gamma", False, GAMMA_BOUNDS))
    if delta != "per-actor":
        return _build(design.decision, delta, [*spec, kappa])
    actors = design.actors
    ref_name = actors[0] if reference_actor is None else str(reference_actor)
    if ref_name not in actors:
        raise InputError(
            f"reference_actor: {reference_actor!r} is not among the actors of the data "
            f"{list(actors)}"
        )
    ref = actors.index(ref_name)
    heights = np.concatenate([design.h_a[design.ia == ref], design.h_b[design.ib == ref]])
    free = tuple(j for j in range(len(actors)) if j != ref)
    spec += [(f"delta[{actors[j]}]", True, LOG_DELTA_BOUNDS) for j in free]
    reference_delta = float(heights[0]) ** design.height_exponent
    return _build(design.decision, delta, [*spec, kappa], free, ref, reference_delta)


def require_design(design: object, function: str) -> Design:
    """``design`` if it is a :class:`Design`, else :class:`InputError` naming ``function``."""
    return require_instance(
        design, f"{function}: design", Design, "a Design (from pickup_design or pass_design)"
    )


def require_theta(theta: object, model: object, function: str, *, many: bool = False) -> np.ndarray:
    """``theta`` as floats, one value per parameter of ``model`` (per row when ``many``).

    Raises :class:`InputError` unless ``model`` is a :class:`Parameterisation` and
    ``theta`` a 1-D array (or, with ``many``, a 2-D array of rows) of its ``n_params``
    numbers.
    """
    model = require_instance(
        model, f"{function}: model", Parameterisation, "a Parameterisation (from parameterisation)"
    )
    th = np.asarray(check_numbers(theta, f"{function}: theta"))
    if th.ndim not in ((1, 2) if many else (1,)) or th.shape[-1] != model.n_params:
        per = " per row" if many else ""
        raise InputError(
            f"{function}: theta must hold {model.n_params} values{per} "
            f"({', '.join(model.names)}), got shape {th.shape}"
        )
    return th


def _build(
    decision: str,
    delta: str | None,
    spec: list[tuple[str, bool, tuple[float, float]]],
    free: tuple[int, ...] = (),
    reference: int = -1,
    reference_delta: float = math.nan,
) -> Parameterisation:
    return Parameterisation(
        decision=decision,
        delta=delta,
        names=tuple(s[0] for s in spec),
        log_scale=tuple(s[1] for s in spec),
        bounds=tuple(s[2] for s in spec),
        free_actors=free,
        reference=reference,
        reference_delta=reference_delta,
    )


def _log_sigmoid(z: np.ndarray) -> np.ndarray:
    return -np.logaddexp(0.0, -z)


def choice_probability(z: np.ndarray) -> np.ndarray:
    """``1 / (1 + exp(-z))`` without overflow: the probability of acting at ``z = kappa x``.

    Parameters
    ----------
    z : numpy.ndarray
        ``kappa`` times the state.

    Returns
    -------
    numpy.ndarray
        Probabilities.

    Examples
    --------
    >>> choice_probability(np.array([0.0, -1000.0])).tolist()
    [0.5, 0.0]
    """
    return np.exp(_log_sigmoid(np.asarray(z, dtype=float)))


def log_likelihood(
    theta: np.ndarray, model: Parameterisation, design: Design, params: DecisionParams | None = None
) -> np.ndarray:
    """Log-likelihood of the design's choices for one or many ``theta``.

    Parameters
    ----------
    theta : numpy.ndarray
        Shape ``(P,)`` or ``(C, P)`` on the optimiser's scale.
    model : Parameterisation
        The parameterisation.
    design : Design
        The data.
    params : DecisionParams, optional
        Euler steps and step size.

    Returns
    -------
    numpy.ndarray
        Scalar array or shape ``(C,)``.

    Raises
    ------
    InputError
        If ``design`` or ``model`` is of the wrong type, or ``theta`` does not hold one
        value per parameter (per row).

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"], "block": [1], "trial": [1], "passed": [True],
    ...     "holder_id": ["p"], "holder_side": ["A"], "holder_rest_target_distance": [0.9],
    ...     "arm_length_A": [0.5], "arm_length_B": [0.6]})
    >>> d = pass_design(t)
    >>> m = parameterisation(d)
    >>> bool(log_likelihood(np.array([1.4, np.log(4.0), np.log(5.0)]), m, d) > np.log(0.5))
    True
    """
    require_design(design, "log_likelihood")
    th = np.atleast_2d(require_theta(theta, model, "log_likelihood", many=True))
    params = DecisionParams() if params is None else params
    x = integrate_sequences(
        model.alpha(th, design), design.start, n_steps=params.n_steps, step=params.step
    )
    scored = design.scored
    y = design.y[scored]
    with np.errstate(invalid="ignore", over="ignore"):
        z = np.exp(th[:, -1:]) * x[:, scored]
        ll = (y * _log_sigmoid(z) + (1.0 - y) * _log_sigmoid(-z)).sum(axis=1)
    # A drive so strong that the explicit Euler steps diverge has no finite state.
    ll = np.where(np.isfinite(ll), ll, -np.inf)
    return ll if np.ndim(theta) == 2 else ll[0]


@njit_cached
def _adjoint(direct: np.ndarray, d_prev: np.ndarray, start: np.ndarray) -> np.ndarray:
    """``dLL/dx_t`` through the state chain: ``l_t = direct_t + l_{t+1} dx_{t+1}/dx_t``."""
    n = direct.shape[0]
    out = np.empty(n)
    carry = 0.0
    for t in range(n - 1, -1, -1):
        out[t] = direct[t] + carry
        carry = 0.0 if start[t] else out[t] * d_prev[t]
    return out


def log_likelihood_and_gradient(
    theta: np.ndarray, model: Parameterisation, design: Design, params: DecisionParams | None = None
) -> tuple[float, np.ndarray, np.ndarray]:
    """Log-likelihood, its exact gradient and the states, for one ``theta``.

    Parameters
    ----------
    theta : numpy.ndarray
        Shape ``(P,)`` on the optimiser's scale.
    model, design, params
        As :func:`log_likelihood`.

    Returns
    -------
    tuple
        ``(ll, grad, x)``: the log-likelihood, ``dLL/dtheta`` (shape ``(P,)``) and the states.
        ``ll`` is ``-inf`` (and ``grad`` zero) where the Euler integration diverges, which
        happens for drives of several hundred.

    Raises
    ------
    InputError
        As :func:`log_likelihood`.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"], "block": [1], "trial": [1], "passed": [True],
    ...     "holder_id": ["p"], "holder_side": ["A"], "holder_rest_target_distance": [0.9],
    ...     "arm_length_A": [0.5], "arm_length_B": [0.6]})
    >>> d = pass_design(t)
    >>> ll, grad, x = log_likelihood_and_gradient(np.array([1.4, 1.0, 1.0]), parameterisation(d), d)
    >>> grad.shape
    (3,)
    """
    require_design(design, "log_likelihood_and_gradient")
    th = require_theta(theta, model, "log_likelihood_and_gradient")
    params = DecisionParams() if params is None else params
    alpha = model.alpha(th, design)
    x, d_prev, d_alpha = integrate_sequences(
        alpha, design.start, n_steps=params.n_steps, step=params.step, gradient=True
    )
    kappa = math.exp(th[-1])
    scored = design.scored
    if not np.all(np.isfinite(x[scored])):
        # The explicit Euler steps diverged (a drive far beyond the bistable range).
        return -math.inf, np.zeros(th.size), x
    z = kappa * x
    y = np.where(scored, design.y, 0.0)
    ll = float(np.sum(np.where(scored, y * _log_sigmoid(z) + (1.0 - y) * _log_sigmoid(-z), 0.0)))
    residual = np.where(scored, y - choice_probability(z), 0.0)
    lam = _adjoint(kappa * residual, d_prev, design.start)
    grad_alpha = lam * d_alpha
    jacobian = model.alpha_jacobian(th, design)
    grad = np.empty(th.size)
    # Rows with an unknown drive do not move the state (d_alpha = 0): drop their NaN terms.
    grad[:-1] = np.where(np.isfinite(jacobian), jacobian, 0.0) @ grad_alpha
    grad[-1] = float(np.sum(residual * z))
    return ll, grad, x


def check_identifiable(design: Design, group: str = "all") -> list[str]:
    """Raise when the data cannot determine the drive's parameters at all.

    Parameters
    ----------
    design : Design
        The data of one fit.
    group : str
        Its name, for the message.

    Returns
    -------
    list of str
        Pick-up: the sessions in which one actor picked up every disc (they carry no
        information on how distances drive the choice); empty for the pass.

    Raises
    ------
    InputError
        If ``design`` is not a :class:`Design`.
    NotIdentifiableError
        Pick-up: no scored trial with known hand positions, or one actor picked up every
        disc in every session. Pass: no disc was passed, or every disc was.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"] * 2, "block": [1, 1], "trial": [1, 2],
    ...     "holder_id": ["p", "p"], "holder_side": ["A", "A"], "passed": [False, False],
    ...     "holder_rest_target_distance": [0.9, 0.5], "arm_length_A": [0.5, 0.5],
    ...     "arm_length_B": [0.6, 0.6]})
    >>> check_identifiable(pass_design(t), "p")
    Traceback (most recent call last):
    ...
    papa_analysis.errors.NotIdentifiableError: sigma_s, delta_s and kappa are not identifiable in
    group 'p': none of its 2 picked-up discs was passed, so nothing shows at which distance the
    holder starts to pass
    """
    require_design(design, "check_identifiable")
    return drive_of(design.decision).identifiable(design, group)


def _pass_identifiable(design: Design, group: str) -> list[str]:
    known = design.scored
    n, k = int(known.sum()), int(design.y[known].sum())
    what = f"sigma_s, delta_s and kappa are not identifiable in group {group!r}"
    if n == 0:
        raise NotIdentifiableError(f"{what}: it has no pass decision")
    if k == 0:
        raise NotIdentifiableError(
            f"{what}: none of its {n} picked-up discs was passed, so nothing shows at "
            "which distance the holder starts to pass"
        )
    if k == n:
        raise NotIdentifiableError(
            f"{what}: all of its {n} picked-up discs were passed, so nothing shows at "
            "which distance the holder stops passing"
        )
    return []


def _pickup_identifiable(design: Design, group: str) -> list[str]:
    known = design.scored
    what = f"the pick-up drive (sigma, delta, kappa) is not identifiable in group {group!r}"
    if not known.any():
        raise NotIdentifiableError(
            f"{what}: no trial has both an observed pick-up and both hands' positions at disc "
            "appearance"
        )
    picker = np.where(design.y == 1.0, design.ia, design.ib)[known]
    sessions = design.keys["session_id"].astype(str).to_numpy()[known]
    frame = pd.DataFrame({"session": sessions, "picker": picker})
    counts = frame.groupby("session")["picker"].nunique()
    single = sorted(counts.index[counts == 1])
    if len(single) == len(counts):
        who = frame.groupby("session")["picker"].first()
        detail = "; ".join(
            f"in session {s} {design.actors[int(who[s])]} picked up all "
            f"{int((frame['session'] == s).sum())} discs"
            for s in single[:3]
        )
        raise NotIdentifiableError(
            f"{what}: {detail}{' ...' if len(single) > 3 else ''}, so the choices never depend on "
            "the hands' distances"
        )
    return single


@dataclass(frozen=True)
class DriveModel:
    """What the likelihood does differently for each decision (one per :class:`DecisionKind`).

    Attributes
    ----------
    kind : DecisionKind
        The decision.
    design : callable
        ``design(table, params)``: the :class:`Design` of a decision table.
    inputs : tuple of str
        The :class:`Design` covariates the drive reads (a row is scored where they are known).
    parameterise : callable
        ``parameterise(design, delta, reference_actor)``: the :class:`Parameterisation`.
    alpha, jacobian : callable
        ``(model, theta, design)``: the drives for candidate rows of ``theta``, and their
        derivatives for one ``theta``.
    identifiable : callable
        ``identifiable(design, group)``: :func:`check_identifiable` for this decision.
    """

    kind: DecisionKind
    design: Callable[[pd.DataFrame, DecisionParams | None], Design]
    inputs: tuple[str, ...]
    parameterise: Callable[[Design, str | None, str | None], Parameterisation]
    alpha: Callable[[Parameterisation, np.ndarray, Design], np.ndarray]
    jacobian: Callable[[Parameterisation, np.ndarray, Design], np.ndarray]
    identifiable: Callable[[Design, str], list[str]]


DRIVES: dict[str, DriveModel] = {
    PICKUP.name: DriveModel(
        PICKUP,
        pickup_design,
        ("u_a", "u_b"),
        _pickup_parameters,
        _pickup_alpha,
        _pickup_jacobian,
        _pickup_identifiable,
    ),
    PASS.name: DriveModel(
        PASS, pass_design, ("v",), _pass_parameters, _pass_alpha, _pass_jacobian, _pass_identifiable
    ),
}


def drive_of(decision: str | DecisionKind) -> DriveModel:
    """The :class:`DriveModel` of a decision (by name or :class:`DecisionKind`).

    Raises
    ------
    InputError
        For another decision.

    Examples
    --------
    >>> drive_of("pass").inputs
    ('v',)
    """
    return DRIVES[decision_kind(decision).name]


def decision_design(
    table: pd.DataFrame, decision: str | DecisionKind, params: DecisionParams | None = None
) -> Design:
    """The :class:`Design` of a pick-up or pass decision table.

    Parameters
    ----------
    table : pandas.DataFrame
        A decision table of ``decision``.
    decision : {"pickup", "pass"} or DecisionKind
        Which decision.
    params : DecisionParams, optional
        The pick-up's height scaling (see :func:`pickup_design`).

    Returns
    -------
    Design
        As :func:`pickup_design` or :func:`pass_design`.

    Raises
    ------
    InputError
        For another decision, a missing column or a non-positive body size.

    Examples
    --------
    >>> t = pd.DataFrame({"session_id": ["s"], "block": [1], "trial": [1], "passed": [True],
    ...     "holder_id": ["p"], "holder_side": ["A"], "holder_rest_target_distance": [0.9],
    ...     "arm_length_A": [0.5], "arm_length_B": [0.6]})
    >>> decision_design(t, "pass").decision
    'pass'
    """
    return drive_of(decision).design(table, params)
