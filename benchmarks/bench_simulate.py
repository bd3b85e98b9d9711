"""Benchmark of the simulator.

Prints (1) agent-updates per second per core of the compiled per-update step
(``papa_analysis.simulate.kernel.agent_update``: one actor's decision, 100 Euler steps, and
its movement step) next to the same step run as plain Python (the identical code with
``NUMBA_DISABLE_JIT=1``, in a subprocess of this run; there the model's equations also run
their argument checks, which compiled code drops, see ``papa_analysis.jit.python_only``),
and (2) the wall time of the default
study (30 sessions x 2 blocks x 150 trials) on 2 worker processes after compilation.

Targets (issue 3): >= 1,000,000 agent-updates/s/core; default study <= 10 s on 2 cores.

Run: ``.venv/bin/python benchmarks/bench_simulate.py``
"""

from __future__ import annotations

import os
import subprocess
import sys
import time

import numpy as np
from numba import njit

from papa_analysis.geometry import TaskGeometry
from papa_analysis.simulate import HumanPopulation, StudyConfig, papa_actor, simulate_study
from papa_analysis.simulate import kernel as K

REFERENCE_FLAG = "--python-reference"


@njit
def _drive(n, t0, dt, fs, ist, prm, w, wi, targets, colors, task, rng, spots):
    # Keep both hands busy: move the free disc to the next spot every 100 updates of each actor.
    t = t0
    for k in range(n):
        if k % 200 == 0:
            j = (k // 200) % spots.shape[0]
            w[K.W_DX], w[K.W_DY] = spots[j, 0], spots[j, 1]
        K.agent_update(k % 2, t, dt, fs, ist, prm, w, wi, targets, colors, task, rng)
        if k % 2 == 1:
            t += dt
    return t


def _setup():
    g = TaskGeometry()
    papa = papa_actor()
    human = HumanPopulation().draw(np.random.default_rng(0), papa)
    prm = np.vstack([K.actor_vector(human, g.rest("A")), K.actor_vector(papa, g.rest("B"))])
    fs, ist = K.initial_state(prm)
    w = np.zeros(K.N_WORLD)
    wi = np.zeros(K.N_IWORLD, dtype=np.int64)
    wi[K.WI_STATE], wi[K.WI_HOLDER], wi[K.WI_TRIAL], wi[K.WI_FIRST] = K.D_FREE, -1, 0, -1
    targets = np.array([g.target(c) for c in "MYGBR"])
    colors = np.zeros(1, dtype=np.int64)
    task = np.zeros(K.N_TASK)
    task[K.T_CONTACT], task[K.T_LIFT_H], task[K.T_LIFT_V], task[K.T_LIFT_PEAK] = (
        0.075,
        0.05,
        0.5,
        0.08,
    )
    spots = np.array([[0.12, 0.40], [0.60, 0.45], [0.10, 0.55], [1.20, 0.45]])
    args = (fs, ist, prm, w, wi, targets, colors, task, np.random.default_rng(1), spots)
    return args


def measure_rate(n: int) -> float:
    """Agent-updates per second of ``n`` calls of the step (compiled unless JIT is disabled)."""
    args = _setup()
    _drive(10, 0.0, 1 / 80, *args)  # compile outside the timing
    start = time.perf_counter()
    _drive(n, 0.0, 1 / 80, *args)
    return n / (time.perf_counter() - start)


def main() -> None:
    if REFERENCE_FLAG in sys.argv:
        print(measure_rate(int(sys.argv[-1])))
        return
    compiled = measure_rate(4_000_000)
    env = dict(os.environ, NUMBA_DISABLE_JIT="1")
    out = subprocess.run(
        [sys.executable, __file__, REFERENCE_FLAG, "20000"],
        env=env,
        capture_output=True,
        text=True,
        check=True,
    )
    python = float(out.stdout.strip().splitlines()[-1])
    print("agent-update (decision: 100 Euler steps + one movement step), one core:")
    print(f"  compiled (numba)   {compiled:14,.0f} agent-updates/s")
    print(
        f"  plain Python       {python:14,.0f} agent-updates/s   (same code, NUMBA_DISABLE_JIT=1)"
    )
    print(f"  speed-up           {compiled / python:14,.0f} x      target >= 1,000,000/s/core")

    config = StudyConfig()
    simulate_study(
        n_hhi=1, n_deception=1, n_informed=0, random_state=1, jobs=2
    )  # load/compile cache
    start = time.perf_counter()
    ds = simulate_study(random_state=2019, config=config, jobs=2)
    wall = time.perf_counter() - start
    g = ds.frames.groupby(["session_id", "block"], observed=True)["time"]
    simulated_s = float((g.max() - g.min()).sum())
    updates = 2 * simulated_s * config.protocol.update_rate_hz
    print("default study (30 sessions x 2 blocks x 150 trials), 2 worker processes:")
    print(f"  wall time          {wall:14.1f} s        target <= 10 s")
    print(f"  simulated time     {simulated_s / 3600:14.2f} h")
    per_core = updates / wall / 2
    print(f"  agent-updates      {updates:14,.0f}        ({per_core:,.0f} /s/core incl. tables)")
    print(f"  frame rows         {len(ds.frames):14,d}")


if __name__ == "__main__":
    main()
