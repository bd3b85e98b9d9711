"""The model: decision potentials (Figure 2) and hysteresis."""

from __future__ import annotations

from papa_analysis.io.dataset import Dataset
from papa_analysis.model.decision import CRITICAL_ALPHA
from papa_analysis.model.plot import plot_hysteresis, plot_potentials
from papa_analysis.paper_results import finding
from papa_analysis.report.document import Comparison, Figure, Section, Text
from papa_analysis.report.runner import Context, Stage
from papa_analysis.report.sections._common import new_axes


def build(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Figure 2 and the bifurcation diagram of the decision system (no data needed)."""
    fig, (left, right) = new_axes(2, width=5.5)
    plot_potentials(ax=left)
    plot_hysteresis(ax=right)
    section.add(
        Text(
            "Pick-up and pass decisions follow x' = -α + x - x³ (equations 3 and 5), integrated "
            "from the current state at every update, so a decision persists until the drive α "
            f"passes ±α_c = 2/(3√3) ≈ {CRITICAL_ALPHA:.3f}."
        ),
        Figure(
            "fig2_potentials_hysteresis",
            fig,
            "Left: V(x) = αx − x²/2 + x⁴/4 for a sweep of α (cf. Figure 2). Right: fixed "
            "points and a sweep of α up (red) and down (blue) from the current state.",
        ),
    )
    paper = finding("critical_alpha")
    section.comparisons.append(
        Comparison(
            "critical drive α_c of the decision system",
            paper["where"],
            f"{paper['relation']} ±{paper['value']}",
            f"±{CRITICAL_ALPHA:.3f}",
            "same",
            "exact saddle-node value of x' = -α + x - x³; the paper's figure is approximate",
        )
    )


STAGES = [Stage("model", "The decision model", "Section 1.2, Figure 2", build)]
