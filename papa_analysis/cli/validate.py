"""``papa validate PATH``: print every problem of a dataset; exit 1 when there is any error."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` subcommand."""
    parser = add_command(
        subparsers,
        "validate",
        "Check a dataset folder against data_schema/ and print every problem found.",
        "papa validate reports/default-study/data",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the problems; 0 when there are no errors (warnings allowed), else 1."""
    from papa_analysis.io import validate_dataset

    problems = validate_dataset(args.path)
    for problem in problems:
        print(problem)
    n_errors = sum(p.severity == "error" for p in problems)
    n_warnings = len(problems) - n_errors
    verdict = "valid" if n_errors == 0 else "INVALID"
    print(f"{args.path}: {verdict} ({n_errors} error(s), {n_warnings} warning(s))")
    return 0 if n_errors == 0 else 1
