"""Import throughput: a 100 MB Unity-style CSV and a C3D file, beside their bare readers.

CSV: the Unity fixture's session S01 (tests/importers/data/unity/) is repeated, trial
numbers and time stamps shifted, into one log of about ``--mb`` megabytes in a temporary
folder. Ours is :func:`papa_analysis.importers.import_wide` with
``examples/mappings/unity.toml`` (read, check, transform, events, plausibility warnings),
and ``papa import`` of the same file in a fresh process (writing Parquet); the baseline is
``pandas.read_csv`` of the same file with default options, in the same run.

C3D: ``--c3d-frames`` frames of 20 markers at 100 Hz written with the ``c3d`` package; ours
is ``import_wide`` with ``[file] format = "c3d"``, the baseline the same package's
``Reader.read_frames`` loop alone (what any Python program reading C3D pays).

Figures are log rows (frames) per second. Run: .venv/bin/python benchmarks/bench_import.py
"""

from __future__ import annotations

import argparse
import subprocess
import sys
import tempfile
import time
import warnings
from pathlib import Path

import numpy as np
import pandas as pd

ROOT = Path(__file__).resolve().parents[1]
UNITY = ROOT / "tests" / "importers" / "data" / "unity"
MAPPING = ROOT / "examples" / "mappings" / "unity.toml"


def make_csv(folder: Path, megabytes: float) -> tuple[Path, Path, int]:
    """``(log, mapping, rows)``: the repeated Unity log and a mapping pointing at it."""
    one = pd.read_csv(UNITY / "pickplace_S01_2019-03-14.csv", dtype=str, keep_default_na=False)
    one = one[one["Block"] == "1"]
    size = len(one.to_csv(index=False).encode())
    copies = max(1, int(megabytes * 1e6 / size))
    span = float(one["Time"].astype(float).max()) + 1.0
    trials = int(one["Trial"].astype(int).max()) + 1
    parts = []
    for k in range(copies):
        part = one.copy()
        part["Time"] = (part["Time"].astype(float) + k * span).round(5).astype(str)
        part["Trial"] = (part["Trial"].astype(int) + k * trials).astype(str)
        parts.append(part)
    log = folder / "pickplace_S01_bench.csv"
    table = pd.concat(parts, ignore_index=True)
    table.to_csv(log, index=False)
    text = MAPPING.read_text().replace(
        "../../tests/importers/data/unity/participants.csv", str(UNITY / "participants.csv")
    )
    mapping = folder / "unity.toml"
    mapping.write_text(text)
    return log, mapping, len(table)


def make_c3d(folder: Path, frames: int, markers: int = 20) -> tuple[Path, Path]:
    import c3d

    rng = np.random.default_rng(0)
    writer = c3d.Writer(point_rate=100.0, point_units="mm  ")
    labels = ["RHandA", "RHandB", "Disc", *[f"M{k:02d}" for k in range(markers - 3)]]
    writer.set_point_labels(labels)
    t = np.arange(frames) / 100.0
    base = np.array([0.0, 0.0, -730.0])  # the table's middle, 30 mm above its top
    points = np.zeros((frames, markers, 5), dtype=np.float32)
    points[:, :, :3] = base + 200 * np.sin(t[:, None, None] + rng.uniform(0, 6, (markers, 3)))
    writer.add_frames([(p, np.zeros((0, 0), dtype=np.float32)) for p in points])
    path = folder / "S01_B1_T01.c3d"
    with path.open("wb") as fh:
        writer.write(fh)
    mapping = folder / "c3d.toml"
    mapping.write_text(
        (ROOT / "examples" / "mappings" / "c3d.toml")
        .read_text()
        .replace(
            "../../tests/importers/data/mocap/participants.csv",
            str(ROOT / "tests" / "importers" / "data" / "mocap" / "participants.csv"),
        )
    )
    return path, mapping


def timed(fn, repeats: int) -> float:
    best = []
    for _ in range(repeats):
        start = time.perf_counter()
        fn()
        best.append(time.perf_counter() - start)
    return min(best)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--mb", type=float, default=100.0, help="size of the CSV log")
    parser.add_argument("--c3d-frames", type=int, default=30_000)
    parser.add_argument("--repeats", type=int, default=2)
    args = parser.parse_args()
    from papa_analysis.importers import import_wide

    warnings.simplefilter("ignore")  # the c3d package warns about files without analog data
    with tempfile.TemporaryDirectory() as tmp:
        folder = Path(tmp)
        log, mapping, rows = make_csv(folder, args.mb)
        mb = log.stat().st_size / 1e6
        print(f"CSV log: {mb:.0f} MB, {rows:,} rows (frames) x 3 points")
        ours = timed(lambda: import_wide([log], mapping), args.repeats)
        base = timed(lambda: pd.read_csv(log), args.repeats)
        start = time.perf_counter()
        subprocess.run(
            [sys.executable, "-m", "papa_analysis", "import", "--mapping", str(mapping),
             "--out", str(folder / "out"), str(log)],
            check=True, capture_output=True,
        )  # fmt: skip
        command = time.perf_counter() - start
        print(
            f"  import_wide (best of {args.repeats}): {ours:7.2f} s  {rows / ours:>12,.0f} frames/s"
        )
        print(f"  pandas.read_csv (baseline):   {base:7.2f} s  {rows / base:>12,.0f} frames/s")
        print(
            f"  papa import, fresh process:   {command:7.2f} s  {rows / command:>12,.0f} frames/s"
        )
        print(f"  ratio import_wide / read_csv: {ours / base:.2f}")

        import c3d

        path, c3d_mapping = make_c3d(folder, args.c3d_frames)
        print(
            f"C3D file: {path.stat().st_size / 1e6:.0f} MB, {args.c3d_frames:,} frames x 20 markers"
        )

        def bare() -> None:
            with path.open("rb") as fh:
                for _ in c3d.Reader(fh).read_frames(copy=False):
                    pass

        ours = timed(lambda: import_wide([path], c3d_mapping), args.repeats)
        base = timed(bare, args.repeats)
        n = args.c3d_frames
        print(f"  import_wide (best of {args.repeats}): {ours:7.2f} s  {n / ours:>12,.0f} frames/s")
        print(f"  c3d.Reader.read_frames alone: {base:7.2f} s  {n / base:>12,.0f} frames/s")
        print(f"  ratio import_wide / reader:   {ours / base:.2f}")


if __name__ == "__main__":
    main()
