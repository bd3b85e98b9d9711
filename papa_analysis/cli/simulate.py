"""``papa simulate --out DIR``: simulate a study with the PAPA model and save it as a dataset."""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

from papa_analysis.cli._common import add_command, add_engine_options


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` subcommand."""
    parser = add_command(
        subparsers,
        "simulate",
        "Simulate a study (PAPA model agents and simulated humans) and save it as a dataset.",
        "papa simulate --out reports/default-study/data --seed 2019 --jobs 2",
    )
    parser.add_argument("--out", required=True, help="dataset folder to create")
    parser.add_argument(
        "--seed",
        type=int,
        default=None,
        help="study seed (default: fresh entropy, recorded in the provenance)",
    )
    parser.add_argument(
        "--hhi", type=int, default=10, help="HHI sessions (two simulated humans); default 10"
    )
    parser.add_argument(
        "--hai-deception",
        type=int,
        default=10,
        help="HAI-deception sessions (human + PAPA); default 10",
    )
    parser.add_argument(
        "--hai-informed",
        type=int,
        default=10,
        help="HAI-informed sessions (human + PAPA); default 10",
    )
    parser.add_argument(
        "--blocks", type=int, default=2, help="experimental blocks per session; default 2"
    )
    parser.add_argument(
        "--trials", type=int, default=150, help="trials per experimental block; default 150"
    )
    parser.add_argument(
        "--practice", action="store_true", help="prepend the paper's two practice blocks"
    )
    add_engine_options(parser)
    parser.add_argument(
        "--format", choices=("parquet", "csv"), default="parquet", help="table file format"
    )
    parser.add_argument("--name", default="simulated-study", help="dataset name")
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="replace an existing dataset at --out (any other folder is refused)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Simulate into the dataset folder session by session; print a one-line summary."""
    from papa_analysis.io.save import check_target
    from papa_analysis.parallel import open_executor
    from papa_analysis.simulate import StudyConfig, save_simulated_study

    check_target(args.out, overwrite=args.overwrite, flag="--overwrite")
    base = StudyConfig()
    protocol = replace(
        base.protocol, n_blocks=args.blocks, n_trials=args.trials, practice=args.practice
    )
    config = replace(base, protocol=protocol)
    start = time.perf_counter()
    # Each session is written as soon as it is simulated (memory stays flat in the number
    # of sessions); the folder appears at --out only when complete.
    with open_executor(args.scheduler) as executor:
        saved = save_simulated_study(
            args.out,
            n_hhi=args.hhi,
            n_deception=args.hai_deception,
            n_informed=args.hai_informed,
            random_state=args.seed,
            config=config,
            jobs=args.jobs,
            executor=executor,
            progress=True,
            name=args.name,
            format=args.format,
            overwrite=args.overwrite,
        )
    elapsed = time.perf_counter() - start
    print(
        f"{saved.path}: {len(saved.tables['sessions'])} sessions, "
        f"{len(saved.tables['trials']):,} trials, {saved.frame_rows:,} frame rows simulated "
        f"and saved in {elapsed:.1f} s (seed {saved.meta.provenance['seed']})"
    )
    return 0
