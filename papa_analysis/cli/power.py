"""``papa power --test NAME --pairs 4,10``: power of a headline test, by simulation."""

from __future__ import annotations

import argparse
from pathlib import Path

from papa_analysis.cli._common import add_command, add_engine_options, require_out_folders
from papa_analysis.errors import InputError

TEST_NAMES = ("emd-pairs", "pass-informed", "division-equivalence", "pickup-tree")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``power`` subcommand."""
    parser = add_command(
        subparsers,
        "power",
        "Power of one of the paper's headline tests per number of pairs: simulate studies, "
        "run the report's analysis on each, write the power table (with Monte-Carlo SE), "
        "every replicate and the power curve.",
        "papa power --test emd-pairs --pairs 4,10 --replicates 20 --seed 1 --out power-emd",
    )
    parser.add_argument("--test", required=True, choices=TEST_NAMES, help="which test")
    parser.add_argument(
        "--pairs",
        required=True,
        metavar="N,N,...",
        help="pairs (sessions) per condition to try, comma-separated, e.g. 4,6,8,10,15,20",
    )
    parser.add_argument(
        "--replicates", type=int, default=100, help="simulated studies per size (default 100)"
    )
    parser.add_argument("--seed", type=int, default=0, help="root seed (default 0)")
    parser.add_argument(
        "--actors",
        type=Path,
        default=None,
        metavar="ACTORS.toml",
        help="draw the simulated humans from this actors file's population (papa calibrate) "
        "instead of the default population",
    )
    parser.add_argument(
        "--out",
        type=Path,
        default=None,
        help="folder for power.csv, replicates.csv and power_curve.png (default power-<test>)",
    )
    add_engine_options(parser)
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bar")
    parser.set_defaults(func=run)


def parse_sizes(text: str) -> list[int]:
    """``"4,6,10"`` -> ``[4, 6, 10]``, with a clear error for anything else."""
    try:
        return [int(part) for part in text.split(",") if part.strip()]
    except ValueError:
        raise InputError(
            f"--pairs {text!r}: expected comma-separated whole numbers such as 4,6,10"
        ) from None


def run(args: argparse.Namespace) -> int:
    """Run the sweep, write the outputs and print the power table."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from papa_analysis.io.files import write_atomically, write_csv
    from papa_analysis.parallel import open_executor
    from papa_analysis.power import TESTS, plot_power_curve, study_power
    from papa_analysis.simulate import read_actors

    sizes = parse_sizes(args.pairs)
    out = args.out if args.out is not None else Path(f"power-{args.test}")
    require_out_folders(out)
    config = None if args.actors is None else read_actors(args.actors).study_config()
    with open_executor(args.scheduler) as executor:
        result = study_power(
            args.test,
            sizes,
            args.replicates,
            config=config,
            random_state=args.seed,
            jobs=args.jobs,
            executor=executor,
            progress=not args.no_progress,
        )
    out.mkdir(exist_ok=True)
    write_csv(result.summary, out / "power.csv")
    write_csv(result.replicates, out / "replicates.csv")
    ax = plot_power_curve(result.summary, title=TESTS[args.test].title).ax
    write_atomically(
        out / "power_curve.png",
        lambda p: ax.figure.savefig(p, format="png", dpi=150, bbox_inches="tight"),
    )
    plt.close(ax.figure)
    population = "default population" if args.actors is None else f"humans from {args.actors}"
    print(f"power of {args.test}: {TESTS[args.test].title} (seed {args.seed}, {population})")
    print(result.summary.to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    print(f"wrote {out}/power.csv, replicates.csv and power_curve.png")
    return 0
