"""Peak memory of ``papa validate`` and ``papa info`` as sessions grow (target <= 600 MB, flat).

Each command runs in a fresh process, as a user meets it; its peak resident set size comes
from the kernel's accounting of the finished child (``getrusage(RUSAGE_CHILDREN)`` in
a small launcher process). Baseline, measured in the
same run on the same folders: the whole-load approach both commands used before, i.e. a
fresh process that runs ``load_dataset`` (every frame in memory at once; that is what
``validate`` did) and then ``summarize`` on it (what ``info`` did).

The dataset has the default study's shape, 252,000 frame rows per session (15.1 million at
60 sessions): six sessions are generated, and larger datasets replicate their frame files
under new session ids, with the descriptor's size, hash and row records rewritten to match.

Run: ``.venv/bin/python benchmarks/bench_memory.py [--sessions 6 30 60]``.
"""

from __future__ import annotations

import argparse
import json
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

import pandas as pd
import pyarrow as pa
import pyarrow.parquet as pq

sys.path.insert(0, str(Path(__file__).resolve().parent))
from bench_io import synthetic_dataset

from papa_analysis.io import load_dataset, save_dataset
from papa_analysis.io.integrity import FileRecord
from papa_analysis.io.package import DESCRIPTOR, Resource, descriptor_json
from papa_analysis.schema import table_schema

BIN = Path(sys.executable).parent
WHOLE_LOAD = (
    "import sys; from papa_analysis.io import load_dataset; "
    "from papa_analysis.io.summary import summarize; summarize(load_dataset(sys.argv[1]))"
)
BASE_SESSIONS = 6


def replicate(base: Path, out: Path, copies: int) -> Path:
    """A dataset of ``copies`` times the sessions of ``base``, frame files copied and renamed."""
    small = load_dataset(base, columns={"frames": []})
    out.mkdir()
    (out / "frames").mkdir()
    ids = list(small.sessions["session_id"])
    rename = [{s: f"{s}c{k:02d}" for s in ids} for k in range(copies)]
    tables = {}
    for name in ("sessions", "blocks", "trials"):
        table = getattr(small, name)
        tables[name] = pd.concat(
            [table.assign(session_id=table["session_id"].map(r)) for r in rename],
            ignore_index=True,
        )
    tables["participants"] = small.participants
    resources = {}
    for name, df in tables.items():
        rel = f"{name}.parquet"
        pq.write_table(pa.Table.from_pandas(df, preserve_index=False), out / rel)
        resources[name] = Resource(
            name, (rel,), "parquet", {rel: FileRecord.of_file(out / rel, len(df))}
        )
    paths, records = [], {}
    for r in rename:
        for old, new in r.items():
            part = pq.read_table(base / "frames" / f"session_id={old}.parquet")
            column = pa.array([new] * part.num_rows).dictionary_encode()
            part = part.set_column(part.schema.get_field_index("session_id"), "session_id", column)
            rel = f"frames/session_id={new}.parquet"
            pq.write_table(part, out / rel)
            paths.append(rel)
            records[rel] = FileRecord.of_file(out / rel, part.num_rows)
    resources["frames"] = Resource("frames", tuple(paths), "parquet", records)
    order = ["participants", "sessions", "blocks", "trials", "frames"]
    resources = {name: resources[name] for name in order}
    schemas = {name: table_schema(name).to_json() for name in order}
    (out / DESCRIPTOR).write_text(json.dumps(descriptor_json(small.meta, resources, schemas)))
    return out


#: A small launcher runs each measured command, so the child's peak RSS is its own: a child
#: forked straight from this process would start from this process's (large) image.
LAUNCHER = (
    "import resource, subprocess, sys; "
    "code = subprocess.run(sys.argv[1:], stdout=subprocess.DEVNULL).returncode; "
    "print(resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss); sys.exit(code)"
)


def peak_rss_mb(args: list[str]) -> tuple[float, float]:
    """Peak RSS (MB) and wall time (s) of a fresh process running ``args``."""
    start = time.perf_counter()
    done = subprocess.run(
        [sys.executable, "-c", LAUNCHER, *args], capture_output=True, text=True, check=False
    )
    seconds = time.perf_counter() - start
    if done.returncode != 0:
        raise SystemExit(f"{' '.join(args)} failed: {done.stderr}")
    return int(done.stdout.split()[-1]) / 1024, seconds


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--sessions", type=int, nargs="+", default=[6, 30, 60])
    args = parser.parse_args()
    if any(n % BASE_SESSIONS for n in args.sessions):
        raise SystemExit(f"--sessions must be multiples of {BASE_SESSIONS}")
    papa = str(BIN / "papa")
    print(f"{'sessions':>8} {'frame rows':>12} {'command':<34} {'peak RSS':>10} {'time':>8}")
    with tempfile.TemporaryDirectory() as tmp:
        base = save_dataset(synthetic_dataset(BASE_SESSIONS), Path(tmp) / "base")
        for n in args.sessions:
            path = replicate(base, Path(tmp) / f"s{n}", n // BASE_SESSIONS)
            rows = 252_000 * n
            runs = [
                ("papa --version (start-up only)", [papa, "--version"]),
                ("papa validate", [papa, "validate", str(path)]),
                ("papa info", [papa, "info", str(path)]),
                ("baseline: whole load + summarize", [sys.executable, "-c", WHOLE_LOAD, str(path)]),
            ]
            for label, command in runs:
                mb, seconds = peak_rss_mb(command)
                print(f"{n:>8} {rows:>12,} {label:<34} {mb:>7,.0f} MB {seconds:>6.1f} s")
            shutil.rmtree(path)
    print("target: papa validate and papa info <= 600 MB at 60 sessions, flat as sessions grow")


if __name__ == "__main__":
    main()
