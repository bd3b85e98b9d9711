"""Helpers shared by the subcommands."""

from __future__ import annotations

import argparse
from pathlib import Path

from papa_analysis.errors import InputError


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


def _names(text: str) -> list[str]:
    return [part.strip() for part in text.split(",") if part.strip()]


def add_speed_options(parser: argparse.ArgumentParser, *, dims: str = "x,y") -> None:
    """Add how a hand's speed and its movements are found (``movement_segments``'s options).

    Unset numbers stay None, so ``movement_segments`` applies its own defaults (the help
    quotes them; ``tests/cli/test_hands_only.py`` checks that it quotes them right).
    """
    group = parser.add_argument_group("speed and movement segmentation")
    group.add_argument(
        "--dims",
        type=_names,
        default=_names(dims),
        metavar="X,Y[,Z]",
        help=f"coordinates the speed is taken over (default {dims}; x,y,z for vertical reaches)",
    )
    group.add_argument(
        "--points",
        type=_names,
        default=None,
        metavar="P1,P2",
        help="tracked points to segment (default: every hand_* point)",
    )
    group.add_argument(
        "--onset-fraction",
        type=float,
        default=None,
        help="onset and offset at this fraction of each movement's peak speed (default 0.05)",
    )
    group.add_argument(
        "--threshold",
        type=float,
        default=None,
        metavar="M_S",
        help="a fixed onset / offset speed in m/s instead of --onset-fraction",
    )
    group.add_argument(
        "--min-peak-speed",
        type=float,
        default=None,
        metavar="M_S",
        help="slower peaks are not movements (default 0.2 m/s)",
    )
    group.add_argument(
        "--smooth-s",
        type=float,
        default=None,
        metavar="S",
        help="moving average of the velocity before its norm (default 0.05 s; 0: none)",
    )


def require_out_folders(*paths: Path | None) -> None:
    """Stop before any work when an output's folder is missing (``None``: not asked for)."""
    for path in paths:
        if path is not None and not path.parent.is_dir():
            raise InputError(f"--out: the folder {path.parent} does not exist")
