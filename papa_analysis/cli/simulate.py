"""``papa simulate --out DIR``: simulate a study with the PAPA model and save it as a dataset.

With ``--actors actors.toml --design-of DATA`` it simulates the digital twins instead: the
design of the dataset DATA, each participant replaced by their twin from the actors file,
``--replicates`` times, into ``DIR/replicate-001``, ...
"""

from __future__ import annotations

import argparse
import time
from dataclasses import replace

from papa_analysis.cli._common import add_command, add_engine_options
from papa_analysis.errors import InputError

#: The design options, and their defaults when the design is not another dataset's.
DESIGN_DEFAULTS = {"hhi": 10, "hai_deception": 10, "hai_informed": 10, "blocks": 2, "trials": 150}


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``simulate`` subcommand."""
    parser = add_command(
        subparsers,
        "simulate",
        "Simulate a study (PAPA model agents and simulated humans) and save it as a dataset.",
        "papa simulate --out reports/default-study/data --seed 2019 --jobs 2\n"
        "  papa simulate --actors actors.toml --design-of DATA --replicates 20 --out twins",
    )
    parser.add_argument("--out", required=True, help="dataset folder to create")
    parser.add_argument(
        "--seed",
        type=int,
        default=None,
        help="study seed (default: fresh entropy, recorded in the provenance)",
    )
    parser.add_argument(
        "--hhi", type=int, default=None, help="HHI sessions (two simulated humans); default 10"
    )
    parser.add_argument(
        "--hai-deception",
        type=int,
        default=None,
        help="HAI-deception sessions (human + PAPA); default 10",
    )
    parser.add_argument(
        "--hai-informed",
        type=int,
        default=None,
        help="HAI-informed sessions (human + PAPA); default 10",
    )
    parser.add_argument(
        "--blocks", type=int, default=None, help="experimental blocks per session; default 2"
    )
    parser.add_argument(
        "--trials", type=int, default=None, help="trials per experimental block; default 150"
    )
    parser.add_argument(
        "--practice", action="store_true", help="prepend the paper's two practice blocks"
    )
    twins = parser.add_argument_group("digital twins (instead of the design options above)")
    twins.add_argument(
        "--actors", default=None, metavar="TOML", help="actors file (papa calibrate --out)"
    )
    twins.add_argument(
        "--design-of",
        default=None,
        metavar="DATA",
        help="dataset whose design (sessions, sides, blocks, trials) the twins repeat",
    )
    twins.add_argument(
        "--replicates", type=int, default=1, help="twin studies to simulate (default 1)"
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

    if args.actors is not None or args.design_of is not None:
        return _run_twins(args)
    for name, default in DESIGN_DEFAULTS.items():
        if getattr(args, name) is None:
            setattr(args, name, default)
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


def _run_twins(args: argparse.Namespace) -> int:
    """``--actors`` with ``--design-of``: the twin studies, one folder per replicate."""
    from papa_analysis.io import load_dataset
    from papa_analysis.parallel import open_executor
    from papa_analysis.simulate import read_actors, save_twin_studies, study_design

    if args.actors is None or args.design_of is None:
        raise InputError("--actors and --design-of go together (twins of a dataset's design)")
    given = [f"--{n.replace('_', '-')}" for n in DESIGN_DEFAULTS if getattr(args, n) is not None]
    if given or args.practice:
        raise InputError(
            f"{', '.join(given + ['--practice'] * args.practice)}: the twins repeat the "
            "design of --design-of; leave out the design options"
        )
    actors = read_actors(args.actors)
    design = study_design(load_dataset(args.design_of, frames=False))
    start = time.perf_counter()
    with open_executor(args.scheduler) as executor:
        saved = save_twin_studies(
            args.out,
            design,
            actors,
            replicates=args.replicates,
            random_state=args.seed,
            jobs=args.jobs,
            executor=executor,
            progress=True,
            format=args.format,
            overwrite=args.overwrite,
        )
    elapsed = time.perf_counter() - start
    for study in saved:
        print(
            f"{study.path}: {len(study.tables['sessions'])} sessions, "
            f"{len(study.tables['trials']):,} trials, {study.frame_rows:,} frame rows"
        )
    print(
        f"{len(saved)} twin studies of {design.name} simulated in {elapsed:.1f} s "
        f"(seed {args.seed if args.seed is not None else 'fresh entropy'})"
    )
    return 0
