"""Figures of the decision system: potential landscapes (paper, Figure 2) and hysteresis."""

from __future__ import annotations

from collections.abc import Sequence

import matplotlib.pyplot as plt
import numpy as np
import pandas as pd
from matplotlib.axes import Axes

from papa_analysis.errors import InputError
from papa_analysis.model.decision import CRITICAL_ALPHA, fixed_points, hysteresis_sweep, potential
from papa_analysis.plotting import Plot, axes_or_new

DEFAULT_ALPHAS: tuple[float, ...] = (-0.6, -0.3, 0.0, 0.3, 0.6)


def plot_potentials(
    alphas: Sequence[float] = DEFAULT_ALPHAS,
    *,
    x_range: tuple[float, float] = (-1.6, 1.6),
    ax: Axes | None = None,
) -> Plot:
    """Draw ``V(x) = alpha x - x^2/2 + x^4/4`` for each alpha, as in the paper's Figure 2.

    Parameters
    ----------
    alphas : sequence of float
        Drive values, one curve each.
    x_range : (float, float)
        Range of the decision state ``x``.
    ax : matplotlib Axes, optional
        Where to draw; a new figure when omitted.

    Returns
    -------
    Plot
        The axes, and the data drawn: ``alpha, x, V``.

    Examples
    --------
    >>> drawn = plot_potentials([0.0])
    >>> round(float(drawn.data["V"].min()), 3)
    -0.25
    """
    a = np.asarray(list(alphas), dtype=float)
    if a.size == 0 or not np.all(np.isfinite(a)):
        raise InputError(f"plot_potentials: alphas must be non-empty and finite, got {a!r}")
    if not x_range[0] < x_range[1]:
        raise InputError(f"plot_potentials: x_range must be (low, high), got {x_range!r}")
    ax = axes_or_new(ax, (6, 4))
    x = np.linspace(*x_range, 401)
    rows = []
    colors = plt.get_cmap("coolwarm")(np.linspace(0, 1, a.size))
    for alpha, color in zip(a, colors, strict=True):
        v = potential(x, alpha)
        ax.plot(x, v, color=color, label=f"α = {alpha:+.2f}")
        rows.append(pd.DataFrame({"alpha": alpha, "x": x, "V": v}))
    ax.axvline(0, color="0.7", lw=0.8)
    ax.set(
        xlabel="decision state x  (x > 0: act)",
        ylabel="potential V(x)",
        title="Decision potential for a sweep of α",
    )
    ax.legend(fontsize=8)
    return Plot(ax, pd.concat(rows, ignore_index=True))


def plot_hysteresis(
    *,
    alpha_max: float = 0.6,
    n_values: int = 121,
    updates_per_alpha: int = 20,
    ax: Axes | None = None,
) -> Plot:
    """Draw the fixed points against alpha and a sweep of alpha up then down.

    The sweep starts at ``x = 1`` (act) for ``alpha = -alpha_max`` and integrates from the
    current state at each value, as the agent does, so it switches only beyond
    ``+alpha_c`` going up and beyond ``-alpha_c`` coming down.

    Parameters
    ----------
    alpha_max : float
        The sweep runs over ``[-alpha_max, alpha_max]``.
    n_values : int
        Alpha values per direction.
    updates_per_alpha : int
        Model updates (of 100 Euler steps) at each alpha value.
    ax : matplotlib Axes, optional
        Where to draw.

    Returns
    -------
    Plot
        The axes, and the data drawn: ``curve`` ("stable", "unstable", "sweep up",
        "sweep down"), ``alpha``, ``x``.

    Examples
    --------
    >>> drawn = plot_hysteresis(n_values=11)
    >>> sorted(drawn.data["curve"].unique())
    ['stable', 'sweep down', 'sweep up', 'unstable']
    """
    if not (np.isfinite(alpha_max) and alpha_max > CRITICAL_ALPHA):
        raise InputError(
            f"plot_hysteresis: alpha_max must exceed the critical {CRITICAL_ALPHA:.3f} for the "
            f"sweep to switch, got {alpha_max!r}"
        )
    ax = axes_or_new(ax, (6, 4))
    up = np.linspace(-alpha_max, alpha_max, n_values)
    sweep = hysteresis_sweep(
        np.concatenate([up, up[::-1]]), x0=1.0, updates_per_alpha=updates_per_alpha
    )
    fp = fixed_points(np.linspace(-alpha_max, alpha_max, 4 * n_values + 1))
    parts = []
    for stable, style, label in ((True, "-", "stable"), (False, ":", "unstable")):
        pts = fp[fp["stable"] == stable]
        ax.plot(
            pts["alpha"],
            pts["x"],
            style,
            color="0.4",
            lw=0 if stable else 1,
            marker="." if stable else None,
            ms=2,
            label=f"{label} fixed points",
        )
        parts.append(pd.DataFrame({"curve": label, "alpha": pts["alpha"], "x": pts["x"]}))
    halves = {"sweep up": sweep.iloc[:n_values], "sweep down": sweep.iloc[n_values:]}
    for (label, half), color in zip(halves.items(), ("tab:red", "tab:blue"), strict=True):
        ax.plot(half["alpha"], half["x"], color=color, lw=1.8, label=label)
        parts.append(pd.DataFrame({"curve": label, "alpha": half["alpha"], "x": half["x"]}))
    for sign in (-1, 1):
        ax.axvline(sign * CRITICAL_ALPHA, color="0.6", ls="--", lw=0.8)
    ax.set(
        xlabel="drive α",
        ylabel="decision state x",
        title="Bistability and hysteresis (α_c = 2/(3√3))",
    )
    ax.legend(fontsize=8)
    return Plot(ax, pd.concat(parts, ignore_index=True))
