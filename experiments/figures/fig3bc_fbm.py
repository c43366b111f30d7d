#!/usr/bin/python3
"""Fig. 3b/3c of the seed paper: the FBM drawn at the most static frame: markers coloured by group,
parent links between group centroids, the root group's centroid marked.
Usage: fig3bc_fbm.py CASE_DIR  (writes CASE_DIR/fig3bc_fbm.{png,svg} from model.json and
static_frame.csv)"""
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt
import numpy as np

from fbm_figures import group_colours, load_model, load_static_frame, save


def main():
    case = sys.argv[1]
    model = load_model(case)
    pos = load_static_frame(case)
    up = model["tdcb"]["up"] if model["tdcb"]["up"] in ("x", "y", "z") else "z"
    # Draw with the capture's vertical up.
    axes = {"x": (1, 2, 0), "y": (2, 0, 1), "z": (0, 1, 2)}[up]
    groups = model["groups"]
    colours = group_colours(len(groups))
    fig = plt.figure(figsize=(7.5, 7.5), constrained_layout=True)
    ax = fig.add_subplot(projection="3d")
    centroid = {}
    for g in groups:
        p = np.array([pos[m] for m in g["markers"] if m in pos and np.all(np.isfinite(pos[m]))])
        if p.size == 0:
            continue
        p = p[:, axes]
        centroid[g["id"]] = p.mean(axis=0)
        ax.scatter(p[:, 0], p[:, 1], p[:, 2], color=colours[g["id"]], s=22, depthshade=False,
                   label=f"G{g['id']} ({len(g['markers'])})")
    for g in groups:
        if g["parent"] is not None and g["id"] in centroid and g["parent"] in centroid:
            a, b = centroid[g["id"]], centroid[g["parent"]]
            ax.plot([a[0], b[0]], [a[1], b[1]], [a[2], b[2]], color="0.3", lw=1.2)
    r = centroid.get(model["root_group"])
    if r is not None:
        ax.scatter([r[0]], [r[1]], [r[2]], marker="*", s=220, color="red", depthshade=False, label="root")
    unassigned = [pos[m] for m in model.get("unassigned", []) if m in pos and np.all(np.isfinite(pos[m]))]
    if unassigned:
        u = np.array(unassigned)[:, axes]
        ax.scatter(u[:, 0], u[:, 1], u[:, 2], marker="x", color="k", s=20, label="unassigned")
    allp = np.array([centroid[k] for k in centroid])
    span = max(np.ptp(allp, axis=0).max(), 1.0)
    mid = allp.mean(axis=0)
    for f, c in zip((ax.set_xlim, ax.set_ylim, ax.set_zlim), mid):
        f(c - 0.6 * span, c + 0.6 * span)
    ax.set_box_aspect((1, 1, 1))
    ax.view_init(elev=12, azim=-60)
    ax.set_xlabel("mm")
    ax.set_title(f"FBM at the most static frame (frame {model['tdcb']['static_frame']}): "
                 f"{model['source']['file'].split('/')[-1]}, {len(groups)} groups", fontsize=9)
    ax.legend(fontsize=6, ncol=2, loc="upper left")
    save(fig, case, "fig3bc_fbm")
    plt.close(fig)


if __name__ == "__main__":
    main()
