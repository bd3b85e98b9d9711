"""HHI vs HAI: division of labour (Table 1), pass percentages (Figure 7), trajectory heat maps
per condition (Figure 8) and their earth mover's distances at pair and individual level."""

from __future__ import annotations

import warnings
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from papa_analysis.coverage import (
    ONE_ACTOR,
    no_block,
    one_person_sessions,
    sessions_without_phase,
    warn_left_out,
)
from papa_analysis.errors import NotIdentifiableError
from papa_analysis.heatmaps import (
    Signatures,
    dataset_signatures,
    mean_emd_per_unit,
    pairwise_emd,
    trajectory_histogram,
)
from papa_analysis.io.dataset import Dataset
from papa_analysis.paper_results import (
    printed_anova,
    printed_bf10,
    printed_group,
    printed_tukey,
    published_test,
)
from papa_analysis.report.document import Comparison, Figure, Missing, Section, Table, Text
from papa_analysis.report.figures import MIN_UNITS, condition_heatmaps, group_values_axes
from papa_analysis.report.render import PAGE_WIDTH_IN
from papa_analysis.report.runner import Context, SessionWork, Stage
from papa_analysis.report.sections._common import (
    ALPHA,
    by_session,
    fmt_p,
    join_tables,
    new_axes,
    require_two_actors,
    sessions_of,
    verdict,
)
from papa_analysis.schema import STUDY_CONDITIONS, STUDY_PHASES
from papa_analysis.stats import division_of_labour, emd_comparisons, pass_percentages
from papa_analysis.stats.measures import GroupComparison

CONDITIONS = STUDY_CONDITIONS
#: Per EMD level: the HAI groups, and the HHI group each is compared with (Tukey).
EMD_GROUPS: dict[str, tuple[tuple[str, str], str]] = {
    "pair": (("HAI-deception", "HAI-informed"), "HHI"),
    "individual": (("agent in HAI", "human in HAI"), "human in HHI"),
}


def _mean(group: str) -> str:
    """The printed mean pass percentage of a group or subgroup of the paper's Figure 7."""
    test = published_test("pass_percentages")
    return next(g["mean"] for g in test["groups"] + test["subgroups"] if g["name"] == group)


def _require_hai(dataset: Dataset) -> None:
    require_two_actors(dataset)
    if not sessions_of(dataset, "HAI-deception", "HAI-informed"):
        raise NotIdentifiableError(
            "the dataset has no HAI sessions, so there is nothing to compare the HHI pairs with"
        )


def _comparison_tables(section: Section, name: str, result: GroupComparison) -> None:
    for part in ("groups", "anova", "tukey", "bayes", "subgroups"):
        table = getattr(result, part)
        if table is not None:
            section.add(Table(f"{name}_{part}", table, f"{result.measure}: {part}."))
    if result.notes:
        section.add(Text("Notes: " + " ".join(result.notes)))


def _group_figure(result: GroupComparison, name: str, ylabel: str, title: str, ref: str) -> Figure:
    """One panel of Figure 7: each group's mean ± SD (SD from 3 units up) and every unit."""
    fig, (ax,) = new_axes(1, width=0.7 * PAGE_WIDTH_IN, height=2.8)
    drawn = group_values_axes(
        ax, result.values, result.between, result.dv, CONDITIONS, ylabel=ylabel, title=title
    )
    few = drawn.loc[~drawn["sd_drawn"], "group"].tolist()
    if few:
        warnings.warn(
            f"{result.measure}: fewer than {MIN_UNITS} units in {', '.join(few)}; "
            "no SD bar drawn there",
            UserWarning,
            stacklevel=2,
        )
    spread = "" if not few else f" No SD bar where a group has fewer than {MIN_UNITS} units."
    return Figure(name, fig, f"{title}: mean ± SD and each {result.unit} {ref}.{spread}")


def _tukey_p(result: GroupComparison, a: str, b: str) -> tuple[float, float]:
    """Tukey p of groups a vs b and the mean difference b - a."""
    t = result.tukey
    if t is None:
        return np.nan, np.nan
    row = t[
        ((t["group_a"] == a) & (t["group_b"] == b)) | ((t["group_a"] == b) & (t["group_b"] == a))
    ]
    if row.empty:
        return np.nan, np.nan
    r = row.iloc[0]
    diff = r["mean_b"] - r["mean_a"] if r["group_a"] == a else r["mean_a"] - r["mean_b"]
    return float(r["p_tukey"]), float(diff)


def informed_pass_more(result: GroupComparison) -> bool:
    """The paper's pass finding: HAI-informed actors pass more than HHI ones (Tukey, alpha).

    ``result`` is :func:`~papa_analysis.stats.pass_percentages`'s comparison.
    """
    p_inf, diff_inf = _tukey_p(result, "HHI", "HAI-informed")
    return bool(diff_inf > 0 and p_inf < ALPHA)


def hhi_more_variable(result: GroupComparison, level: str) -> tuple[bool, list[str]]:
    """The paper's EMD finding at ``level`` ("pair" or "individual"): the ANOVA and both
    Tukey contrasts of HHI with the HAI groups significant, HHI the larger.

    Returns the verdict and the contrasts as text (``"HHI vs HAI-deception: p = .01"``).
    """
    others, base = EMD_GROUPS[level]
    contrasts = [_tukey_p(result, base, o) for o in others]
    p = float(result.anova["p"].iloc[0]) if result.anova is not None else np.nan
    found = p < ALPHA and all(d < 0 and q < ALPHA for q, d in contrasts)
    text = [f"{base} vs {o}: {fmt_p(q)}" for o, (q, _) in zip(others, contrasts, strict=True)]
    return bool(found), text


def build_division(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Division of labour per pair across conditions, with the JZS Bayesian ANOVA."""
    _require_hai(dataset)
    result = division_of_labour(dataset.trials, dataset.blocks, dataset.sessions)
    section.add(
        Text(
            "Per pair: |share of trials in which one actor initiated the pick-up − the "
            "other's|, in percent, compared across conditions."
        )
    )
    section.add(
        _group_figure(
            result,
            "fig7_division_of_labour",
            "difference in pick-ups (%)",
            "Division of labour per pair",
            "(cf. Figure 7, left)",
        )
    )
    _comparison_tables(section, "division_of_labour", result)
    if result.anova is None or result.bayes is None:
        return
    f, p = float(result.anova["F"].iloc[0]), float(result.anova["p"].iloc[0])
    bf = float(result.bayes["bf10"].iloc[1])
    hhi = result.groups.set_index(result.between).loc["HHI"]
    section.comparisons += [
        Comparison(
            "division of labour, HHI pairs (%)",
            "Section 4.2.1",
            printed_group("division_of_labour", "HHI"),
            f"M = {hhi['mean']:.1f}, SD = {hhi['sd']:.1f}, N = {int(hhi['n'])}",
            verdict(hhi["mean"] < 20),
            "pairs share the pick-ups (mean difference < 20 %)",
        ),
        Comparison(
            "division of labour across conditions",
            "Table 1",
            f"BF10 = {printed_bf10('division_of_labour')} ({printed_anova('division_of_labour')})",
            f"BF10 = {bf:.3f} (F({int(result.anova['df_between'].iloc[0])}, "
            f"{int(result.anova['df_within'].iloc[0])}) = {f:.2f}, {fmt_p(p)})",
            verdict(p >= ALPHA and bf < 1),
            "no difference: ANOVA not significant and evidence for the null (BF10 < 1)",
        ),
    ]


def build_passes(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Passes per pick-up per actor, by condition (and agents vs humans within HAI)."""
    _require_hai(dataset)
    result = pass_percentages(
        dataset.trials, dataset.blocks, dataset.sessions, dataset.participants
    )
    values = result.values
    section.add(
        Text(
            "Per actor: passes / pick-ups in percent; HAI groups hold the human and the "
            "agent of each session."
        ),
        _group_figure(
            result,
            "fig7_pass_percentages",
            "passes per pick-up (%)",
            "Pass percentages per actor",
            "(cf. Figure 7, right)",
        ),
        Table("pass_percentages_values", values, "One row per actor."),
    )
    _comparison_tables(section, "pass_percentages", result)
    if result.anova is None:
        return
    p_inf, diff_inf = _tukey_p(result, "HHI", "HAI-informed")
    f, p = float(result.anova["F"].iloc[0]), float(result.anova["p"].iloc[0])
    section.comparisons.append(
        Comparison(
            "pass percentage per actor: HAI-informed vs HHI (the paper's test)",
            "Section 4.2.1, Figure 7",
            f"{printed_anova('pass_percentages')}; Tukey informed vs HHI p "
            f"{printed_tukey('pass_percentages', 'HAI-informed', 'HHI')}",
            f"F = {f:.2f}, {fmt_p(p)}; informed − HHI {diff_inf:+.1f} points, Tukey {fmt_p(p_inf)}",
            verdict(informed_pass_more(result)),
            "same when informed > HHI at alpha = .05; HAI groups hold humans and agents",
        )
    )
    humans = values[values["kind"] == "human"]
    informed = humans.loc[humans[result.between] == "HAI-informed", result.dv].dropna()
    hhi_humans = humans.loc[humans[result.between] == "HHI", result.dv].dropna()
    if len(informed) > 1 and len(hhi_humans) > 1:
        welch = stats.ttest_ind(informed, hhi_humans, equal_var=False, alternative="greater")
        section.comparisons.append(
            Comparison(
                "informed participants pass more than HHI participants (humans only)",
                "Sections 4.2.1 and 5.1.2",
                f"{_mean('HAI-informed humans')} % vs {_mean('HHI')} % (significantly more)",
                f"{informed.mean():.1f} % vs {hhi_humans.mean():.1f} %, one-sided Welch "
                f"t({welch.df:.1f}) = {welch.statistic:.2f}, {fmt_p(welch.pvalue)}",
                verdict(welch.pvalue < ALPHA),
                "the paper's conclusion about the participants themselves",
            )
        )
    hhi = result.groups.set_index(result.between).loc["HHI"]
    section.comparisons.append(
        Comparison(
            "HHI pass rate per actor (%)",
            "Section 4.2.1",
            printed_group("pass_percentages", "HHI"),
            f"M = {hhi['mean']:.1f}, SD = {hhi['sd']:.1f}, N = {int(hhi['n'])}",
            verdict(15 <= hhi["mean"] <= 35),
            "within the 15-35 % band",
        )
    )


def _session_trajectories(one: Dataset, ctx: Context) -> dict[str, Any]:
    """One session's Figure 8 histogram and frame rows, and its pair and actor signatures
    (None for a session without an experimental block, which the EMDs leave out)."""
    usable = not sessions_without_phase(one.blocks, STUDY_PHASES)
    pair = usable and not one_person_sessions(one.blocks)
    return {
        "heatmap": trajectory_histogram(one.frames, bins="figure8", geometry=one.geometry),
        "rows": len(one.frames),
        "pair": dataset_signatures(one, level="pair", phases=STUDY_PHASES) if pair else None,
        "actor": dataset_signatures(one, level="actor", phases=STUDY_PHASES) if usable else None,
    }


TRAJECTORIES = SessionWork("trajectories", _session_trajectories)


def _joined_signatures(parts: list[Signatures]) -> Signatures:
    """The sessions' signatures as one stack, in session order."""
    return Signatures(
        join_tables([p.index for p in parts]),
        np.concatenate([p.counts for p in parts]),
        parts[0].x_edges,
        parts[0].y_edges,
    )


def build_trajectories(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Heat maps per condition and EMD between trajectory signatures (pair and individual).

    Runs on any dataset with hand positions: with one condition only, the heat map and the
    EMDs within that condition are shown and the across-condition tests are left out.
    """
    parts = ctx.session_results(TRAJECTORIES)
    fig, panels = condition_heatmaps(
        {sid: (p["heatmap"], p["rows"]) for sid, p in parts},
        dataset.sessions,
        dataset.geometry,
        CONDITIONS,
    )
    section.add(
        Figure(
            "fig8_heatmaps_by_condition",
            fig,
            "Hand positions of every session of each condition on the 150 x 133 grid, "
            "64-level colour map (cf. Figure 8).",
        ),
        Table("heatmap_panels", panels, "Sessions and frame rows behind each heat map."),
    )
    pairs, actors, results = emd_levels(ctx)
    section.add(
        Text(
            "Signatures: 50 x 62 histograms of hand positions per block, per pair and per "
            "actor; EMD with city-block ground distance between signatures of the same "
            "block and group (actors: also standing on the same side), in metres; each "
            "unit's mean EMD to the others is averaged over blocks (the paper prints a "
            "different unit, so only directions and significance are compared)."
        ),
        Table(
            "emd_pairwise_pair_level", pairs, "EMD between pairs of the same condition and block."
        ),
        Table(
            "emd_pairwise_individual_level",
            actors,
            "EMD between actors of the same group, block and side.",
        ),
    )
    for level in ("pair", "individual"):
        if level not in results:
            section.add(Missing(f"the {level}-level EMD", "no two units share a group and block"))
    section.add(_emd_figure(results))
    for level, result in results.items():
        _comparison_tables(section, f"emd_{level}", result)
        if sessions_of(dataset, "HAI-deception", "HAI-informed") and sessions_of(dataset, "HHI"):
            _emd_verdicts(section, level, result)


def emd_levels(ctx: Context) -> tuple[pd.DataFrame, pd.DataFrame, dict[str, GroupComparison]]:
    """The EMDs between pairs and between actors, and each level's comparison of groups.

    From the :data:`TRAJECTORIES` work of ``ctx``. Returns the pair-level and the
    individual-level pairwise EMD tables and, per level with EMDs (``"pair"``,
    ``"individual"``), the comparison of each unit's mean EMD across groups.

    Raises
    ------
    NotIdentifiableError
        If no session has an experimental block or no two signatures can be compared.
    """
    parts = ctx.session_results(TRAJECTORIES)
    unusable = sorted(sid for sid, p in parts if p["actor"] is None)
    warn_left_out("signatures", "session", unusable, no_block(STUDY_PHASES))
    alone = sorted(sid for sid, p in parts if p["actor"] is not None and p["pair"] is None)
    warn_left_out("pair signatures", "session", alone, ONE_ACTOR)
    usable = [p for p in by_session(parts) if p["actor"] is not None]
    if not usable:
        raise NotIdentifiableError("no session has an experimental block to take signatures of")
    actor_sig = _joined_signatures([p["actor"] for p in usable]).without_empty()
    pair_parts = [p["pair"] for p in usable if p["pair"] is not None]
    pair_sig = _joined_signatures(pair_parts).without_empty() if pair_parts else None
    engine = {"jobs": ctx.jobs, "executor": ctx.executor, "progress": False}
    pairs = (
        pairwise_emd(pair_sig, within=("condition", "block"), **engine)
        if pair_sig is not None
        else pd.DataFrame()
    )
    # Actors are compared only with actors standing on the same side in the same block: in
    # HHI half the humans of a block stand on each side, while every HAI human starts on
    # side A, so comparing across sides would make HHI look variable by design alone.
    actors = pairwise_emd(actor_sig, within=("agent_group", "block", "side"), **engine)
    if pairs.empty and actors.empty:
        raise NotIdentifiableError(
            "no two signatures share a condition and block, so no EMD can be computed"
        )
    results = {}
    for level, emd, group, drop in (
        ("pair", pairs, "condition", []),
        ("individual", actors, "agent_group", ["side"]),
    ):
        if not emd.empty:
            per_unit = mean_emd_per_unit(emd.drop(columns=drop))
            results[level] = emd_comparisons(per_unit, group=group)["emd"]
    return pairs, actors, results


def _emd_figure(results: dict[str, GroupComparison]) -> Figure:
    fig, axes = new_axes(len(results), height=2.8)
    orders = {"pair": CONDITIONS, "individual": ("human in HHI", "human in HAI", "agent in HAI")}
    for ax, (level, result) in zip(axes, results.items(), strict=True):
        group_values_axes(
            ax, result.values, result.between, "emd", orders[level],
            ylabel="mean EMD to the others (m)", title=f"{level} level",
        )  # fmt: skip
        ax.tick_params(axis="x", labelrotation=15)
    return Figure(
        "emd_by_group",
        fig,
        "Each unit's mean EMD to the others of its group and block: mean ± SD (from 3 units "
        "up) and every unit.",
    )


def _emd_verdicts(section: Section, level: str, result: GroupComparison) -> None:
    if result.anova is None:
        return
    f, p = float(result.anova["F"].iloc[0]), float(result.anova["p"].iloc[0])
    df = f"F({int(result.anova['df_between'].iloc[0])}, {int(result.anova['df_within'].iloc[0])})"
    printed = printed_anova(f"emd_{'pairs' if level == 'pair' else 'individuals'}")
    found, contrasts = hhi_more_variable(result, level)
    section.comparisons.append(
        Comparison(
            f"EMD, {level} level: HHI more variable than each HAI group",
            "Section 4.2.2",
            printed,
            f"{df} = {f:.2f}, {fmt_p(p)}; Tukey " + ", ".join(contrasts),
            verdict(found),
            "same when the ANOVA and both HHI contrasts are significant with HHI the larger",
        )
    )


STAGES = [
    Stage("division", "Division of labour (HHI vs HAI)", "Section 4.2.1, Table 1", build_division),
    Stage(
        "pass-percentages", "Pass percentages (HHI vs HAI)", "Section 4.2.1, Figure 7", build_passes
    ),
    Stage(
        "trajectories",
        "Trajectory heat maps and EMD",
        "Section 4.2.2, Figure 8",
        build_trajectories,
        sessions=(TRAJECTORIES,),
        weight=18,
    ),
]
