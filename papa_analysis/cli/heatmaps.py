"""``papa heatmaps DATA --out DIR``: where each side's hand went, and how alike people were."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command

GRIDS = ("figure5", "figure8", "signature")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``heatmaps`` subcommand."""
    parser = add_command(
        subparsers,
        "heatmaps",
        "Heat maps of the hand positions of each side of the table (per condition with "
        "--by condition), drawn on the dataset's own geometry, and the EMD between every two "
        "actors' trajectory signatures on the same side of the table in the same block.",
        "papa heatmaps tests/data/example-dataset --out heatmaps",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.add_argument("--out", metavar="DIR", required=True, help="folder for the outputs")
    parser.add_argument(
        "--by",
        choices=["none", "condition"],
        default="none",
        help="one heat map per side (none, default) or per side and condition",
    )
    parser.add_argument(
        "--bins", choices=GRIDS, default="figure8", help="heat-map grid (default figure8)"
    )
    parser.add_argument(
        "--all-phases",
        action="store_true",
        help="signatures of every block (default: experimental blocks, as the paper)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the figure and tables into ``--out``; 0 unless an error occurs."""
    from pathlib import Path

    from papa_analysis.errors import InputError, NotIdentifiableError
    from papa_analysis.io import load_dataset

    out = Path(args.out)
    try:
        out.mkdir(parents=True, exist_ok=True)
    except OSError as exc:
        raise InputError(f"--out {out}: cannot make the output folder: {exc.strerror}") from None
    dataset = load_dataset(args.path)
    panels = _heatmaps(dataset, out, args.by, args.bins)
    print(f"{panels} heat map(s) -> {out / 'heatmaps.png'}, counts -> {out / 'heatmap_cells.csv'}")
    phases = None if args.all_phases else ("experimental",)
    try:
        pairs, actors = _same_side_emd(dataset, out, args.by, phases)
    except NotIdentifiableError as exc:
        print(f"no EMD written: {exc}")
        return 0
    print(
        f"EMD of {pairs} same-side signature pair(s) -> {out / 'emd_pairs.csv'}; "
        f"mean per actor ({actors}) -> {out / 'emd_per_actor.csv'}"
    )
    return 0


def _heatmaps(dataset: object, out: object, by: str, bins: str) -> int:
    """Draw and write one heat map per side (and condition); return how many."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    import pandas as pd

    from papa_analysis.heatmaps import plot_heatmap, trajectory_histogram
    from papa_analysis.io.files import write_atomically, write_csv

    frames = dataset.frames
    if by == "condition":
        frames = frames.merge(dataset.sessions[["session_id", "condition"]], on="session_id")
        groups = [str(c) for c in pd.unique(dataset.sessions["condition"])]
    else:
        groups = ["all sessions"]
    # a one-person task tracks one side's hand: no empty map for the other
    sides = [s for s in ("A", "B") if (frames["point"] == f"hand_{s}").any()] or ["A", "B"]
    fig, axes = plt.subplots(
        len(groups),
        len(sides),
        figsize=(5.5 * len(sides), 3.6 * len(groups)),
        squeeze=False,
        layout="constrained",
    )
    cells = []
    for row, group in zip(axes, groups, strict=True):
        rows = frames if by == "none" else frames[frames["condition"] == group]
        for ax, side in zip(row, sides, strict=True):
            hist = trajectory_histogram(
                rows, bins=bins, geometry=dataset.geometry, points=(f"hand_{side}",)
            )
            drawn = plot_heatmap(
                hist, geometry=dataset.geometry, title=f"{group}: side {side}'s hand", ax=ax
            )
            cells.append(drawn.data.assign(group=group, side=side))
    table = pd.concat(cells, ignore_index=True)
    table = table.loc[table["count"] > 0, ["group", "side", *drawn.data.columns]]
    write_csv(table, out / "heatmap_cells.csv")
    write_atomically(
        out / "heatmaps.png", lambda p: fig.savefig(p, format="png", dpi=150, bbox_inches="tight")
    )
    plt.close(fig)
    return len(groups) * len(sides)


def _same_side_emd(
    dataset: object, out: object, by: str, phases: tuple[str, ...] | None
) -> tuple[int, int]:
    """Write the EMDs between actors' signatures of one side and block (and condition, as
    the heat maps are grouped); return the numbers of pairs and of actors."""
    from papa_analysis.heatmaps import dataset_signatures, mean_emd_per_unit, pairwise_emd
    from papa_analysis.io.files import write_csv

    signatures = dataset_signatures(dataset, level="actor", phases=phases).without_empty()
    within = ("condition", "block", "side") if by == "condition" else ("block", "side")
    pairs = pairwise_emd(signatures, within=within)
    per_actor = mean_emd_per_unit(pairs)
    write_csv(pairs, out / "emd_pairs.csv")
    write_csv(per_actor, out / "emd_per_actor.csv")
    return len(pairs), len(per_actor)
