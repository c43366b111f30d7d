"""The README's tables of experiment 06 from results/06_gap_filling/{table,paired}.csv.

    /usr/bin/python3 experiments/06_gap_filling/summary.py [results/06_gap_filling]
"""
import csv
import os
import sys


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def num(x):
    return float(x) if x not in ("", "nan") else float("nan")


def cell(r, key="median"):
    v, lo, hi = num(r[key + "_mm"]), num(r[key + "_ci_low"]), num(r[key + "_ci_high"])
    return f"{v:.2f} [{lo:.2f}, {hi:.2f}]"


def main():
    here = os.path.dirname(os.path.abspath(__file__))
    out = sys.argv[1] if len(sys.argv) > 1 else os.path.join(here, "..", "..", "results", "06_gap_filling")
    table, paired = rows(os.path.join(out, "table.csv")), rows(os.path.join(out, "paired.csv"))
    gaps = []
    for r in table:
        if r["gap"] not in gaps:
            gaps.append(r["gap"])
    conditions = []
    for r in table:
        if (r["condition"], r["fraction"]) not in conditions:
            conditions.append((r["condition"], r["fraction"]))
    print("Median error, mm [95 % CI over captures], and the share of removed samples each method filled:\n")
    print("| condition | occluded | gap | fbm, 3+ mates seen | fbm, all | linear | spline | PCA |")
    print("|---|---|---|---|---|---|---|---|")
    for condition, fraction in conditions:
        for gap in gaps:
            sel = {(r["method"], r["subset"]): r for r in table
                   if r["condition"] == condition and r["fraction"] == fraction and r["gap"] == gap}
            if not sel:
                continue
            cells = []
            for key in [("fbm", "three_mates"), ("fbm", "all"), ("linear", "all"), ("spline", "all"), ("pca", "all")]:
                r = sel.get(key)
                cells.append("-" if r is None else f"{cell(r)} ({100 * num(r['filled_fraction']):.0f} %)")
            print(f"| {condition} | {100 * num(fraction):.0f} % | {gap} | " + " | ".join(cells) + " |")
    print("\nPaired per capture on the samples both filled: fbm's median minus the baseline's, mm [95 % CI], "
          "captures where fbm is lower:\n")
    print("| condition | occluded | gap | - linear | - spline | - PCA |")
    print("|---|---|---|---|---|---|")
    for condition, fraction in conditions:
        for gap in gaps:
            sel = {r["baseline"]: r for r in paired if r["condition"] == condition and r["fraction"] == fraction and r["gap"] == gap}
            if not sel:
                continue
            cells = []
            for base in ["linear", "spline", "pca"]:
                r = sel.get(base)
                cells.append("-" if r is None else
                             f"{num(r['difference_mm']):+.2f} [{num(r['ci_low']):+.2f}, {num(r['ci_high']):+.2f}] {r['fbm_better_captures']}/{r['captures']}")
            print(f"| {condition} | {100 * num(fraction):.0f} % | {gap} | " + " | ".join(cells) + " |")


if __name__ == "__main__":
    main()
