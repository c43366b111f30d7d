#!/usr/bin/python3
"""Fig. 2a/2b of the seed paper: the R^c and R^E matrices of a capture with the markers in TDCB
order (grouped, each group in TDCB order) and the inferred groups outlined.
Usage: fig2ab_matrices.py CASE_DIR  (writes CASE_DIR/fig2a_coherence.{png,svg}, fig2b_distance.*)"""
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.patches as patches
import matplotlib.pyplot as plt
import numpy as np

from fbm_figures import figure_order, load_matrix, load_model, save


def draw(case, model, matrix_file, title, name):
    labels, m = load_matrix(os.path.join(case, matrix_file))
    order, group_of = figure_order(model)
    order = [x for x in order if x in labels]
    idx = [labels.index(x) for x in order]
    a = m[np.ix_(idx, idx)]
    n = len(order)
    fig, ax = plt.subplots(figsize=(7.5, 6.6), constrained_layout=True)
    finite = a[np.isfinite(a)]
    vmax = np.percentile(finite, 95) if finite.size else 1
    im = ax.imshow(a, cmap="magma_r", vmin=0, vmax=vmax, interpolation="nearest")
    start = 0
    while start < n:
        g = group_of[order[start]]
        end = start
        while end + 1 < n and group_of[order[end + 1]] == g:
            end += 1
        if g >= 0:
            ax.add_patch(patches.Rectangle((start - 0.5, start - 0.5), end - start + 1, end - start + 1, fill=False,
                                           edgecolor="cyan", lw=1.4))
        start = end + 1
    fs = 7 if n <= 50 else 4
    ax.set_xticks(range(n))
    ax.set_yticks(range(n))
    ax.set_xticklabels(order, rotation=90, fontsize=fs)
    ax.set_yticklabels(order, fontsize=fs)
    fig.colorbar(im, ax=ax, shrink=0.8, label=title + " (mm)" if "E" in title else title)
    ax.set_title(f"{title}: {model['source']['file'].split('/')[-1]}, {len(model['groups'])} groups outlined, "
                 f"markers in TDCB order by group", fontsize=9)
    save(fig, case, name)
    plt.close(fig)


def main():
    case = sys.argv[1]
    model = load_model(case)
    draw(case, model, "coherence_range.csv", "R^c", "fig2a_coherence")
    draw(case, model, "distance_range.csv", "R^E", "fig2b_distance")


if __name__ == "__main__":
    main()
