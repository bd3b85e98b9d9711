"""``papa validate PATH``: print every problem of a dataset; exit 1 when there is any error."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command
from papa_analysis.errors import InputError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``validate`` subcommand."""
    parser = add_command(
        subparsers,
        "validate",
        "Check a dataset folder against data_schema/ and print every problem found (frames are "
        "read one session at a time, so memory stays small).",
        "papa validate reports/default-study/data",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.add_argument(
        "--fast",
        action="store_true",
        help="skip the SHA-256 of each file (sizes and row counts are still checked)",
    )
    parser.add_argument(
        "--silence",
        action="append",
        default=[],
        metavar="CHECK",
        help="leave out one kind of plausibility warning (repeatable), e.g. time-jump; "
        "data_schema/README.md lists them, and an unknown name is refused with the list",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Print the problems; 0 when there are no errors (warnings allowed), else 1."""
    from papa_analysis.io import validate_dataset
    from papa_analysis.io.plausibility import PLAUSIBILITY_CHECKS

    unknown = sorted(set(args.silence) - set(PLAUSIBILITY_CHECKS))
    if unknown:
        raise InputError(
            f"--silence: unknown check(s) {unknown}; the checks are: "
            + "; ".join(f"{k} ({v})" for k, v in PLAUSIBILITY_CHECKS.items())
        )
    problems = validate_dataset(args.path, fast=args.fast, silence=args.silence)
    for problem in problems:
        print(problem)
    n_errors = sum(p.severity == "error" for p in problems)
    n_warnings = len(problems) - n_errors
    verdict = "valid" if n_errors == 0 else "INVALID"
    print(f"{args.path}: {verdict} ({n_errors} error(s), {n_warnings} warning(s))")
    return 0 if n_errors == 0 else 1
