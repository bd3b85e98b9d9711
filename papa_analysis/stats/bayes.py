r"""JZS Bayes factor for a one-way between-subjects design (Rouder et al., 2012).

Model and prior, as R's ``BayesFactor::anovaBF`` defines them for one fixed factor with k
levels: :math:`y = \mu 1 + X\beta + \varepsilon`, :math:`\varepsilon \sim N(0, \sigma^2 I)`,
where :math:`X` is the group-indicator matrix times an orthonormal basis :math:`S` of the
sum-to-zero contrasts (so the level effects :math:`S\beta` sum to zero and share one prior
scale); :math:`\beta \mid g, \sigma^2 \sim N(0, g\sigma^2 I_{k-1})`,
:math:`g \sim \text{InvGamma}(1/2, r^2/2)` (a Cauchy prior of scale r on the standardised
effects; r = 1/2 is "medium"); Jeffreys priors :math:`p(\mu, \sigma^2) \propto 1/\sigma^2`
under both models. Integrating :math:`\mu`, :math:`\sigma^2` and :math:`\beta` analytically
leaves one dimension:

.. math::

    B_{10} = \int_0^\infty \prod_{j=1}^{k-1} (1 + g\lambda_j)^{-1/2}
        \Bigl(1 - \frac{g}{SS_T} \sum_j \frac{z_j^2}{1 + g\lambda_j}\Bigr)^{-(N-1)/2}
        p(g)\, dg,

with :math:`\lambda_j` the eigenvalues of :math:`X_c^\top X_c = S^\top (D - nn^\top/N) S`
(:math:`X_c` the column-centred design, :math:`D = \text{diag}(n_i)`),
:math:`z = V^\top S^\top (n_i(\bar y_i - \bar y))_i` the data projected on their eigenvectors,
and :math:`SS_T = SS_W + SS_B`. So the Bayes factor depends on the data only through the
group sizes, the group means and the within-group sum of squares: it can be recomputed
from a table of N, M and SD. In a balanced design (:math:`n_i = n`) every
:math:`\lambda_j = n` and :math:`\sum_j z_j^2 = n\, SS_B`, so

.. math::

    B_{10}(g) = (1 + gn)^{(N-k)/2} \bigl(1 + gn(1 - R^2)\bigr)^{-(N-1)/2},
    \qquad R^2 = \frac{SS_B}{SS_T} = \frac{F\,df_1}{F\,df_1 + df_2}:

the Bayes factor is a function of F, its degrees of freedom and n alone (the route of
``BayesFactor::oneWayAOV.Fstat``). With unequal sizes it also depends on which groups differ,
so F alone does not determine it.

The integral is computed with QUADPACK's ``qagi`` (``scipy.integrate.quad``, the routine
behind R's ``integrate``) at R's default tolerances; its error estimate divided by the value
is the relative error that JASP prints as "error %" (times 100). The integrand is scaled as
``BayesFactor`` scales it (by its value at g = 1 for balanced designs with three or more
groups, at its mode otherwise), so the error estimates agree with R's too. Where R's
quadrature fails (very large effects; ``anovaBF`` then returns NA), the same integral is
taken over log g around its peak instead. With two groups
``BayesFactor`` takes the JZS t test route (same Bayes factor, a different integral), so
only the Bayes factor, not its error estimate, is comparable there.
"""

from __future__ import annotations

import math
import warnings
from collections.abc import Callable
from functools import cached_property

import numpy as np
import pandas as pd
from scipy import integrate, optimize, special

from papa_analysis.errors import InputError, NotIdentifiableError
from papa_analysis.inputs import is_finite_number
from papa_analysis.stats.summary import GroupSummary

#: Named prior scales of ``BayesFactor``'s fixed effects (``rscaleFixed``).
RSCALE_FIXED: dict[str, float] = {"medium": 0.5, "wide": math.sqrt(2) / 2, "ultrawide": 1.0}

#: R's default tolerance for ``integrate`` (both relative and absolute).
_R_TOL = float(np.finfo(float).eps ** 0.25)
#: R's default number of subintervals for ``integrate``.
_R_LIMIT = 100
#: Window of the fallback integral over log g, below and above the peak.
_WINDOW = (60.0, 120.0)
#: Largest log-scale at which exp() of the scaled integrand stays comfortably finite.
_SAFE_LOG = 300.0

NULL_MODEL = "Null model"


def _rscale(r: float | str) -> float:
    if isinstance(r, str):
        if r not in RSCALE_FIXED:
            raise InputError(
                f"r: unknown prior scale {r!r}; expected a number or one of {sorted(RSCALE_FIXED)}"
            )
        return RSCALE_FIXED[r]
    if not (is_finite_number(r) and r > 0):
        raise InputError(f"r: the prior scale must be a positive number, got {r!r}")
    return float(r)


class _Integrand:
    """log of BF10(g) p(g), from the design's eigenvalues and projected data."""

    def __init__(self, lam: np.ndarray, z2: np.ndarray, sst: float, n_total: int, r: float):
        self.lam, self.z2, self.sst, self.n_total, self.r = lam, z2, sst, n_total, r
        self.log_prior_const = math.log(r) - 0.5 * math.log(2.0 * math.pi)

    def log(self, g: float) -> float:
        if not g > 0.0:
            return -math.inf
        explained = g * float(np.sum(self.z2 / (1.0 + g * self.lam)))
        residual = max(self.sst - explained, 0.0) / self.sst
        if residual <= 0.0:
            return math.inf
        log_bf = -0.5 * float(np.sum(np.log1p(g * self.lam))) - 0.5 * (self.n_total - 1) * math.log(
            residual
        )
        return log_bf + self.log_prior_const - 1.5 * math.log(g) - self.r**2 / (2.0 * g)

    @cached_property
    def peak(self) -> tuple[float, float]:
        """(q, value) at the maximum over q = log g of log(BF10(g) p(g) g)."""
        res = optimize.minimize_scalar(lambda q: -(self.log(math.exp(min(q, 700.0))) + q))
        return float(res.x), float(-res.fun)

    def log_mode(self) -> float:
        """BayesFactor's scale: the log-g peak minus log g at the peak."""
        q, value = self.peak
        return value - q


def _quad(func: Callable[[float], float], lower: float, upper: float) -> tuple[float, float] | None:
    """QUADPACK at R's default tolerances; None when it reports non-convergence."""
    with warnings.catch_warnings():
        warnings.simplefilter("error", integrate.IntegrationWarning)
        try:
            return integrate.quad(func, lower, upper, epsabs=_R_TOL, epsrel=_R_TOL, limit=_R_LIMIT)
        except integrate.IntegrationWarning:
            return None


def _integrate(f: _Integrand, scale_at_one: bool) -> tuple[float, float]:
    """log BF10 and its relative error: the integral over g, as BayesFactor computes it.

    When that quadrature does not converge (a very large effect puts the mass of g far out),
    the same integral is taken over log g around its peak, where it is well behaved: below
    the peak the prior's exp(-r^2 / 2g) vanishes, above it the integrand decays at least as
    exp(-(q - q_peak) k / 2), so a window of [-60, +120] around the peak loses nothing.
    """
    log_mode = f.log_mode()
    const = f.log(1.0) if scale_at_one else log_mode
    if abs(log_mode - const) > _SAFE_LOG:
        const = log_mode
    done = _quad(lambda g: math.exp(min(f.log(g) - const, 700.0)), 0.0, math.inf)
    if done is None:
        q, const = f.peak
        done = _quad(
            lambda u: math.exp(min(f.log(math.exp(u)) + u - const, 700.0)),
            q - _WINDOW[0],
            min(q + _WINDOW[1], 700.0),
        )
    if done is None or not done[0] > 0.0:
        raise NotIdentifiableError(
            "bayes_anova: the integral over g did not converge numerically; the Bayes "
            "factor is beyond what quadrature can estimate for these data"
        )
    value, abserr = done
    return math.log(value) + const, abserr / value


def _basis(k: int) -> np.ndarray:
    """Orthonormal basis (k x k-1) of the contrasts that sum to zero."""
    centering = np.eye(k) - 1.0 / k
    w, v = np.linalg.eigh(centering)
    return v[:, np.argsort(w)[::-1][: k - 1]]


def _from_summary(s: GroupSummary, r: float) -> tuple[float, float]:
    s.require_testable("bayes_anova")
    balanced = bool(np.all(s.n == s.n[0]))
    if balanced:
        n = float(s.n[0])
        lam = np.full(s.k - 1, n)
        z2 = np.zeros(s.k - 1)
        z2[0] = n * s.ss_between
    else:
        basis = _basis(s.k)
        nf = s.n.astype(float)
        xtx = basis.T @ (np.diag(nf) - np.outer(nf, nf) / s.n_total) @ basis
        xty = basis.T @ (nf * (s.mean - s.grand_mean))
        lam, vecs = np.linalg.eigh(xtx)
        z2 = (vecs.T @ xty) ** 2
    sst = s.ss_within + s.ss_between
    f = _Integrand(lam, z2, sst, s.n_total, r)
    return _integrate(f, scale_at_one=balanced and s.k > 2)


def _model_table(log_bf10: float, rel_error: float, effect: str) -> pd.DataFrame:
    bf10 = math.exp(log_bf10) if log_bf10 < 709.0 else math.inf
    bf01 = math.exp(-log_bf10) if log_bf10 > -709.0 else math.inf
    post1, post0 = float(special.expit(log_bf10)), float(special.expit(-log_bf10))
    return pd.DataFrame(
        {
            "model": [NULL_MODEL, effect],
            "prior_prob": [0.5, 0.5],
            "posterior_prob": [post0, post1],
            "bf_m": [bf01, bf10],
            "bf10": [1.0, bf10],
            "error_pct": [math.nan, 100.0 * rel_error],
            "log_bf10": [0.0, log_bf10],
        }
    )


def bayes_anova(data: pd.DataFrame, dv: str, between: str, r: float | str = 0.5) -> pd.DataFrame:
    """One-way Bayesian ANOVA: the JZS Bayes factor of the group model against the null.

    Parameters
    ----------
    data : pandas.DataFrame
        One row per unit of analysis; aggregate to the unit first.
    dv : str
        Numeric dependent-variable column (no missing values).
    between : str
        Group column (equal or unequal group sizes).
    r : float or {"medium", "wide", "ultrawide"}, default 0.5
        Scale of the Cauchy prior on the standardised fixed effects (``rscaleFixed`` of
        ``BayesFactor::anovaBF``; "medium" = 0.5, "wide" = sqrt(2)/2, "ultrawide" = 1).

    Returns
    -------
    pandas.DataFrame
        Two rows, as JASP prints the model comparison: ``model`` ("Null model", then the
        factor's name); ``prior_prob`` (P(M), 0.5 each); ``posterior_prob`` (P(M|data));
        ``bf_m`` (BF_M, the change from prior to posterior odds of the model against the
        other: 1/BF10 for the null, BF10 for the effect); ``bf10`` (Bayes factor against
        the null: 1 for the null itself); ``error_pct`` (100 x the integration's relative
        error estimate of BF10; NaN for the null, which needs no integral); ``log_bf10``
        (natural log of BF10).

    Raises
    ------
    InputError
        If a column is missing or not numeric, values are missing or infinite, there are
        fewer than two groups, every group has a single value, every group is constant
        (the Bayes factor is infinite), or ``r`` is not a positive scale.
    NotIdentifiableError
        If the integral over g does not converge numerically.

    References
    ----------
    Rouder, J. N., Morey, R. D., Speckman, P. L., & Province, J. M. (2012). Default Bayes
    factors for ANOVA designs. Journal of Mathematical Psychology, 56(5), 356-374.

    Morey, R. D., & Rouder, J. N. BayesFactor: Computation of Bayes factors for common
    designs (R package; ``anovaBF``, ``oneWayAOV.Fstat``).

    Examples
    --------
    >>> df = pd.DataFrame({"g": list("aaaabbbbcccc"),
    ...                    "y": [1, 2, 3, 2, 2, 3, 4, 3, 5, 6, 5, 7.0]})
    >>> bayes_anova(df, "y", "g")[["model", "bf10"]].round(3)
            model   bf10
    0  Null model   1.00
    1           g  55.01
    """
    s = GroupSummary.from_data(data, dv, between)
    log_bf, err = _from_summary(s, _rscale(r))
    return _model_table(log_bf, err, s.factor)


def bayes_anova_from_summary(
    summary: pd.DataFrame | None = None,
    *,
    group: str = "group",
    f: float | None = None,
    df_between: int | None = None,
    df_within: int | None = None,
    r: float | str = 0.5,
) -> pd.DataFrame:
    """JZS Bayes factor recomputed from group summaries, or from F with its df.

    Give either ``summary`` (exact for equal and unequal group sizes) or ``f`` with
    ``df_between`` and ``df_within``: the Bayes factor depends on F alone only when the
    groups have equal sizes, n = (df_between + df_within + 1) / (df_between + 1), which is
    assumed (see the module notes).

    Parameters
    ----------
    summary : pandas.DataFrame, optional
        One row per group with the label column ``group`` and ``n``, ``mean``, ``sd``.
    group : str, default "group"
        Name of the label column of ``summary``; also the effect row's label.
    f : float, optional
        F statistic of the one-way ANOVA.
    df_between, df_within : int, optional
        Its degrees of freedom, k - 1 and N - k.
    r : float or {"medium", "wide", "ultrawide"}, default 0.5
        Prior scale of the fixed effects, as in :func:`bayes_anova`.

    Returns
    -------
    pandas.DataFrame
        The table of :func:`bayes_anova`: ``model``, ``prior_prob``, ``posterior_prob``,
        ``bf_m``, ``bf10``, ``error_pct``, ``log_bf10`` (the effect row is labelled
        ``group``, or "effect" when computed from F).

    Raises
    ------
    InputError
        If both or neither of ``summary`` and ``f`` are given, the summary is invalid (see
        :meth:`GroupSummary.from_table`), F is negative or not finite, a df is not a whole
        number >= 1, or the df do not correspond to equal group sizes.
    NotIdentifiableError
        If the integral over g does not converge numerically.

    References
    ----------
    Rouder, J. N., Morey, R. D., Speckman, P. L., & Province, J. M. (2012). Default Bayes
    factors for ANOVA designs. Journal of Mathematical Psychology, 56(5), 356-374.

    Examples
    --------
    The paper's Table 1 (division of labour) from F(2, 27) = 0.43:

    >>> t = bayes_anova_from_summary(f=0.43, df_between=2, df_within=27)
    >>> t[["posterior_prob", "bf_m", "bf10", "error_pct"]].round(3)
       posterior_prob   bf_m  bf10  error_pct
    0           0.781  3.569  1.00        NaN
    1           0.219  0.280  0.28       0.01
    """
    rscale = _rscale(r)
    if (summary is None) == (f is None):
        raise InputError(
            "bayes_anova_from_summary: give either a summary table or f with df_between "
            "and df_within, not both or neither"
        )
    if summary is not None:
        s = GroupSummary.from_table(summary, group)
        log_bf, err = _from_summary(s, rscale)
        return _model_table(log_bf, err, s.factor)
    for name, dof in (("df_between", df_between), ("df_within", df_within)):
        if not (is_finite_number(dof) and dof >= 1 and dof == int(dof)):
            raise InputError(f"{name}: expected a whole number >= 1, got {dof!r}")
    if not (is_finite_number(f) and f >= 0):
        raise InputError(f"f: expected a finite F statistic >= 0, got {f!r}")
    k = int(df_between) + 1
    n_total = int(df_between) + int(df_within) + 1
    if n_total % k:
        raise InputError(
            f"df_between={df_between}, df_within={df_within}: N = {n_total} is not a "
            f"multiple of k = {k}, so the groups cannot have equal sizes and F alone does "
            "not determine the Bayes factor; pass the group summary instead"
        )
    n = n_total // k
    r2 = f * df_between / (f * df_between + df_within)
    lam = np.full(k - 1, float(n))
    z2 = np.zeros(k - 1)
    z2[0] = n * r2
    log_bf, err = _integrate(_Integrand(lam, z2, 1.0, n_total, rscale), scale_at_one=k > 2)
    return _model_table(log_bf, err, "effect")
