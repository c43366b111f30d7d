"""Experiment 07's tables for README.md from results/07_artefact_check (events.csv, findings.csv, real.csv).

    /usr/bin/python3 experiments/07_artefact_check/summary.py [DIR] [--compare NAME=DIR ...]

--compare adds, per condition and model, the recall of each kind and the false findings per
minute of other runs (e.g. other --z-limit values) beside DIR's.
"""
import argparse
import csv
import os


def rows(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def pct(k, n):
    return f"{int(k)}/{int(n)}" if int(n) else "-"


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("dir", nargs="?", default="results/07_artefact_check")
    ap.add_argument("--compare", nargs="*", default=[])
    a = ap.parse_args()
    ev = rows(os.path.join(a.dir, "events.csv"))
    fi = {(r["condition"], r["model"]): r for r in rows(os.path.join(a.dir, "findings.csv"))}
    kinds = ["swap", "jump", "slide", "spike"]
    print("| condition | model | " + " | ".join(f"{k} recall [95 % CI] (right kind, IoU)" for k in kinds) +
          " | precision [95 % CI] | false / min | false / min, no events |")
    print("|---|---|" + "---|" * (len(kinds) + 3))
    by = {}
    for r in ev:
        by.setdefault((r["condition"], r["model"]), {})[r["kind"]] = r
    for (cond, model), kk in by.items():
        cells = []
        for k in kinds:
            r = kk[k]
            cells.append(f"{float(r['recall']):.2f} [{float(r['recall_ci_low']):.2f}, {float(r['recall_ci_high']):.2f}] "
                         f"({pct(r['kind_right'], r['detected'])}, {r['mean_iou']})")
        f = fi[(cond, model)]
        cells.append(f"{float(f['precision']):.2f} [{float(f['precision_ci_low']):.2f}, {float(f['precision_ci_high']):.2f}]")
        cells.append(f"{float(f['false_per_minute']):.2f}")
        cells.append(f"{float(f['clean_false_per_minute']):.2f}")
        print(f"| {cond} | {model} | " + " | ".join(cells) + " |")
    print()
    print("Checkable events only (every marker of the event has a group mate in the model):")
    print()
    print("| condition | model | " + " | ".join(f"{k}" for k in kinds) + " |")
    print("|---|---|" + "---|" * len(kinds))
    for (cond, model), kk in by.items():
        print(f"| {cond} | {model} | " + " | ".join(
            f"{pct(kk[k]['checkable_detected'], kk[k]['checkable'])}" for k in kinds) + " |")
    for spec in a.compare:
        name, d = spec.split("=", 1)
        ev2 = rows(os.path.join(d, "events.csv"))
        fi2 = {(r["condition"], r["model"]): r for r in rows(os.path.join(d, "findings.csv"))}
        print()
        print(f"{name}:")
        print()
        print("| condition | model | " + " | ".join(kinds) + " | precision | false / min, no events |")
        print("|---|---|" + "---|" * (len(kinds) + 2))
        by2 = {}
        for r in ev2:
            by2.setdefault((r["condition"], r["model"]), {})[r["kind"]] = r
        for (cond, model), kk in by2.items():
            f = fi2[(cond, model)]
            print(f"| {cond} | {model} | " + " | ".join(f"{float(kk[k]['recall']):.2f}" for k in kinds) +
                  f" | {float(f['precision']):.2f} | {float(f['clean_false_per_minute']):.2f} |")
    real = os.path.join(a.dir, "real.csv")
    if os.path.exists(real):
        print()
        print("| file | markers | frames | groups | checked | swap | jump | slide | spike |")
        print("|---|---|---|---|---|---|---|---|---|")
        for r in rows(real):
            print(f"| {r['file']} | {r['markers']} | {r['frames']} | {r['groups']} | {r['checked']} | {r['swap']} | "
                  f"{r['jump']} | {r['slide']} | {r['spike']} |")


if __name__ == "__main__":
    main()
