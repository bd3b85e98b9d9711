"""HHI decisions: the C4.5 trees of pick-up and pass (section 2.2.1), and the decision
model's trial-by-trial validation and fitted parameters (section 3.1)."""

from __future__ import annotations

import warnings

import pandas as pd

from papa_analysis.coverage import no_block, sessions_without_phase, warn_left_out
from papa_analysis.decisions import decision_tree_analysis, model_prediction, tree_figure
from papa_analysis.decisions.analysis import paper_tree
from papa_analysis.decisions.datasets import decision_tables
from papa_analysis.errors import NotIdentifiableError
from papa_analysis.fit import fit_pass, fit_pickup
from papa_analysis.io.dataset import Dataset
from papa_analysis.model import DecisionParams
from papa_analysis.paper_results import finding
from papa_analysis.report.document import Code, Comparison, Figure, Section, Table, Text
from papa_analysis.report.runner import Context, SessionWork, Stage
from papa_analysis.report.sections._common import (
    by_session,
    join_tables,
    require_two_actors,
    sessions_of,
    verdict,
)
from papa_analysis.schema import STUDY_PHASES

#: What the paper's final tree of each decision holds: for every group, the final tree must
#: keep at least one attribute whose name contains one of the group's stems (body size:
#: height, arm length and waist height all scale with stature).
PAPER_ATTRIBUTES: dict[str, tuple[tuple[str, tuple[str, ...]], ...]] = {
    "pickup": (
        ("a hand-to-disc distance", ("hand_disc_distance",)),
        ("a body-size attribute", ("height", "arm_length")),
    ),
    "pass": (("a resting-hand-to-target distance", ("rest_target_distance",)),),
}


def paper_pattern_kept(decision: str, attributes: set[str]) -> tuple[bool, str]:
    """Whether a final tree's attributes hold the paper's pattern, and the rule as text."""
    groups = PAPER_ATTRIBUTES[decision]
    kept = all(any(stem in a for a in attributes for stem in stems) for _, stems in groups)
    return kept, "same when the tree keeps " + " and ".join(name for name, _ in groups)


def _session_tables(one: Dataset, ctx: Context) -> dict[str, pd.DataFrame] | None:
    """One HHI session's pick-up and pass decision tables (None without an experimental
    block: the whole-study table leaves that session out, and says so)."""
    if sessions_without_phase(one.blocks, STUDY_PHASES):
        return None
    return decision_tables(one, ("pickup", "pass"), conditions=("HHI",), phases=STUDY_PHASES)


#: The HHI decision tables, built one session at a time (the hand positions at each
#: disc's appearance come from the frames).
DECISION_TABLES = SessionWork("decision-tables", _session_tables, conditions=("HHI",))


def hhi_table(dataset: Dataset, ctx: Context, decision: str) -> pd.DataFrame:
    """The HHI decision table of ``decision``, as ``decision_table`` builds it whole."""
    require_two_actors(dataset)
    if not sessions_of(dataset, "HHI"):
        raise NotIdentifiableError("the dataset has no HHI sessions")
    parts = ctx.session_results(DECISION_TABLES)
    unusable = sorted(sid for sid, tables in parts if tables is None)
    warn_left_out("decision table", "session", unusable, no_block(STUDY_PHASES))
    usable = [tables[decision] for tables in by_session(parts) if tables is not None]
    if not usable:
        raise NotIdentifiableError("no HHI session has an experimental block")
    return join_tables(usable)


def build_trees(dataset: Dataset, ctx: Context, section: Section, decision: str) -> None:
    """C4.5 (J48 -M 50, 10-fold CV) with the paper's attribute exclusion, of one decision
    (the stage's two parts, built side by side)."""
    table = hhi_table(dataset, ctx, decision)
    if decision == "pickup":
        section.add(
            Text(
                "C4.5 as Weka's J48 builds it (confidence 0.25, minimum node size 50), "
                "10-fold cross-validation; an attribute is excluded when the tree does not "
                "use it or removing it changes the CV accuracy by less than 3 points."
            )
        )
    title = {"pickup": "Pick-up decision", "pass": "Pass decision"}[decision]
    result = decision_tree_analysis(table, decision, random_state=ctx.random_state, jobs=ctx.jobs)
    paper = paper_tree(decision)
    section.add(
        Text(
            f"*{title}*: {result.n} decisions, CV accuracy "
            f"{100 * result.accuracy:.1f} % (paper {100 * paper['accuracy']:.0f} %)."
        ),
        Code(result.tree_text or "(a single leaf)"),
    )
    if result.tree is not None:
        fig = tree_figure(result.tree).ax.figure
        section.add(
            Figure(
                f"tree_{decision}",
                fig,
                f"The final {decision} tree, {result.tree.n_leaves_} leaves: each row a "
                "node, its branch test then its own test, or at a leaf the class and "
                "(weight/errors) as Weka prints them.",
            )
        )
    section.add(
        Table(f"tree_{decision}_summary", result.summary, "Ours beside the paper's."),
        Table(f"tree_{decision}_attributes", result.attributes, "Final attributes."),
        Table(f"tree_{decision}_elimination", result.steps, "Each elimination step."),
    )
    used = set(result.attributes["attribute"])
    kept, rule = paper_pattern_kept(decision, used)
    section.comparisons.append(
        Comparison(
            f"{decision} tree: attributes kept and CV accuracy",
            paper["where"],
            f"{paper['attributes']}; {100 * paper['accuracy']:.0f} %",
            f"{', '.join(sorted(used)) or '(none)'}; {100 * result.accuracy:.1f} %",
            verdict(kept),
            rule,
        )
    )


def simulated_humans_height_exponent(dataset: Dataset) -> float | None:
    """The simulated humans' ``pickup_height_exponent`` from a simulated dataset's
    provenance (None for recorded data or a provenance without it)."""
    if not dataset.meta.simulated:
        return None
    population = dataset.meta.provenance.get("config", {}).get("population", {})
    value = population.get("pickup_height_exponent") if isinstance(population, dict) else None
    return float(value) if isinstance(value, int | float) else None


def build_model(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Pick-ups predicted from equations (5)-(6) per HHI pair, and sigma/delta fitted."""
    pickups = hhi_table(dataset, ctx, "pickup")
    pred = model_prediction(pickups, "pickup")
    mean = float(pred.summary.set_index("statistic").loc["mean", "ours"])
    section.add(
        Text(
            "Each trial's pick-up predicted from equations (5)-(6) with sigma = 2.8, the "
            "hands at the disc's appearance, heights and arm lengths, the decision state "
            "carried from trial to trial as in the agent."
        ),
        Table("model_prediction_pairs", pred.pairs, "Accuracy per HHI pair."),
        Table("model_prediction_summary", pred.summary, "Ours beside the paper's."),
    )
    humans_gamma = simulated_humans_height_exponent(dataset)
    model_gamma = DecisionParams().pickup_height_exponent
    if humans_gamma is not None and humans_gamma != model_gamma:
        own = model_prediction(
            pickups, "pickup", params=DecisionParams(pickup_height_exponent=humans_gamma)
        )
        own_mean = float(own.summary.set_index("statistic").loc["mean", "ours"])
        section.add(
            Text(
                f"The simulated humans weigh a disc's distance by (height / 1.70) ** "
                f"{humans_gamma:g}, the model by (height / 1.70) ** {model_gamma:g} "
                "(docs/simulation.md, body size in the pick-up decision); scored with the "
                f"humans' own rule the model predicts {100 * own_mean:.1f} % per pair."
            ),
            Table(
                "model_prediction_summary_humans_rule",
                own.summary,
                "The same prediction with the simulated humans' height exponent.",
            ),
        )
    printed = finding("model_pickup_accuracy")
    section.comparisons.append(
        Comparison(
            "pick-up decisions predicted by the model per pair (sigma = 2.8)",
            printed["where"],
            f"{printed['mean_pct']} % (SD {printed['sd_pct']} %, "
            f"{printed['min_pct']}-{printed['max_pct']} %)",
            f"{100 * mean:.1f} %",
            verdict(mean > 0.5),
            "same when the model predicts better than chance",
        )
    )
    options = {
        "conditions": ["HHI"],
        "random_state": ctx.random_state,
        "jobs": ctx.jobs,
        "executor": ctx.executor,
    }
    fits = [fit_pickup(pickups, **options), fit_pass(hhi_table(dataset, ctx, "pass"), **options)]
    section.add(
        Text(
            "sigma and delta fitted to the HHI decisions by maximum likelihood "
            "(logistic in the carried decision state; docs/fitting.md), pooled, delta "
            "from height; Wald 95 % intervals, accuracy on held-out blocks."
        )
    )
    for fit in fits:
        section.add(Table(f"fit_{fit.decision}", fit.table(), f"Fitted {fit.decision} parameters."))
        for message in fit.warnings:
            section.add(Text(f"Fit warning ({fit.decision}): {message}"))
            # also in the report's warnings section, where every doubt is gathered
            warnings.warn(f"fit ({fit.decision}): {message}", UserWarning, stacklevel=2)


STAGES = [
    Stage(
        "trees",
        "Decision trees (HHI)",
        "Section 2.2.1",
        build_trees,
        sessions=(DECISION_TABLES,),
        parts=("pickup", "pass"),
        weight=9,
    ),
    Stage(
        "model-validation",
        "Decision model: validation and fitted parameters",
        "Section 3.1",
        build_model,
        sessions=(DECISION_TABLES,),
        weight=13,
    ),
]
