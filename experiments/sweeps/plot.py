#!/usr/bin/python3
"""Accuracy against artefacts and bodies, from the merged tables of experiments/sweeps/run.sh
(results/sweeps/<name>/table.csv and table_paired.csv): mean ARI and edge F1 with their 95 %
intervals per level, both methods, and the paired difference auto minus paper. Writes
results/sweeps/artefacts.{png,svg} and prints the README tables.
Usage: /usr/bin/python3 experiments/sweeps/plot.py"""
import csv
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt

ROOT = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "results", "sweeps")
ARTEFACTS = [("noise", "noise sigma (mm)"), ("breathing", "breathing (mm)"), ("sta", "soft tissue (mm/rad)"),
             ("occlusion", "occluded fraction")]


def read(name):
    with open(os.path.join(ROOT, name, "table.csv")) as f:
        cells = list(csv.DictReader(f))
    with open(os.path.join(ROOT, name, "table_paired.csv")) as f:
        paired = list(csv.DictReader(f))
    return cells, paired


def main():
    fig, axes = plt.subplots(2, len(ARTEFACTS) + 1, figsize=(4.2 * (len(ARTEFACTS) + 1), 7), constrained_layout=True)
    tables = []
    for c, (axis, label) in enumerate(ARTEFACTS + [("body", "body")]):
        name = "bodies" if axis == "body" else "artefacts_" + axis
        cells, paired = read(name)
        levels = list(dict.fromkeys(r[axis] for r in cells))
        for k, score in enumerate(("ari", "edge_f1")):
            ax = axes[k, c]
            for m, (method, colour) in enumerate((("paper", "tab:blue"), ("auto", "tab:orange"))):
                rows = [r for r in cells if r["method"] == method]
                x = list(range(len(levels))) if axis == "body" else [float(r[axis]) for r in rows]
                y = [float(r[score + "_mean"]) for r in rows]
                lo = [float(r[score + "_mean"]) - float(r[score + "_ci_low"]) for r in rows]
                hi = [float(r[score + "_ci_high"]) - float(r[score + "_mean"]) for r in rows]
                if axis == "body":
                    x = [v + (m - 0.5) * 0.3 for v in x]
                    ax.bar(x, y, width=0.3, yerr=[lo, hi], color=colour, label=method, capsize=3)
                else:
                    ax.errorbar(x, y, yerr=[lo, hi], marker="o", color=colour, label=method, capsize=3)
            if axis == "body":
                ax.set_xticks(range(len(levels)))
                ax.set_xticklabels(levels, fontsize=8)
            ax.set_xlabel(label)
            ax.set_ylabel("mean " + ("ARI" if score == "ari" else "edge F1"))
            ax.set_ylim(0, 1.02)
            ax.legend(fontsize=8)
        for r in cells:
            if r["method"] != "auto":
                continue
            p = {x["score"]: x for x in paired if x[axis] == r[axis]}
            paper = [x for x in cells if x["method"] == "paper" and x[axis] == r[axis]][0]
            tables.append((name, axis, r[axis], paper, r, p))
    fig.suptitle("The human ROM with the demo's artefacts, one varied (20 captures per level; 95 % BCa intervals); "
                 "and each body (right)", fontsize=10)
    for ext in ("png", "svg"):
        fig.savefig(os.path.join(ROOT, "artefacts." + ext), dpi=100)
    print("| sweep | level | paper ARI [95 % CI] | auto ARI [95 % CI] | auto - paper ARI [95 % CI], Holm p | paper F1 | auto F1 | auto - paper F1 [95 % CI] | groups paper / auto |")
    print("|---|---|---|---|---|---|---|---|---|")
    for name, axis, level, paper, auto, p in tables:
        f = lambda r, s: "%.3f [%.3f, %.3f]" % (float(r[s + "_mean"]), float(r[s + "_ci_low"]), float(r[s + "_ci_high"]))
        d = lambda s: "%+.3f [%+.3f, %+.3f]" % (float(p[s]["mean_difference"]), float(p[s]["ci_low"] or 0), float(p[s]["ci_high"] or 0))
        print(f"| {axis} | {level} | {f(paper, 'ari')} | {f(auto, 'ari')} | {d('ari')}, p {float(p['ari']['p_holm']):.2g} | "
              f"{float(paper['edge_f1_mean']):.3f} | {float(auto['edge_f1_mean']):.3f} | {d('edge_f1')} | "
              f"{float(paper['groups_mean']):.1f} / {float(auto['groups_mean']):.1f} |")


if __name__ == "__main__":
    main()
