"""precompile (papa compile, run by make install) leaves every kernel in numba's cache."""

from __future__ import annotations

import json
import subprocess
import sys

#: The modules whose kernels Python calls (the others are compiled into these).
ENTRY_MODULES = {
    "papa_analysis.simulate.kernel",
    "papa_analysis.decisions._build",
    "papa_analysis.fit.likelihood",
    "papa_analysis.heatmaps._gridflow",
    "papa_analysis.clustering.kmeans",
    "papa_analysis.events._rest_moves",
}

SCRIPT = """
import collections, json
from papa_analysis.jit import compiled_functions
from papa_analysis.precompile import precompile
table = precompile(jobs=1)
stats = collections.defaultdict(lambda: [0, 0])
for f in compiled_functions():
    stats[f.py_func.__module__][0] += sum(f.stats.cache_hits.values())
    stats[f.py_func.__module__][1] += sum(f.stats.cache_misses.values())
print(json.dumps({"tasks": table["task"].tolist(), "stats": stats}))
"""


def _run() -> dict:
    done = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr
    return json.loads(done.stdout.strip().splitlines()[-1])


def test_a_second_precompile_loads_every_kernel_from_the_cache():
    result = _run()
    if any(misses for _, misses in result["stats"].values()):
        result = _run()  # the cache was stale (an edited source): the first run refilled it
    assert result["tasks"] == [
        "simulator",
        "trees and clusters",
        "report statistics",
        "decisions",
    ]
    loaded = {m for m, (hits, _) in result["stats"].items() if hits}
    assert loaded >= ENTRY_MODULES, sorted(ENTRY_MODULES - loaded)
    compiled = {m: misses for m, (_, misses) in result["stats"].items() if misses}
    assert not compiled, f"compiled again after precompile: {compiled}"
