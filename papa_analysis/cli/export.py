"""``papa export DATA --bids --out DIR``: write a dataset in another format (BIDS motion)."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``export`` subcommand."""
    parser = add_command(
        subparsers,
        "export",
        "Export a dataset folder as a BIDS 1.9 motion dataset (docs/importing.md); "
        "'papa import --bids' reads it back exactly.",
        "papa export tests/data/example-dataset --bids --out bids-copy",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.add_argument(
        "--bids", action="store_true", required=True, help="write BIDS motion (the one format)"
    )
    parser.add_argument("--out", required=True, metavar="DIR", help="folder to create")
    parser.add_argument("--task", default="pickandplace", help="BIDS task label")
    parser.add_argument("--tracksys", default="papa", help="BIDS tracksys label")
    parser.add_argument("--overwrite", action="store_true", help="replace an existing --out")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Load (validating), export, and say what was written."""
    from papa_analysis.importers import export_bids
    from papa_analysis.io import load_dataset

    dataset = load_dataset(args.path)
    out = export_bids(
        dataset, args.out, task=args.task, tracksys=args.tracksys, overwrite=args.overwrite
    )
    recordings = dataset.blocks[["session_id", "block"]].drop_duplicates()
    print(
        f"exported {len(dataset.sessions)} session(s), {len(recordings)} recording(s) "
        f"(one per block), {len(dataset.frames):,} frame rows -> {out}"
    )
    return 0
