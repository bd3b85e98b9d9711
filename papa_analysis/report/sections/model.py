"""The task layout (Figure 3) and the model: decision potentials (Figure 2), hysteresis."""

from __future__ import annotations

from papa_analysis.geometry import TaskGeometry
from papa_analysis.io.dataset import Dataset
from papa_analysis.model.decision import CRITICAL_ALPHA
from papa_analysis.model.plot import plot_hysteresis, plot_potentials
from papa_analysis.paper_results import finding
from papa_analysis.report.document import Comparison, Figure, Section, Table, Text
from papa_analysis.report.figures import task_layout_figure
from papa_analysis.report.runner import Context, Stage
from papa_analysis.report.sections._common import new_axes


def build(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Figure 2 and the bifurcation diagram of the decision system (no data needed)."""
    fig, (left, right) = new_axes(2)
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
            from_data=False,
        )
    )


def build_task(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Figure 3's layout drawn from the geometry stored with the dataset."""
    fig, places = task_layout_figure(dataset.geometry)
    default = dataset.geometry == TaskGeometry()
    section.add(
        Text(
            "The table seen from above in the table frame: x along the table from the "
            "disc-appearance end, y from side A's edge to side B's. "
            + (
                "This dataset uses the default geometry; `papa_analysis.geometry.SOURCES` "
                "says which numbers the paper states and which are assumed."
                if default
                else "This dataset stores its own geometry (datapackage.json), drawn here."
            )
        ),
        Figure(
            "fig3_task_layout",
            fig,
            f"Appearance box, the {len(dataset.geometry.targets)} target(s) and both rest "
            "positions of this dataset (cf. Figure 3).",
        ),
        Table("task_layout_places", places, "Centre of each place drawn (m).", "{:.3f}"),
    )


STAGES = [
    Stage("task", "The task layout", "Section 2.1.2, Figure 3", build_task),
    Stage("model", "The decision model", "Section 1.2, Figure 2", build),
]
