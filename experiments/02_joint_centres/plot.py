#!/usr/bin/python3
"""Figure of experiment 02, table A: centre error against the range of motion (Ehrig protocol).

Reads results/02_joint_centres/ehrig_protocol.csv (written by fbm_exp02_joint_centres) and writes
results/02_joint_centres/ehrig_protocol.png beside it. It recomputes nothing.

    /usr/bin/python3 experiments/02_joint_centres/plot.py [results/02_joint_centres]
"""
import csv
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    folder = sys.argv[1] if len(sys.argv) > 1 else "results/02_joint_centres"
    rows = list(csv.DictReader(open(os.path.join(folder, "ehrig_protocol.csv"))))
    labels = {"score_static_shape": "SCoRE (static-frame shape)", "score_mean_shape": "SCoRE (mean shape)",
              "sphere_one_marker": "sphere fit, one child marker"}
    fig, ax = plt.subplots(figsize=(6.4, 4.2))
    for method, label in labels.items():
        r = [x for x in rows if x["method"] == method]
        rom = [float(x["rom_deg"]) for x in r]
        med = [float(x["median_error_mm"]) for x in r]
        lo = [float(x["median_ci_low"]) for x in r]
        hi = [float(x["median_ci_high"]) for x in r]
        p95 = [float(x["p95_error_mm"]) for x in r]
        line, = ax.plot(rom, med, marker="o", label=label + ": median")
        ax.fill_between(rom, lo, hi, color=line.get_color(), alpha=0.25)
        ax.plot(rom, p95, linestyle="--", color=line.get_color(), label=label + ": 95th percentile")
    ax.axhline(3.0, color="grey", linewidth=0.8)
    ax.text(90, 3.2, "3 mm", ha="right", color="grey", fontsize=8)
    ax.set_xscale("log")
    ax.set_yscale("log")
    ax.set_xticks([5, 10, 20, 30, 45, 60, 90])
    ax.set_xticklabels(["5", "10", "20", "30", "45", "60", "90"])
    ax.set_xlabel("range of motion (deg)")
    ax.set_ylabel("centre error (mm)")
    ax.set_title("Ball joint, 4 markers per segment, 1 mm noise, %s trials per range" % rows[0]["trials"], fontsize=9)
    ax.legend(fontsize=7)
    fig.tight_layout()
    out = os.path.join(folder, "ehrig_protocol.png")
    tmp = out + ".tmp.png"
    fig.savefig(tmp, dpi=120)
    os.replace(tmp, out)
    print("wrote", out)


if __name__ == "__main__":
    main()
