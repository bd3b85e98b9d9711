"""``papa movements DATA --out CSV``: every hand movement, segmented from speed alone."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command, add_speed_options


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``movements`` subcommand."""
    parser = add_command(
        subparsers,
        "movements",
        "Segment every tracked hand's movements from its speed alone (no disc or events "
        "needed) and write one row per movement: onset, offset, peak speed and its time, "
        "ends, distance, and which end was cut for a movement at a trial edge or drop-out.",
        "papa movements tests/data/example-dataset --out movements.csv",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.add_argument("--out", metavar="CSV", required=True, help="the movements table")
    add_speed_options(parser)
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the movements and print their counts per point; 0 unless an error occurs."""
    from papa_analysis.io import load_dataset
    from papa_analysis.io.files import write_csv

    dataset = load_dataset(args.path)
    moves = speed_movements(dataset, args)
    write_csv(moves, args.out)
    print(f"{len(moves)} movements (speed over {'+'.join(args.dims)}) -> {args.out}")
    if len(moves):
        cut = moves["truncated"].replace("", "whole")
        print(cut.groupby(moves["point"]).value_counts().unstack(fill_value=0).to_string())
    return 0


def speed_movements(dataset: object, args: argparse.Namespace) -> object:
    """:func:`~papa_analysis.events.movement_segments` of ``dataset`` with the speed options."""
    from papa_analysis.events import movement_segments

    given = {
        "onset_fraction": args.onset_fraction,
        "threshold_m_s": args.threshold,
        "min_peak_speed_m_s": args.min_peak_speed,
        "smooth_s": args.smooth_s,
    }
    options = {name: value for name, value in given.items() if value is not None}
    return movement_segments(
        dataset.frames, points=args.points, blocks=dataset.blocks, dims=args.dims, **options
    )
