"""The compiled simulator follows every edit of the model (issue 17: no stale numba cache).

numba caches a compiled function against its own file only, but the kernel's machine code
holds the model's equations too. A temporary copy of the package, its compiled cache
included, simulates the same block before and after an edit of equation (6) in
``papa_analysis/model/equations.py``: the first run must load the cached machine code, the
second must compile the new equation.
"""

from __future__ import annotations

import json
import os
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent.parent

# One block of PAPA against PAPA, discs alternately nearer A's and B's rest positions.
SCRIPT = """
import json
import numpy as np
import pandas as pd
import papa_analysis
from papa_analysis.simulate import Protocol, StudyConfig, papa_actor, simulate_block
from papa_analysis.simulate import kernel

config = StudyConfig(protocol=Protocol(n_blocks=1, n_trials=4, log_jitter=0.0))
schedule = pd.DataFrame(
    {
        "trial": [1, 2, 3, 4],
        "color": list("GGGG"),
        "disc_x": [0.10] * 4,
        "disc_y": [0.30, 0.59, 0.30, 0.59],
        "iti_s": [0.8] * 4,
    }
)
rec, _ = simulate_block(papa_actor(), papa_actor(), schedule, config, np.random.default_rng(0))
print(json.dumps({
    "package": papa_analysis.__file__,
    "pickup_side": rec[:, kernel.R_PICK_SIDE].tolist(),
    "cache_hits": sum(kernel.run_block.stats.cache_hits.values()),
}))
"""


def simulate(root: Path) -> dict:
    """The block simulated by the package in ``root``, in a fresh process.

    Its numba cache is the one beside its sources (``__pycache__``), whatever the caller's
    ``NUMBA_CACHE_DIR``, so that a copy of the tree carries its cache along.
    """
    env = {k: v for k, v in os.environ.items() if k != "NUMBA_CACHE_DIR"}
    out = subprocess.run(
        [sys.executable, "-c", SCRIPT], cwd=root, env=dict(env, PYTHONPATH=str(root)),
        capture_output=True, text=True,
    )  # fmt: skip
    assert out.returncode == 0, out.stderr
    result = json.loads(out.stdout.strip().splitlines()[-1])
    assert Path(result["package"]).is_relative_to(root)  # this tree's package
    return result


@pytest.mark.slow
def test_editing_a_model_equation_recompiles_the_simulator(tmp_path):
    simulate(ROOT)  # the project's own cache holds the compiled simulator (compiled if not)
    copy = tmp_path / "src"
    # copied with their times: numba's cache index is stamped with its source's mtime
    shutil.copytree(ROOT / "papa_analysis", copy / "papa_analysis")
    shutil.copytree(ROOT / "data_schema", copy / "data_schema")

    before = simulate(copy)
    assert before["cache_hits"] > 0  # unchanged sources: the copied cache is used
    assert before["pickup_side"] == [0, 1, 0, 1]  # the nearer actor picks up

    # Reverse the sign of equation (6)'s drive: the nearer actor no longer picks up.
    equations = copy / "papa_analysis" / "model" / "equations.py"
    text = equations.read_text()
    old = "    return sigma * ((d_i / reach_i) * delta_i - (d_c / reach_c) * delta_c)\n"
    assert old in text
    equations.write_text(text.replace(old, old.replace("return sigma", "return -sigma")))

    after = simulate(copy)
    assert after["cache_hits"] == 0
    assert after["pickup_side"] != before["pickup_side"]
