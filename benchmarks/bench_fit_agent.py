"""Recovery of the agent-scale decision fit (indirect inference) on continuously deciding agents.

Studies of 10 HHI pairs of simulated humans (the paper's design: 2 blocks of 150 trials)
whose actors decide continuously (``Protocol(decision_mode="continuous")``, the default:
every 80 Hz update, with drive noise and urgency), every actor with the same decision
parameters (:class:`papa_analysis.simulate.decision_studies.DecisionStudy`):

1. pick-up: sigma in {2.0, 2.8, 4.0}; one calibration (grid 1.5-6.0, 5 points x 3 studies)
   shared by all replicates;
2. pass: (sigma_s, delta_s) in {1.35, 1.50} x {3, 6}; one calibration (3 x 3 grid x 3).

Each replicate is a fresh study; it is fitted by :func:`fit_agent_scale` and, as the
baseline measured in the same run, by the trial-level maximum-likelihood fit
(:func:`fit_pickup` / :func:`fit_pass`). Printed per truth: median estimate, relative median
bias, 95 % interval coverage over replicates (targets, issue 19: |bias| <= 10 %, coverage
>= 90 %).

Run: .venv/bin/python benchmarks/bench_fit_agent.py [--replicates 10] [--pass-replicates 8]
[--jobs 2]
"""

from __future__ import annotations

import argparse
import itertools
import time
import warnings

import numpy as np
import pandas as pd

from papa_analysis.fit import FITS, FitWarning, recovery_summary
from papa_analysis.fit.agent_scale import calibrate_agent_scale, fit_agent_scale
from papa_analysis.model import DecisionParams
from papa_analysis.parallel import parallel_map, spawn_seeds
from papa_analysis.simulate.decision_studies import DecisionStudy

SEED = 2019
#: the simulated humans judge distances in arm lengths (gamma = 0, docs/simulation.md)
HUMANS = DecisionParams(pickup_height_exponent=0)
STUDY = DecisionStudy(n_hhi=10)


def _rows(truth_id, rep, truth, fit, method):
    est = fit.estimates.set_index("parameter")
    rows = []
    for name, true in truth.items():
        r = est.loc[name]
        rows.append(
            {
                "method": method,
                "truth_id": truth_id,
                "replicate": rep,
                "parameter": name,
                "true": true,
                "estimate": float(r["estimate"]),
                "ci_low": float(r["ci_low"]),
                "ci_high": float(r["ci_high"]),
                "covered": bool(r["ci_low"] <= true <= r["ci_high"]),
                "at_bound": bool(r["at_bound"]),
            }
        )
    return rows


def replicate(item):
    truth_id, rep, truth, decision, calibration, seed = item
    data = STUDY(truth, seed)
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        agent = fit_agent_scale(data, calibration)
        options = {"params": HUMANS} if decision == "pickup" else {}
        trial = FITS[decision](data, conditions=["HHI"], cv_folds=0, n_starts=3, **options)
    return _rows(truth_id, rep, truth, agent, "agent") + _rows(truth_id, rep, truth, trial, "trial")


def recover(decision, truths, grid, n_cal, n_rep, jobs, seed):
    t0 = time.perf_counter()
    calibration = calibrate_agent_scale(
        STUDY,
        grid,
        decision=decision,
        n_replicates=n_cal,
        params=HUMANS,
        random_state=seed,
        jobs=jobs,
    )
    t_cal = time.perf_counter() - t0
    seeds = spawn_seeds(seed + 1, len(truths) * n_rep)
    items = [
        (i, r, truth, decision, calibration, seeds[i * n_rep + r])
        for i, truth in enumerate(truths)
        for r in range(n_rep)
    ]
    t0 = time.perf_counter()
    rows = pd.DataFrame([row for part in parallel_map(replicate, items, jobs=jobs) for row in part])
    t_fit = time.perf_counter() - t0
    print(
        f"\n{decision}: calibration {len(calibration.runs)} studies in {t_cal:.0f} s; "
        f"{len(items)} replicate studies simulated and fitted both ways in {t_fit:.0f} s"
    )
    cols = ["parameter", "true", "n", "median", "relative_bias", "coverage", "median_ci_width"]
    for method, part in rows.groupby("method", sort=False):
        summary = recovery_summary(part)
        label = "agent scale (fit_agent_scale)" if method == "agent" else "trial level (baseline)"
        print(f"  {label}:")
        print(summary[cols].to_string(index=False, float_format=lambda v: f"{v:.3f}"))
        worst = summary["relative_bias"].abs().max()
        print(
            f"    worst |median bias| {100 * worst:.1f} %, coverage over all "
            f"{len(part)} intervals {part['covered'].mean():.3f}"
        )
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--replicates", type=int, default=10)
    parser.add_argument(
        "--pass-replicates", type=int, default=8, help="replicates per pass grid point"
    )
    parser.add_argument("--jobs", type=int, default=2)
    parser.add_argument("--decision", choices=["pickup", "pass", "both"], default="both")
    args = parser.parse_args()
    t_start = time.perf_counter()
    if args.decision in ("pickup", "both"):
        recover(
            "pickup",
            [{"sigma": s} for s in (2.0, 2.8, 4.0)],
            [{"sigma": s} for s in (1.5, 2.1, 3.0, 4.2, 6.0)],
            3,
            args.replicates,
            args.jobs,
            SEED,
        )
    if args.decision in ("pass", "both"):
        recover(
            "pass",
            [{"sigma_s": s, "delta_s": d} for s, d in itertools.product((1.35, 1.5), (3.0, 6.0))],
            [
                {"sigma_s": s, "delta_s": d}
                for s, d in itertools.product((1.3, 1.45, 1.6), (2, 4, 8))
            ],
            3,
            args.pass_replicates,
            args.jobs,
            SEED + 7,
        )
    print(f"\nbenchmark total {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    np.seterr(all="ignore")
    main()
