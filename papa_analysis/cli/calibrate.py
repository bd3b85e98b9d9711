"""``papa calibrate DATA --out actors.toml``: every participant's fitted parameters.

Fits each participant's movement gains, reaction delay and movement noise from their frames
and the decision parameters on the agent's own scale (pooled over the HHI pairs, with a
``sigma_s`` shift per condition), and writes them, with the population's distribution, as
an actors file (TOML, whole or not at all) that ``papa simulate --actors`` and
``papa check-model`` read (docs/fitting.md, Calibration).
"""

from __future__ import annotations

import argparse
import sys
import time
import warnings
from pathlib import Path

from papa_analysis.cli._common import add_command, add_engine_options, require_out_folders
from papa_analysis.errors import InputError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``calibrate`` subcommand."""
    parser = add_command(
        subparsers,
        "calibrate",
        "Fit every participant's model parameters (movements per participant, decisions on "
        "the agent's scale) and write them, with their population, as an actors file.",
        "papa calibrate DATA --out actors.toml --jobs 2\n"
        "  papa simulate --actors actors.toml --design-of DATA --replicates 20 --out twins",
    )
    parser.add_argument("data", help="dataset folder (holding datapackage.json)")
    parser.add_argument(
        "--out", type=Path, required=True, metavar="FILE.toml", help="the actors file to write"
    )
    parser.add_argument(
        "--calibration-studies",
        type=int,
        default=3,
        metavar="N",
        help="simulated studies per grid point of each agent-scale decision calibration "
        "(default 3)",
    )
    parser.add_argument(
        "--no-decisions",
        action="store_true",
        help="keep the population centre's decision parameters (movements only; fast)",
    )
    parser.add_argument(
        "--seed", type=int, default=0, help="seed of the decision calibrations (default 0)"
    )
    parser.add_argument(
        "--overwrite", action="store_true", help="replace an existing actors file at --out"
    )
    add_engine_options(parser)
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bars")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Calibrate, write the actors file and print each participant's main parameters."""
    from papa_analysis.calibrate import calibrate
    from papa_analysis.io import load_dataset
    from papa_analysis.parallel import open_executor
    from papa_analysis.simulate import write_actors

    require_out_folders(args.out)
    if args.out.exists() and not args.overwrite:
        raise InputError(f"{args.out}: already exists (pass --overwrite to replace it)")
    if args.calibration_studies < 2:
        raise InputError(
            f"--calibration-studies: expected an integer >= 2, got {args.calibration_studies}"
        )
    dataset = load_dataset(args.data)
    start = time.perf_counter()
    with warnings.catch_warnings(record=True) as caught, open_executor(args.scheduler) as ex:
        warnings.simplefilter("always")
        actors = calibrate(
            dataset,
            calibration_studies=args.calibration_studies,
            decisions=not args.no_decisions,
            random_state=args.seed,
            jobs=args.jobs,
            executor=ex,
            progress=not args.no_progress,
        )
    for w in caught:
        if str(w.message).startswith("calibrate:"):
            print(f"papa calibrate: warning: {w.message}", file=sys.stderr)
    write_actors(actors, args.out)
    for pid, a in actors.participants.items():
        m, d = a.movement, a.decision
        print(
            f"{pid:>14} {a.kind:5}  v_max {m.v_max_mps:.3g} m/s  k_v {m.k_v:.3g}  "
            f"b_v {m.b_v:.3g}  delay {a.reaction_delay_s:.3g} s  sigma {d.sigma_pickup:.3g}  "
            f"sigma_s {d.sigma_s:.3g}  delta_s {d.delta_s:.3g}"
        )
    print(
        f"{len(actors.participants)} participants calibrated in "
        f"{time.perf_counter() - start:.0f} s; wrote {args.out}"
    )
    return 0
