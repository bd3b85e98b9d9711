"""``papa check-published``: recompute the paper's reported statistics from its own numbers."""

from __future__ import annotations

import argparse
import sys

from papa_analysis.cli._common import add_command


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``check-published`` subcommand."""
    parser = add_command(
        subparsers,
        "check-published",
        "Recompute every statistic the paper reports (F, p, Tukey p, Bayes factors, SE, pooled "
        "groups) from its printed numbers and explain each disagreement.",
        "papa check-published --only-disagreements",
    )
    parser.add_argument(
        "--format",
        choices=["text", "csv"],
        default="text",
        help="text: table plus an explanation of every disagreement (default); csv: the table",
    )
    parser.add_argument(
        "--only-disagreements",
        action="store_true",
        help="list only the figures that do not agree with their recomputation",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the check table; the exit status is 0 whatever the paper's disagreements."""
    from papa_analysis.stats.published import check_published, format_check

    table = check_published()
    if args.only_disagreements:
        table = table[~table["agrees"]].reset_index(drop=True)
    if args.format == "csv":
        table.to_csv(sys.stdout, index=False)
    else:
        sys.stdout.write(format_check(table))
    return 0
