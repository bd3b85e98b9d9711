"""``papa compile``: compile the numerical kernels now, not on their first use."""

from __future__ import annotations

import argparse
import time

from papa_analysis.cli._common import add_command


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``compile`` subcommand."""
    parser = add_command(
        subparsers,
        "compile",
        "Compile the simulator, trees, likelihood, EMD and k-means into numba's cache now "
        "(once after installing; make install runs it), so that no later command, worker "
        "or test compiles them, and none compiles them twice side by side.",
        "papa compile --jobs 2",
    )
    parser.add_argument("--jobs", type=int, default=2, help="worker processes (default 2)")
    parser.add_argument("--no-progress", action="store_true", help="no progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Compile and print each task's time."""
    from papa_analysis.precompile import precompile

    start = time.perf_counter()
    table = precompile(jobs=args.jobs, progress=not args.no_progress)
    tasks = ", ".join(f"{r.task} {r.seconds:.1f} s" for r in table.itertuples())
    print(f"compiled in {time.perf_counter() - start:.0f} s ({tasks})")
    return 0
