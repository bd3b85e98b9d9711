"""HHI pass locations: gap statistic per pair and side (Figure 4), chosen k, centres."""

from __future__ import annotations

import warnings

import numpy as np
import pandas as pd

from papa_analysis.clustering import figure4_data, mean_pass_location, pass_location_clusters
from papa_analysis.errors import NotIdentifiableError
from papa_analysis.io.dataset import Dataset
from papa_analysis.paper_results import finding, value
from papa_analysis.report.document import Comparison, Figure, Section, Table, Text
from papa_analysis.report.figures import MIN_UNITS, gap_figure
from papa_analysis.report.runner import Context, Stage
from papa_analysis.report.sections._common import require_two_actors, sessions_of, verdict


def _paper_sides() -> dict[str, dict[str, object]]:
    """The paper's clusters and mean pass locations per passing side (section 2.2.1; the
    centres' x origin is not stated)."""
    return {s["side"]: s for s in finding("pass_clusters")["sides"]}


def build(dataset: Dataset, ctx: Context, section: Section) -> None:
    """Cluster each HHI pair's pass locations per passing side."""
    require_two_actors(dataset)
    hhi = sessions_of(dataset, "HHI")
    if not hhi:
        raise NotIdentifiableError("the dataset has no HHI sessions")
    trials = dataset.trials[dataset.trials["session_id"].isin(hhi)]
    if not trials["passed"].fillna(False).any():
        raise NotIdentifiableError("no HHI trial has a pass")
    clusters = pass_location_clusters(
        trials,
        blocks=dataset.blocks,
        random_state=ctx.random_state,
        jobs=ctx.jobs,
        executor=ctx.executor,
        progress=False,
    )
    fig, bars = gap_figure(figure4_data(clusters.gaps), clusters.centres, dataset.geometry)
    if not bars["sd_drawn"].all():
        warnings.warn(
            f"gap SDs over fewer than {MIN_UNITS} pairs are not drawn in Figure 4",
            UserWarning,
            stacklevel=2,
        )
    choice = clusters.choice
    decided = choice.dropna(subset=["k_globalmax"])
    share_k1 = float((decided["k_globalmax"] == 1).mean()) if len(decided) else np.nan
    per_side = (
        decided.assign(k1=decided["k_globalmax"] == 1)
        .groupby("side")
        .agg(pairs=("session_id", "nunique"), k1=("k1", "sum"))
        .reset_index()
    )
    locations = mean_pass_location(trials, dataset.geometry, blocks=dataset.blocks)
    sides = _paper_sides()
    paper = pd.DataFrame(
        [
            {"side": s, "paper_x": value(p["centre_x_m"]), "paper_y": value(p["centre_y_m"])}
            for s, p in sides.items()
        ]
    )
    section.add(
        Text(
            f"Pass (release) locations of each HHI pair, separately for each passing side, "
            f"clustered by k-means for k = 1..3; the number of clusters is the k of largest gap "
            f"(the paper's rule), with reference sets uniform over the principal-component box "
            f"(as R cluster::clusGap, B = 100). {len(decided)} pair-sides had enough passes."
        ),
        Figure(
            "fig4_gap_values",
            fig,
            "Mean gap (± SD over pairs) for k = 1..3, passes from side A and B (cf. Figure 4); "
            "right: cluster centres over the table, marker size by number of passes.",
        ),
        Table("pass_clusters_choice", choice, "Chosen k per pair and side, for every rule."),
        Table(
            "pass_clusters_k1_by_side", per_side, "Pair-sides where the largest gap is at k = 1."
        ),
        Table(
            "pass_locations_mean",
            locations.merge(paper, on="side", how="left"),
            "Mean pass location per passing side beside the receiver's rest position and "
            "the paper's reported centres.",
        ),
    )
    section.comparisons += [
        Comparison(
            "pair-sides whose pass locations form one cluster (largest gap at k = 1)",
            finding("pass_clusters")["where"],
            ", ".join(f"side {s} {p['one_cluster']}/{p['pairs']}" for s, p in sides.items())
            + " pairs",
            ", ".join(f"side {r.side} {r.k1}/{r.pairs}" for r in per_side.itertuples()),
            verdict(share_k1 > 0.5),
            "same when most pair-sides choose k = 1",
        ),
        *[
            Comparison(
                f"mean pass location from side {r.side} (m)",
                finding("pass_clusters")["where"],
                f"({sides[r.side]['centre_x_m']}, {sides[r.side]['centre_y_m']})",
                f"({r.x:.2f}, {r.y:.2f}), "
                f"{r.distance_to_receiver_rest:.2f} m from the receiver's rest",
                verdict(r.distance_to_receiver_rest < 0.25),
                "the paper's conclusion: passes land near the receiver's resting hand",
            )
            for r in locations.itertuples()
        ],
    ]


STAGES = [Stage("passes", "Pass locations (HHI)", "Section 2.2.1, Figure 4", build, weight=3)]
