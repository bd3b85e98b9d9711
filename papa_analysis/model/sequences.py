"""The decision system along a sequence of trials, and the two decisions it serves.

The fits (:mod:`papa_analysis.fit`) and the model's trial-by-trial prediction
(:mod:`papa_analysis.decisions.model_prediction`) both integrate equation (3)/(5) trial after
trial, each trial starting from the state the previous one left (hysteresis), reset at the
start of a sequence: one numba-compiled loop here serves both, with the derivatives the
fit's gradient needs. :class:`DecisionKind` describes each of the two decisions once (what
``x > 0`` means, which equation drives it, along which rows its state is carried, which
column records the observed choice), so the code that handles both asks it instead of
switching on the strings ``"pickup"`` and ``"pass"``.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from papa_analysis.errors import InputError
from papa_analysis.inputs import check_integer, check_positive
from papa_analysis.jit import njit_cached
from papa_analysis.model.equations import decision_rate
from papa_analysis.model.params import DecisionParams


@dataclass(frozen=True)
class DecisionKind:
    """One of the two decisions of the model.

    Attributes
    ----------
    name : {"pickup", "pass"}
        Its name in tables and options.
    equation : str
        The drive's equation in the paper.
    acts : str
        What a positive state (``x > 0``) means.
    sequence : tuple of str
        Columns identifying one sequence its state is carried along: a block for the
        pick-up (one state for the pair), each holder within a block for the pass.
    label : str
        The decision table's column holding the observed choice.
    actor : str or None
        The column naming the actor who decides (``None``: both actors share the state).
    parameters : tuple of str
        The drive's parameters, as the fits name them.
    choices : tuple
        The ``label`` column's values for acting and for not acting.
    choice_dtype : str
        The pandas dtype of the ``label`` column (``object`` or ``boolean``).
    height_scaled : bool
        Whether the drive scales distances by each actor's height (equation 6's ``delta``).

    Examples
    --------
    >>> decision_kind("pass").sequence
    ('session_id', 'block', 'holder_id')
    """

    name: str
    equation: str
    acts: str
    sequence: tuple[str, ...]
    label: str
    actor: str | None
    parameters: tuple[str, ...]
    choices: tuple[object, object]
    choice_dtype: str
    height_scaled: bool

    @property
    def missing(self) -> object:
        """The ``label`` column's missing value (None or ``pd.NA``)."""
        return None if self.choice_dtype == "object" else pd.NA

    def labels(self, act: np.ndarray, known: np.ndarray) -> pd.Series:
        """Choices as the ``label`` column holds them: acting where ``act``, missing where
        not ``known``.

        Examples
        --------
        >>> PICKUP.labels(np.array([True, False]), np.array([True, False])).tolist()
        ['A', None]
        """
        act_value, other = self.choices
        values = pd.Series(np.where(np.asarray(act, dtype=bool), act_value, other))
        return values.astype(self.choice_dtype).where(np.asarray(known, dtype=bool), self.missing)

    def observed(self, labels: pd.Series) -> np.ndarray:
        """The ``label`` column as 1 (acted), 0 (did not) or NaN (unknown).

        Examples
        --------
        >>> PASS.observed(pd.Series([True, False, None], dtype="boolean")).tolist()
        [1.0, 0.0, nan]
        """
        values = pd.Series(labels).astype(self.choice_dtype)
        act_value, other = self.choices
        return np.where(
            values.eq(act_value).fillna(False).to_numpy(dtype=bool),
            1.0,
            np.where(values.eq(other).fillna(False).to_numpy(dtype=bool), 0.0, np.nan),
        )


PICKUP = DecisionKind(
    name="pickup",
    equation="(6)",
    acts="the actor on side A picks the disc up",
    sequence=("session_id", "block"),
    label="pickup_side",
    actor=None,
    parameters=("sigma",),
    choices=("A", "B"),
    choice_dtype="object",
    height_scaled=True,
)
PASS = DecisionKind(
    name="pass",
    equation="(4)",
    acts="the holder passes the disc",
    sequence=("session_id", "block", "holder_id"),
    label="passed",
    actor="holder_id",
    parameters=("sigma_s", "delta_s"),
    choices=(True, False),
    choice_dtype="boolean",
    height_scaled=False,
)
#: The two decisions by name.
DECISIONS: dict[str, DecisionKind] = {PICKUP.name: PICKUP, PASS.name: PASS}


def decision_kind(decision: str | DecisionKind) -> DecisionKind:
    """The :class:`DecisionKind` named ``decision`` (a kind is returned as is).

    Raises
    ------
    InputError
        For any other name.

    Examples
    --------
    >>> decision_kind("pickup").label
    'pickup_side'
    """
    if isinstance(decision, DecisionKind):
        return decision
    try:
        return DECISIONS[decision]
    except (KeyError, TypeError):
        names = " or ".join(repr(name) for name in DECISIONS)
        raise InputError(f"decision: expected {names}, got {decision!r}") from None


@njit_cached
def _integrate(
    alpha: np.ndarray, start: np.ndarray, n_steps: int, step: float
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    n_cand, n = alpha.shape
    x_out = np.empty((n_cand, n))
    d_prev = np.empty((n_cand, n))
    d_alpha = np.empty((n_cand, n))
    for c in range(n_cand):
        x = 0.0
        for t in range(n):
            if start[t]:
                x = 0.0
            a = alpha[c, t]
            if math.isnan(a):
                d_prev[c, t] = 1.0
                d_alpha[c, t] = 0.0
                x_out[c, t] = x
                continue
            gp = 1.0
            ga = 0.0
            for _ in range(n_steps):
                slope = 1.0 + step * (1.0 - 3.0 * x * x)
                x = x + step * decision_rate(x, a)
                gp *= slope
                ga = ga * slope - step
            x_out[c, t] = x
            d_prev[c, t] = gp
            d_alpha[c, t] = ga
    return x_out, d_prev, d_alpha


def integrate_sequences(
    alpha: np.ndarray,
    start: np.ndarray,
    *,
    n_steps: int = 100,
    step: float = 0.01,
    gradient: bool = False,
) -> np.ndarray | tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Integrate equation (3)/(5) trial after trial, carrying the state (hysteresis).

    Element ``t`` starts from the state element ``t - 1`` ended with (from 0 where
    ``start[t]`` is True) and runs ``n_steps`` Euler steps of ``x' = -alpha + x - x^3`` at
    the constant drive ``alpha[t]``. A NaN drive leaves the state unchanged (a trial whose
    drive is unknown).

    Parameters
    ----------
    alpha : numpy.ndarray
        Drives, shape ``(n,)`` or ``(n_candidates, n)`` (one row per parameter candidate,
        all integrated in one compiled loop).
    start : numpy.ndarray of bool, shape ``(n,)``
        True where a new sequence (a block, or an actor's first pick-up in a block) begins.
    n_steps, step : int, float
        Euler steps per trial and step size (the paper: 100 and 0.01).
    gradient : bool
        Also return ``dx[t]/dx[t-1]`` and ``dx[t]/dalpha[t]`` (for the fit's gradient).

    Returns
    -------
    numpy.ndarray or tuple of numpy.ndarray
        The states after each trial, shaped like ``alpha``; with ``gradient`` the two
        derivative arrays as well.

    Raises
    ------
    InputError
        If the shapes disagree, ``alpha`` holds infinities, or a step option is invalid.

    Examples
    --------
    >>> x = integrate_sequences(np.array([-1.0, 0.2, 0.2]), np.array([True, False, False]))
    >>> (x > 0).tolist()  # a weak opposite drive does not undo the decision: hysteresis
    [True, True, True]
    """
    a = np.asarray(alpha, dtype=float)
    one = a.ndim == 1
    a2 = a[None, :] if one else a
    s = np.asarray(start, dtype=bool)
    if a2.ndim != 2 or s.ndim != 1 or s.shape[0] != a2.shape[1]:
        raise InputError(
            f"integrate_sequences: alpha of shape {a.shape} and start of shape {s.shape} do "
            "not match; expected alpha (n,) or (n_candidates, n) and start (n,)"
        )
    if np.isinf(a2).any():
        raise InputError("integrate_sequences: alpha must be finite or NaN (unknown), got inf")
    n_steps = check_integer(n_steps, "integrate_sequences: n_steps", minimum=1)
    step = check_positive(step, "integrate_sequences: step")
    x, dp, da = _integrate(np.ascontiguousarray(a2), s, int(n_steps), float(step))
    if one:
        x, dp, da = x[0], dp[0], da[0]
    return (x, dp, da) if gradient else x


def sequence_starts(keys: pd.DataFrame) -> np.ndarray:
    """True where a row's key differs from the previous row's (the start of a sequence).

    Parameters
    ----------
    keys : pandas.DataFrame
        The columns that identify a sequence (e.g. ``session_id, block``), rows in
        sequence order.

    Returns
    -------
    numpy.ndarray of bool
        ``start`` for :func:`integrate_sequences`.

    Examples
    --------
    >>> sequence_starts(pd.DataFrame({"b": [1, 1, 2]})).tolist()
    [True, False, True]
    """
    if keys.empty:
        return np.zeros(0, dtype=bool)
    changed = (keys != keys.shift(1)).any(axis=1).to_numpy(dtype=bool, copy=True)
    changed[0] = True
    return changed


def sequence_order(table: pd.DataFrame, keys: Sequence[str]) -> tuple[np.ndarray, np.ndarray]:
    """Row order and sequence starts for carrying a decision state through ``table``.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows with the ``keys`` columns and ``trial``.
    keys : sequence of str
        Columns that identify one sequence (e.g. ``session_id, block``).

    Returns
    -------
    order : numpy.ndarray of int
        Row positions sorted by ``keys`` then ``trial``.
    start : numpy.ndarray of bool
        In that order: True at the first row of each sequence.

    Examples
    --------
    >>> t = pd.DataFrame({"block": [2, 1, 1], "trial": [1, 2, 1]})
    >>> order, start = sequence_order(t, ["block"])
    >>> order.tolist(), start.tolist()
    ([2, 1, 0], [True, False, True])
    """
    keys = list(keys)
    ordered = table[[*keys, "trial"]].reset_index(drop=True)
    ordered = ordered.astype(
        {k: str for k in keys if not pd.api.types.is_numeric_dtype(ordered[k])}
    )
    ordered = ordered.sort_values([*keys, "trial"], kind="stable")
    return ordered.index.to_numpy(), sequence_starts(ordered[keys])


def carried_states(
    table: pd.DataFrame, alpha: np.ndarray, keys: Sequence[str], params: DecisionParams
) -> np.ndarray:
    """States after each row's integration, carried along the ``keys`` sequences.

    Parameters
    ----------
    table : pandas.DataFrame
        Rows with ``keys`` and ``trial``.
    alpha : numpy.ndarray
        Each row's drive (NaN: unknown, the state is carried unchanged).
    keys : sequence of str
        ``PICKUP.sequence`` or ``PASS.sequence`` (:class:`DecisionKind`).
    params : DecisionParams
        Euler steps and step size.

    Returns
    -------
    numpy.ndarray
        The states, in the table's row order.

    Examples
    --------
    >>> t = pd.DataFrame({"block": [1, 1], "trial": [2, 1]})
    >>> (carried_states(t, np.array([0.2, -1.0]), ["block"], DecisionParams()) > 0).tolist()
    [True, True]
    """
    order, start = sequence_order(table, keys)
    x = np.empty(len(table))
    x[order] = integrate_sequences(
        np.asarray(alpha, dtype=float)[order], start, n_steps=params.n_steps, step=params.step
    )
    return x
