#!/usr/bin/python3
"""Plots the pairwise statistics' time against M(M-1)/2 x N from the Google Benchmark sweep.

  build/tests/infer_benchmark --benchmark_filter='PairwiseSweep|PairwiseVsBare' \
      --benchmark_out=results/speed/sweep.json --benchmark_out_format=json
  /usr/bin/python3 results/speed/sweep.py results/speed/sweep.json -o results/speed/sweep.png

The bare pass (a running min/max of the squared distance, float, vectorised: the least work any
R^E needs) is drawn as a line through its measured rate on 400 x 30 000.
"""

import argparse
import json

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("json")
    ap.add_argument("-o", "--out", default="sweep.png")
    args = ap.parse_args()
    runs = json.load(open(args.json))["benchmarks"]
    sweep = [r for r in runs if r["name"].startswith("BM_PairwiseSweep")]
    bare = [r for r in runs if r["name"].startswith("BM_PairwiseVsBarePass")]
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    by_m = {}
    for r in sweep:
        by_m.setdefault(int(r["markers"]), []).append((r["pair_frames"], r["real_time"] / 1000.0))
    for m, pts in sorted(by_m.items()):
        pts.sort()
        ax.loglog([p for p, _ in pts], [t for _, t in pts], "o-", label=f"fbm, M = {m}")
    if bare:
        pf = 400 * 399 / 2 * 30000
        rate = pf / bare[0]["bare_s"]
        xs = [min(p for p, _ in sum(by_m.values(), [])), max(p for p, _ in sum(by_m.values(), []))]
        ax.loglog(xs, [x / rate for x in xs], "k--", label="bare pass (min/max of d^2)")
    ax.set_xlabel("pair-frames M(M-1)/2 x N")
    ax.set_ylabel("time (s), 2 threads")
    ax.set_title("Pairwise ranges R^E and R^c (exact), frames N = 1e3..1e5")
    ax.grid(True, which="both", alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(args.out, dpi=120)
    print("wrote", args.out)


if __name__ == "__main__":
    main()
