"""Maximum-likelihood search: multi-start bounded quasi-Newton, and Wald standard errors.

Starting points: a neutral default (the paper's sigma, height deltas) and a Latin
hypercube of candidates inside the bounds (only sigma and kappa vary for the per-actor
deltas, whose other entries start at the height-derived values), scored in one vectorised
likelihood call; the default and the best candidates start L-BFGS-B runs with the exact
gradient, and the best optimum wins. Standard errors come from the observed information, the
Hessian of the log-likelihood by central differences of the exact gradient.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from scipy import optimize
from scipy.stats import qmc

from papa_analysis.fit.likelihood import (
    Design,
    Parameterisation,
    log_likelihood,
    log_likelihood_and_gradient,
)
from papa_analysis.model.params import DecisionParams

#: Latin-hypercube candidates scored to choose the starting points.
N_CANDIDATES: int = 64
#: Objective value where the Euler integration diverges (finite, so L-BFGS-B backs off).
DIVERGED: float = 1e15
#: A parameter within this share of its range of a bound is "at the bound".
BOUND_TOLERANCE: float = 1e-3
#: Largest standard error (optimiser scale) of an identifiable parameter: a log-scale SE of
#: 1 means a 95 % interval spanning a factor of 7 either way.
MAX_SE_LOG: float = 1.0
#: The same for a linear parameter, as a share of its bounds' range.
MAX_SE_LINEAR_SHARE: float = 0.25


@dataclass(frozen=True)
class Optimum:
    """The best maximum found.

    Attributes
    ----------
    theta : numpy.ndarray
        Parameters on the optimiser's scale.
    log_likelihood : float
        Log-likelihood at ``theta``.
    converged : bool
        Whether the winning run reported convergence.
    n_evaluations : int
        Likelihood-and-gradient evaluations over all runs.
    """

    theta: np.ndarray
    log_likelihood: float
    converged: bool
    n_evaluations: int


def default_theta(model: Parameterisation, design: Design) -> np.ndarray:
    """A neutral starting point: the paper's sigma (2.8), gamma 1, height deltas, kappa 5.

    Parameters
    ----------
    model : Parameterisation
        The parameterisation.
    design : Design
        The data (heights of the per-actor deltas).

    Returns
    -------
    numpy.ndarray
        ``theta`` clipped to the bounds.
    """
    values = []
    for name in model.names:
        if name == "sigma":
            values.append(math.log(2.8))
        elif name == "gamma":
            values.append(1.0)
        elif name == "sigma_s":
            values.append(1.4)
        elif name == "delta_s":
            values.append(math.log(4.0))
        elif name == "kappa":
            values.append(math.log(5.0))
        else:  # delta[actor]: its height-derived value
            values.append(math.log(_actor_height(design, model.names.index(name) - 1, model)))
    lo, hi = np.array(model.bounds).T
    return np.clip(np.array(values), lo, hi)


def _actor_height(design: Design, k: int, model: Parameterisation) -> float:
    j = model.free_actors[k]
    heights = np.concatenate([design.h_a[design.ia == j], design.h_b[design.ib == j]])
    return float(heights[0]) ** design.height_exponent


def starting_points(
    model: Parameterisation,
    design: Design,
    n_starts: int,
    rng: np.random.Generator,
    params: DecisionParams | None = None,
) -> np.ndarray:
    """:func:`default_theta` and the ``n_starts - 1`` best of :data:`N_CANDIDATES` candidates.

    Parameters
    ----------
    model, design : Parameterisation, Design
        What is fitted.
    n_starts : int
        How many starting points.
    rng : numpy.random.Generator
        Seeds the hypercube.
    params : DecisionParams, optional
        Euler steps and step size.

    Returns
    -------
    numpy.ndarray
        Shape ``(n_starts, P)``: the default, then the candidates best first.
    """
    base = default_theta(model, design)
    lo, hi = np.array(model.bounds).T
    varied = [i for i, name in enumerate(model.names) if not name.startswith("delta[")]
    sample = qmc.LatinHypercube(d=len(varied), rng=rng).random(N_CANDIDATES)
    candidates = np.tile(base, (N_CANDIDATES + 1, 1))
    candidates[1:, varied] = qmc.scale(sample, lo[varied], hi[varied])
    scores = log_likelihood(candidates[1:], model, design, params)
    best = 1 + np.argsort(-scores, kind="stable")[: n_starts - 1]
    # The neutral default always starts one run: the best-scoring candidates can all lie
    # in the basin of the flat solution (tiny drive gain, choices near 50:50).
    return candidates[np.concatenate([[0], best])]


def maximise(
    model: Parameterisation,
    design: Design,
    starts: np.ndarray,
    params: DecisionParams | None = None,
) -> Optimum:
    """Run bounded L-BFGS-B (exact gradient) from each start; keep the best maximum.

    Parameters
    ----------
    model, design : Parameterisation, Design
        What is fitted.
    starts : numpy.ndarray
        Shape ``(S, P)``.
    params : DecisionParams, optional
        Euler steps and step size.

    Returns
    -------
    Optimum
        The best run.
    """

    def objective(theta: np.ndarray) -> tuple[float, np.ndarray]:
        ll, grad, _ = log_likelihood_and_gradient(theta, model, design, params)
        if not math.isfinite(ll):
            return DIVERGED, np.zeros_like(theta)  # the line search backs off
        return -ll, -grad

    runs = [
        optimize.minimize(
            objective,
            x0,
            jac=True,
            method="L-BFGS-B",
            bounds=model.bounds,
            options={"maxiter": 500},
        )
        for x0 in np.atleast_2d(starts)
    ]
    best = min(runs, key=lambda run: run.fun)
    evaluations = sum(int(run.nfev) for run in runs)
    return Optimum(
        np.asarray(best.x, dtype=float), float(-best.fun), bool(best.success), evaluations
    )


def observed_information(
    theta: np.ndarray, model: Parameterisation, design: Design, params: DecisionParams | None = None
) -> np.ndarray:
    """Minus the Hessian of the log-likelihood, by central differences of the gradient.

    Parameters
    ----------
    theta : numpy.ndarray
        Where (optimiser scale).
    model, design, params
        What is fitted.

    Returns
    -------
    numpy.ndarray
        Symmetric ``(P, P)`` matrix.
    """
    p = theta.size
    out = np.empty((p, p))
    for j in range(p):
        h = 1e-4 * max(1.0, abs(theta[j]))
        step = np.zeros(p)
        step[j] = h
        _, g_plus, _ = log_likelihood_and_gradient(theta + step, model, design, params)
        _, g_minus, _ = log_likelihood_and_gradient(theta - step, model, design, params)
        out[:, j] = -(g_plus - g_minus) / (2.0 * h)
    return (out + out.T) / 2.0


@dataclass(frozen=True)
class Uncertainty:
    """Wald standard errors and the identifiability diagnosis.

    Attributes
    ----------
    se : numpy.ndarray
        Standard errors on the optimiser's scale (inf where the information is singular).
    at_bound : numpy.ndarray of bool
        Parameters within :data:`BOUND_TOLERANCE` of a bound.
    identifiable : numpy.ndarray of bool
        Finite, small enough standard error (:data:`MAX_SE_LOG`, :data:`MAX_SE_LINEAR_SHARE`).
    """

    se: np.ndarray
    at_bound: np.ndarray
    identifiable: np.ndarray


def wald(
    theta: np.ndarray, model: Parameterisation, design: Design, params: DecisionParams | None = None
) -> Uncertainty:
    """Standard errors from the observed information, and which parameters the data fix.

    A parameter at a bound is left out of the inversion (its SE is reported as NaN), so a
    boundary estimate does not make the others' errors meaningless.

    Parameters
    ----------
    theta : numpy.ndarray
        The maximum (optimiser scale).
    model, design, params
        What was fitted.

    Returns
    -------
    Uncertainty
        Standard errors, bound and identifiability flags.
    """
    lo, hi = np.array(model.bounds).T
    span = hi - lo
    at_bound = (theta - lo <= BOUND_TOLERANCE * span) | (hi - theta <= BOUND_TOLERANCE * span)
    info = observed_information(theta, model, design, params)
    inner = ~at_bound
    se = np.full(theta.size, np.nan)
    if inner.any():
        sub = info[np.ix_(inner, inner)]
        eig = np.linalg.eigvalsh(sub)
        if eig.min() > 1e-10 * max(eig.max(), 1e-300):
            se[inner] = np.sqrt(np.clip(np.diag(np.linalg.inv(sub)), 0.0, None))
        else:
            se[inner] = np.inf
    limit = np.where(np.asarray(model.log_scale), MAX_SE_LOG, MAX_SE_LINEAR_SHARE * span)
    identifiable = np.isfinite(se) & (se <= limit)
    return Uncertainty(se=se, at_bound=at_bound, identifiable=identifiable)
