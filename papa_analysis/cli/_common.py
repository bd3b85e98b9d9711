"""Helpers shared by the subcommands."""

from __future__ import annotations

import argparse


def add_command(
    subparsers: argparse._SubParsersAction, name: str, summary: str, example: str
) -> argparse.ArgumentParser:
    """Add a subcommand whose ``--help`` ends with a worked example."""
    return subparsers.add_parser(
        name,
        help=summary,
        description=summary,
        epilog=f"example:\n  {example}",
        formatter_class=argparse.RawDescriptionHelpFormatter,
    )


def add_engine_options(parser: argparse.ArgumentParser, *, jobs_default: int | None = None) -> None:
    """Add ``--jobs`` (local process pool) and ``--scheduler`` (Dask) to a parallel command."""
    shown = "all cores" if jobs_default is None else str(jobs_default)
    parser.add_argument(
        "--jobs", type=int, default=jobs_default, help=f"worker processes (default: {shown})"
    )
    parser.add_argument(
        "--scheduler",
        default=None,
        metavar="ADDRESS",
        help="run on Dask instead of the local pool: a running scheduler's address "
        "(tcp://host:8786) or local:N for a LocalCluster of N worker processes "
        "(needs the dask extra)",
    )
