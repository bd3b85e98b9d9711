"""Group statistics: descriptives, one-way ANOVA, Tukey HSD and the JZS Bayesian ANOVA.

Every test has a raw-data form (one row per unit of analysis) and a ``*_from_summary`` form
(N, mean and SD per group, or F with its df) so that published results can be recomputed.
:mod:`~papa_analysis.stats.measures` computes the study's measures at their units of
analysis and compares them across conditions; :mod:`~papa_analysis.stats.published` checks
the paper's reported statistics against each other.
"""

from papa_analysis.stats.anova import anova, anova_from_summary, tukey, tukey_from_summary
from papa_analysis.stats.bayes import bayes_anova, bayes_anova_from_summary
from papa_analysis.stats.describe import describe_groups
from papa_analysis.stats.measures import (
    GroupComparison,
    compare_groups,
    division_of_labour,
    emd_comparisons,
    pass_percentages,
    questionnaire_counts,
)
from papa_analysis.stats.published import check_published, format_check, load_published
from papa_analysis.stats.summary import GroupSummary, combine_groups

__all__ = [
    "GroupComparison",
    "GroupSummary",
    "anova",
    "anova_from_summary",
    "bayes_anova",
    "bayes_anova_from_summary",
    "check_published",
    "combine_groups",
    "compare_groups",
    "describe_groups",
    "division_of_labour",
    "emd_comparisons",
    "format_check",
    "load_published",
    "pass_percentages",
    "questionnaire_counts",
    "tukey",
    "tukey_from_summary",
]
