"""``papa info PATH``: what a dataset holds."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``info`` subcommand."""
    parser = add_command(
        subparsers,
        "info",
        "Summarise a dataset: tables, row counts, conditions, sessions, duration, sampling.",
        "papa info tests/data/example-dataset",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load (which validates) and print the summary."""
    from papa_analysis.io import load_dataset
    from papa_analysis.io.summary import summarize

    print(summarize(load_dataset(args.path)).to_text())
    return 0
