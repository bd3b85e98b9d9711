"""``papa profiles DATA --out CSV``: time-normalised speed profiles of hand movements."""

from __future__ import annotations

import argparse

from papa_analysis.cli._common import add_command, add_speed_options

SEGMENTS = ("auto", "subtasks", "movements")


def register(subparsers: argparse._SubParsersAction) -> None:
    """Add the ``profiles`` subcommand."""
    parser = add_command(
        subparsers,
        "profiles",
        "Speed profile of every hand movement, normalised to the movement's duration: one "
        "row per segment with its peak speed, the peak's relative time, duration and "
        "distance. Segments are the paper's subtasks (with a tracked disc) or movements "
        "segmented from speed alone; one speed definition (--dims) serves both steps.",
        "papa profiles tests/data/example-dataset --out profiles.csv --samples speed.csv",
    )
    parser.add_argument("path", help="dataset folder (holding datapackage.json)")
    parser.add_argument("--out", metavar="CSV", required=True, help="one row per segment")
    parser.add_argument(
        "--segments",
        choices=SEGMENTS,
        default="auto",
        help="subtasks (needs a tracked disc), movements (speed alone), or auto: subtasks "
        "when the frames have a disc point and any is found, else movements (default)",
    )
    parser.add_argument(
        "--samples", metavar="CSV", help="also write every profile sample (long, tidy)"
    )
    parser.add_argument(
        "--n-samples", type=int, default=512, help="points per profile (default 512)"
    )
    add_speed_options(parser, dims="x,y,z")
    parser.set_defaults(func=run)


def run(args: argparse.Namespace) -> int:
    """Write the profiles and say which segments and speed were used; 0 unless an error."""
    from papa_analysis.cli.movements import speed_movements
    from papa_analysis.errors import NotIdentifiableError
    from papa_analysis.events import subtask_segments
    from papa_analysis.io import load_dataset
    from papa_analysis.io.files import write_csv
    from papa_analysis.kinematics import segment_profiles

    dataset = load_dataset(args.path)
    kind = args.segments
    if kind == "auto":
        has_disc = (dataset.frames["point"] == "disc").any()
        kind = "subtasks" if has_disc else "movements"
    if kind == "subtasks":
        segments = subtask_segments(dataset).segments
        if segments.empty and args.segments == "auto":
            # a tracked disc nobody was seen to pick up (the events' note says why): the
            # movements are still there, so profile those and say so rather than fail
            print(
                f"{args.path}: the disc is tracked but no subtask segment was found "
                "(trials without a pick-up: the note column of papa events --out says "
                "why); profiling movements segmented from speed instead"
            )
            kind = "movements"
    if kind == "movements":
        moves = speed_movements(dataset, args)
        cut = moves["truncated"] != ""
        if cut.any():
            print(
                f"{int(cut.sum())} of {len(moves)} movements left out: cut at a trial edge or "
                "a drop-out, so their extent is unknown (see papa movements)"
            )
        segments = moves.loc[~cut].assign(subtask="movement")
    if segments.empty:
        raise NotIdentifiableError(f"{args.path}: no {kind} to profile were found")
    result = segment_profiles(
        dataset.frames, segments, n_samples=args.n_samples, dims=tuple(args.dims)
    )
    write_csv(result.segments, args.out)
    noted = int((result.segments["note"] != "").sum())
    print(
        f"{len(segments)} {kind} profiled, speed over {'+'.join(args.dims)} "
        f"({noted} without a profile, reasons in the note column) -> {args.out}"
    )
    if args.samples:
        write_csv(result.long(), args.samples)
        print(f"{args.n_samples} samples per profile -> {args.samples}")
    return 0
