"""``papa check-model DATA --actors actors.toml``: the predictive check of the whole model.

Simulates the study's design ``--replicates`` times with every participant replaced by
their twin from the actors file, computes every statistic of the report on the study and on
each twin study, and writes one row per statistic: observed, the twins' mean, SD and 95 %
prediction interval, and whether the observed value lies inside (docs/fitting.md, Calibration).
"""

from __future__ import annotations

import argparse
import time
from pathlib import Path

from papa_analysis.cli._common import add_command, add_engine_options, require_out_folders


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``check-model`` subcommand."""
    parser = add_command(
        subparsers,
        "check-model",
        "Predictive check: every statistic of the report on DATA against the same statistic "
        "on twin studies (DATA's design, each participant replaced by their twin from the "
        "actors file), with a 95-percent interval over replicates and a verdict per row.",
        "papa check-model DATA --actors actors.toml --replicates 20 --out check.csv --jobs 2",
    )
    parser.add_argument("data", help="dataset folder (holding datapackage.json)")
    parser.add_argument(
        "--actors", required=True, metavar="TOML", help="actors file (papa calibrate --out)"
    )
    parser.add_argument(
        "--replicates", type=int, default=20, help="twin studies to simulate (default 20)"
    )
    parser.add_argument("--seed", type=int, default=0, help="seed of the twin studies (default 0)")
    parser.add_argument(
        "--report-seed",
        type=int,
        default=0,
        help="seed of the study's own analyses (gap statistic, tree folds), as papa report "
        "--seed (default 0); each twin draws its own from --seed",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=Path("check-model.csv"),
        metavar="FILE.csv",
        help="the table (default check-model.csv); FILE-replicates.csv gets every "
        "replicate's statistics",
    )
    add_engine_options(parser)
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Run the check, write the tables and print them."""
    from papa_analysis.calibrate import check_model
    from papa_analysis.io import load_dataset
    from papa_analysis.io.files import write_csv
    from papa_analysis.parallel import open_executor
    from papa_analysis.simulate import read_actors

    require_out_folders(args.out)
    actors = read_actors(args.actors)
    dataset = load_dataset(args.data)
    start = time.perf_counter()
    with open_executor(args.scheduler) as executor:
        result = check_model(
            dataset,
            actors,
            replicates=args.replicates,
            random_state=args.seed,
            report_seed=args.report_seed,
            jobs=args.jobs,
            executor=executor,
            progress=not args.no_progress,
        )
    elapsed = time.perf_counter() - start
    write_csv(result.table, args.out)
    replicates = args.out.with_name(f"{args.out.stem}-replicates.csv")
    write_csv(result.replicates, replicates)
    shown = result.table[
        ["statistic", "group", "observed", "interval_low", "interval_high", "verdict"]
    ]
    print(shown.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    decided = result.table[result.table["verdict"] != "not computed"]
    print(
        f"{int((decided['verdict'] == 'inside').sum())} of {len(decided)} computed statistics "
        f"inside the twins' {100 * result.level:.0f} % interval ({args.replicates} twin "
        f"studies, {elapsed:.0f} s); wrote {args.out} and {replicates}"
    )
    return 0
