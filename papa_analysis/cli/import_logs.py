"""``papa import``: turn recorded logs into a dataset folder (mapped logs or BIDS motion)."""

from __future__ import annotations

import argparse
import sys
import warnings

from papa_analysis.cli._common import add_command
from papa_analysis.errors import InputError


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``import`` subcommand."""
    parser = add_command(
        subparsers,
        "import",
        "Import recorded logs (wide per-frame CSVs, C3D, OptiTrack Motive or Vicon Nexus "
        "exports, with a TOML mapping; or a BIDS motion folder) into a validated dataset "
        "folder. What the import dropped and its plausibility warnings go to stderr.",
        "papa import --mapping examples/mappings/unity.toml --out data/unity "
        "tests/importers/data/unity/pickplace_*.csv",
    )
    source = parser.add_mutually_exclusive_group(required=True)
    source.add_argument("--mapping", metavar="MAP.toml", help="mapping file for wide logs")
    source.add_argument(
        "--bids",
        action="store_true",
        help="FILES is one BIDS motion folder written by papa-analysis (with papa/ tables)",
    )
    parser.add_argument("--out", required=True, metavar="DIR", help="dataset folder to write")
    parser.add_argument("--format", choices=["parquet", "csv"], default="parquet")
    parser.add_argument(
        "--overwrite",
        action="store_true",
        help="replace an existing dataset at --out (any other folder is refused)",
    )
    parser.add_argument("files", nargs="+", metavar="FILES", help="log files (or BIDS folder)")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Import, validate and save; print what was written."""
    if args.bids and len(args.files) != 1:
        raise InputError(f"--bids takes one BIDS folder, got {len(args.files)} paths")
    from papa_analysis.io.save import check_target

    check_target(args.out, overwrite=args.overwrite, flag="--overwrite")
    from papa_analysis.importers import import_bids, import_wide
    from papa_analysis.importers.plausibility import ImportCheckWarning
    from papa_analysis.io import save_dataset

    with warnings.catch_warnings():
        # printed below from the provenance, each once, after the import's own messages
        warnings.simplefilter("ignore", ImportCheckWarning)
        dataset = import_bids(args.files[0]) if args.bids else import_wide(args.files, args.mapping)
    provenance = dataset.meta.provenance
    for note in provenance.get("dropped", []):
        print(f"papa import: note: {note}", file=sys.stderr)
    for message in provenance.get("warnings", []):
        print(f"papa import: warning: {message}", file=sys.stderr)
    out = save_dataset(dataset, args.out, format=args.format, overwrite=args.overwrite)
    print(
        f"imported {len(args.files)} file(s): {len(dataset.sessions)} session(s), "
        f"{len(dataset.blocks)} block(s), {len(dataset.trials)} trial(s), "
        f"{len(dataset.frames):,} frame rows -> {out}"
    )
    return 0
