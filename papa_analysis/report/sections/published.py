"""The exit questionnaire (Table 2) and the check of the paper's published statistics."""

from __future__ import annotations

from papa_analysis.errors import NotIdentifiableError
from papa_analysis.io.dataset import Dataset
from papa_analysis.report.document import Section, Table, Text
from papa_analysis.report.runner import Context, Stage
from papa_analysis.stats import check_published, questionnaire_counts


def build_questionnaire(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Counts per question and answer."""
    if dataset.questionnaire is None or dataset.questionnaire.empty:
        raise NotIdentifiableError("the dataset has no questionnaire table")
    section.add(
        Table(
            "questionnaire_counts",
            questionnaire_counts(dataset.questionnaire),
            "Answers per exit question (cf. Table 2).",
        )
    )


def build_check(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Recompute every reported test from the paper's printed summary numbers."""
    table = check_published()
    bad = table[~table["agrees"].astype(bool)]
    section.add(
        Text(
            f"Each reported F, p, post hoc p and Bayes factor recomputed from the paper's own "
            f"printed means, SDs and Ns (over the rounding range of the printed inputs): "
            f"{len(table) - len(bad)} of {len(table)} figures agree within rounding; each "
            "disagreement is explained in its note. This does not use the dataset."
        ),
        Table("published_check", table, "One row per published figure."),
    )


STAGES = [
    Stage("questionnaire", "Exit questionnaire", "Section 4.2.3, Table 2", build_questionnaire),
    Stage("published", "Check of the published statistics", "Sections 4.2.1-4.2.2", build_check),
]
