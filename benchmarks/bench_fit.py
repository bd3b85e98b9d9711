"""Fitting the decision model: speed on a default study, and parameter recovery.

1. Speed. The default simulated study (30 sessions, 2 x 150 trials) is fitted pooled
   (pick-up, delta from height; pass), without bootstrap, on 2 cores. Baselines measured in
   the same run: one likelihood evaluation by a plain Python loop over trials calling
   :func:`papa_analysis.model.integrate_decision` (the model's reference integration)
   against the compiled vectorised loop; and the accuracy of the paper's fixed sigma = 2.8
   (:func:`papa_analysis.decisions.model_prediction.model_prediction`) beside the fitted
   model's.
2. Recovery, model-consistent. Covariates of the default study's HHI sessions (hand
   positions, body sizes, targets: 3000 decisions); choices drawn from the model with known
   parameters on a grid (pick-up: sigma x height exponent gamma; pass: sigma_s x delta_s);
   refitted; bias and Wald-interval coverage. Targets (issue 6): sigma within 10 %
   (median over replicates), 95 % intervals covering in 90-99 % of replicates.
3. Recovery on whole simulated studies: ``simulate_study`` with the actors' sigma of
   equation (6) set to each grid value (10 HHI pairs a study). This measures how the
   trial-level likelihood reads data from the simulator's continuous decision process.

Run: .venv/bin/python benchmarks/bench_fit.py [--replicates 12] [--plot recovery.png]
"""

from __future__ import annotations

import argparse
import itertools
import math
import time
import warnings

import numpy as np
import pandas as pd

from papa_analysis.decisions.datasets import pass_decisions, pickup_decisions
from papa_analysis.decisions.model_prediction import model_prediction
from papa_analysis.fit import (
    FitWarning,
    ModelSimulator,
    fit_pass,
    fit_pickup,
    log_likelihood,
    parameter_recovery,
    parameterisation,
    pickup_design,
    plot_recovery,
)
from papa_analysis.fit.likelihood import PASS_COLUMNS, PICKUP_COLUMNS
from papa_analysis.fit.recovery import theta_from
from papa_analysis.model import integrate_decision
from papa_analysis.model.params import DecisionParams
from papa_analysis.simulate import (
    HumanPopulation,
    Protocol,
    StudyConfig,
    papa_actor,
    simulate_study,
)

SEED = 2019
JOBS = 2


def python_loop_log_likelihood(table: pd.DataFrame, sigma: float, kappa: float) -> float:
    """Baseline: the same likelihood, one trial at a time with integrate_decision."""
    ll, x, key = 0.0, 0.0, None
    for row in table.sort_values(["session_id", "block", "trial"]).itertuples(index=False):
        if (row.session_id, row.block) != key:
            key, x = (row.session_id, row.block), 0.0
        alpha = sigma * (
            row.hand_disc_distance_A / row.arm_length_A * row.height_A / 1.70
            - row.hand_disc_distance_B / row.arm_length_B * row.height_B / 1.70
        )
        x = float(integrate_decision(x, alpha))
        z = kappa * x
        ll += -math.log1p(math.exp(-z)) if row.pickup_side == "A" else -math.log1p(math.exp(z))
    return ll


def speed(ds) -> tuple[pd.DataFrame, pd.DataFrame]:
    t0 = time.perf_counter()
    pickups, passes = pickup_decisions(ds), pass_decisions(ds)
    t_tables = time.perf_counter() - t0
    t0 = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore", FitWarning)
        pick = fit_pickup(pickups, random_state=SEED, jobs=JOBS)
        t_pick = time.perf_counter() - t0
        t0 = time.perf_counter()
        pas = fit_pass(passes, random_state=SEED, jobs=JOBS)
        t_pass = time.perf_counter() - t0
    print(f"default study: {len(pickups)} pick-up and {len(passes)} pass decisions")
    print(f"  decision tables from frames         {t_tables:7.1f} s")
    print(f"  fit_pickup pooled (+5-fold CV)      {t_pick:7.1f} s")
    print(f"  fit_pass pooled (+5-fold CV)        {t_pass:7.1f} s")
    print(
        f"  total                               {t_tables + t_pick + t_pass:7.1f} s"
        "  (target < 60 s)"
    )
    design = pickup_design(pickups)
    model = parameterisation(design, "height")
    theta = theta_from({"sigma": 2.8, "kappa": 5.0}, model)
    log_likelihood(theta, model, design)  # compiled already; time a warm call
    t0 = time.perf_counter()
    ours = float(log_likelihood(theta, model, design))
    t_ours = time.perf_counter() - t0
    t0 = time.perf_counter()
    base = python_loop_log_likelihood(pickups, 2.8, 5.0)
    t_base = time.perf_counter() - t0
    print(
        f"  one likelihood evaluation: compiled {1e3 * t_ours:.1f} ms, Python loop over "
        f"integrate_decision {1e3 * t_base:.0f} ms (x{t_base / t_ours:.0f}); "
        f"values {ours:.4f} / {base:.4f}"
    )
    paper = model_prediction(pickups, "pickup").pairs["accuracy"].mean()
    print(
        f"  pick-up accuracy per pair: fitted sigma {pick.summary['accuracy'].iloc[0]:.3f} "
        f"(CV {pick.summary['cv_accuracy'].iloc[0]:.3f}), paper's sigma = 2.8: {paper:.3f}"
    )
    print("  estimates:")
    for res in (pick, pas):
        for r in res.estimates.itertuples(index=False):
            print(
                f"    {res.decision:6s} {r.parameter:8s} {r.estimate:8.3f}"
                f"  [{r.ci_low:.3f}, {r.ci_high:.3f}]"
            )
    # Only the columns the model reads: the simulator object travels to every worker.
    pick_cols, pass_cols = list(PICKUP_COLUMNS), list(PASS_COLUMNS)
    hhi = pickups["condition"] == "HHI"
    return pickups.loc[hhi, pick_cols], passes.loc[passes["condition"] == "HHI", pass_cols]


def report(title: str, result) -> None:
    s = result.summary
    print(f"\n{title}")
    cols = [
        "parameter",
        "true",
        "n",
        "median",
        "relative_bias",
        "coverage",
        "median_ci_width",
        "n_at_bound",
    ]
    print(s[cols].to_string(index=False, float_format=lambda v: f"{v:.3f}"))
    for name in s["parameter"].unique():
        part = result.replicates[(result.replicates["parameter"] == name)]
        ok = part[np.isfinite(part["estimate"])]
        rel = s[s["parameter"] == name]["relative_bias"].abs().max()
        print(
            f"  {name}: worst |median bias| {100 * rel:.1f} %, coverage over all "
            f"{len(ok)} intervals {ok['covered'].mean():.3f}"
        )


def simulated_pickups(
    truth: dict[str, float], random_state: np.random.SeedSequence
) -> pd.DataFrame:
    """A whole simulated study (10 HHI pairs) whose actors decide once per trial (the
    likelihood's generative model) with sigma = truth['sigma']."""
    config = StudyConfig(
        protocol=Protocol(decision_mode="per-trial"),
        papa=papa_actor(decision=DecisionParams(sigma_pickup=truth["sigma"])),
    )
    ds = simulate_study(
        n_hhi=10, n_deception=0, n_informed=0, random_state=random_state, config=config
    )
    return pickup_decisions(ds)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--replicates", type=int, default=12)
    parser.add_argument("--plot", default=None, help="save the sigma recovery plot here")
    parser.add_argument(
        "--whole-study", type=int, default=6, help="replicates of whole simulated studies per sigma"
    )
    args = parser.parse_args()
    t_start = time.perf_counter()
    t0 = time.perf_counter()
    ds = simulate_study(random_state=SEED, jobs=JOBS)
    print(f"simulated the default study in {time.perf_counter() - t0:.1f} s")
    pickups, passes = speed(ds)

    fast = {"cv_folds": 0, "n_starts": 3}
    grid = pd.DataFrame(
        [
            {"sigma": s, "gamma": g, "kappa": 6.0}
            for s, g in itertools.product([1.5, 2.8, 5.0], [0.5, 1.5])
        ]
    )
    t0 = time.perf_counter()
    pick = parameter_recovery(
        ModelSimulator("pickup", table=pickups, delta="exponent"),
        grid,
        decision="pickup",
        n_replicates=args.replicates,
        fit_options={**fast, "delta": "exponent"},
        random_state=SEED,
        jobs=JOBS,
    )
    report(f"pick-up recovery on the HHI covariates ({time.perf_counter() - t0:.0f} s)", pick)
    grid_pass = pd.DataFrame(
        [
            {"sigma_s": s, "delta_s": d, "kappa": 6.0}
            for s, d in itertools.product([1.35, 1.45], [2.0, 6.0])
        ]
    )
    t0 = time.perf_counter()
    pas = parameter_recovery(
        ModelSimulator("pass", table=passes),
        grid_pass,
        decision="pass",
        n_replicates=max(args.replicates // 2, 5),
        fit_options=fast,
        random_state=SEED,
        jobs=JOBS,
    )
    report(f"pass recovery on the HHI covariates ({time.perf_counter() - t0:.0f} s)", pas)

    t0 = time.perf_counter()
    # the simulated humans' own height exponent, so the fit is the generating model
    humans = DecisionParams(pickup_height_exponent=HumanPopulation().pickup_height_exponent)
    full = parameter_recovery(
        simulated_pickups,
        [{"sigma": s} for s in (2.0, 2.8, 4.0)],
        decision="pickup",
        n_replicates=args.whole_study,
        fit_options={**fast, "params": humans},
        random_state=SEED,
        jobs=JOBS,
    )
    report(
        "pick-up recovery on whole simulated studies, 10 HHI pairs each "
        f"({time.perf_counter() - t0:.0f} s)",
        full,
    )
    print(
        "  (Protocol(decision_mode='per-trial'): each decision integrated once per trial and "
        "drawn as the likelihood assumes; the paper's continuous agent re-decides at every "
        "80 Hz update, and fitting its studies gives a larger, trial-level sigma: "
        "docs/fitting.md)"
    )
    if args.plot:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt

        fig, ax = plt.subplots(figsize=(5, 4))
        plot_recovery(pick, "sigma", ax=ax)
        fig.tight_layout()
        fig.savefig(args.plot, dpi=120)
        print(f"\nwrote {args.plot}")
    print(f"\nbenchmark total {time.perf_counter() - t_start:.0f} s")


if __name__ == "__main__":
    main()
