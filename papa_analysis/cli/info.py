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
    parser.add_argument("--fast", action="store_true", help="skip the SHA-256 of each file")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Validate session by session (bounded memory) and print the summary."""
    from papa_analysis.io.summary import summarize_folder

    print(summarize_folder(args.path, fast=args.fast).to_text())
    return 0
