#!/usr/bin/python3
"""Experiment 05: heat maps of mean ARI and edge F1 over the paper's s_distance x s_coherence, per
condition, from the merged tables of fbm sweep (results/05_s_sweep/<condition>/table.csv).

The best cell (highest mean) is marked with a star; every cell whose 95 % BCa interval reaches the
best cell's lower bound (not distinguishable from the best at this n) with a dot. Writes
results/05_s_sweep/heatmaps.png and .svg and results/05_s_sweep/best.csv, and prints the table in
README form.

Usage: /usr/bin/python3 experiments/05_s_sweep/heatmaps.py
"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..")
RESULTS = os.path.join(ROOT, "results", "05_s_sweep")
CONDITIONS = ["human_rom", "human_dense", "dog_gait", "poor_rom", "noise_0.25", "noise_1", "noise_2"]
SCORES = [("ari", "mean ARI"), ("edge_f1", "mean edge F1")]


def read(condition):
    with open(os.path.join(RESULTS, condition, "table.csv")) as f:
        rows = list(csv.DictReader(f))
    sd = sorted({float(r["s-distance"]) for r in rows})
    sc = sorted({float(r["s-coherence"]) for r in rows})
    grids = {}
    for key, _ in SCORES:
        m = np.full((len(sc), len(sd)), np.nan)
        lo, hi = m.copy(), m.copy()
        for r in rows:
            i, j = sc.index(float(r["s-coherence"])), sd.index(float(r["s-distance"]))
            m[i, j] = float(r[key + "_mean"])
            lo[i, j] = float(r[key + "_ci_low"])
            hi[i, j] = float(r[key + "_ci_high"])
        grids[key] = (m, lo, hi)
    n = int(rows[0]["n"])
    return np.array(sd), np.array(sc), grids, n


def best_cells(m, lo, hi):
    i, j = np.unravel_index(np.nanargmax(m), m.shape)
    tied = hi >= lo[i, j]
    return (i, j), tied


def main():
    fig, axes = plt.subplots(len(SCORES), len(CONDITIONS), figsize=(3.1 * len(CONDITIONS), 6.4), constrained_layout=True)
    rows = []
    for c, condition in enumerate(CONDITIONS):
        sd, sc, grids, n = read(condition)
        for k, (key, label) in enumerate(SCORES):
            m, lo, hi = grids[key]
            (bi, bj), tied = best_cells(m, lo, hi)
            ax = axes[k, c]
            im = ax.imshow(m, origin="lower", cmap="viridis", vmin=np.nanmin(m), vmax=np.nanmax(m),
                           extent=[sd[0] - 0.125, sd[-1] + 0.125, sc[0] - 0.125, sc[-1] + 0.125], aspect="equal")
            ti, tj = np.nonzero(tied)
            ax.plot(sd[tj], sc[ti], "o", ms=2.2, color="white", alpha=0.8)
            ax.plot(sd[bj], sc[bi], "*", ms=11, color="red", markeredgecolor="white")
            ax.plot([sd[0], sd[-1]], [sc[0], sc[-1]], ":", color="white", lw=0.8)
            ax.set_title(f"{condition}: {label}", fontsize=9)
            ax.set_xlabel("s_distance", fontsize=8)
            if c == 0:
                ax.set_ylabel("s_coherence", fontsize=8)
            ax.tick_params(labelsize=7)
            fig.colorbar(im, ax=ax, shrink=0.75).ax.tick_params(labelsize=7)
            # The diagonal (one s for both criteria, as `fbm infer --s`), and s = 1.
            diag = [m[i, i] for i in range(min(len(sd), len(sc)))]
            d = int(np.nanargmax(diag))
            one = list(sd).index(1.0)
            rows.append({
                "condition": condition, "score": key, "n": n,
                "best_s_distance": sd[bj], "best_s_coherence": sc[bi], "best_mean": m[bi, bj],
                "best_ci_low": lo[bi, bj], "best_ci_high": hi[bi, bj],
                "tied_cells": int(tied.sum()), "cells": tied.size,
                "tied_s_distance_range": f"{sd[tj].min():g}..{sd[tj].max():g}",
                "tied_s_coherence_range": f"{sc[ti].min():g}..{sc[ti].max():g}",
                "best_diagonal_s": sd[d], "best_diagonal_mean": diag[d],
                "s1_mean": m[one, one], "s1_ci_low": lo[one, one], "s1_ci_high": hi[one, one],
                "s1_tied_with_best": bool(tied[one, one]),
            })
    fig.suptitle("Experiment 05: the paper's method over s_distance x s_coherence (star: best cell; dots: "
                 "cells whose 95 % interval reaches the best's; dotted: s_distance = s_coherence)", fontsize=10)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(RESULTS, "heatmaps." + ext), dpi=110)
    with open(os.path.join(RESULTS, "best.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        for r in rows:
            w.writerow({k: (f"{v:.4f}" if isinstance(v, float) else v) for k, v in r.items()})
    print("| condition | score | best (s_d, s_c) | best mean [95 % CI] | cells tied with the best | their s_d / s_c | best s_d = s_c | s = 1 [95 % CI] |")
    print("|---|---|---|---|---|---|---|---|")
    for r in rows:
        print(f"| {r['condition']} | {r['score']} | ({r['best_s_distance']:g}, {r['best_s_coherence']:g}) | "
              f"{r['best_mean']:.3f} [{r['best_ci_low']:.3f}, {r['best_ci_high']:.3f}] | {r['tied_cells']} of {r['cells']} | "
              f"{r['tied_s_distance_range']} / {r['tied_s_coherence_range']} | {r['best_diagonal_s']:g} ({r['best_diagonal_mean']:.3f}) | "
              f"{r['s1_mean']:.3f} [{r['s1_ci_low']:.3f}, {r['s1_ci_high']:.3f}]{'' if r['s1_tied_with_best'] else ' (below)'} |")


if __name__ == "__main__":
    main()
