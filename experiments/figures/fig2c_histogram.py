#!/usr/bin/python3
"""Fig. 2c of the seed paper: the histogram of the R^c values of all marker pairs with the fitted
mixture's components, mu1, the crossing o(g1, g2) and T(s) for several s (eq. 5).
Usage: fig2c_histogram.py CASE_DIR  (writes CASE_DIR/fig2c_histogram.{png,svg})"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from fbm_figures import load_matrix, load_model, save, threshold


def main():
    case = sys.argv[1]
    model = load_model(case)
    t = model["thresholds"]["coherence"]
    _, m = load_matrix(os.path.join(case, "coherence_range.csv"))
    v = m[np.triu_indices_from(m, 1)]
    v = v[np.isfinite(v)]
    if t.get("transform") == "log":
        v = np.log(v[v > 0])
    fig, ax = plt.subplots(figsize=(7.5, 4.2), constrained_layout=True)
    ax.hist(v, bins=80, density=True, color="0.75", label=f"R^c of {v.size} pairs")
    x = np.linspace(v.min(), v.max(), 800)
    total = np.zeros_like(x)
    for k, c in enumerate(t["components"]):
        y = c["weight"] * np.exp(-0.5 * ((x - c["mean"]) / c["sd"]) ** 2) / (c["sd"] * np.sqrt(2 * np.pi))
        total += y
        ax.plot(x, y, lw=1, label=f"g{k + 1}: w {c['weight']:.2f}, mean {c['mean']:.3g}, sd {c['sd']:.3g}")
    ax.plot(x, total, "k", lw=1.2, label=f"mixture ({t['selector']}, {len(t['components'])} components)")
    ax.axvline(t["mu1"], color="tab:blue", ls="--", lw=1, label=f"mu1 = {t['mu1']:.3g}")
    ax.axvline(t["o"], color="tab:red", ls="--", lw=1, label=f"o(g1, g2) = {t['o']:.3g}")
    for s in (0.5, 1.5, 2.0, 2.5):
        ax.axvline(threshold(t, s), color="tab:green", ls=":", lw=1)
        ax.text(threshold(t, s), ax.get_ylim()[1] * 0.92, f"s={s:g}", rotation=90, fontsize=7, color="tab:green", ha="right")
    ax.set_xlabel("R^c" + (" (log)" if t.get("transform") == "log" else ""))
    ax.set_ylabel("density")
    ax.set_title(f"R^c histogram and mixture: {model['source']['file'].split('/')[-1]} (T(1) = o; dotted: T(s))", fontsize=9)
    ax.legend(fontsize=7)
    save(fig, case, "fig2c_histogram")
    plt.close(fig)


if __name__ == "__main__":
    main()
