"""``papa report DATA``: the study's analyses on a dataset, as one report."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from papa_analysis.cli._common import add_command, add_engine_options


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``report`` subcommand."""
    parser = add_command(
        subparsers,
        "report",
        "Run every analysis of the study on a dataset and write index.html, report.md, "
        "figures/, tables/ and provenance.json.",
        "papa report my-study --out reports/my-study --pdf",
    )
    parser.add_argument("data", help="dataset folder (holding datapackage.json)")
    parser.add_argument("--out", help="output folder (default: reports/<dataset name>/)")
    parser.add_argument("--seed", type=int, default=2019, help="seed of every random step")
    add_engine_options(parser)
    parser.add_argument(
        "--simulate-default",
        action="store_true",
        help="first simulate the default study into DATA (reused when already there with the "
        "same seed and simulator source)",
    )
    parser.add_argument(
        "--actors",
        default=None,
        metavar="TOML",
        help="add the model check: every statistic against twin studies of this actors file "
        "(papa calibrate), before and after calibration (docs/fitting.md)",
    )
    parser.add_argument(
        "--check-replicates",
        type=int,
        default=20,
        metavar="R",
        help="with --actors: twin studies per check (default 20; twice as many are simulated)",
    )
    parser.add_argument(
        "--pdf",
        action="store_true",
        help="also print the report to report.pdf beside index.html (A4, the print "
        "stylesheet) with headless Chromium; needs Chromium and chromedriver (checked first)",
    )
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Build the report and print where it is."""
    from papa_analysis.parallel import open_executor
    from papa_analysis.report.study import ensure_default_study, report_dataset

    if args.pdf:
        from papa_analysis.report.browser import BrowserUnavailableError, find_browser

        try:  # before the report: a missing browser should not cost a whole report's time
            find_browser()
        except BrowserUnavailableError as exc:
            print(
                f"papa report --pdf: {exc} No report written: without --pdf it writes the HTML "
                "report alone.",
                file=sys.stderr,
            )
            return 1
    extra = []
    if args.actors is not None:
        from papa_analysis.calibrate.section import model_check_stage
        from papa_analysis.simulate import read_actors

        extra.append(
            model_check_stage(
                read_actors(args.actors), replicates=args.check_replicates, random_state=args.seed
            )
        )
    with open_executor(args.scheduler) as executor:
        engine = {"jobs": args.jobs, "executor": executor}
        if args.simulate_default:
            made = ensure_default_study(args.data, random_state=args.seed, **engine)
            print(f"{'simulated' if made else 'reusing cached'} default study in {args.data}")
        result = report_dataset(
            args.data,
            args.out,
            random_state=args.seed,
            progress=True,
            extra_stages=extra,
            **engine,
        )
    index = Path(result.out) / "index.html"
    print(f"report written to {index}")
    timing = ", ".join(f"{r.stage} {r.seconds:.1f} s" for r in result.timings.itertuples())
    print(f"stage timings: {timing}")
    if not result.warnings.empty:
        print(f"{len(result.warnings)} warning(s) listed in the report's last section")
    if args.pdf:
        from papa_analysis.report.browser import print_pdf

        print(f"PDF written to {print_pdf(index, Path(result.out) / 'report.pdf')}")
    return 0
