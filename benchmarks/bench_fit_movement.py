"""Recovery of each participant's movement parameters (equations 1-2) and noise by fit_movement.

Simulated studies (3 HHI pairs and 1 HAI-informed session each, so 7 simulated humans a
study, with the simulator's between-person spread of the gains) are fitted by
:func:`papa_analysis.fit.fit_movement`; each estimate is compared with the human's true
value (the dataset's provenance). Per parameter the script prints the median absolute
relative error, the median signed relative error (bias) and the coverage of the 95 %
percentile bootstrap intervals, beside two baselines measured on the same humans:

- ``naive LS``: ordinary least squares on finite differences of the same movements (same
  goals, same movements left out by the speed fit's trimming, same Euler correction):
  heading ``phi'' = -b_g phi' - k_g K(d) e`` on the same rows as ours but without
  instruments; speed ``v'' = -b_v v' - k_v v + k_v V_max (1 - exp(-d))`` with central
  differences of the chord speeds;
- ``default``: the population's central value (PAPA's gains, the population's noise and
  mean reaction delay), i.e. not fitting at all.

The seeds differ from those on which the estimator's settings were chosen (11-13).

Run: .venv/bin/python benchmarks/bench_fit_movement.py [--studies 6] [--trials 60]
[--blocks 1] [--boot 200]
"""

from __future__ import annotations

import argparse
import time

import numpy as np
import pandas as pd

from papa_analysis.fit import fit_movement
from papa_analysis.fit import movement as fm
from papa_analysis.fit.movement import GAINS, NOISE
from papa_analysis.fit.movement_paths import hand_movements
from papa_analysis.fit.movement_speed import fit_speed
from papa_analysis.model.params import MovementParams
from papa_analysis.simulate import HumanPopulation, StudyConfig, papa_actor, simulate_study
from papa_analysis.simulate.protocol import Protocol

FIRST_SEED = 2101
DT = 1.0 / Protocol().update_rate_hz


def _truth(actor: dict, name: str) -> float:
    for group in ("movement", "noise"):
        if name in actor[group]:
            return float(actor[group][name])
    return float(actor[name])


def _defaults() -> dict[str, float]:
    papa = papa_actor()
    pop = HumanPopulation()
    out = {name: float(getattr(papa.movement, name)) for name in GAINS}
    out.update({name: float(getattr(pop.noise, name)) for name in NOISE})
    out["reaction_delay_s"] = float(pop.reaction_delay_s[0])
    return out


def _naive(ds, pid: str) -> dict[str, float]:
    """Naive least-squares gains of one participant (see the module's description)."""
    moves = hand_movements(ds, [pid], MovementParams().arrival_tolerance_m)
    data = fm._collect(moves, pid, ds.geometry, fm._arm_lengths(ds), DT)
    fit = fit_speed(data.speed)
    used = fit.used if fit is not None else np.ones(data.n, dtype=bool)
    out = {}
    h = data.heading
    keep = used & (h.rows > 0)
    b_g, k_g = np.linalg.solve(h.xx[keep].sum(0), h.xa[keep].sum(0))
    euler = 1.0 + b_g * DT / 2.0
    out["b_g"], out["k_g"] = b_g / euler, k_g / euler
    rows = np.flatnonzero((moves.table["participant_id"] == pid).to_numpy())
    design, target = [], []
    for j in np.flatnonzero(used):
        t, x, y = moves.samples(int(rows[j]))
        gx, gy = moves.table[["goal_x", "goal_y"]].iloc[rows[j]]
        t, x, y = t[1:], x[1:], y[1:]
        if t.size < 6:
            continue
        mid = (t[1:] + t[:-1]) / 2.0
        v = np.hypot(np.diff(x), np.diff(y)) / np.diff(t)
        d = np.hypot(gx - (x[1:] + x[:-1]) / 2.0, gy - (y[1:] + y[:-1]) / 2.0)
        dv = np.gradient(v, mid)
        ddv = np.gradient(dv, mid)
        design.append(np.column_stack([-dv, -v, 1.0 - np.exp(-d)]))
        target.append(ddv)
    b_v, k_v, c = np.linalg.lstsq(np.concatenate(design), np.concatenate(target), rcond=None)[0]
    euler = 1.0 + b_v * DT / 2.0
    out["b_v"], out["k_v"], out["v_max_mps"] = b_v / euler, k_v / euler, c / k_v
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--studies", type=int, default=6)
    parser.add_argument("--trials", type=int, default=60)
    parser.add_argument("--blocks", type=int, default=1)
    parser.add_argument("--boot", type=int, default=200)
    args = parser.parse_args()
    defaults = _defaults()
    rows = []
    t_sim = t_fit = 0.0
    for k in range(args.studies):
        start = time.perf_counter()
        config = StudyConfig(protocol=Protocol(n_blocks=args.blocks, n_trials=args.trials))
        ds = simulate_study(
            n_hhi=3, n_deception=0, n_informed=1, random_state=FIRST_SEED + k, config=config
        )
        t_sim += time.perf_counter() - start
        start = time.perf_counter()
        fit = fit_movement(ds, n_boot=args.boot, random_state=k)
        t_fit += time.perf_counter() - start
        actors = ds.meta.provenance["actors"]
        for pid, part in fit[fit["fitted"]].groupby("participant_id", observed=True):
            naive = _naive(ds, str(pid))
            for r in part.itertuples(index=False):
                truth = _truth(actors[str(pid)], r.parameter)
                rows.append(
                    {
                        "parameter": r.parameter,
                        "ours": r.estimate / truth - 1.0,
                        "covered": r.ci_low <= truth <= r.ci_high,
                        "naive": naive[r.parameter] / truth - 1.0
                        if r.parameter in naive
                        else np.nan,
                        "default": defaults[r.parameter] / truth - 1.0,
                    }
                )
    table = pd.DataFrame(rows)
    order = [*GAINS, "reaction_delay_s", *NOISE]
    print(
        f"{args.studies} studies x 7 humans, {args.blocks} block(s) x {args.trials} trials, "
        f"{args.boot} bootstrap replicates; simulate {t_sim:.1f} s, fit {t_fit:.1f} s"
    )
    print(
        "| parameter | humans | ours: median abs. error | ours: median signed error "
        "| 95 % interval coverage | naive LS: median abs. error | naive LS: median signed "
        "error | default: median abs. error |"
    )
    print("| --- | --- | --- | --- | --- | --- | --- | --- |")
    for name in order:
        g = table[table["parameter"] == name]
        if g.empty:
            continue
        naive = g["naive"].abs().median()
        naive_text = "-" if np.isnan(naive) else f"{100 * naive:.1f} %"
        signed = "-" if np.isnan(naive) else f"{100 * g['naive'].median():+.1f} %"
        print(
            f"| {name} | {len(g)} | {100 * g['ours'].abs().median():.1f} % "
            f"| {100 * g['ours'].median():+.1f} % | {g['covered'].mean():.0%} "
            f"| {naive_text} | {signed} | {100 * g['default'].abs().median():.1f} % |"
        )


if __name__ == "__main__":
    main()
