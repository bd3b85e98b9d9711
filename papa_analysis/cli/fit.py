"""``papa fit DATA --decision pickup|pass [--scale trial|agent]``: estimate the decision
model's parameters, on the trial level (maximum likelihood) or on the agent's own scale
(indirect inference on simulated studies of the data's design, docs/fitting.md)."""

from __future__ import annotations

import argparse
import math
import sys
import warnings
from pathlib import Path

from papa_analysis.cli._common import add_command, add_engine_options, require_out_folders
from papa_analysis.errors import InputError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``fit`` subcommand."""
    parser = add_command(
        subparsers,
        "fit",
        "Fit sigma and delta of the pick-up drive (equation 6) or sigma_s and delta_s of the "
        "pass drive (equation 4) to a dataset's decisions; write estimates, intervals, "
        "log-likelihood and accuracy as CSV.",
        "papa fit tests/data/example-dataset --decision pickup --by pooled --out fit.csv",
    )
    parser.add_argument("data", help="dataset folder (holding datapackage.json)")
    parser.add_argument(
        "--decision", choices=["pickup", "pass"], required=True, help="which decision"
    )
    parser.add_argument(
        "--scale",
        choices=["trial", "agent"],
        default="trial",
        help="trial: one decision per trial, maximum likelihood (default); agent: the values "
        "to put into PAPA's continuous decision process, by indirect inference on simulated "
        "HHI studies of the data's design (pooled, HHI sessions; takes minutes)",
    )
    parser.add_argument(
        "--calibration-studies",
        type=int,
        default=3,
        metavar="N",
        help="--scale agent: simulated studies per calibration grid point (default 3)",
    )
    parser.add_argument(
        "--by",
        choices=["pooled", "pair", "participant"],
        default="pooled",
        help="one fit for all data, per pair (session) or per participant (default pooled)",
    )
    parser.add_argument(
        "--delta",
        choices=["height", "exponent", "per-actor"],
        default=None,
        help="pick-up only: delta = height/h_ref (default), (height/h_ref)^gamma, or one per actor",
    )
    parser.add_argument(
        "--height-exponent",
        type=float,
        default=None,
        metavar="GAMMA",
        help="pick-up only: the fixed gamma of delta = (height/h_ref)^gamma with --delta height "
        "or per-actor (default 1; simulated humans use 0, docs/simulation.md)",
    )
    parser.add_argument(
        "--bootstrap",
        type=int,
        default=0,
        metavar="N",
        help="bootstrap replicates for percentile intervals (default 0: Wald intervals)",
    )
    parser.add_argument(
        "--resample",
        choices=["block", "session"],
        default="block",
        help="bootstrap unit (default block)",
    )
    parser.add_argument(
        "--condition",
        action="append",
        default=None,
        metavar="NAME",
        help="fit only this condition (repeatable; default all)",
    )
    parser.add_argument("--cv-folds", type=int, default=5, help="held-out-block CV folds (0: none)")
    parser.add_argument("--seed", type=int, default=0, help="random seed (default 0)")
    add_engine_options(parser, jobs_default=1)
    parser.add_argument(
        "--predictions",
        type=Path,
        default=None,
        metavar="FILE.csv",
        help="also write the per-trial predictions here",
    )
    parser.add_argument(
        "--out", type=Path, required=True, metavar="FILE.csv", help="where to write the estimates"
    )
    parser.add_argument("--no-progress", action="store_true", help="hide the progress bars")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load the dataset, fit, write the CSV file(s) and print a short summary."""
    from papa_analysis.fit import FITS, FitWarning
    from papa_analysis.io import load_dataset
    from papa_analysis.model import DecisionParams
    from papa_analysis.model.sequences import decision_kind
    from papa_analysis.parallel import open_executor

    kind = decision_kind(args.decision)
    if not kind.height_scaled:
        for flag, value in (("--delta", args.delta), ("--height-exponent", args.height_exponent)):
            if value is not None:
                raise InputError(
                    f"{flag} applies to the pick-up decision only (the {kind.name} drive, "
                    f"equation {kind.equation}, has no height scaling)"
                )
    if args.height_exponent is not None:
        if args.delta == "exponent":
            raise InputError("--height-exponent fixes gamma, which --delta exponent fits")
        if not math.isfinite(args.height_exponent):
            raise InputError(
                f"--height-exponent: expected a finite number, got {args.height_exponent}"
            )
    if args.scale == "agent":
        for flag, given in (
            ("--by", args.by != "pooled"),
            ("--bootstrap", args.bootstrap != 0),
            ("--delta", args.delta not in (None, "height")),
            ("--predictions", args.predictions is not None),
        ):
            if given:
                raise InputError(
                    f"{flag} applies to --scale trial only: the agent-scale fit is pooled, "
                    "with intervals from the calibration's simulated studies"
                )
        if args.calibration_studies < 2:
            raise InputError(
                f"--calibration-studies: expected an integer >= 2, got {args.calibration_studies}"
            )
    require_out_folders(args.out, args.predictions)
    dataset = load_dataset(args.data)
    options = dict(
        by=args.by,
        bootstrap=args.bootstrap,
        resample=args.resample,
        cv_folds=args.cv_folds,
        conditions=args.condition,
        random_state=args.seed,
        jobs=args.jobs,
        progress=not args.no_progress,
    )
    if kind.height_scaled:
        gamma = 1.0 if args.height_exponent is None else args.height_exponent
        options["delta"] = args.delta or "height"
        options["params"] = DecisionParams(pickup_height_exponent=gamma)
    with warnings.catch_warnings(), open_executor(args.scheduler) as executor:
        warnings.simplefilter("ignore", FitWarning)
        options["executor"] = executor
        if args.scale == "agent":
            result = _agent_scale(dataset, kind.name, args, options)
        else:
            result = FITS[kind.name](dataset, **options)
    result.table().to_csv(args.out, index=False)
    if args.predictions is not None:
        result.predictions.to_csv(args.predictions, index=False)
    for message in result.warnings:
        print(f"papa fit: warning: {message}", file=sys.stderr)
    shown = result.estimates[["group", "parameter", "estimate", "ci_low", "ci_high"]]
    print(shown.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    summary = result.summary[["group", "log_likelihood", "accuracy", "cv_accuracy"]]
    print(summary.to_string(index=False, float_format=lambda v: f"{v:.4g}"))
    print(f"wrote {args.out}")
    return 0


def _agent_scale(dataset: object, decision: str, args: argparse.Namespace, options: dict):
    """Calibrate on simulated studies of the dataset's design, then fit (--scale agent)."""
    from papa_analysis.fit import calibrate_agent_scale, fit_agent_scale
    from papa_analysis.model import DecisionParams
    from papa_analysis.simulate.decision_studies import DecisionStudy

    params = options.get("params", DecisionParams())
    calibration = calibrate_agent_scale(
        DecisionStudy.like(dataset),
        decision=decision,
        n_replicates=args.calibration_studies,
        params=params,
        random_state=args.seed,
        jobs=args.jobs,
        executor=options["executor"],
        progress=options["progress"],
    )
    return fit_agent_scale(dataset, calibration)
