"""``papa events DATA``: derive trial events from frames and compare them with logged ones."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``events`` subcommand."""
    parser = add_command(
        subparsers,
        "events",
        "Derive pick-ups, passes and placements from a dataset's frames and report their "
        "agreement with the logged events, trial by trial.",
        "papa events tests/data/example-dataset --holder derived",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.add_argument(
        "--holder",
        choices=["auto", "logged", "derived"],
        default="auto",
        help="use frames.holder (auto: when present) or derive holds from co-movement",
    )
    parser.add_argument(
        "--tolerance-frames", type=float, default=2.0, help="time tolerance (default 2)"
    )
    parser.add_argument("--out", metavar="CSV", help="write the derived events here")
    parser.add_argument(
        "--show", type=int, default=10, metavar="N", help="disagreeing trials to list"
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the agreement summary and the first disagreements; 0 unless an error occurs."""
    from papa_analysis.events import compare_events, derive_events, event_columns
    from papa_analysis.io import load_dataset
    from papa_analysis.io.files import write_csv

    dataset = load_dataset(args.path)
    derived = derive_events(dataset, holder=args.holder)
    if args.out:
        write_csv(derived, args.out)
        print(f"derived events of {len(derived)} trials -> {args.out}")
    logged = dataset.trials
    if not any(c in logged.columns and logged[c].notna().any() for c in event_columns()):
        print(f"{args.path}: no logged events to compare with; derived {len(derived)} trials")
        return 0
    result = compare_events(
        logged, derived, 1.0 / dataset.meta.nominal_rate_hz, tolerance_frames=args.tolerance_frames
    )
    print(result.summary())
    print(result.by_field.to_string(index=False))
    bad = result.per_trial[~result.per_trial["agree"]]
    for row in bad.head(args.show).itertuples(index=False):
        print(f"  {row.session_id} block {row.block} trial {row.trial}: {row.disagreements}")
    if len(bad) > args.show:
        print(f"  ... and {len(bad) - args.show} more")
    return 0
